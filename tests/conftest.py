"""Shared pytest setup: make the wheel's libmpi loadable and expose the plugin/launcher paths."""

import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
VENV = Path(sys.prefix)

# The lammps Python module (unlike the lmp launcher) does not put the mpich wheel's libmpi on
# the loader path: load it before any test imports lammps (granular_wet.lammps() does the same).
from granular_wet.plugin_path import plugin_file  # noqa: E402
from granular_wet.session import load_mpi, lmp_executable, mpirun_executable  # noqa: E402

# build/'s, or that of GRANULAR_WET_PLUGIN_DIR (the folder that the lmp launcher and
# 'import lammps' put on LAMMPS_PLUGIN_PATH)
PLUGIN = plugin_file()
# GRANULAR_WET_LMP / GRANULAR_WET_MPIRUN: run the deck-driven tests with another LAMMPS, e.g. the
# in-tree Open MPI build of 'make cluster-check' (the Python-module tests keep the wheel+plugin)
LMP = lmp_executable()
MPIRUN = mpirun_executable()
load_mpi()


@pytest.fixture(scope="session")
def plugin():
    if not PLUGIN.exists():
        pytest.fail(f"{PLUGIN} is missing: run 'make build'")
    return PLUGIN


def legend_of(monkeypatch, draw):
    """The legend texts of the figures `draw()` saves through granular_wet.figures._save."""
    from granular_wet import figures

    texts, save = [], figures._save

    def capture(fig, path):
        texts.extend(t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts())
        return save(fig, path)

    monkeypatch.setattr(figures, "_save", capture)
    draw()
    return texts
