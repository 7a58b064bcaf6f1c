"""compute granular/wet/energy: the energy balance of wet, frictional, damped grains, in a fixed
cell and under Lees-Edwards shear, its invariance across ranks and newton settings, and that
keeping the ledger does not change the dynamics."""

import numpy as np
import pytest

from helpers import new_lammps, run_lmp

DECK = """
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
newton ${newton}
boundary p p p
read_data ${start}
pair_style granular/wet time_order ${time_order} law ${law}
pair_coeff * * young 700000 poisson 0.3 friction 0.3 damping 0.5 capillary 0.3183 0.001 viscosity ${viscosity} 0.001 tangential_damping ${tangential_damping}
neighbor 0.1 bin
neigh_modify every 1 delay 0 check yes
timestep 5e-4
fix 1 all nve/sphere
variable rate equal ${gdot}
if "${gdot} > 0" then "fix sh all deform 1 xy erate ${gdot} remap v" "compute tdef all temp/deform" &
  else "compute tdef all temp"
compute press all pressure tdef
if "${ledger} == yes" then "compute en all granular/wet/energy" else "variable dummy equal 0"
compute rot all erotate/sphere
compute tq all property/atom tqz
compute tqs all reduce sum c_tq
compute hertz all pe pair
variable ket equal 0.5*(c_tdef[1]+c_tdef[2]+c_tdef[3])
# the Lees-Edwards work: P_xy as sum (y_i - y_j) F_x, which is LAMMPS's xy plus the total torque
variable power equal -(vol*c_press[4]+c_tqs)*v_rate
fix pm all ave/time 1 1 1 v_power ave running
variable t0 equal $(time)
variable W equal f_pm*(time-v_t0+dt)
if "${ledger} == yes" then &
  "fix out all print ${every} '$(step) $(v_ket:%.15g) $(c_rot:%.15g) $(c_en[1]:%.15g) $(c_en[2]:%.15g) $(c_en[3]:%.15g) $(c_en[4]:%.15g) $(c_en[5]:%.15g) $(c_en[6]:%.15g) $(c_en[7]:%.15g) $(c_en[8]:%.15g) $(c_en[9]:%.15g) $(c_hertz:%.15g) $(v_W:%.15g) $(c_en[10]:%.15g) $(c_en[11]:%.15g)' file energy.txt screen no"
run ${steps}
write_dump all custom final.dump id x y z vx vy vz omegax omegay omegaz modify sort id format float %.17g
"""
# 120 grains at random in a triclinic cell, with velocities (written once, on one rank, so that
# every run starts from the same state whatever its rank count)
START = """
units lj
atom_style sphere
boundary p p p
region box prism 0 6 0 6 0 6 0 0 0
create_box 1 box
create_atoms 1 random 120 5 NULL overlap 1.0 maxtry 1000
set type 1 diameter 1.0 density 1.909859
velocity all create 0.05 4 mom yes rot no dist gaussian
write_data start.data
"""
COLUMNS = ["step", "ke", "rot", "hertz", "spring", "capillary", "viscous", "sliding", "stiffness",
           "bridge", "stored", "dissipated", "pe", "work", "lubrication", "tangential_viscous"]


@pytest.fixture(scope="module")
def start(tmp_path_factory):
    d = tmp_path_factory.mktemp("energy_start")
    (d / "start.in").write_text(START)
    r = run_lmp(d / "start.in", cwd=d)
    assert r.returncode == 0, r.stdout[-2000:]
    return d / "start.data"


def _run(tmp_path, start, nprocs=1, newton="on", gdot=0.0, steps=40000, every=500, ledger="yes",
         law="paper", deck_text=DECK, time_order=2, viscosity=0, tangential_damping=0):
    deck = tmp_path / "energy.in"
    deck.write_text(deck_text)
    r = run_lmp(deck, {"start": start, "newton": newton, "gdot": gdot, "steps": steps, "every": every,
                       "ledger": ledger, "law": law, "time_order": time_order, "viscosity": viscosity,
                       "tangential_damping": tangential_damping},
                nprocs=nprocs, cwd=tmp_path)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    final = np.loadtxt(tmp_path / "final.dump", skiprows=9)
    if ledger != "yes":
        return None, final
    d = np.loadtxt(tmp_path / "energy.txt", comments="#", ndmin=2)
    return {c: d[:, k] for k, c in enumerate(COLUMNS)}, final


@pytest.mark.parametrize("gdot,law,time_order,viscosity,tangential_damping", [
    (0.0, "paper", 2, 0, 0), (0.1, "paper", 2, 0, 0), (0.1, "willett", 2, 0, 0), (0.0, "paper", 1, 0, 0),
    (0.1, "radius", 2, 0.01, 0), (0.1, "radius", 2, 0, 0.5)])
def test_kinetic_plus_stored_plus_dissipated_minus_work_is_constant(tmp_path, start, gdot, law, time_order,
                                                                    viscosity, tangential_damping):
    e, _ = _run(tmp_path, start, gdot=gdot, law=law, time_order=time_order, viscosity=viscosity,
                tangential_damping=tangential_damping)
    balance = e["ke"] + e["rot"] + e["stored"] + e["dissipated"] - e["work"]
    scale = max(e["ke"][0], e["dissipated"][-1], abs(e["work"][-1]))
    error = np.max(np.abs(balance - balance[0])) / scale
    print(f"energy balance error {error:.2e} (gdot {gdot}, law {law}, time_order {time_order}, "
          f"viscosity {viscosity}, tangential_damping {tangential_damping})")    # pytest -s
    # measured: time_order 2 1.04e-3 (fixed cell), 5.5e-4 to 6.1e-4 (shear); time_order 1 6.4e-4
    # (fixed cell). Both are second order (next test); the booking F_k u_k dt of the
    # second-order damping differs from velocity Verlet's trapezoid by F_k (a_(k-1) - a_k) dt^2 / 2
    # With the tangential dashpot (zeta_t 0.5, shear): 6.1e-4, second order too (next test).
    assert error < (1.5e-3 if time_order == 2 else 1e-3)
    # every channel is exercised by this scene, and the kinetic energy really went somewhere
    for c in ("viscous", "sliding", "stiffness", "bridge"):
        assert e[c][-1] > 1e-4 * scale, c
    assert e["dissipated"][-1] > 0.3 * e["ke"][0]
    # dissipation only grows (bridge: each formation adds -U > 0, a rupture takes back at most
    # the energy of the last step)
    for c in ("viscous", "sliding", "stiffness", "lubrication", "tangential_viscous"):
        assert np.all(np.diff(e[c]) >= -1e-12 * scale), c
    # the viscous bridges' and the tangential dashpot's own channels: part of the dissipated
    # sum, zero without them
    assert (e["lubrication"][-1] > 1e-3 * scale) if viscosity else np.all(e["lubrication"] == 0)
    assert (e["tangential_viscous"][-1] > 1e-3 * scale) if tangential_damping else \
        np.all(e["tangential_viscous"] == 0)
    np.testing.assert_allclose(e["dissipated"], e["viscous"] + e["sliding"] + e["stiffness"] + e["bridge"]
                               + e["lubrication"] + e["tangential_viscous"], rtol=1e-12, atol=1e-15)
    assert np.all(e["capillary"] <= 0)
    np.testing.assert_allclose(e["hertz"], e["pe"], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(e["stored"], e["hertz"] + e["spring"] + e["capillary"], rtol=1e-12, atol=1e-15)
    if gdot > 0:
        assert e["work"][-1] > 0.1 * e["dissipated"][-1]    # the shear drives the dissipation


@pytest.mark.parametrize("tangential_damping", [0, 0.5])
def test_balance_error_is_second_order_in_dt(tmp_path, start, tangential_damping):
    errors = []
    for k, dtfac in enumerate((2.0, 1.0)):
        folder = tmp_path / f"dt{k}"
        folder.mkdir()
        e, _ = _run(folder, start, steps=int(20000 / dtfac), every=int(500 / dtfac),
                    tangential_damping=tangential_damping,
                    deck_text=DECK.replace("timestep 5e-4", f"timestep {5e-4 * dtfac!r}"))
        b = e["ke"] + e["rot"] + e["stored"] + e["dissipated"] - e["work"]
        errors.append(abs(b[-1] - b[0]) / e["dissipated"][-1])
    assert errors[0] / errors[1] > 3.0, errors


@pytest.mark.parametrize("nprocs,newton,viscosity,tangential_damping",
                         [(1, "off", 0, 0), (2, "on", 0, 0), (2, "off", 0, 0), (2, "off", 0.01, 0),
                          (2, "on", 0, 0.5)])
def test_ledger_identical_across_ranks_and_newton(tmp_path, start, nprocs, newton, viscosity,
                                                  tangential_damping):
    ref_dir = tmp_path / "ref"
    ref_dir.mkdir()
    ref, _ = _run(ref_dir, start, gdot=0.1, steps=400, every=100, viscosity=viscosity,
                  tangential_damping=tangential_damping)
    other, _ = _run(tmp_path, start, nprocs=nprocs, newton=newton, gdot=0.1, steps=400, every=100,
                    viscosity=viscosity, tangential_damping=tangential_damping)
    for c in COLUMNS[3:12] + ["lubrication", "tangential_viscous"]:
        np.testing.assert_allclose(other[c], ref[c], rtol=1e-9, atol=1e-13, err_msg=c)
    assert (ref["lubrication"][-1] > 0) == (viscosity > 0)
    assert (ref["tangential_viscous"][-1] > 0) == (tangential_damping > 0)


def test_keeping_the_ledger_does_not_change_the_dynamics(tmp_path, start):
    a, b = tmp_path / "with", tmp_path / "without"
    a.mkdir()
    b.mkdir()
    _, with_ledger = _run(a, start, gdot=0.1, steps=400, every=100)
    _, without = _run(b, start, gdot=0.1, steps=400, every=100, ledger="no")
    np.testing.assert_allclose(with_ledger, without, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("line,message", [
    ("compute e all granular/wet/energy 1", "takes no arguments"),
    ("compute e one granular/wet/energy", "must use group all"),
])
def test_bad_compute_lines_name_the_problem(line, message):
    lmp = new_lammps()
    for c in ["units lj", "atom_style sphere", "region box block 0 4 0 4 0 4", "create_box 1 box",
              "create_atoms 1 single 1 1 1", "group one id 1", "pair_style granular/wet",
              "pair_coeff * * young 1e5 poisson 0.3 friction 0.3 damping 0.5"]:
        lmp.command(c)
    with pytest.raises(Exception, match=message):
        lmp.command(line)
    lmp.close()


def test_energy_compute_needs_the_pair_style():
    lmp = new_lammps()
    for c in ["units lj", "atom_style sphere", "region box block 0 4 0 4 0 4", "create_box 1 box",
              "create_atoms 1 single 1 1 1", "pair_style zero 1.0", "pair_coeff * *",
              "compute e all granular/wet/energy"]:
        lmp.command(c)
    with pytest.raises(Exception, match="requires pair style granular/wet"):
        lmp.command("run 0")
    lmp.close()


def _collide(lmp, steps=3000):
    lmp.command("velocity all set 0 0 0")
    lmp.command("velocity one set 0.5 0 0")    # grain 1 at the origin runs into grain 2
    lmp.command(f"run {steps}")


def test_ledger_follows_computes_and_pair_styles_without_stale_state():
    from helpers import two_grains

    coeff = "young 1e5 poisson 0.3 friction 0.3 damping 0.5"
    lmp = two_grains(coeff, 1.05)
    lmp.command("group one id 1")
    lmp.command("fix 1 all nve/sphere")
    lmp.command("compute en all granular/wet/energy")
    _collide(lmp)
    first = lmp.numpy.extract_compute("en", 0, 1)[3]
    assert first > 0    # the damped collision dissipated energy
    # a redefined pair style finds the compute again at its init
    lmp.command("pair_style granular/wet")
    lmp.command(f"pair_coeff * * {coeff}")
    lmp.command("set atom 1 x 0 y 0 z 0")
    lmp.command("set atom 2 x 1.05 y 0 z 0")
    _collide(lmp)
    assert lmp.numpy.extract_compute("en", 0, 1)[3] > 0
    # without the compute for a run, the ledger stops; a new compute starts from zero
    lmp.command("uncompute en")
    lmp.command("run 10")
    lmp.command("compute en2 all granular/wet/energy")
    lmp.command("run 0")
    assert lmp.numpy.extract_compute("en2", 0, 1)[3] == 0.0
    lmp.close()
