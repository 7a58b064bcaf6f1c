# GRANULAR-WET top-level targets. Everything lives in .venv (Python, LAMMPS, MPICH) and build/.
SHELL := /bin/bash
VENV    := .venv
PY      := $(VENV)/bin/python
STAMP   := $(VENV)/.requirements-installed
PLUGIN  := build/granularwetplugin.so
JOBS    ?= 2
PYTEST_ARGS ?=

.PHONY: build venv test test-law test-lammps demo clean distclean

build: $(PLUGIN)

venv: $(STAMP)

$(STAMP): requirements.txt pyproject.toml
	@test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	$(PY) -m pip install --quiet --no-deps --no-build-isolation -e .
	@touch $@

build/CMakeCache.txt: $(STAMP) CMakeLists.txt
	cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DGRANULAR_WET_VENV=$(abspath $(VENV)) > build.log 2>&1 || (cat build.log; exit 1)
	@touch $@

$(PLUGIN): build/CMakeCache.txt $(wildcard src-granular-wet/*.h src-granular-wet/*.cpp src-granular-wet/law/*.h tests/law/*.cpp tests/law/*.h)
	cmake --build build -j $(JOBS)
	@touch $@

test: build
	cd build && ctest --output-on-failure
	$(PY) -m pytest tests $(PYTEST_ARGS)

test-law: build
	cd build && ctest --output-on-failure

test-lammps: build
	$(PY) -m pytest tests $(PYTEST_ARGS)

demo: build
	$(PY) -m granular_wet.demo --out build/demo

clean:
	rm -rf build build.log

distclean: clean
	rm -rf $(VENV)
