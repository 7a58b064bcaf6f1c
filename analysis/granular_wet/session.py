"""LAMMPS from Python with the granular/wet plugin: an instance in one call (``lammps()``), and
the one place the command line of an ``lmp`` run is built (``lmp_command()``).

The ``lammps`` module of the PyPI wheel opens liblammps, which needs the mpich wheel's
``libmpi.so.12``; unlike the ``lmp`` launcher, the module does not put it on the loader path, so
``from lammps import lammps`` alone fails with ``OSError: libmpi.so.12``. ``lammps()`` loads it
first (from the running interpreter's prefix, i.e. the venv), then creates the instance and loads
the plugin (``granular_wet.plugin_file()``: build/'s, or GRANULAR_WET_PLUGIN_DIR's).

    >>> import granular_wet
    >>> lmp = granular_wet.lammps()
    >>> lmp.command("units lj")
"""

import ctypes
import os
import sys
from pathlib import Path

from .plugin_path import plugin_file

_QUIET = ["-log", "none", "-screen", "none", "-nocite"]


def load_mpi():
    """Make the venv's MPI library (the mpich wheel's) loadable by liblammps; a no-op where
    there is none (a LAMMPS built against a system MPI)."""
    lib = Path(sys.prefix) / "lib" / "libmpi.so.12"
    if lib.exists():
        ctypes.CDLL(str(lib), mode=ctypes.RTLD_GLOBAL)


def lammps(cmdargs=None, plugin=True, **kwargs):
    """A ``lammps.lammps`` object with the plugin loaded.

    cmdargs: LAMMPS command-line arguments (default: no log file, no screen output, no
    log.cite); the other keyword arguments go to ``lammps.lammps``. plugin=False gives the bare
    instance (e.g. to load another build with ``plugin load``)."""
    load_mpi()
    from lammps import lammps as _lammps

    if plugin and not plugin_file().exists():
        raise FileNotFoundError(f"{plugin_file()} is missing: run 'make build' (or set GRANULAR_WET_PLUGIN_DIR)")
    lmp = _lammps(cmdargs=list(_QUIET if cmdargs is None else cmdargs), **kwargs)
    if plugin:
        lmp.command(f"plugin load {plugin_file()}")
    return lmp


def lmp_executable():
    """The LAMMPS executable of deck runs: GRANULAR_WET_LMP (another build, e.g. the in-tree one
    of make cluster-check, or a stub in tests), else the venv's lmp launcher."""
    return Path(os.environ.get("GRANULAR_WET_LMP") or Path(sys.prefix) / "bin" / "lmp")


def mpirun_executable():
    """GRANULAR_WET_MPIRUN (the launcher of that build's MPI), else the mpich wheel's mpirun."""
    return Path(os.environ.get("GRANULAR_WET_MPIRUN") or Path(sys.prefix) / "bin" / "mpirun")


def wheel_lmp():
    """The wheel's own lmp binary, without the launcher (.venv/bin/lmp) and so without the
    plugin path its entry points add: for runs that choose the plugin themselves
    (``plugin_env``), such as A/B benchmarks of two builds."""
    import lammps

    return Path(lammps.__file__).resolve().parent / "lmp"


def plugin_env(plugin_dir, env=None):
    """The environment of a ``wheel_lmp()`` run that loads the plugin of ``plugin_dir``: one
    OpenMP thread, LAMMPS_PLUGIN_PATH, and the mpich wheel's libmpi on the loader path."""
    env = dict(os.environ if env is None else env)
    lib = Path(sys.prefix) / "lib"
    env.update(OMP_NUM_THREADS="1", LAMMPS_PLUGIN_PATH=str(plugin_dir),
               LD_LIBRARY_PATH=f"{lib}:{env.get('LD_LIBRARY_PATH', '')}")
    return env


def lmp_command(deck, variables=None, *, nprocs=1, log="none", options=(), executable=None):
    """The argv of ``lmp -in DECK -log LOG [OPTIONS] -var K V ...``, under mpirun -np NPROCS
    when nprocs > 1, with the executables above (or `executable` for lmp)."""
    cmd = [str(mpirun_executable()), "-np", str(nprocs)] if nprocs > 1 else []
    cmd += [str(executable or lmp_executable()), "-in", str(deck), "-log", str(log), *map(str, options)]
    for k, v in (variables or {}).items():
        cmd += ["-var", str(k), str(v)]
    return cmd

