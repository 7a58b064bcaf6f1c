"""fix granular/wet/servo: box lengths that follow a stress target, with the grains' coordinates
rescaled affinely (protocol C holds sigma_22 = P with it)."""

import numpy as np
import pytest

from helpers import DENSITY, new_lammps

E, NU = 1.0e4, 0.3


def _gas(lmp, triclinic=False):
    """27 grains at rest on a lattice, none touching, in a periodic 9 x 9 x 9 box."""
    for line in ["units lj", "atom_style sphere", "atom_modify map array", "boundary p p p",
                 "comm_modify vel yes",
                 "region box prism 0 9 0 9 0 9 0.5 0 0" if triclinic else "region box block 0 9 0 9 0 9",
                 "create_box 1 box", "lattice sc 0.037037037037037035 origin 0.5 0.5 0.5", "create_atoms 1 box",
                 f"set type 1 diameter 1.0 density {DENSITY!r}", "velocity all set 0 0 0",
                 "pair_style granular/wet", f"pair_coeff * * young {E} poisson {NU} friction 0.3",
                 "neighbor 0.2 bin", "timestep 0.01", "fix nve all nve/sphere",
                 "compute press all pressure thermo_temp", "thermo_style custom step ly press"]:
        lmp.command(line)


def _fractions(lmp):
    x = np.array(lmp.numpy.extract_atom("x")[: lmp.get_natoms()], copy=True)
    lo, hi = np.array(lmp.extract_box()[0]), np.array(lmp.extract_box()[1])
    xy = lmp.extract_box()[2]
    ly = hi[1] - lo[1]
    fy = (x[:, 1] - lo[1]) / ly
    fx = (x[:, 0] - lo[0] - xy * fy) / (hi[0] - lo[0])
    return fx, fy, (x[:, 2] - lo[2]) / (hi[2] - lo[2]), ly


@pytest.mark.parametrize("triclinic", [False, True])
def test_length_follows_the_rate_law_and_grains_dilate_affinely(triclinic):
    """A gas at rest has zero stress; a target of -1 with band 0.5 saturates the clamp, so L_y
    grows by the factor (1 + rate dt) on every step after the first (the rate is set at the end
    of a step and used on the next), and every grain keeps its box fractions."""
    lmp = new_lammps()
    _gas(lmp, triclinic)
    before = _fractions(lmp)
    lmp.command("fix servo all granular/wet/servo press y -1 rate 0.2 band 0.5")
    lmp.command("run 50")
    after = _fractions(lmp)
    assert after[3] == pytest.approx(9.0 * (1 + 0.2 * 0.01) ** 49, rel=1e-12)
    for b, a in zip(before[:3], after[:3]):
        assert np.allclose(a, b, rtol=0, atol=1e-12)
    assert lmp.extract_box()[1][0] - lmp.extract_box()[0][0] == pytest.approx(9.0, abs=1e-12)
    assert lmp.extract_fix("servo", 0, 1, 1) == pytest.approx(0.2)    # the last y strain rate
    # inside the band the rate is proportional to the error: target 0.1 P above a zero stress
    lmp.command("unfix servo")
    lmp.command("fix servo all granular/wet/servo press y 0.1 rate 0.2 band 0.5")
    lmp.command("run 1")
    assert lmp.extract_fix("servo", 0, 1, 1) == pytest.approx(-0.2 * 0.1 / 0.5)
    lmp.close()


def test_variable_targets_and_all_three_lengths():
    lmp = new_lammps()
    _gas(lmp)
    lmp.command("variable target equal -1")
    lmp.command("variable r equal 0.1")
    lmp.command("fix servo all granular/wet/servo press x v_target y v_target z v_target rate v_r band 1")
    lmp.command("run 10")
    lengths = lambda: np.array(lmp.extract_box()[1]) - np.array(lmp.extract_box()[0])
    assert np.allclose(lengths(), 9.0 * (1 + 0.1 * 0.01) ** 9, rtol=1e-12)
    # rate 0 holds the box from the second step on: the first step of a run uses the rate the
    # last step of the previous run set, as an unbroken run would
    lmp.command("variable r equal 0")
    lmp.command("run 10")
    held = lengths()
    assert np.allclose(held, 9.0 * (1 + 0.1 * 0.01) ** 10, rtol=1e-12)
    lmp.command("run 10")
    assert np.allclose(lengths(), held, rtol=1e-14)
    lmp.close()


@pytest.mark.parametrize("args,message", [
    ("press y 1 rate 0.1", "missing keyword 'band'"),
    ("press y 1 band 0.1", "missing keyword 'rate'"),
    ("press y 1 rate 0.1 band 0", "band must be > 0"),
    ("press y 1 rate -1 band 0.1", "rate must be >= 0"),
    ("press w 1 rate 0.1 band 0.1", "unknown keyword 'w'"),
    ("press y 1 y 2 rate 0.1 band 0.1", "dimension y given twice"),
    ("nopress y 1 rate 0.1 band 0.1", "no compute with ID nopress"),
    ("press y v_nothing rate 0.1 band 0.1", "no variable named nothing"),
])
def test_errors_name_the_keyword(args, message):
    lmp = new_lammps()
    _gas(lmp)
    with pytest.raises(Exception, match=message):
        lmp.command(f"fix servo all granular/wet/servo {args}")
        lmp.command("run 0")
    lmp.close()


def test_refuses_a_second_fix_on_the_same_length():
    lmp = new_lammps()
    _gas(lmp)
    lmp.command("fix servo all granular/wet/servo press y 1 rate 0.1 band 0.1")
    lmp.command("fix d all deform 1 y scale 1.01")
    with pytest.raises(Exception, match="multiple fixes change box parameter y"):
        lmp.command("run 0")
    lmp.close()
