"""Two-grain tests through LAMMPS: the pair style against the analytic laws (docs/model.md, sections 1-2)."""

import math

import numpy as np
import pytest

from granular_wet.restitution import restitution

from helpers import per_atom, rotate_pair_rigidly, two_grains

E, NU, MU = 1.0e4, 0.3, 0.3
GAMMA, VOL = 0.1, 1.0e-3  # F0 = pi Gamma a = 0.314, D0 = 0.1 a
ETILDE = E / (1 - NU**2)
F0 = math.pi * GAMMA * 1.0
D0 = VOL ** (1 / 3)
WET = f"young {E} poisson {NU} friction {MU} capillary {GAMMA} {VOL}"
DRY = f"young {E} poisson {NU} friction {MU}"


def hertz(overlap, estar=ETILDE / 2, rstar=0.25):
    return 4.0 / 3.0 * estar * math.sqrt(rstar) * overlap**1.5


def maugis(gap, c):
    return F0 * (1 - 1 / math.sqrt(1 + c / gap**2))


def fx1(lmp):
    return per_atom(lmp, "f")[0][0]


@pytest.mark.parametrize("overlap", [1e-4, 1e-3, 5e-3])
@pytest.mark.parametrize("wet", [False, True])
def test_normal_force_vs_overlap(overlap, wet):
    lmp = two_grains((WET if wet else DRY) + " damping 0", 1.0 - overlap)
    lmp.command("run 0")
    # force on grain 1 (n = +x): capillary pull +F0, Hertz push -F
    want = (F0 if wet else 0.0) - ETILDE * math.sqrt(1.0) / 3.0 * overlap**1.5
    assert fx1(lmp) == pytest.approx(want, rel=1e-12)
    lmp.close()


def test_polydisperse_mixed_materials():
    # grain radii 0.5 and 1.0, two materials mixed from their I I and J J coefficients
    E2, NU2 = 3.0e4, 0.2
    lmp = two_grains(DRY + " damping 0", 1.5 - 2e-3, d1=1.0, d2=2.0, types=(1, 2), ntypes=2,
                     pairs="1 1",
                     extra_coeff=[f"2 2 young {E2} poisson {NU2} friction {MU} damping 0"])
    lmp.command("run 0")
    estar = 1 / ((1 - NU**2) / E + (1 - NU2**2) / E2)
    rstar = 0.5 * 1.0 / 1.5
    assert fx1(lmp) == pytest.approx(-hertz(2e-3, estar, rstar), rel=1e-12)
    lmp.close()


def test_bridge_hysteresis_path():
    """Approach below D0: nothing; touch: F0; pull apart: Maugis law up to D0; beyond: gone for good."""
    lmp = two_grains(WET + " damping 0", 1.05)
    c = 2 * VOL / (math.pi * 0.5)  # the default radius form, 2V/(pi R h^2), R = a/2
    steps = [
        (1.05, 0.0),                        # approach from gap 0.05 < D0: no force
        (1.0 - 1e-3, F0 - hertz(1e-3)),     # contact
        (1.05, maugis(0.05, c)),            # pulled apart: bridge
        (1.0 + 0.099, maugis(0.099, c)),    # just below rupture
        (1.0 + 0.101, 0.0),                 # beyond D0: ruptured
        (1.05, 0.0),                        # back below D0: still nothing
    ]
    for x2, want in steps:
        lmp.command(f"set atom 2 x {x2!r}")
        lmp.command("run 1")
        assert fx1(lmp) == pytest.approx(want, rel=1e-10, abs=1e-14), f"x2={x2}"
    lmp.close()


@pytest.mark.parametrize("law,c_factor", [("radius", 4.0), ("paper", 2.0)])
def test_no_hysteresis_attracts_on_first_approach(law, c_factor):
    lmp = two_grains(WET + " damping 0 hysteresis no", 1.04, style=f"law {law}")
    lmp.command("run 1")
    assert fx1(lmp) == pytest.approx(maugis(0.04, c_factor * VOL / math.pi), rel=1e-12)
    lmp.command(f"set atom 2 x {1.0 + 1.01 * D0!r}")
    lmp.command("run 1")
    assert fx1(lmp) == 0.0
    lmp.close()


def test_willett_law_after_contact():
    lmp = two_grains(WET + " damping 0", 1.0 - 1e-4, style="law willett")
    lmp.command("run 1")
    lmp.command("set atom 2 x 1.03")
    lmp.command("run 1")
    s = 0.5 * 0.03 * math.sqrt(0.5 / VOL)
    assert fx1(lmp) == pytest.approx(F0 / (1 + 2.1 * s + 10 * s * s), rel=1e-12)
    lmp.close()


def test_pair_modify_changes_the_law_and_keeps_the_bridge():
    """pair_modify law: the new law's force at once on the bridge formed in contact, and back;
    max_partners (a limit, not a capacity) can change; LAMMPS's own keywords still work."""
    lmp = two_grains(WET + " damping 0", 1.0 - 1e-4, style="time_order 1")
    lmp.command("run 1")
    lmp.command("set atom 2 x 1.03")
    lmp.command("run 1")
    s = 0.5 * 0.03 * math.sqrt(0.5 / VOL)
    assert fx1(lmp) == pytest.approx(maugis(0.03, 4 * VOL / math.pi), rel=1e-12)
    lmp.command("pair_modify law willett")
    lmp.command("run 0")
    assert fx1(lmp) == pytest.approx(F0 / (1 + 2.1 * s + 10 * s * s), rel=1e-12)
    lmp.command("pair_modify law radius")
    lmp.command("run 0")
    assert fx1(lmp) == pytest.approx(maugis(0.03, 4 * VOL / math.pi), rel=1e-12)
    lmp.command("pair_modify max_partners 1")
    lmp.command("run 1")
    lmp.command("pair_modify max_partners none")
    with pytest.raises(Exception, match="max_partners must be >= 1 or none, got 0"):
        lmp.command("pair_modify max_partners 0")
    with pytest.raises(Exception, match=r"unknown law 'maugis' \(paper, radius or willett\)"):
        lmp.command("pair_modify law maugis")
    lmp.command("pair_modify shift no")    # LAMMPS's own keyword, in a command of its own
    lmp.close()


def lubrication(eta, hmin, gap, approach, Rstar=0.25):
    """The viscous force of a bridge by hand (docs/model.md, section 2), repulsive when > 0."""
    h = max(gap, hmin)
    c = VOL / (math.pi * Rstar)
    return 6 * math.pi * eta * Rstar**2 * (1 - h / math.sqrt(h * h + c)) ** 2 * approach / h


@pytest.mark.parametrize("order", [1, 2])
@pytest.mark.parametrize("x2,speed", [(1.03, 0.2), (1.03, -0.1), (1.0 - 1e-3, 0.05)])
def test_viscous_bridge_force(order, x2, speed):
    """pair_coeff viscosity ETA HMIN: on a bridge at a gap, and in contact at HMIN, the force
    6 pi eta R*^2 v_n / h [1 - 1/sqrt(1 + V/(pi R* h^2))]^2 on top of the capillary and contact
    forces; it repels an approach (speed < 0: grain 2 moves towards grain 1) and holds back a
    separation. In a setup (run 0) the velocities are the full-step ones at either order."""
    eta, hmin = 0.02, 1e-3
    lmp = two_grains(WET + " damping 0 hysteresis no", x2, style=f"time_order {order}")
    lmp.command("run 0")
    dry = fx1(lmp)
    lmp.command(f"pair_coeff * * {WET} damping 0 hysteresis no viscosity {eta} {hmin}")
    lmp.command(f"velocity all set 0 0 0")
    lmp.command(f"set atom 2 vx {speed}")
    lmp.command("run 0")
    gap = x2 - 1.0
    # on grain 1, along +x (towards 2): the capillary pull minus the repulsion of an approach
    want = dry - lubrication(eta, hmin, gap, -speed)
    assert fx1(lmp) == pytest.approx(want, rel=1e-12)
    assert abs(fx1(lmp) - dry) > 1e-4 * abs(dry)
    lmp.close()


@pytest.mark.parametrize("order", [1, 2])
def test_viscous_bridge_uses_the_full_step_velocity_at_order_2(order):
    """One step of nve/sphere from a bridged pair pulled apart: at time_order 2 the viscous force
    of the distant bridge takes the full-step estimate v(1/2) + dt/2 f(0)/m of both grains, at
    order 1 the half-step velocity (by hand: the setup's force f0, one velocity Verlet step)."""
    eta, hmin, s, dt, x2 = 0.02, 1e-3, 0.2, 1e-4, 1.03
    lmp = two_grains(WET + f" damping 0 hysteresis no viscosity {eta} {hmin}", x2, style=f"time_order {order}")
    lmp.command(f"set atom 2 vx {s}")
    lmp.command("fix 1 all nve/sphere")
    lmp.command("run 0")
    f0 = fx1(lmp)                       # on grain 1 (+x, towards 2); grain 2 gets -f0; m = 1
    lmp.command("run 1")
    half = -s + dt * f0                 # (v1 - v2)(1/2)
    gap = (x2 + dt * (s - 0.5 * dt * f0)) - 0.5 * dt * dt * f0 - 1.0
    u = half + dt * f0 if order == 2 else half
    want = maugis(gap, 4 * VOL / math.pi) - lubrication(eta, hmin, gap, u)
    assert fx1(lmp) == pytest.approx(want, rel=1e-9)
    other = half if order == 2 else half + dt * f0    # the other order's velocity: not this force
    assert abs(fx1(lmp) - (maugis(gap, 4 * VOL / math.pi) - lubrication(eta, hmin, gap, other))) > 1e-6 * abs(want)
    lmp.close()


def test_bonded_pair_relaxes_to_elastic_force_F0():
    lmp = two_grains(WET, 1.0)  # default damping
    lmp.command("fix 1 all nve/sphere")
    lmp.command("run 40000")
    x = per_atom(lmp, "x")
    overlap = 1.0 - (x[1][0] - x[0][0])
    assert hertz(overlap) == pytest.approx(F0, rel=1e-6)
    assert abs(fx1(lmp)) < 1e-8 * F0
    lmp.close()


def _tangential_drive(coeff, overlap, vt, nsteps):
    """Grains held in place (no integrator) with grain 1 sliding at vt along y: F_T per step."""
    lmp = two_grains(coeff + " damping 0", 1.0 - overlap)
    lmp.command(f"set atom 1 vy {vt!r}")
    out = []
    for _ in range(nsteps):
        lmp.command("run 1")
        out.append(per_atom(lmp, "f")[0].copy())
    lmp.close()
    return np.array(out)


@pytest.mark.parametrize("coeff", [DRY, WET])
def test_tangential_stiffness_and_coulomb_on_elastic_force(coeff):
    overlap, vt, dt = 2e-3, 0.05, 1e-4
    f = _tangential_drive(coeff, overlap, vt, 120)
    kn = ETILDE * math.sqrt(0.25 * overlap)  # 2 E* sqrt(R* d), E* = Etilde/2
    kt = (2 - 2 * NU) / (2 - NU) * kn
    elastic = hertz(overlap)
    bound = MU * elastic
    ft = -f[:, 1]  # on grain 1, opposing its sliding
    n_elastic = int(bound / (kt * vt * dt))
    k = np.arange(1, len(ft) + 1)
    assert np.allclose(ft[: n_elastic - 1], kt * vt * dt * k[: n_elastic - 1], rtol=1e-12)
    assert ft[-1] == pytest.approx(bound, rel=1e-12)  # mu * ELASTIC force, not the net force
    assert abs(f[-1, 0]) == pytest.approx(abs(elastic - (F0 if "capillary" in coeff else 0)), rel=1e-12)
    # torque: the tangential force acts at the contact point
    assert n_elastic < len(ft) - 10


@pytest.mark.parametrize("axis", [(0, 0, 1), (1, 0, 0), (0, 1, 1)])
def test_rigid_rotation_keeps_forces_and_turns_spring(axis):
    """Rotate a loaded bonded pair rigidly: force magnitudes fixed, the force turns with the pair.

    Axis x is the pair axis: there the stored tangential force turns only through the spin
    term (omega . n) of the update; for the other axes through the change of normal."""
    overlap, vt, dt = 2e-3, 0.05, 1e-4
    lmp = two_grains(WET + " damping 0", 1.0 - overlap)
    lmp.command(f"set atom 1 vy {vt!r} vz {0.5 * vt!r}")
    lmp.command("run 20")
    lmp.command("set atom 1 vx 0 vy 0 vz 0")
    lmp.command("run 1")
    f_ref = per_atom(lmp, "f")[0]
    assert np.linalg.norm(f_ref[1:]) > 0
    center = np.array([0.5 * (1.0 - overlap), 0, 0])
    rotation = rotate_pair_rigidly(lmp, center, axis, 0.01, dt, 30)
    f = per_atom(lmp, "f")[0]
    lmp.close()
    want = rotation @ f_ref
    assert np.linalg.norm(f) == pytest.approx(np.linalg.norm(f_ref), rel=1e-12)
    x_ref = np.array([1.0, 0, 0])
    n = rotation @ x_ref
    assert np.dot(f, n) == pytest.approx(np.dot(f_ref, x_ref), rel=1e-12)
    # direction: the update turns the spring to second order in the angle per step
    print("rotation error", np.linalg.norm(f - want) / np.linalg.norm(f_ref))
    assert np.linalg.norm(f - want) < 1e-5 * np.linalg.norm(f_ref)


def _collide(zeta, speed):
    lmp = two_grains(DRY + f" damping {zeta}", 1.0 + 1e-6)
    lmp.command(f"set atom 1 vx {speed!r}")
    lmp.command("fix 1 all nve/sphere")
    nsteps = int(3.0 * 0.23 * (0.1 / speed) ** 0.2 / 1e-4) + 200
    lmp.command(f"run {nsteps}")
    v = per_atom(lmp, "v")
    x = per_atom(lmp, "x")
    lmp.close()
    assert x[1][0] - x[0][0] > 1.0, "grains still in contact at the end of the run"
    return (v[1][0] - v[0][0]) / speed


def test_restitution_elastic_without_damping():
    assert _collide(0.0, 0.1) == pytest.approx(1.0, abs=1e-4)


def test_restitution_independent_of_speed():
    zeta = 0.3
    e1, e2 = _collide(zeta, 0.01), _collide(zeta, 0.1)
    assert e1 == pytest.approx(e2, rel=2e-3)
    assert e2 == pytest.approx(restitution(zeta), rel=5e-3)


@pytest.mark.parametrize("past_rupture", [False, True])
def test_a_dry_frictionless_run_drops_the_bridges(past_rupture):
    """Wet -> dry frictionless (a stateless kernel, which updates no record) -> wet: the
    bridge is gone, whether or not the grains moved past D0 meanwhile (a dry frictional run
    drops it at its first update too), and forms again at the next contact."""
    lmp = two_grains(WET + " damping 0", 1.0 - 1e-3)
    lmp.command("run 1")
    lmp.command(f"pair_coeff * * young {E} poisson {NU} friction 0 damping 0")
    lmp.command("set atom 2 x 1.05")
    lmp.command("run 3")
    assert fx1(lmp) == 0.0
    if past_rupture:
        lmp.command(f"set atom 2 x {1.0 + 1.5 * D0!r}")
        lmp.command("run 3")
        lmp.command("set atom 2 x 1.05")
        lmp.command("run 3")
    lmp.command(f"pair_coeff * * {WET} damping 0")
    lmp.command("run 1")
    assert fx1(lmp) == 0.0
    lmp.command("set atom 2 x 0.999")
    lmp.command("run 1")
    lmp.command("set atom 2 x 1.05")
    lmp.command("run 1")
    assert fx1(lmp) == pytest.approx(maugis(0.05, 4 * VOL / math.pi), rel=1e-12)
    lmp.close()


def test_a_dry_frictional_run_breaks_the_bridges_too():
    lmp = two_grains(WET + " damping 0", 1.0 - 1e-3)
    lmp.command("run 1")
    lmp.command(f"pair_coeff * * young {E} poisson {NU} friction {MU} damping 0")
    lmp.command("set atom 2 x 1.05")
    lmp.command("run 3")
    lmp.command(f"pair_coeff * * {WET} damping 0")
    lmp.command("run 1")
    assert fx1(lmp) == 0.0
    lmp.close()


def _sliding_pair(coeff, adapt=None, nsteps=20):
    """Two dry touching grains, grain 2 moving tangentially: the force on grain 1 after
    nsteps, with an optional 'fix adapt' line applied from the start."""
    lmp = two_grains(coeff + " damping 0", 1.0 - 1e-3)
    lmp.command("velocity all set 0 0 0")
    lmp.command("set atom 2 vx 0 vy 0.01 vz 0")
    lmp.command("fix 1 all nve/sphere")
    if adapt:
        lmp.command("variable mu equal 0.3")
        lmp.command(f"fix 2 all adapt 1 {adapt}")
    lmp.command(f"run {nsteps}")
    f = per_atom(lmp, "f")[0].copy()
    lmp.close()
    return f


@pytest.mark.parametrize("start", ["friction 0", "friction 0.1"])
def test_fix_adapt_friction_selects_the_kernel_again(start):
    """fix adapt ... friction from a frictionless start (the frictionless kernel keeps no
    tangential state) gives the run of a frictional start: the kernel is chosen again."""
    want = _sliding_pair(f"young {E} poisson {NU} friction 0.3")
    assert abs(want[1]) > 1e-6    # the tangential force exists
    got = _sliding_pair(f"young {E} poisson {NU} {start}", adapt="pair granular/wet friction * * v_mu")
    assert np.allclose(got, want, rtol=1e-12, atol=1e-15)
    assert not np.allclose(_sliding_pair(f"young {E} poisson {NU} friction 0")[1], want[1])


@pytest.mark.parametrize("order", [1, 2])
def test_damped_scene_minimizes_and_runs_on(order):
    """A minimisation between runs of a damped pair, at either time order, gives finite forces
    and the run goes on (that the half-kicks are zero in it is tested on a periodic packing,
    whose ghosts carry them: test_many_grain)."""
    lmp = two_grains(WET + " damping 0.8", 0.998)
    lmp.command(f"pair_style granular/wet time_order {order}")
    lmp.command("fix 1 all nve/sphere")
    lmp.command("set atom 1 vx 0.01")
    lmp.command("run 50")
    lmp.command("unfix 1")
    lmp.command("minimize 0 1e-10 200 2000")
    f = per_atom(lmp, "f")
    assert np.all(np.isfinite(f))
    lmp.command("fix 1 all nve/sphere")
    lmp.command("run 50")
    x = per_atom(lmp, "x")
    assert np.all(np.isfinite(x)) and x[1, 0] - x[0, 0] > 0.99
    lmp.close()


def test_half_kick_fix_exists_only_while_a_kernel_uses_it():
    """The internal fix of the full-step damping takes the half-kicks and sends them to the
    ghosts every step: it is there for a damped scene at time_order 2 only, and goes when a
    later run is undamped or first order (and comes back with the damping)."""
    lmp = two_grains(WET + " damping 0.8", 0.998)
    lmp.command("fix 1 all nve/sphere")
    has = lambda: lmp.has_id("fix", "GRANULAR_WET_VELOCITY")
    lmp.command("run 10")
    assert has()
    lmp.command(f"pair_coeff * * {WET} damping 0")
    lmp.command("run 10")
    assert not has()
    lmp.command(f"pair_coeff * * {WET} damping 0.8")
    lmp.command("run 10")
    assert has()
    lmp.command("pair_style granular/wet time_order 1")
    lmp.command("run 10")
    assert not has()
    lmp.close()
