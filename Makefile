# GRANULAR-WET top-level targets. Everything lives in .venv (Python, LAMMPS, MPICH) and build/.
SHELL := /bin/bash
.SHELLFLAGS := -o pipefail -c
VENV    := .venv
PY      := $(VENV)/bin/python
STAMP   := $(VENV)/.requirements-installed
PLUGIN  := build/granularwetplugin.so
JOBS    ?= 2
PYTEST_ARGS ?=

.PHONY: build venv test test-long test-law test-lammps demo bench bench-quick stress cluster-check campaign reproduction clean distclean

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

# make test: the law tests and every pytest test but the long protocol validations (marked
# slow), which make test-long runs
test: build
	cd build && ctest --output-on-failure
	$(PY) -m pytest tests -m "not slow" $(PYTEST_ARGS)

test-long: build
	$(PY) -m pytest tests -m slow $(PYTEST_ARGS)

test-law: build
	cd build && ctest --output-on-failure

test-lammps: build
	$(PY) -m pytest tests -m "not slow" $(PYTEST_ARGS)

demo: build
	$(PY) -m granular_wet.demo --out build/demo

# Benchmarks (about 40 min on 2 cores, the sum of its parts): tables and figures go to
# results/bench/, the Pareto runs to runs/pareto (resumable). See docs/benchmarks.md.
GENERIC := build/generic/granularwetplugin.so
$(GENERIC): build/CMakeCache.txt $(wildcard src-granular-wet/*.h src-granular-wet/*.cpp src-granular-wet/law/*.h)
	cmake -S . -B build/generic -DCMAKE_BUILD_TYPE=Release -DGRANULAR_WET_NATIVE=OFF -DGRANULAR_WET_VENV=$(abspath $(VENV)) > build/generic.log 2>&1 || (cat build/generic.log; exit 1)
	cmake --build build/generic --target granularwetplugin -j $(JOBS)
	@touch $@

BENCH_OUT := results/bench
bench: build $(GENERIC)
	@mkdir -p $(BENCH_OUT)
	$(PY) bench/throughput.py --natoms 4000 32000 --ranks 1 2 --repeats 3 --steps 1000 --csv $(BENCH_OUT)/throughput.csv | tee $(BENCH_OUT)/throughput.txt
	$(PY) bench/throughput.py --packing fcc --repeats 3 --steps 1000 --csv $(BENCH_OUT)/throughput_fcc.csv | tee $(BENCH_OUT)/throughput_fcc.txt
	$(PY) bench/collision.py --csv $(BENCH_OUT)/collision.csv | tee $(BENCH_OUT)/collision.txt
	$(PY) -m granular_wet campaign run bench/pareto.toml
	$(PY) bench/pareto.py runs/pareto --csv $(BENCH_OUT)/pareto.csv --figure $(BENCH_OUT)/pareto | tee $(BENCH_OUT)/pareto.txt
	$(PY) bench/scaling.py --csv $(BENCH_OUT)/scaling.csv --figure $(BENCH_OUT)/scaling | tee $(BENCH_OUT)/scaling.txt

# a few minutes: every benchmark script once on small inputs (what the test suite also checks)
bench-quick: build $(GENERIC)
	$(PY) bench/throughput.py --natoms 500 --steps 100 --warmup 20 --repeats 1
	$(PY) bench/collision.py --fractions 0.05 0.02

# Numerical-stability stress suite (about 10 min): table in results/stress/
stress: build
	@mkdir -p results/stress
	$(PY) stress/stress.py --csv results/stress/stress.csv | tee results/stress/stress.txt

# In-tree LAMMPS (Debian source package) with Open MPI and our styles compiled in; runs the
# many-grain tests and two protocol decks under mpirun (about 30 min; not part of 'make test')
cluster-check: build
	.ci/cluster-check

# The reproduction study (studies/reproduction/): its campaign (round 2; many hours on 2 cores,
# resumable, skips what the study's archive/ already holds), then its tables, figures and
# report.md. Round 1 (printed law, quench at percolation) is archived in its round1_* folder.
STUDY := studies/reproduction
ROUND1 := $(STUDY)/round1_paper_law_early_quench
REPRO_ROUND2 := $(PY) $(STUDY)/reproduction.py --cost-reference $(ROUND1)/campaign.toml
REPRO_ROUND1 := $(PY) $(STUDY)/reproduction.py --campaign $(ROUND1)/campaign.toml
campaign: build
	$(PY) -m granular_wet campaign run $(STUDY)/campaign.toml
	$(REPRO_ROUND2)

# tables, figures and the reports of both rounds (with the open-questions study's section)
# again from the committed archives (seconds)
reproduction: venv
	$(PY) studies/open_questions/open_questions.py
	$(REPRO_ROUND2)
	$(REPRO_ROUND1)

clean:
	rm -rf build build.log

distclean: clean
	rm -rf $(VENV)
