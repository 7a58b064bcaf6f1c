"""Rolling and twisting resistance through LAMMPS (pair_coeff ... rolling MU_R ZETA_R twisting
marshall; law/rolling.h): the moments of a pair turned against itself, up to and at their
bounds, by hand; objectivity; the energy they store and dissipate in the ledger. Rank counts,
newton and restarts: test_many_grain.py (-var rolling)."""

import math

import numpy as np
import pytest

from helpers import per_atom, rotate_pair_rigidly, two_grains

E, NU, MU, MU_R = 1.0e4, 0.3, 0.5, 0.05
ETILDE = E / (1 - NU**2)
RSTAR = 0.25
KT_OVER_KN = (2 - 2 * NU) / (2 - NU)
ROLLING = f"young {E} poisson {NU} friction {MU} damping 0 rolling {MU_R} 0 twisting marshall"


def _hertz(overlap):
    a = math.sqrt(RSTAR * overlap)
    return 4.0 / 3.0 * (ETILDE / 2) * math.sqrt(RSTAR) * overlap**1.5, ETILDE * a, a    # F, K_N, a


def _turned_against_itself(coeff, overlap, axis, spin, nsteps, dt=1e-4):
    """Grains held in place at `overlap`, spinning at +spin and -spin about `axis` (no
    integrator): the torques on grain 1 and 2 at each step."""
    lmp = two_grains(coeff, 1.0 - overlap)
    lmp.command(f"timestep {dt!r}")
    w = [float(c) for c in spin * np.asarray(axis, float) / np.linalg.norm(axis)]
    lmp.command(f"set atom 1 omega {w[0]!r} {w[1]!r} {w[2]!r}")
    lmp.command(f"set atom 2 omega {-w[0]!r} {-w[1]!r} {-w[2]!r}")
    t1, t2, f = [], [], []
    for _ in range(nsteps):
        lmp.command("run 1")
        t = per_atom(lmp, "torque")
        t1.append(t[0])
        t2.append(t[1])
        f.append(per_atom(lmp, "f")[0])
    lmp.close()
    return np.array(t1), np.array(t2), np.array(f)


@pytest.mark.parametrize("kind", ["rolling", "twisting"])
def test_moment_follows_the_spring_then_holds_its_bound(kind):
    """Opposite spins turn the grains against each other without sliding at the contact: the
    moment on grain 1 grows as k theta (k_r = K_T R*^2, or k_tw = K_T a^2 / 2 about n), opposes
    the turn, is the couple of grain 2's, and stays at mu_r R* F_N^e (rolling) or
    (3 pi / 16) mu a F_N^e (twisting) once the turn is larger."""
    overlap, spin, dt = 2e-3, 0.5, 1e-4
    elastic, kn, a = _hertz(overlap)
    kt = KT_OVER_KN * kn
    if kind == "rolling":
        axis, k, bound = (0, 0, 1), kt * RSTAR**2, MU_R * RSTAR * elastic
    else:
        axis, k, bound = (1, 0, 0), 0.5 * kt * a * a, 3 * math.pi / 16 * MU * a * elastic
    rate = 2 * spin    # omega_1 - omega_2
    n_elastic = int(bound / (k * rate * dt))
    t1, t2, f = _turned_against_itself(ROLLING, overlap, axis, spin, n_elastic + 40, dt)
    ax = np.asarray(axis, float)
    moment = -t1 @ ax    # opposing the turn of grain 1
    steps = np.arange(1, len(moment) + 1)
    assert np.allclose(moment[: n_elastic - 1], k * rate * dt * steps[: n_elastic - 1], rtol=1e-10)
    assert np.allclose(moment[n_elastic + 1:], bound, rtol=1e-12)
    assert np.abs(t1 - (t1 @ ax)[:, None] * ax).max() <= 1e-12 * bound    # along the turn's axis only
    assert np.allclose(t2, -t1, rtol=0, atol=1e-14 * bound)    # a couple
    # no sliding: no tangential force; the normal force is Hertz's
    assert np.abs(f[:, 1:]).max() <= 1e-12 * elastic
    assert f[-1, 0] == pytest.approx(-elastic, rel=1e-12)


def test_no_moment_without_the_keywords_or_for_a_common_spin():
    """The same turn without 'rolling'/'twisting' gives no moment; both grains spinning alike
    (no relative rotation) give none either, whatever the tangential force does."""
    coeff = f"young {E} poisson {NU} friction {MU} damping 0"
    t1, _, _ = _turned_against_itself(coeff, 2e-3, (0, 0, 1), 0.5, 20)
    assert np.abs(t1).max() == 0.0
    lmp = two_grains(ROLLING, 1.0 - 2e-3)
    lmp.command("set atom * omega 0 0 0.5")
    lmp.command("run 20")
    t, f = per_atom(lmp, "torque"), per_atom(lmp, "f")
    lmp.close()
    # the torques are those of the tangential force alone: F_T x lever on each grain
    lever = 0.5 * (1.0 - 2e-3)
    want = np.cross(np.array([1.0, 0, 0]), f[0]) * lever
    assert np.allclose(t[0], want, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("axis", [(0, 0, 1), (0, 1, 1), (1, 1, 0)])
def test_a_rigid_rotation_turns_the_stored_moment_with_the_pair(axis):
    """Load the rolling and twisting springs, then rotate the pair rigidly (positions, velocities
    and both spins): the moment keeps its size and turns with the pair, to the order of the
    spring's rotation per step (as the tangential spring's, test_two_grain.py)."""
    overlap, dt = 2e-3, 1e-4
    lmp = two_grains(ROLLING, 1.0 - overlap)
    lmp.command(f"timestep {dt!r}")
    lmp.command("set atom 1 omega 0.3 0 0.4")
    lmp.command("set atom 2 omega -0.3 0 -0.4")
    lmp.command("run 10")
    lmp.command("set atom * omega 0 0 0")
    lmp.command("run 1")
    t_ref = per_atom(lmp, "torque")[0]
    assert np.linalg.norm(t_ref) > 0
    center = np.array([0.5 * (1.0 - overlap), 0, 0])
    rotation = rotate_pair_rigidly(lmp, center, axis, 0.01, dt, 30)
    t = per_atom(lmp, "torque")[0]
    lmp.close()
    assert np.linalg.norm(t) == pytest.approx(np.linalg.norm(t_ref), rel=1e-9)
    print("rotation error", np.linalg.norm(t - rotation @ t_ref) / np.linalg.norm(t_ref))
    assert np.linalg.norm(t - rotation @ t_ref) < 1e-5 * np.linalg.norm(t_ref)


def _spun_wet_pair(spin, dt, time):
    """A wet pair at rest where Hertz balances F0 (held by its bridge), spun against itself
    about z (rolling) and x (twisting, along n) for `time`: the ledger's energies at the start
    and at the end, and the spins at the end."""
    # (the tangential dashpot damps the twisting; much above zeta_t 1 its explicit step would not be
    # stable here: its rate 2 zeta_t sqrt(m* K_T) R^2 / I is ~ 1/dt at zeta_t 10)
    coeff = (f"young {E} poisson {NU} friction {MU} damping 0.5 tangential_damping 1 "
             f"rolling {MU_R} 0.5 twisting marshall capillary 0.1 1e-3")
    lmp = two_grains(coeff, 1.0 - WET_OVERLAP)
    lmp.command(f"timestep {dt!r}")
    lmp.command(f"set atom 1 omega {spin!r} 0 {spin!r}")
    lmp.command(f"set atom 2 omega {-spin!r} 0 {-spin!r}")
    # (one step forms the bridge, whose formation the ledger would book as dissipated)
    for line in ["fix 1 all nve/sphere", "run 1", "compute en all granular/wet/energy",
                 "compute rot all erotate/sphere", "compute kin all ke", "run 0"]:
        lmp.command(line)

    def ledger():
        en = lmp.numpy.extract_compute("en", 0, 1)
        kinetic = lmp.numpy.extract_compute("kin", 0, 0) + lmp.numpy.extract_compute("rot", 0, 0)
        # kinetic, stored, dissipated, and their rotational parts
        return np.array([kinetic, en[7], en[8], en[11], en[12]])

    start = ledger()
    lmp.command(f"run {int(round(time / dt))}")
    end = ledger()
    omega = per_atom(lmp, "omega")
    lmp.close()
    return start, end, omega


F0_WET = math.pi * 0.1
WET_OVERLAP = (F0_WET / (4.0 / 3.0 * (ETILDE / 2) * math.sqrt(RSTAR))) ** (2.0 / 3.0)


@pytest.mark.parametrize("spin", [1e-3, 2.0])
def test_the_ledger_books_the_rotational_springs_and_their_losses(spin):
    """Below the bounds (spin 1e-3) the springs and their dashpots stop the turn; above them
    (spin 2) the sliders hold the moments at their bounds, so each spin falls at bound / I:
    mu_r R* F0 / I about z, (3 pi / 16) mu a F0 / I about x. Kinetic energy + stored +
    dissipated stays constant to first order in dt (the rotational dashpots take the half-step
    spins; measured 1.4e-2 and 2.9e-5 of the initial spin energy at dt 2e-3, halving with dt)."""
    dt, time = 2e-3, 40.0
    drifts = []
    for step in (dt, dt / 2):
        start, end, omega = _spun_wet_pair(spin, step, time)
        k0 = start[0]
        drifts.append(abs(end[:3].sum() - start[:3].sum()) / k0)
    print("spin", spin, "balance at dt, dt/2:", drifts, "rotational stored/lost", end[3] / k0, end[4] / k0)
    assert end[3] >= 0.0 and end[4] > 0.0
    if spin < 0.1:
        assert end[0] < 0.05 * k0    # stopped
        assert end[4] > 0.9 * k0     # by the rolling and twisting elements
        assert drifts[0] < 3e-2
    else:
        inertia, a = 0.1, math.sqrt(RSTAR * WET_OVERLAP)
        rolling, twisting = MU_R * RSTAR * F0_WET, 3 * math.pi / 16 * MU * a * F0_WET
        assert omega[0][2] == pytest.approx(spin - rolling * time / inertia, abs=0.01 * rolling * time / inertia)
        assert omega[0][0] == pytest.approx(spin - twisting * time / inertia, abs=0.01 * twisting * time / inertia)
        assert np.allclose(omega[1], -omega[0], rtol=1e-9)
        assert drifts[0] < 1e-4
    assert drifts[1] < 0.6 * drifts[0]    # first order


def test_fix_adapt_cannot_switch_the_rolling_resistance_within_a_run():
    """Friction through 0 in a scene with 'rolling' would change the pair records' size in the
    middle of a run: an error names it (the records are not silently cut)."""
    lmp = two_grains(ROLLING, 1.0 - 2e-3)
    lmp.command("variable mu equal 0")
    lmp.command("fix a all adapt 1 pair granular/wet friction * * v_mu")
    lmp.command("fix 1 all nve/sphere")
    with pytest.raises(Exception, match="fix adapt switched the rolling resistance off"):
        lmp.command("run 10")
    lmp.close()
