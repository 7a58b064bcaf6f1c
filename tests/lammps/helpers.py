"""Small helpers for driving LAMMPS with the granular/wet plugin from tests."""

import math
import os
import re
import subprocess
from pathlib import Path

import numpy as np

from conftest import PLUGIN, REPO
from granular_wet.session import lmp_command

# LJ-unit reference grains used by the two-grain tests: diameter 1, mass 1.
DENSITY = 6.0 / math.pi


def new_lammps():
    import granular_wet

    return granular_wet.lammps()


def two_grains(coeff, x2, d1=1.0, d2=1.0, types=(1, 1), ntypes=1, extra_coeff=(), pairs="* *", style=""):
    """Two grains on the x axis: grain 1 at the origin, grain 2 at (x2, 0, 0); style: the
    pair_style keywords (e.g. 'law willett')."""
    lmp = new_lammps()
    for line in [
        "units lj",
        "atom_style sphere",
        "atom_modify map array",
        "boundary f f f",
        "comm_modify vel yes",
        "region box block -5 5 -5 5 -5 5",
        f"create_box {ntypes} box",
        f"create_atoms {types[0]} single 0 0 0",
        f"create_atoms {types[1]} single {x2!r} 0 0",
        f"set atom 1 diameter {d1!r} density {DENSITY!r}",
        f"set atom 2 diameter {d2!r} density {DENSITY!r}",
        "velocity all set 0 0 0",
        f"pair_style granular/wet {style}",
        f"pair_coeff {pairs} {coeff}",
        *[f"pair_coeff {c}" for c in extra_coeff],
        "neighbor 0.2 bin",
        "neigh_modify every 1 delay 0 check no",
        "timestep 1e-4",
        "thermo_style custom step",
    ]:
        lmp.command(line)
    return lmp


def per_atom(lmp, name, ncols=3):
    """Per-atom array ordered by atom id."""
    n = lmp.get_natoms()
    ids = np.ctypeslib.as_array(lmp.extract_atom("id"), shape=(n,)).copy()
    raw = lmp.extract_atom(name)
    if ncols == 1:
        vals = np.ctypeslib.as_array(raw, shape=(n,)).copy()
    else:
        vals = np.array([[raw[i][k] for k in range(ncols)] for i in range(n)])
    return vals[np.argsort(ids)]


def move_grain2(lmp, x2):
    """Put grain 2 at (x2, 0, 0), keeping every stored pair state."""
    pos = per_atom(lmp, "x")
    lmp.command(f"set atom 2 x {x2!r} y {pos[1][1]!r} z {pos[1][2]!r}")


def rotation_matrix(axis, angle):
    """The rotation by angle (radians) about axis."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def rotate_pair_rigidly(lmp, center, axis, angle, dt, nsteps):
    """Turn the two grains rigidly about axis through center by angle per step, for nsteps
    steps: positions by displace_atoms, velocities and spins those of the rotation, then one
    step ('run 1') each time. Returns the rotation matrix of the whole turn."""
    ax = np.asarray(axis, float) / np.linalg.norm(axis)
    w = angle / dt
    for _ in range(nsteps):
        lmp.command(f"displace_atoms all rotate {float(center[0])!r} {float(center[1])!r} {float(center[2])!r} "
                    f"{float(ax[0])!r} {float(ax[1])!r} {float(ax[2])!r} {math.degrees(angle)!r}")
        x = per_atom(lmp, "x")
        for i in (1, 2):
            v = w * np.cross(ax, x[i - 1] - center)
            lmp.command(f"set atom {i} vx {float(v[0])!r} vy {float(v[1])!r} vz {float(v[2])!r} "
                        f"omega {float(w * ax[0])!r} {float(w * ax[1])!r} {float(w * ax[2])!r}")
        lmp.command("run 1")
    return rotation_matrix(ax, nsteps * angle)


def run_lmp(deck, variables=None, nprocs=1, cwd=None, env=None, timeout=600, plugin_line=True):
    """Run a deck with .venv/bin/lmp (under mpirun when nprocs > 1); returns the CompletedProcess."""
    cmd = lmp_command(deck, variables, nprocs=nprocs, log="log.lammps", options=["-nocite"])
    e = dict(os.environ)
    e["OMP_NUM_THREADS"] = "1"
    if plugin_line:
        e["GW_PLUGIN"] = str(PLUGIN)
    if env:
        e.update(env)
    return subprocess.run(cmd, cwd=cwd, env=e, capture_output=True, text=True, timeout=timeout)


def read_dump(path):
    """A 'dump custom' text file sorted by id: returns (columns, array)."""
    lines = Path(path).read_text().splitlines()
    k = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    data = np.array([[float(v) for v in l.split()] for l in lines[k + 1 :] if l.strip()])
    return cols, data[np.argsort(data[:, 0])]
