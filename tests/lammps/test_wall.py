"""fix granular/wet/wall: sphere-on-plane forces by hand, the bridge's hysteresis at a wall,
friction against a shearing wall, the energy balance of a walled wet gas, and identical results
across ranks, newton settings and restart files."""

import math

import numpy as np
import pytest

from helpers import DENSITY, new_lammps, per_atom, read_dump, run_lmp

E, NU, MU, GAMMA, VOL = 1e5, 0.3, 0.4, 0.1, 1e-3
MATERIAL = f"young {E!r} poisson {NU!r} friction {MU!r}"
ESTAR = E / (2.0 * (1.0 - NU * NU))    # grain and wall of one material
R = 0.5
F0 = 4.0 * math.pi * GAMMA * R           # sphere on plane: R* = R


def one_grain(z, wall_extra="", coeff_extra=""):
    """A grain of diameter 1 at height z above a lower wall at z = 0, no integrator."""
    lmp = new_lammps()
    for line in [
        "units lj", "atom_style sphere", "atom_modify map array", "boundary p p f", "comm_modify vel yes",
        "region box block -3 3 -3 3 0 5", "create_box 1 box", f"create_atoms 1 single 0 0 {z!r}",
        f"set atom 1 diameter 1.0 density {DENSITY!r}", "velocity all set 0 0 0",
        "pair_style granular/wet", f"pair_coeff * * {MATERIAL} damping 0 capillary {GAMMA!r} {VOL!r} {coeff_extra}",
        f"fix lo all granular/wet/wall zplane 0 NULL {MATERIAL} damping 0 capillary {GAMMA!r} {VOL!r} {wall_extra}",
        "neighbor 0.2 bin", "timestep 1e-4", "thermo_style custom step f_lo[3] f_lo[7] f_lo[9]",
    ]:
        lmp.command(line)
    return lmp


def set_z(lmp, z):
    lmp.command(f"set atom 1 z {z!r}")


def test_sphere_on_plane_forces_by_hand():
    d = 2e-3
    lmp = one_grain(R - d)
    lmp.command("run 0")
    f = per_atom(lmp, "f")[0]
    elastic = (4.0 / 3.0) * ESTAR * math.sqrt(R) * d**1.5
    assert f[2] == pytest.approx(elastic - F0, rel=1e-12)
    assert f[0] == 0.0 and f[1] == 0.0
    assert lmp.extract_fix("lo", 0, 1, 2) == pytest.approx(-f[2], rel=1e-12)    # on the wall
    assert lmp.extract_fix("lo", 0, 1, 6) == 1.0 and lmp.extract_fix("lo", 0, 1, 8) == 0.0
    lmp.close()


def test_the_wall_bridge_forms_on_contact_and_breaks_at_the_rupture_distance():
    D0 = VOL ** (1.0 / 3.0)
    h = 0.3 * D0
    maugis = F0 * (1.0 - h / math.sqrt(h * h + VOL / (math.pi * R)))
    lmp = one_grain(R + h)
    lmp.command("run 1")
    assert per_atom(lmp, "f")[0][2] == 0.0    # no bridge before the grain has touched the wall
    set_z(lmp, R - 1e-4)
    lmp.command("run 1")
    set_z(lmp, R + h)
    lmp.command("run 1")
    assert per_atom(lmp, "f")[0][2] == pytest.approx(-maugis, rel=1e-12)
    assert lmp.extract_fix("lo", 0, 1, 8) == 1.0 and lmp.extract_fix("lo", 0, 1, 6) == 0.0
    set_z(lmp, R + 1.001 * D0)
    lmp.command("run 1")
    set_z(lmp, R + h)
    lmp.command("run 1")
    assert per_atom(lmp, "f")[0][2] == 0.0    # broken: back within range, but not yet in contact
    lmp.close()


def test_a_shearing_wall_drags_a_pressed_grain_at_the_coulomb_limit():
    d = 2e-3
    lmp = one_grain(R - d, wall_extra="shear x 0.2")
    lmp.command("run 2000")    # the spring: K_T 0.2 t grows past mu F_N^e within the run
    f, t = per_atom(lmp, "f")[0], per_atom(lmp, "torque")[0]
    elastic = (4.0 / 3.0) * ESTAR * math.sqrt(R) * d**1.5
    assert f[0] == pytest.approx(MU * elastic, rel=1e-9)    # along the wall's motion
    assert f[1] == pytest.approx(0.0, abs=1e-12 * elastic)
    assert t[1] == pytest.approx(-R * f[0], rel=1e-9)        # lever R, n = -z: R n x F_t
    assert lmp.extract_fix("lo", 0, 1, 0) == pytest.approx(-f[0], rel=1e-12)
    lmp.close()


def grain_in_region(x, region, wall_extra=""):
    """A grain of diameter 1 at (x, 0, 0) and a region wall, no integrator."""
    lmp = new_lammps()
    for line in [
        "units lj", "atom_style sphere", "atom_modify map array", "boundary f f f", "comm_modify vel yes",
        "region box block -5 5 -5 5 -5 5", "create_box 1 box", f"create_atoms 1 single {x!r} 0 0",
        f"set atom 1 diameter 1.0 density {DENSITY!r}", "velocity all set 0 0 0",
        "pair_style granular/wet", f"pair_coeff * * {MATERIAL} damping 0 capillary {GAMMA!r} {VOL!r}",
        region, f"fix rw all granular/wet/wall region cage {MATERIAL} damping 0 capillary {GAMMA!r} {VOL!r} {wall_extra}",
        "neighbor 0.2 bin", "timestep 1e-4", "thermo_style custom step f_rw[1] f_rw[7]",
    ]:
        lmp.command(line)
    return lmp


def test_inside_a_spherical_region_the_wall_is_concave():
    """R* = R Rs / (Rs - R) on the inside of a sphere of radius Rs, R Rs / (Rs + R) outside it."""
    d, Rs = 2e-3, 3.0
    for side, x, Rstar, sign in (("in", Rs - R + d, R * Rs / (Rs - R), -1.0),
                                 ("out", Rs + R - d, R * Rs / (Rs + R), 1.0)):
        lmp = grain_in_region(x, f"region cage sphere 0 0 0 {Rs!r} side {side}")
        lmp.command("run 0")
        f = per_atom(lmp, "f")[0]
        elastic = (4.0 / 3.0) * ESTAR * math.sqrt(Rstar) * d**1.5
        assert f[0] == pytest.approx(sign * (elastic - 4.0 * math.pi * GAMMA * Rstar), rel=1e-10), side
        assert lmp.extract_fix("rw", 0, 1, 0) == pytest.approx(-f[0], rel=1e-12)
        assert lmp.extract_fix("rw", 0, 1, 6) == 1.0
        lmp.close()


def test_a_grain_in_the_corner_of_a_block_region_touches_two_walls():
    """Each face is a plane wall of its own, with its own contact record."""
    d = 2e-3
    lmp = grain_in_region(-4.0 - d, "region cage block -4.5 4.5 -4.5 4.5 -4.5 4.5 side in", "")
    lmp.command(f"set atom 1 x {-4.0 - d!r} y {-4.0 - d!r} z 0")
    lmp.command("run 0")
    f = per_atom(lmp, "f")[0]
    one = (4.0 / 3.0) * ESTAR * math.sqrt(R) * d**1.5 - F0    # each face, R* = R
    assert f[0] == pytest.approx(one, rel=1e-10) and f[1] == pytest.approx(one, rel=1e-10)
    assert lmp.extract_fix("rw", 0, 1, 6) == 2.0
    lmp.command("velocity all set 0.1 0 0")
    lmp.command("run 100")
    # moving along x, the grain slides on the y face (its spring reaches mu F_N^e within the run)
    # and pushes straight into the x face (no spring there): only the y face's record gives a
    # torque, R n x F_t with n = -y, F_t = -mu F_N^e x; records swapped or merged would not
    t = per_atom(lmp, "torque")[0]
    elastic = (4.0 / 3.0) * ESTAR * math.sqrt(R) * d**1.5
    assert t[2] == pytest.approx(-R * MU * elastic, rel=1e-9)
    assert t[0] == 0.0 and t[1] == 0.0
    assert lmp.extract_fix("rw", 0, 1, 6) == 2.0
    lmp.close()


WALLED = """
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
newton ${newton}
boundary p p f
read_data ${start}
pair_style granular/wet time_order ${time_order}
pair_coeff * * young 700000 poisson 0.3 friction 0.3 damping 0.5 capillary 0.3183 0.001
fix lo all granular/wet/wall zplane 0 NULL young 700000 poisson 0.3 friction 0.3 damping 0.5 capillary 0.3183 0.001
fix hi all granular/wet/wall zplane NULL 6 young 700000 poisson 0.3 friction 0.3 damping 0.5 capillary 0.3183 0.001 shear x ${vwall}
neighbor 0.1 bin
timestep ${dt}
fix 1 all nve/sphere
compute en all granular/wet/energy
compute rot all erotate/sphere
compute kin all ke
if "${every} > 0" then "restart ${every} rst.*"
fix out all print ${print} '$(step) $(c_kin:%.15g) $(c_rot:%.15g) $(c_en[8]:%.15g) $(c_en[9]:%.15g) $(f_lo[11]:%.15g) $(f_hi[11]:%.15g) $(f_lo[7]+f_hi[7]) $(f_lo[9]+f_hi[9])' file energy.txt screen no
run ${steps}
write_dump all custom ${out}.dump id x y z vx vy vz modify sort id format float %.17g
"""
RESUME = WALLED.replace("read_data ${start}", "read_restart ${start}").replace(
    "pair_style granular/wet time_order ${time_order}\n", "").replace(
    "pair_coeff * * young 700000 poisson 0.3 friction 0.3 damping 0.5 capillary 0.3183 0.001\n", "")
START = """
units lj
atom_style sphere
boundary p p f
region box block 0 6 0 6 0 6
region inside block 0 6 0 6 0.6 5.4
create_box 1 box
create_atoms 1 random 120 5 inside overlap 1.0 maxtry 1000
set type 1 diameter 1.0 density 1.909859
velocity all create 0.5 4 mom yes rot no dist gaussian
write_data start.data
"""


@pytest.fixture(scope="module")
def start(tmp_path_factory):
    d = tmp_path_factory.mktemp("walled")
    (d / "start.in").write_text(START)
    r = run_lmp(d / "start.in", cwd=d)
    assert r.returncode == 0, r.stdout[-2000:]
    return d


def _walled(folder, deck=WALLED, nprocs=1, newton="on", steps=40000, vwall=0.5, time_order=2, every=0,
            start="start.data", out="final", printed=500, dt=5e-4, deck_extra_print=False):
    """deck_extra_print: the deck has fix ob (a region wall), whose contacts go in a 10th column."""
    if deck_extra_print:
        deck = deck.replace("$(f_lo[9]+f_hi[9])'", "$(f_lo[9]+f_hi[9]) $(f_ob[7])'")
    (folder / "walled.in").write_text(deck)
    r = run_lmp(folder / "walled.in", {"start": start, "newton": newton, "steps": steps, "vwall": vwall,
                                       "time_order": time_order, "every": every, "out": out, "print": printed,
                                       "dt": dt},
                nprocs=nprocs, cwd=folder)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return np.loadtxt(folder / "energy.txt", comments="#", ndmin=2)


def _balance_error(e):
    ke, rot, stored, dissipated, w_lo, w_hi = e[:, 1:7].T
    balance = ke + rot + stored + dissipated - w_lo - w_hi
    return np.max(np.abs(balance - balance[0])) / max(ke[0], dissipated[-1], abs(w_hi[-1]))


@pytest.mark.parametrize("time_order", [2, 1])
def test_energy_balance_closes_with_walls(start, tmp_path, time_order):
    """K + stored + dissipated - the walls' work is constant, to second order in dt."""
    (tmp_path / "start.data").write_text((start / "start.data").read_text())
    errors = []
    for k, (dt, steps) in enumerate(((5e-4, 40000), (2.5e-4, 80000))):
        folder = tmp_path / f"dt{k}"
        folder.mkdir()
        (folder / "start.data").write_text((start / "start.data").read_text())
        e = _walled(folder, time_order=time_order, dt=dt, steps=steps, printed=steps // 80)
        errors.append(_balance_error(e))
        if k == 0:
            w_lo, w_hi, touching, bridged = e[:, 5:].T
            assert np.all(w_lo == 0.0) and w_hi[-1] > 0.05 * e[-1, 4]    # the shear wall drives
            assert touching.max() > 0 and bridged.max() > 0    # wall contacts and distant wall bridges
    print(f"walled energy balance error {errors[0]:.2e}, at dt/2 {errors[1]:.2e} (time_order {time_order})")
    # measured: time_order 2 2.3e-3 and 5.1e-4 (ratio 4.5), time_order 1 1.4e-3 and 3.3e-4
    assert errors[0] < 3e-3
    assert errors[1] < errors[0] / 3.0


def test_walls_agree_across_ranks_newton_and_restart_files(start, tmp_path):
    """1 rank, 2 ranks (newton on and off), and the run continued on 2 ranks from a 'restart N'
    file of the damped scene: the same positions."""
    for name in ("start.data",):
        (tmp_path / name).write_text((start / name).read_text())
    _walled(tmp_path, steps=3000, every=1500, out="ref")
    cols, ref = read_dump(tmp_path / "ref.dump")
    pos = [cols.index(c) for c in ("x", "y", "z")]
    for nprocs, newton in ((2, "on"), (2, "off")):
        _walled(tmp_path, nprocs=nprocs, newton=newton, steps=3000, out=f"r{nprocs}{newton}")
        _, got = read_dump(tmp_path / f"r{nprocs}{newton}.dump")
        assert np.abs(got[:, pos] - ref[:, pos]).max() < 1e-10, (nprocs, newton)
    _walled(tmp_path, deck=RESUME, nprocs=2, steps=1500, start="rst.1500", out="resumed")
    _, got = read_dump(tmp_path / "resumed.dump")
    assert np.abs(got[:, pos] - ref[:, pos]).max() < 1e-10
    e = np.loadtxt(tmp_path / "energy.txt", comments="#", ndmin=2)
    assert e[:, 7].max() > 0, "some grains should touch a wall in this run"


def test_dry_frictionless_grains_between_walls_continue_exactly(start, tmp_path):
    """Damped grains that keep no pair state (dry, frictionless) between damped walls: a 'restart
    N' file still carries the forces the continued run's setup needs (on the same rank count, so
    that only the setup can differ)."""
    (tmp_path / "start.data").write_text((start / "start.data").read_text())
    bare = "pair_coeff * * young 700000 poisson 0.3 friction 0 damping 0.5\n"
    deck = WALLED.replace("pair_coeff * * young 700000 poisson 0.3 friction 0.3 damping 0.5 capillary 0.3183 0.001\n", bare)
    e = _walled(tmp_path, deck=deck, steps=2000, every=50, out="ref", printed=50)
    cols, ref = read_dump(tmp_path / "ref.dump")
    pos = [cols.index(c) for c in ("x", "y", "z")]
    # continue from a step at which grains touch the walls: their damping at the setup is what
    # the record carries
    touching = e[(e[:, 0] > 0) & (e[:, 0] <= 1000) & (e[:, 7] > 0), 0]
    assert len(touching), "grains should touch the walls"
    step = int(touching[0])
    _walled(tmp_path, deck=RESUME, steps=2000 - step, start=f"rst.{step}", out="resumed")
    _, got = read_dump(tmp_path / "resumed.dump")
    d = got[:, pos] - ref[:, pos]
    d[:, :2] -= 6.0 * np.round(d[:, :2] / 6.0)    # periodic in x and y
    assert np.abs(d).max() < 1e-10


OBSTACLE = "region ball sphere 3 3 3 1.0 side out\nfix ob all granular/wet/wall region ball young 700000 poisson 0.3 friction 0.3 damping 0.5 capillary 0.3183 0.001\n"


def test_a_region_wall_agrees_across_ranks_and_restart_files(tmp_path_factory):
    """The walled gas around a spherical obstacle (a region wall): 1 and 2 ranks and the run
    continued on 2 ranks from a 'restart N' file give the same positions."""
    d = tmp_path_factory.mktemp("obstacle")
    start = START.replace("region inside block 0 6 0 6 0.6 5.4",
                          "region slab block 0 6 0 6 0.6 5.4\nregion hole sphere 3 3 3 1.6 side out\n"
                          "region inside intersect 2 slab hole")
    (d / "start.in").write_text(start)
    assert run_lmp(d / "start.in", cwd=d).returncode == 0
    deck = WALLED.replace("neighbor 0.1 bin", OBSTACLE + "neighbor 0.1 bin")
    resume = RESUME.replace("neighbor 0.1 bin", OBSTACLE + "neighbor 0.1 bin")
    e = _walled(d, deck=deck, deck_extra_print=True, steps=3000, every=1500, out="ref", printed=100)
    cols, ref = read_dump(d / "ref.dump")
    pos = [cols.index(c) for c in ("x", "y", "z")]
    assert e[:, 9].max() > 0, "grains should meet the obstacle"
    _walled(d, deck=deck, nprocs=2, steps=3000, out="two")
    _, got = read_dump(d / "two.dump")
    assert np.abs(got[:, pos] - ref[:, pos]).max() < 1e-10
    _walled(d, deck=resume, nprocs=2, steps=1500, start="rst.1500", out="resumed")
    _, got = read_dump(d / "resumed.dump")
    assert np.abs(got[:, pos] - ref[:, pos]).max() < 1e-10


@pytest.mark.parametrize("line,message", [
    ("fix w all granular/wet/wall xplane 0 NULL " + MATERIAL, "the box is periodic along x"),
    ("fix w all granular/wet/wall zplane NULL NULL " + MATERIAL, "both walls are NULL"),
    ("fix w all granular/wet/wall zplane 3 1 " + MATERIAL, "the lower wall (3) must be below the upper one (1)"),
    ("fix w all granular/wet/wall cylinder 0 NULL " + MATERIAL, "unknown wall style 'cylinder'"),
    ("fix w all granular/wet/wall region nowhere " + MATERIAL, "region nowhere does not exist"),
    ("fix w all granular/wet/wall zplane 0 NULL " + MATERIAL + " colour red", "unknown keyword 'colour'"),
    ("fix w all granular/wet/wall zplane 0 NULL " + MATERIAL + " shear z 1", "shear z moves a zplane wall along its normal"),
    ("fix w all granular/wet/wall zplane 0 NULL young 1e5 poisson 0.7 friction 0.3", "poisson must be in (-1, 0.5)"),
    ("fix w all granular/wet/wall zplane 0 NULL young 1e5 friction 0.3", "missing required keyword 'poisson'"),
    ("fix w all granular/wet/wall zplane 0 NULL " + MATERIAL + " rolling 0.1 0.3", "a wall resists no rolling or twisting"),
])
def test_bad_wall_lines_name_the_problem(line, message):
    lmp = one_grain(2.0)
    with pytest.raises(Exception, match=message.replace("(", r"\(").replace(")", r"\)")):
        lmp.command(line)
    lmp.close()


def test_a_grain_pushed_through_the_wall_is_an_error():
    lmp = one_grain(R - 0.3)    # 30 % of the diameter, above max_overlap 0.1
    with pytest.raises(Exception, match="atom 1 overlaps the lower wall at 0 by 0.3"):
        lmp.command("run 0")
    lmp.close()


def test_the_wall_needs_the_pair_style():
    lmp = new_lammps()
    for line in ["units lj", "atom_style sphere", "boundary p p f", "region box block 0 1 0 1 0 1",
                 "create_box 1 box"]:
        lmp.command(line)
    with pytest.raises(Exception, match="Fix granular/wet/wall requires pair style granular/wet"):
        lmp.command("fix w all granular/wet/wall zplane 0 NULL " + MATERIAL)
    lmp.close()
