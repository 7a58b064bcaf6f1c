"""fix granular/wet/shear: Lees-Edwards simple shear by the box tilt at a rate that follows L_y,
with box flips, and a sheared run under the sigma_yy servo that continues exactly from restart
files (restart N and write_restart) and across run boundaries, on 1 and 2 ranks."""

import shutil
from pathlib import Path

import numpy as np
import pytest

from helpers import DENSITY, new_lammps, read_dump, run_lmp

DENSE = Path(__file__).parent / "decks" / "dense_wet.in"
SHEARED = Path(__file__).parent / "decks" / "sheared_restart.in"


def _gas(lmp, extra=()):
    """27 grains on a lattice, none touching, in a periodic triclinic 9 x 9 x 9 box."""
    for line in ["units lj", "atom_style sphere", "atom_modify map array", "boundary p p p",
                 "comm_modify vel yes", "region box prism 0 9 0 9 0 9 0 0 0", "create_box 1 box",
                 "lattice sc 0.037037037037037035 origin 0.5 0.5 0.5", "create_atoms 1 box",
                 f"set type 1 diameter 1.0 density {DENSITY!r}", "velocity all set 0 0 0",
                 "pair_style granular/wet", "pair_coeff * * young 1e4 poisson 0.3 friction 0.3",
                 "neighbor 0.2 bin", "timestep 0.01", "fix nve all nve/sphere", *extra]:
        lmp.command(line)


def _atoms(lmp, name):
    n = lmp.get_natoms()
    ids = np.array(lmp.numpy.extract_atom("id")[:n], copy=True)
    return np.array(lmp.numpy.extract_atom(name)[:n], copy=True)[np.argsort(ids)]


def _unwrapped(lmp):
    x, image = _atoms(lmp, "x"), _atoms(lmp, "image")
    lo, hi, xy = np.array(lmp.extract_box()[0]), np.array(lmp.extract_box()[1]), lmp.extract_box()[2]
    # LAMMPS packs the three image counts in one integer, 10 bits each about 512
    i = (image & 1023) - 512, (image >> 10 & 1023) - 512, (image >> 20) - 512
    L = hi - lo
    return np.column_stack([x[:, 0] + i[0] * L[0] + i[1] * xy, x[:, 1] + i[1] * L[1], x[:, 2] + i[2] * L[2]])


def test_tilt_grows_at_the_rate_times_ly_and_flips_keep_every_grain():
    """xy grows by gdot L_y dt per step; past L_x / 2 it is taken back by L_x, with the grains
    where they were (same unwrapped positions) and the streaming velocity unchanged; a grain
    that crosses the y boundary has its v_x shifted by gdot L_y."""
    lmp = new_lammps()
    _gas(lmp)
    lmp.command("velocity all ramp vx 0.0 18.9 y 0 9 sum yes units box")    # gdot 2.1 profile
    v0 = _atoms(lmp, "v")
    lmp.command("fix shear all granular/wet/shear 2.1")
    lmp.command("run 10")
    assert lmp.extract_box()[2] == pytest.approx(10 * 2.1 * 9.0 * 0.01, rel=1e-13)
    assert lmp.extract_fix("shear", 0, 0) == pytest.approx(18.9)
    before = _unwrapped(lmp)
    lmp.command("run 20")    # xy passes 4.5 on step 24: one flip, by -9
    assert lmp.extract_box()[2] == pytest.approx(30 * 0.189 - 9.0, rel=1e-12)
    after = _unwrapped(lmp)
    # free flight: each grain moved by its own velocity, none jumped by a cell vector
    assert np.abs(after - before - 20 * 0.01 * v0).max() < 1e-9
    lmp.command("run 0 post no")    # a reneighbouring wraps the grains into the cell
    v = _atoms(lmp, "v")
    assert np.abs(v - v0).max() < 1e-12, "no grain crossed y: velocities unchanged"
    lmp.command("velocity all set NULL 50.0 NULL units box")    # every grain crosses the top within 0.18
    lmp.command("run 20")
    v = _atoms(lmp, "v")
    shift = np.round((v[:, 0] - v0[:, 0]) / -18.9)
    assert set(shift.tolist()) == {1.0}, "one crossing of the top each: v_x - gdot L_y"
    assert np.abs(v[:, 0] - v0[:, 0] + 18.9 * shift).max() < 1e-9
    lmp.close()


def test_a_moving_ly_keeps_the_centred_streaming_profile_and_the_momentum():
    """Under the servo L_y shrinks; the tilt rate follows it and every grain's v_x follows its
    place in the cell: free grains stay on gdot (y - y_c), the profile compute temp/deform
    subtracts (its temperature stays 0), and the total momentum stays 0."""
    lmp = new_lammps()
    _gas(lmp, ["compute tdef all temp/deform", "compute press all pressure tdef"])
    lmp.command("velocity all ramp vx -9.45 9.45 y 0 9 sum yes units box")    # gdot 2.1, centred
    lmp.command("fix servo all granular/wet/servo press y 1.0 rate 0.05 band 1.0")
    lmp.command("fix shear all granular/wet/shear 2.1")
    lmp.command("run 50")
    lo, hi = lmp.extract_box()[0], lmp.extract_box()[1]
    ly, yc = hi[1] - lo[1], 0.5 * (lo[1] + hi[1])
    assert ly < 9.0 * (1 - 0.02), "the servo should have shrunk L_y"
    x, v = _atoms(lmp, "x"), _atoms(lmp, "v")
    assert np.abs(v[:, 0] - 2.1 * (x[:, 1] - yc)).max() < 1e-10
    assert abs(v[:, 0].sum()) < 1e-10
    assert lmp.numpy.extract_compute("tdef", 0, 0) < 1e-20
    lmp.close()


@pytest.mark.parametrize("extra,message", [
    (["fix s all granular/wet/shear"], "missing the shear rate"),
    (["fix s all granular/wet/shear nan"], "GDOT must be a finite number, got .nan."),
    (["fix s all granular/wet/shear 1 flip maybe"], "flip must be yes or no, got 'maybe'"),
    (["fix s all granular/wet/shear 1 rate 2"], "unknown keyword 'rate'"),
    (["comm_modify vel no", "fix s all granular/wet/shear 1", "run 0"], "comm_modify vel yes"),
    (["fix s all granular/wet/shear 1", "fix d all deform 1 xy erate 1", "run 0"],
     "multiple fixes change box parameter xy"),
])
def test_errors_name_the_keyword(extra, message):
    lmp = new_lammps()
    _gas(lmp)
    with pytest.raises(Exception, match=message):
        for line in extra:
            lmp.command(line)
    lmp.close()


def test_orthogonal_box_is_refused():
    lmp = new_lammps()
    for line in ["units lj", "atom_style sphere", "region box block 0 9 0 9 0 9", "create_box 1 box"]:
        lmp.command(line)
    with pytest.raises(Exception, match="needs a triclinic box"):
        lmp.command("fix s all granular/wet/shear 1")
    lmp.close()


@pytest.fixture(scope="module")
def sheared(tmp_path_factory):
    """The dense wet packing, sheared at gdot 2 under the servo to strain 0.2 (a state with the
    streaming profile and bridges across the Lees-Edwards boundary)."""
    d = tmp_path_factory.mktemp("sheared")
    r = run_lmp(DENSE, {"stage": "prep", "restart_out": "prep.restart"}, cwd=d)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    r = run_lmp(SHEARED, {"restart_in": "prep.restart", "nrun": 100, "ramp": "yes", "out": "start"}, cwd=d)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    return d


def _compare(d, got, ref, what):
    cols, a = read_dump(d / f"{ref}.dump")
    _, b = read_dump(d / f"{got}.dump")
    assert np.abs(b[:, 1:4] - a[:, 1:4]).max() < 1e-10, what    # unwrapped positions
    f = slice(cols.index("fx"), cols.index("tqz") + 1)
    assert np.allclose(b[:, f], a[:, f], rtol=1e-7, atol=1e-9 * np.abs(a[:, f]).max()), what
    box_a, box_b = (np.loadtxt(d / f"{n}.box") for n in (ref, got))
    assert np.allclose(box_b[:4], box_a[:4], rtol=1e-13, atol=1e-13), what


@pytest.mark.parametrize("nprocs,newton", [(1, "on"), (2, "off"), (2, "on")])
def test_sheared_run_continues_exactly_from_every_restart(sheared, tmp_path, nprocs, newton):
    """restart N during a sheared, damped run with flips and the servo on L_y: continued from
    each file, the run is the unbroken one to round-off (the box moves before the forces, the
    servo's pending rate and the grains' end-of-step forces are in the file). A run split in
    two 'run' commands recomputes the forces at the second setup (LAMMPS's rule): continued
    from a write_restart file at the split, it is that split run to round-off."""
    shutil.copy(sheared / "start.restart", tmp_path / "start.restart")
    common = {"newton": newton, "restart_in": "start.restart"}
    nrun = 300    # strain 0.6 more: the tilt flips once
    r = run_lmp(SHEARED, {**common, "nrun": nrun, "every": 70, "out": "full"}, nprocs=nprocs, cwd=tmp_path)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    start = int(r.stdout.split("Current step  :")[1].split()[0])
    written = sorted(int(f.name.split(".")[1]) for f in tmp_path.glob("rst.*"))
    written = [w for w in written if w < start + nrun]
    assert len(written) >= 4 and np.loadtxt(tmp_path / "full.box")[3] < 0, "a flip should have happened"
    for step in written:
        r = run_lmp(SHEARED, {**common, "restart_in": f"rst.{step}", "nrun": start + nrun - step,
                              "out": f"from{step}"}, nprocs=nprocs, cwd=tmp_path)
        assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
        _compare(tmp_path, f"from{step}", "full", f"restart at step {step}")
    r = run_lmp(SHEARED, {**common, "nrun": nrun, "split": 133, "out": "split"}, nprocs=nprocs, cwd=tmp_path)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    r = run_lmp(SHEARED, {**common, "nrun": 133, "out": "piece1"}, nprocs=nprocs, cwd=tmp_path)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    r = run_lmp(SHEARED, {**common, "restart_in": "piece1.restart", "nrun": nrun - 133, "out": "piece2"},
                nprocs=nprocs, cwd=tmp_path)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    _compare(tmp_path, "piece2", "split", "write_restart at the split")


FLIP_RANKS_DECK = """
units lj
atom_style sphere
comm_modify vel yes
processors ${px} 1 1
region box prism 0 12 0 6 0 6 0 0 0
create_box 1 box
pair_style granular/wet
pair_coeff * * young 1e4 poisson 0.3 friction 0.3
fix nve all nve/sphere
fix shear all granular/wet/shear 1.0 flip ${flip}
run 0
"""


@pytest.mark.parametrize("px,flip,ok", [(4, "yes", False), (4, "no", True), (2, "yes", True)])
def test_flips_need_at_most_two_processors_along_x(tmp_path, px, flip, ok):
    deck = tmp_path / "ranks.in"
    deck.write_text(FLIP_RANKS_DECK)
    r = run_lmp(deck, {"px": px, "flip": flip}, nprocs=px, cwd=tmp_path)
    if ok:
        assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    else:
        assert r.returncode != 0 and "at most 2 processors along x (here 4)" in r.stdout + r.stderr
