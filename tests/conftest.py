"""Shared pytest setup: make the wheel's libmpi loadable and expose the plugin/launcher paths."""

import ctypes
import os
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
VENV = Path(sys.prefix)
PLUGIN = REPO / "build" / "granularwetplugin.so"
LMP = VENV / "bin" / "lmp"
MPIRUN = VENV / "bin" / "mpirun"

# The lammps Python module (unlike the lmp launcher) does not put the mpich wheel's libmpi on
# the loader path; load it globally before liblammps is opened.
_libmpi = VENV / "lib" / "libmpi.so.12"
if _libmpi.exists():
    ctypes.CDLL(str(_libmpi), mode=ctypes.RTLD_GLOBAL)


@pytest.fixture(scope="session")
def plugin():
    if not PLUGIN.exists():
        pytest.fail(f"{PLUGIN} is missing: run 'make build'")
    return PLUGIN
