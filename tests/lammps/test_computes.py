"""The package computes: coordination, clusters, equilibrium, lifetimes, per-pair output."""

import math

import numpy as np
import pytest
from lammps import LMP_STYLE_GLOBAL, LMP_STYLE_LOCAL, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR

from helpers import DENSITY, new_lammps, per_atom, run_lmp, two_grains
from test_many_grain import prep  # noqa: F401  (module fixture: the dense wet packing)

WET = "young 1e4 poisson 0.3 friction 0.3 damping 0 capillary 0.1 1e-3"
F0 = math.pi * 0.1


def _vector(lmp, cid):
    return np.array(lmp.numpy.extract_compute(cid, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR))


def _array(lmp, cid):
    return np.array(lmp.numpy.extract_compute(cid, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY))


def test_coordination_matches_pair_local_counts(prep):
    lmp = new_lammps()
    lmp.command("comm_modify vel yes")
    lmp.command(f"read_restart {prep / 'prep.restart'}")
    for c in ["fix 1 all nve/sphere", "compute co all granular/wet/coordination",
              "compute pl all pair/local p8 p9 p10",
              "compute n all reduce sum c_pl[2] c_pl[3] inputs local",
              "thermo_style custom step c_co[1] c_n[1]", "run 10"]:
        lmp.command(c)
    co = _vector(lmp, "co")
    n = _vector(lmp, "n")
    natoms = lmp.get_natoms()
    bridges, contacts = n
    assert co[4] == contacts and co[5] == bridges - contacts
    assert co[0] == pytest.approx(2 * contacts / natoms)
    assert co[2] == pytest.approx(2 * bridges / natoms)
    # every wet contact holds a bridge: (contacts + distant bridges) / (contacts + separated
    # pairs within D0)
    assert 0 < co[3] < 1 and co[3] == pytest.approx(bridges / (contacts + co[6]))
    # the same packing without liquid: contacts, but no bridge at all (it used to say 1)
    lmp.command("pair_coeff * * young 1e4 poisson 0.3 friction 0.3 damping 0")
    lmp.command("run 0 post no")
    co = _vector(lmp, "co")
    assert co[4] > 0 and co[5] == 0 and co[3] == 0
    lmp.close()


def _chain_deck(tmp_path):
    # clusters by hand: a bonded pair, a chain of three, one isolated grain, and a pair that
    # only comes within D0 (never touched: no bridge with hysteresis) -> 5 clusters
    deck = tmp_path / "clusters.in"
    deck.write_text(f"""
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
boundary p p p
region box block 0 20 0 20 0 20
create_box 1 box
create_atoms 1 single 2 2 2
create_atoms 1 single 2.999 2 2
create_atoms 1 single 12 2 2
create_atoms 1 single 12.999 2 2
create_atoms 1 single 13.998 2 2
create_atoms 1 single 6 15 6
create_atoms 1 single 15 15 15
create_atoms 1 single 16.05 15 15
set atom * diameter 1.0 density {DENSITY!r}
pair_style granular/wet
pair_coeff * * {WET}
compute cl all granular/wet/clusters
thermo_style custom step c_cl[1] c_cl[2] c_cl[3]
run 1
print "CLUSTERS $(c_cl[1]) $(c_cl[2]) $(c_cl[3])"
""")
    return deck


@pytest.mark.parametrize("nprocs", [1, 2])
def test_cluster_count_on_a_hand_built_configuration(tmp_path, nprocs):
    r = run_lmp(_chain_deck(tmp_path), nprocs=nprocs, cwd=tmp_path)
    assert r.returncode == 0, r.stdout[-2000:]
    line = [l for l in r.stdout.splitlines() if l.startswith("CLUSTERS")][0]
    assert [float(v) for v in line.split()[1:]] == [5.0, 3.0, 3.0]


def test_equilibrium_measure_of_a_pair_at_rest():
    overlap = 2e-3
    lmp = two_grains(WET, 1.0 - overlap)
    lmp.command("variable F equal 2.0*PI*0.1")
    lmp.command("compute eq all granular/wet/equilibrium v_F 1.0")
    lmp.command("thermo_style custom step c_eq[1]")
    lmp.command("run 1")
    eq = _vector(lmp, "eq")
    net = (1e4 / 0.91) / 3 * overlap**1.5 - F0
    assert eq[0] == pytest.approx(net / (2 * F0), rel=1e-12)
    assert eq[1] == pytest.approx(net / (2 * F0), rel=1e-12)
    assert eq[2] == eq[3] == 0.0
    lmp.close()


def test_lifetimes_of_a_contact_and_a_bridge():
    dt = 1e-4
    lmp = two_grains(WET, 1.0 - 1e-3)
    lmp.command("compute life all granular/wet/lifetimes 10 0.01")
    lmp.command("thermo_style custom step c_life[1][2]")
    lmp.command("run 1")                      # contact and bridge born at step 1
    lmp.command("run 30")                     # ... held for 30 more steps
    lmp.command("set atom 2 x 1.05")
    lmp.command("run 20")                     # contact ended at step 32, bridge still there
    lmp.command("set atom 2 x 1.2")
    lmp.command("run 1")                      # bridge broke at step 52
    h = _array(lmp, "life")
    lmp.close()
    assert h[:, 1].sum() == 1 and h[:, 2].sum() == 1
    centres = h[:, 0]
    width = centres[1] - centres[0]
    contact_life = centres[np.argmax(h[:, 2])]
    bridge_life = centres[np.argmax(h[:, 1])]
    assert abs(contact_life - 31 * dt) <= width / 2
    assert abs(bridge_life - 51 * dt) <= width / 2


def test_lifetimes_of_pairs_born_before_the_compute_are_counted_apart():
    # a contact and bridge made in an earlier run (a preparation) end after the compute is
    # defined: their lifetimes span the earlier run, so they go to the vector, not the histogram
    lmp = two_grains(WET, 1.0 - 1e-3)
    lmp.command("run 10")
    lmp.command("compute life all granular/wet/lifetimes 10 0.01")
    lmp.command("thermo_style custom step c_life[1]")
    lmp.command("set atom 2 x 1.05")
    lmp.command("run 5")                      # the old contact ends, the bridge holds
    lmp.command("set atom 2 x 1.2")
    lmp.command("run 1")                      # the old bridge breaks
    lmp.command("set atom 2 x 1.0 vx 0")
    lmp.command("run 20")                     # a new contact and bridge, born after the compute
    lmp.command("set atom 2 x 1.05")
    lmp.command("run 1")                      # ... and the new contact ends after 20 steps
    h, before = _array(lmp, "life"), _vector(lmp, "life")
    lmp.close()
    assert before.tolist() == [1.0, 1.0]
    assert h[:, 1].sum() == 0 and h[:, 2].sum() == 1
    width = h[1, 0] - h[0, 0]
    assert abs(h[np.argmax(h[:, 2]), 0] - 20 * 1e-4) <= width / 2


def test_ages_of_the_existing_contact_and_bridge():
    dt = 1e-4
    lmp = two_grains(WET, 1.0 - 1e-3)
    lmp.command("run 5")                      # born in an earlier run: counted apart
    lmp.command("compute old all granular/wet/ages 10 0.01")
    lmp.command("set atom 2 x 1.2")
    lmp.command("run 1")                      # separated: no pair left
    lmp.command("compute ages all granular/wet/ages 10 0.01 strain 2.0")
    lmp.command("thermo_style custom step c_old[1] c_ages[1]")
    lmp.command("set atom 2 x 1.0 vx 0")
    lmp.command("run 1")                      # contact and bridge born at this step
    lmp.command("run 25")
    lmp.command("set atom 2 x 1.05")
    lmp.command("run 10")                     # contact over at step 27, bridge 36 steps old
    old, old_before = _array(lmp, "old"), _vector(lmp, "old")
    ages, ages_before = _array(lmp, "ages"), _vector(lmp, "ages")
    lmp.close()
    # 'old' was defined before the first pair broke: the second pair is new to both computes
    assert old_before.tolist() == [0.0, 0.0] and ages_before.tolist() == [0.0, 0.0]
    assert old[:, 1].sum() == 1 and old[:, 2].sum() == 0
    assert ages[:, 1].sum() == 1 and ages[:, 2].sum() == 0
    width = old[1, 0] - old[0, 0]
    assert abs(old[np.argmax(old[:, 1]), 0] - 35 * dt) <= width / 2
    # in strain units: age x 2.0
    width = ages[1, 0] - ages[0, 0]
    assert abs(ages[np.argmax(ages[:, 1]), 0] - 2.0 * 35 * dt) <= width / 2


def test_ages_of_pairs_born_before_the_compute_are_counted_apart():
    lmp = two_grains(WET, 1.0 - 1e-3)
    lmp.command("run 5")
    lmp.command("compute ages all granular/wet/ages 10 0.01")
    lmp.command("thermo_style custom step c_ages[1] c_ages[2]")
    lmp.command("run 3")
    h, before = _array(lmp, "ages"), _vector(lmp, "ages")
    lmp.close()
    assert before.tolist() == [1.0, 1.0] and h[:, 1:].sum() == 0


def test_since_counts_the_pairs_born_after_it_in_the_histograms():
    # a restart chain of one shear: computes defined in a later piece, with 'since' the start of
    # the shear, bin the pairs born during the earlier pieces and set apart those born before
    dt = 1e-4
    lmp = two_grains(WET, 1.0 - 1e-3)
    lmp.command("run 10")                     # contact and bridge born at step 1 (time 1e-4)
    lmp.command("compute life all granular/wet/lifetimes 10 0.01 since 0")
    lmp.command("compute ages all granular/wet/ages 10 0.01 since 0")
    lmp.command("compute late all granular/wet/ages 10 0.01 since 5e-4")
    lmp.command("thermo_style custom step c_ages[1] c_late[1] c_life[1]")
    lmp.command("run 25")                     # the pair is about 35 steps old (mid-bin)
    ages, ages_before = _array(lmp, "ages"), _vector(lmp, "ages")
    late_before = _vector(lmp, "late")
    lmp.command("set atom 2 x 1.05")
    lmp.command("run 1")                      # the contact ends after about 35 steps
    life, life_before = _array(lmp, "life"), _vector(lmp, "life")
    lmp.close()
    assert ages_before.tolist() == [0.0, 0.0] and ages[:, 1].sum() == 1 and ages[:, 2].sum() == 1
    width = ages[1, 0] - ages[0, 0]
    assert abs(ages[np.argmax(ages[:, 2]), 0] - 35 * dt) <= width / 2
    assert late_before.tolist() == [1.0, 1.0]    # born at 1e-4, before 5e-4
    assert life_before.tolist() == [0.0, 0.0] and life[:, 2].sum() == 1
    assert abs(life[np.argmax(life[:, 2]), 0] - 35 * dt) <= width / 2


def test_pairs_local_output(tmp_path):
    lmp = two_grains(WET, 1.0 - 1e-3)
    lmp.command("compute pp all granular/wet/pairs")
    lmp.command(f"dump d all local 5 {tmp_path / 'pairs.txt'} c_pp[1] c_pp[2] c_pp[3] c_pp[4] "
                "c_pp[5] c_pp[6] c_pp[7] c_pp[8] c_pp[9] c_pp[10]")
    lmp.command("dump_modify d format float %.17g")
    lmp.command("run 10")
    lmp.close()
    lines = (tmp_path / "pairs.txt").read_text().splitlines()
    start = max(k for k, l in enumerate(lines) if l.startswith("ITEM: ENTRIES")) + 1
    rows = [l.split() for l in lines[start:]]
    last = [float(v) for v in rows[-1]]
    assert sorted(last[:2]) == [1.0, 2.0]
    assert last[2] == pytest.approx(-1e-3)
    assert last[3] == pytest.approx((1e4 / 0.91) / 3 * 1e-3**1.5, rel=1e-12)
    assert last[4] == pytest.approx(F0, rel=1e-12)
    assert last[6:8] == [1.0, 1.0]
    assert last[8] == pytest.approx(9e-4) and last[9] == pytest.approx(9e-4)


def test_pairs_local_output_of_a_stateless_scene(tmp_path):
    # dry and frictionless: no state store, the compute walks the neighbour list itself
    lmp = two_grains("young 1e4 poisson 0.3 friction 0 damping 0", 1.0 - 1e-3)
    lmp.command("compute pp all granular/wet/pairs")
    lmp.command(f"dump d all local 1 {tmp_path / 'pairs.txt'} c_pp[1] c_pp[2] c_pp[3] c_pp[4] "
                "c_pp[5] c_pp[7] c_pp[8]")
    lmp.command("dump_modify d format float %.17g")
    lmp.command("run 0")
    assert not lmp.has_id("fix", "GRANULAR_WET_STATE")
    lmp.close()
    lines = (tmp_path / "pairs.txt").read_text().splitlines()
    start = max(k for k, l in enumerate(lines) if l.startswith("ITEM: ENTRIES")) + 1
    (row,) = [[float(v) for v in l.split()] for l in lines[start:]]
    assert sorted(row[:2]) == [1.0, 2.0] and row[2] == pytest.approx(-1e-3)
    assert row[3] == pytest.approx((1e4 / 0.91) / 3 * 1e-3**1.5, rel=1e-12)
    assert row[4:7] == [0.0, 0.0, 1.0]    # no capillary force, no bridge, in contact
