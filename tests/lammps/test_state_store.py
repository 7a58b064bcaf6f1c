"""The per-pair state store has no fixed capacity: a large grain among small ones keeps every
bridged or touching partner through runs, rank changes, newton settings and restarts."""

import math

import numpy as np
import pytest

from helpers import read_dump, run_lmp

BIG_DIAMETER = 10.0
NSMALL = 60          # small grains of diameter 1 touching the big one (the old capacity was 32)
BOX = 12.0           # half width of the periodic box

DECK = """
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
newton ${newton}
boundary p p p
if "${restart_in} != none" then "read_restart ${restart_in}" else "read_data grains.data"
if "${restart_in} == none" then "pair_style granular/wet" &
   "pair_coeff * * young 1e4 poisson 0.3 friction 0.3 damping 0 capillary 0.1 1e-3" &
   "velocity all create 0.02 4928 mom yes rot no dist gaussian"
if "${limit} > 0" then "pair_modify max_partners ${limit}"
neighbor 0.3 bin
timestep 0.001
fix 1 all nve/sphere
compute co all granular/wet/coordination
compute pp all granular/wet/pairs
compute stored all reduce sum c_pp[7] inputs local
thermo_style custom step c_co[5] c_co[6] c_stored
thermo 100
thermo_modify norm no
run ${nrun}
if "${restart_out} != none" then "write_restart ${restart_out}"
write_dump all custom ${out}.dump id x y z fx fy fz modify sort id format float %.17g
"""


def _write_data(path):
    """The big grain at the centre, the small ones on a Fibonacci sphere around it, each
    overlapping it by 0.001 (near the balance of its bridge and Hertz forces) and no two small ones within bridge range of each other."""
    shell = 0.5 * BIG_DIAMETER + 0.5 - 0.001
    k = np.arange(NSMALL) + 0.5
    polar = np.arccos(1.0 - 2.0 * k / NSMALL)
    azimuth = math.pi * (1.0 + 5.0**0.5) * k
    small = shell * np.column_stack([np.sin(polar) * np.cos(azimuth), np.sin(polar) * np.sin(azimuth),
                                     np.cos(polar)])
    gaps = np.linalg.norm(small[:, None] - small[None], axis=-1) + 10.0 * np.eye(NSMALL)
    assert gaps.min() > 1.5
    lines = ["# big grain among small ones", "", f"{NSMALL + 1} atoms", "1 atom types", "",
             f"{-BOX} {BOX} xlo xhi", f"{-BOX} {BOX} ylo yhi", f"{-BOX} {BOX} zlo zhi", "", "Atoms # sphere", "",
             f"1 1 {BIG_DIAMETER} 1.909859 0.1 0.2 0.3"]
    lines += [f"{n + 2} 1 1.0 1.909859 {x + 0.1:.15g} {y + 0.2:.15g} {z + 0.3:.15g}"
              for n, (x, y, z) in enumerate(small)]
    path.write_text("\n".join(lines) + "\n")


def _run(tmp_path, name, nprocs=1, newton="on", restart_in="none", restart_out="none", nrun=200, limit=0):
    """restart_in, restart_out: file names without a dot (LAMMPS's if compares them as words)."""
    deck = tmp_path / "store.in"
    deck.write_text(DECK)
    r = run_lmp(deck, {"newton": newton, "restart_in": restart_in, "restart_out": restart_out,
                       "nrun": nrun, "out": name, "limit": limit}, nprocs=nprocs, cwd=tmp_path)
    return r


def _positions(tmp_path, name):
    cols, data = read_dump(tmp_path / f"{name}.dump")
    return data[:, [cols.index(c) for c in ("x", "y", "z")]]


def _thermo_rows(stdout):
    rows = []
    for line in stdout.splitlines():
        parts = line.split()
        if len(parts) == 4 and all(p.replace(".", "").replace("e", "").replace("-", "").isdigit() for p in parts):
            rows.append([float(p) for p in parts])
    return np.array(rows)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    d = tmp_path_factory.mktemp("store")
    _write_data(d / "grains.data")
    r = _run(d, "full", nrun=400)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return d, r.stdout


def test_every_partner_of_the_big_grain_is_kept(cluster):
    d, stdout = cluster
    rows = _thermo_rows(stdout)
    contacts, bridges, stored = rows[:, 1], rows[:, 2], rows[:, 3]
    # the small grains touch only the big one: its partners are all the contacts and bridges,
    # and every one of them is a bridge record in the store (geometry alone counts the first two)
    assert contacts[0] == NSMALL
    assert (contacts + bridges).min() > 32
    np.testing.assert_array_equal(stored, contacts + bridges)
    assert bridges.max() > 0, "some contacts should open into distant bridges"


@pytest.mark.parametrize("nprocs,newton", [(2, "on"), (2, "off")])
def test_the_big_grain_runs_the_same_on_two_ranks(cluster, nprocs, newton):
    d, _ = cluster
    r = _run(d, f"r{nprocs}{newton}", nprocs=nprocs, newton=newton, nrun=400)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert np.abs(_positions(d, f"r{nprocs}{newton}") - _positions(d, "full")).max() < 1e-10


def test_the_big_grain_continues_exactly_from_a_restart_on_two_ranks(cluster):
    d, _ = cluster
    r = _run(d, "first", nrun=200, restart_out="half")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    r = _run(d, "second", nprocs=2, restart_in="half", nrun=200)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert np.abs(_positions(d, "second") - _positions(d, "full")).max() < 1e-10
    assert np.abs(_positions(d, "first") - _positions(d, "full")).max() > 1e-4, "grains should move"


@pytest.mark.parametrize("nprocs", [1, 2])
def test_max_partners_stops_the_run_naming_the_grain(cluster, nprocs):
    d, _ = cluster
    r = _run(d, f"limit{nprocs}", nprocs=nprocs, nrun=10, limit=40)
    assert r.returncode != 0
    assert f"atom 1 has {NSMALL} bridged or touching partners, more than max_partners 40" in r.stdout + r.stderr
