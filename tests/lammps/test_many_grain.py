"""Many-grain tests: conservation, rank/newton invariance, restarts, bridges across migrations."""

import shutil
from pathlib import Path

import numpy as np
import pytest

from conftest import PLUGIN
from helpers import new_lammps, read_dump, run_lmp

DECK = Path(__file__).parent / "decks" / "dense_wet.in"


@pytest.fixture(scope="module")
def prep(tmp_path_factory):
    d = tmp_path_factory.mktemp("dense")
    r = run_lmp(DECK, {"stage": "prep", "restart_out": "prep.restart"}, cwd=d)
    assert r.returncode == 0, r.stdout + r.stderr
    return d


def _run(prep, name, nprocs=1, **var):
    v = {"restart_in": "prep.restart", "out": name}
    v.update(var)
    r = run_lmp(DECK, v, nprocs=nprocs, cwd=prep)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    cols, data = read_dump(prep / f"{name}.dump")
    glob = np.loadtxt(prep / f"{name}.global")
    return {c: data[:, k] for k, c in enumerate(cols)}, glob


def _ages_count_every_pair_once(g):
    # compute granular/wet/ages: histogram sum + pairs born before the run = the bridges and
    # contacts that compute pair/local counts (columns of dense_wet.in's .global file)
    bridges, contacts = g[6], g[7]
    assert g[11] + g[13] == bridges and g[14] + g[16] == contacts


def _forces(a):
    return np.column_stack([a[c] for c in ("fx", "fy", "fz", "tqx", "tqy", "tqz")])


@pytest.mark.parametrize("nprocs,newton", [(1, "off"), (2, "on"), (2, "off"), (4, "on")])
def test_step0_forces_identical_across_ranks_and_newton(prep, nprocs, newton):
    ref, gref = _run(prep, "s0_ref", nrun=0, motion="still")
    got, g = _run(prep, f"s0_{nprocs}_{newton}", nprocs=nprocs, newton=newton, nrun=0, motion="still")
    scale = np.abs(_forces(ref)).max()
    assert np.abs(_forces(got) - _forces(ref)).max() <= 1e-12 * scale
    assert g[6:8].tolist() == gref[6:8].tolist()  # bridge and contact counts
    assert gref[6] > 2 * gref[7] > 0, "the packing should hold many distant bridges"
    # ages and lifetimes histograms (of the stored states, which the setup of run 0 leaves as
    # they were: compared with pair/local in the sheared test)
    assert g[11:].tolist() == gref[11:].tolist()
    assert np.allclose(g[:6], gref[:6], rtol=0, atol=1e-12 * np.abs(gref[:6]).max())


@pytest.mark.parametrize("nprocs,newton,viscosity,tangential_damping,rolling",
                         [(2, "off", 0, 0, 0), (4, "on", 0, 0, 0), (2, "off", 0.05, 0, 0), (2, "on", 0.05, 0, 0),
                          (2, "off", 0, 0.5, 0), (4, "on", 0, 0.5, 0), (2, "off", 0, 0, 0.05), (4, "on", 0, 0, 0.05)])
def test_sheared_trajectories_agree_across_ranks(prep, nprocs, newton, viscosity, tangential_damping, rolling):
    extra = {"viscosity": viscosity, "tangential_damping": tangential_damping, "rolling": rolling}
    tag = f"{viscosity}_{tangential_damping}_{rolling}"
    ref, gref = _run(prep, f"sh_ref_{tag}", nrun=100, motion="shear", **extra)
    got, g = _run(prep, f"sh_{nprocs}_{newton}_{tag}", nprocs=nprocs,
                  newton=newton, nrun=100, motion="shear", **extra)
    pos = lambda a: np.column_stack([a["x"], a["y"], a["z"]])
    assert np.abs(pos(got) - pos(ref)).max() < 1e-8
    assert g[6:8].tolist() == gref[6:8].tolist()
    assert g[11:].tolist() == gref[11:].tolist()  # ages and lifetimes histograms
    _ages_count_every_pair_once(g)
    assert gref[11] > 0 and gref[14] > 0, "pairs should form during the shear"
    assert gref[17] + gref[20] > 0 and gref[19] + gref[22] > 0, "pairs should end during the shear"


def test_block_kernel_follows_the_per_pair_law_in_shear(prep):
    """The default kernel runs the law on blocks of contacts (vectorised); `kernel pair` runs it
    one pair at a time. Same law, same order of the force sums: a sheared wet packing stays
    within round-off of the per-pair run (fused multiply-adds round differently)."""
    block, gblock = _run(prep, "sh_ref", nrun=100, motion="shear")
    pair, gpair = _run(prep, "sh_pair", nrun=100, motion="shear", kernel="pair")
    scale = np.abs(_forces(pair)).max()
    assert np.abs(_forces(block) - _forces(pair)).max() <= 1e-9 * scale
    pos = lambda a: np.column_stack([a["x"], a["y"], a["z"]])
    assert np.abs(pos(block) - pos(pair)).max() < 1e-10
    assert gblock[6:8].tolist() == gpair[6:8].tolist()
    assert np.allclose(gblock[:6], gpair[:6], rtol=1e-9, atol=1e-12 * np.abs(gpair[:6]).max())


def test_block_kernel_with_per_pair_parameters(prep):
    """Type pairs with their own friction and damping: the block reads the parameters per pair."""
    def run(kernel):
        return _positions_after(prep, [
            f"pair_style granular/wet max_overlap 1 kernel {kernel}",
            "pair_coeff * * young 1e4 poisson 0.3 friction 0.3 damping 0.3 capillary 0.1 1e-3",
            "pair_coeff 2 2 young 2e4 poisson 0.25 friction 0.6 damping 0.6 capillary 0.15 2e-3",
            "neighbor 0.15 bin", "run 300"])
    block, pair = run("block"), run("pair")
    moved = np.abs(_min_image(block - _positions_after(prep, ["run 0"]), PREP_BOX)).max()
    assert moved > 1e-4, "the grains should move"
    assert np.abs(_min_image(block - pair, PREP_BOX)).max() < 1e-10


def test_momentum_conserved(prep):
    a, _ = _run(prep, "still", nrun=500, motion="still")
    p = np.column_stack([a["mass"] * a[c] for c in ("vx", "vy", "vz")])
    assert np.abs(p.sum(axis=0)).max() < 1e-12 * np.abs(p).sum()


def _bonded_pairs(path):
    """The set of bridged pairs {(smaller id, larger id)} of a dense_wet.in .pairs dump."""
    from granular_wet.readers import read_dump_local

    _, e = read_dump_local(path)[-1]
    i, j, bridge = e["c_bonds[1]"], e["c_bonds[2]"], e["c_bonds[7]"]
    return {(int(min(a, b)), int(max(a, b))) for a, b, f in zip(i, j, bridge) if f == 1}


def _min_image(d, length):
    return d - length * np.round(d / length)


@pytest.mark.parametrize("rolling", [0, 0.05])
def test_restart_split_on_other_rank_count_matches_unsplit_run(prep, rolling):
    """Free evolution (contacts and bridges form and break) split by a restart, without and
    with rolling and twisting resistance (their springs in the file's records).

    Not under fix deform: it moves the box at the end of a step, after the forces, so the forces
    of the last step before a restart were computed in the previous box and a restarted run
    starts from forces in the new box; that is LAMMPS behaviour for every pair style.
    Undamped: LAMMPS evaluates forces with half-step velocities during a run but with full-step
    velocities in the setup of the next run, so velocity-dependent forces cannot match there."""
    extra = {"damping": 0, "rolling": rolling, "rolling_damping": 0}
    tag = "rolling" if rolling else "plain"    # (file names without '.': LAMMPS's if compares them)
    ref, gref = _run(prep, f"full_{tag}", nrun=400, motion="still", **extra)
    _run(prep, f"first_{tag}", nrun=200, motion="still", restart_out=f"mid_restart_{tag}", **extra)
    got, g = _run(prep, f"second_{tag}", nprocs=2, restart_in=f"mid_restart_{tag}", nrun=200,
                  motion="still", **extra)
    pos = lambda a: np.column_stack([a["x"], a["y"], a["z"]])
    assert np.abs(_min_image(pos(got) - pos(ref), PREP_BOX)).max() < 1e-10
    assert g[6:8].tolist() == gref[6:8].tolist()
    assert np.allclose(g[:6], gref[:6], rtol=1e-10, atol=1e-12)
    # the same bridge network: the same set of bridged pairs, not only as many
    assert _bonded_pairs(prep / f"second_{tag}.pairs") == _bonded_pairs(prep / f"full_{tag}.pairs")
    assert len(_bonded_pairs(prep / f"full_{tag}.pairs")) == gref[6]
    first, _ = _run(prep, f"first_{tag}", nrun=0, motion="still", **extra)
    assert np.abs(_min_image(pos(first) - pos(ref), PREP_BOX)).max() > 1e-4, "grains should move"


def test_bridges_survive_migration_across_ranks(prep):
    """A rigid translation moves every grain across rank boundaries: the bridge network stays."""
    _, before = _run(prep, "tr0", nrun=0, motion="translate", damping=0)
    _, after = _run(prep, "tr1", nprocs=2, nrun=2000, motion="translate", damping=0)
    assert after[6] == before[6] and after[7] == before[7]
    assert after[8] == pytest.approx(before[8], rel=1e-9)  # elastic energy
    assert np.allclose(after[:6], before[:6], rtol=1e-9, atol=1e-12)


def test_run0_twice_changes_nothing(prep):
    lmp = new_lammps()
    lmp.command("comm_modify vel yes")
    lmp.command(f"read_restart {prep / 'prep.restart'}")
    lmp.command("run 0")
    f1 = np.array(lmp.numpy.extract_atom("f")).copy()
    p1 = lmp.get_thermo("press")
    lmp.command("run 0")
    f2 = np.array(lmp.numpy.extract_atom("f")).copy()
    assert np.array_equal(f1, f2)
    assert lmp.get_thermo("press") == p1
    lmp.close()


@pytest.mark.parametrize("newton,viscous", [("on", False), ("off", False), ("on", True), ("off", True)])
def test_stress_parts_sum_to_the_virial(prep, newton, viscous):
    """Rows 1 + 2 + 3 and 4 + 2 + 5 of compute granular/wet/stress are the pair virial, also with
    the viscous force of the bridges, whose distant part is in rows 3 and 4 and not in row 5
    (every capillary force)."""
    from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR

    lmp = new_lammps()
    lmp.command(f"newton {newton}")
    lmp.command("comm_modify vel yes")
    lmp.command(f"read_restart {prep / 'prep.restart'}")
    if viscous:
        lmp.command("pair_coeff * * young 1e4 poisson 0.3 friction 0.3 damping 0.3 capillary 0.1 1e-3 viscosity 0.05 2e-3")
    for c in ["fix 1 all nve/sphere", "fix 2 all deform 1 xy erate 0.2 remap v",
              "compute st all granular/wet/stress", "compute vir all pressure NULL virial",
              "thermo_style custom step c_vir[1] c_st[1][1]", "thermo 7", "run 20"]:
        lmp.command(c)
    st = np.array(lmp.numpy.extract_compute("st", LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY))
    vir = np.array(lmp.numpy.extract_compute("vir", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR))
    if viscous:    # two setups of one state, without the viscous force: row 5 the same, row 3 not
        lmp.command("run 0")
        with_it = np.array(lmp.numpy.extract_compute("st", LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY))
        lmp.command("pair_coeff * * young 1e4 poisson 0.3 friction 0.3 damping 0.3 capillary 0.1 1e-3")
        lmp.command("run 0")
        inviscid = np.array(lmp.numpy.extract_compute("st", LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY))
        assert np.abs(inviscid[4] - with_it[4]).max() <= 1e-12 * np.abs(with_it[4]).max()
        assert np.abs(inviscid[2] - with_it[2]).max() > 1e-3 * np.abs(with_it[2]).max()
    lmp.close()
    scale = np.abs(vir).max()
    assert np.abs(st[0] + st[1] + st[2] - vir).max() < 1e-12 * scale
    assert np.abs(st[3] + st[1] + st[4] - vir).max() < 1e-12 * scale
    assert np.abs(st[2]).max() > 0 and np.abs(st[1]).max() > 0  # distant bridges, friction
    assert st[4][0] < 0  # capillarity pulls: tensile contribution
    assert np.all(st[5][:3] > 0)


def test_state_survives_box_flip(prep):
    """Shear past tilt = L/2: with flip yes the box flips (atoms remapped and migrated, lists
    rebuilt), with flip no it keeps tilting. Same physics: same bridges, contacts, energy, stress.

    Grains are held at their y so that none crosses the y boundary on the flip step: in LAMMPS
    22 Jul 2025 fix deform's flip wraps such a grain without the 'remap v' velocity shift (see
    docs/known-issues.md and the next test)."""
    _, flipped = _run(prep, "flip_yes", nrun=400, motion="shear_plane", erate=2.0, flip="yes")
    _, tilted = _run(prep, "flip_no", nrun=400, motion="shear_plane", erate=2.0, flip="no")
    assert abs(flipped[9]) <= 0.5 * flipped[10] < tilted[9], "one box flipped, the other did not"
    assert flipped[6:8].tolist() == tilted[6:8].tolist()
    assert flipped[8] == pytest.approx(tilted[8], rel=1e-8)
    assert np.allclose(flipped[:6], tilted[:6], rtol=1e-8, atol=1e-10 * np.abs(tilted[:6]).max())


def test_pbc_guard_makes_flips_exact_in_free_shear(prep):
    """Free shear through a flip: with fix granular/wet/pbc ahead of fix deform the flipped and
    unflipped runs agree; without it LAMMPS's flip drops the velocity shift of a grain crossing
    the y boundary on the flip step and the two runs part (the bug the guard works around)."""
    # (time_order 1: on that trajectory a grain crosses the y boundary on the flip step, which
    # the unguarded run must show)
    run = lambda name, flip, guard: _run(prep, name, nrun=400, motion="shear", erate=2.0,
                                         flip=flip, guard=guard, time_order=1)[1]
    flipped, tilted = run("g_yes", "yes", "yes"), run("g_no", "no", "yes")
    assert abs(flipped[9]) <= 0.5 * flipped[10] < tilted[9]
    assert flipped[6:8].tolist() == tilted[6:8].tolist()
    assert np.allclose(flipped[:6], tilted[:6], rtol=1e-8, atol=1e-10 * np.abs(tilted[:6]).max())
    unguarded = run("u_yes", "yes", "no")
    assert not np.allclose(unguarded[:6], tilted[:6], rtol=1e-6, atol=0)


def _positions_after(prep, commands, coeff=None, restart=None):
    """Positions (by id) after reading the prepared packing (or `restart`) and running `commands`."""
    lmp = new_lammps()
    lmp.command("comm_modify vel yes")
    lmp.command(f"read_restart {restart or prep / 'prep.restart'}")
    if coeff:
        lmp.command(f"pair_coeff * * {coeff}")
    lmp.command("fix 1 all nve/sphere")
    for c in commands:
        lmp.command(c)
    n = lmp.extract_setting("nlocal")
    x = np.array(lmp.numpy.extract_atom("x"))[:n].copy()
    ids = np.array(lmp.numpy.extract_atom("id"))[:n].copy()
    lmp.close()
    return x[np.argsort(ids)]


PREP_BOX = 6 * (4 / 1.47) ** (1 / 3) * 1.02  # edge of the prepared cubic cell


def test_runs_with_pre_no_continue_exactly(prep):
    """'run N pre no' reuses the neighbour list and the state slots: same as one long run."""
    one = _positions_after(prep, ["run 300"])
    split = _positions_after(prep, ["run 100", "run 100 pre no", "run 100 pre no post no"])
    assert np.abs(_min_image(one - split, PREP_BOX)).max() < 1e-12


def test_minimization_after_a_damped_run_uses_no_half_kicks(prep, tmp_path):
    """A minimisation has no dynamics: the second-order damping's half-kicks are zero there, on
    the ghosts of every list it builds too. Minimising right after a damped run (stale half-kicks
    in memory) equals minimising the same state read back from a restart file."""
    damped = "young 1e4 poisson 0.3 friction 0.3 damping 0.8 capillary 0.1 1e-3"
    mid = tmp_path / "mid.restart"
    minimize = ["unfix 1", "neigh_modify every 1 delay 0 check no", "min_modify dmax 0.01",
                "minimize 0 1e-12 40 400"]
    after_run = _positions_after(prep, ["run 200", f"write_restart {mid}"] + minimize, damped)
    from_file = _positions_after(prep, minimize, restart=mid)
    assert np.abs(_min_image(after_run - from_file, PREP_BOX)).max() < 1e-10


def test_consecutive_runs_continue_exactly(prep):
    """Chunked runs (each with its setup and neighbour rebuild) equal one long undamped run."""
    undamped = "young 1e4 poisson 0.3 friction 0.3 damping 0 capillary 0.1 1e-3"
    one = _positions_after(prep, ["run 300"], undamped)
    chunks = _positions_after(prep, ["run 100", "run 100 post no", "run 100"], undamped)
    assert np.abs(_min_image(one - chunks, PREP_BOX)).max() < 1e-10


def _state_after(lmp):
    n = lmp.extract_setting("nlocal")
    ids = np.array(lmp.numpy.extract_atom("id"))[:n].copy()
    order = np.argsort(ids)
    x = np.array(lmp.numpy.extract_atom("x"))[:n].copy()[order]
    f = np.array(lmp.numpy.extract_atom("f"))[:n].copy()[order]
    t = np.array(lmp.numpy.extract_atom("torque"))[:n].copy()[order]
    return x, f, t


@pytest.mark.parametrize("every,coeff", [
    (100, "young 1e4 poisson 0.3 friction 0.3 damping 0 capillary 0.1 1e-3"),
    (37, "young 1e4 poisson 0.3 friction 0.3 damping 0 capillary 0.1 1e-3"),
    (37, "young 1e4 poisson 0.3 friction 0.3 damping 0.3 capillary 0.1 1e-3 viscosity 0.05 2e-3"),
    (37, "young 1e4 poisson 0.3 friction 0.3 damping 0.3 capillary 0.1 1e-3"),
    (37, "young 1e4 poisson 0.3 friction 0.3 damping 0.3 tangential_damping 0.5 capillary 0.1 1e-3"),
    (37, "young 1e4 poisson 0.3 friction 0.3 damping 0 tangential_damping 0.5 capillary 0.1 1e-3"),
    (37, "young 1e4 poisson 0.3 friction 0.3 damping 0 rolling 0.05 0 twisting marshall capillary 0.1 1e-3"),
    (37, "young 1e4 poisson 0.3 friction 0.3 damping 0.3 tangential_damping 0.5 rolling 0.05 0.3 twisting marshall capillary 0.1 1e-3"),
])
def test_periodic_restart_files_continue_the_run_exactly(prep, tmp_path, every, coeff):
    """A file written during a run by 'restart N' holds that step's pair states: continued
    from it, the run is the unbroken one (forces at the restored step, then positions), undamped
    with friction and bridges, and damped without and with viscous bridges and with the
    tangential dashpot (the file also holds the half-kicks of their full-step velocities and
    spins). The reference is one unbroken run. Every restart step of the run is checked (a step
    whose pair states were gathered at its own reneighbouring, before its force update, was one
    step behind). Rank count and newton: test_restart_split_on_other_rank_count_matches_unsplit_run."""
    lmp = new_lammps()
    lmp.command("comm_modify vel yes")
    lmp.command(f"read_restart {prep / 'prep.restart'}")
    lmp.command(f"pair_coeff * * {coeff}")
    lmp.command("fix 1 all nve/sphere")
    start = lmp.extract_global("ntimestep")
    lmp.command(f"restart {every} {tmp_path}/rst.*")
    lmp.command(f"run {3 * every}")
    ref = _state_after(lmp)
    lmp.close()
    written_steps = sorted(int(f.name.split(".")[1]) for f in tmp_path.glob("rst.*"))
    written_steps = [w for w in written_steps if w < start + 3 * every]
    assert len(written_steps) >= 2    # 'restart N' writes on multiples of N
    for written in written_steps:
        lmp = new_lammps()
        lmp.command("comm_modify vel yes")
        lmp.command(f"read_restart {tmp_path}/rst.{written}")
        lmp.command(f"pair_coeff * * {coeff}")
        lmp.command("fix 1 all nve/sphere")
        lmp.command(f"run {start + 3 * every - written}")
        got = _state_after(lmp)
        lmp.close()
        assert np.abs(_min_image(got[0] - ref[0], PREP_BOX)).max() < 1e-10, written
        assert np.allclose(got[1], ref[1], rtol=1e-8, atol=1e-10), written
        assert np.allclose(got[2], ref[2], rtol=1e-8, atol=1e-10), written


def _bridges_by_position(lmp, tmp_path, name):
    """The bridged pairs as pairs of rounded positions (identities that survive renumbering)."""
    lmp.command("run 0 post no")
    lmp.command(f"write_dump all local {tmp_path / name} c_bonds[1] c_bonds[2] c_bonds[7]")
    n = lmp.extract_setting("nlocal")
    ids = np.array(lmp.numpy.extract_atom("id"))[:n].copy()
    x = np.array(lmp.numpy.extract_atom("x"))[:n].copy()
    where = {int(t): tuple(np.round(p, 9)) for t, p in zip(ids, x)}
    from granular_wet.readers import read_dump_local

    _, e = read_dump_local(tmp_path / name)[-1]
    return {frozenset((where[int(a)], where[int(b)]))
            for a, b, f in zip(e["c_bonds[1]"], e["c_bonds[2]"], e["c_bonds[7]"]) if f == 1}


@pytest.mark.parametrize("command", ["delete_atoms group gone compress yes", "reset_atoms id sort yes",
                                     "delete_atoms group gone compress yes\nreset_atoms id"])
def test_bridges_follow_renumbered_atoms(prep, tmp_path, command):
    """delete_atoms (compress yes) and reset_atoms id give the atoms new IDs: the bridges of the
    grains that remain must be exactly those they had, none lost and none invented."""
    lmp = new_lammps()
    lmp.command("comm_modify vel yes")
    lmp.command(f"read_restart {prep / 'prep.restart'}")
    lmp.command("fix 1 all nve/sphere")
    lmp.command("compute bonds all granular/wet/pairs")
    lmp.command("run 50")
    before = _bridges_by_position(lmp, tmp_path, "before.pairs")
    n = lmp.get_natoms()
    lmp.command(f"group gone id 3 17 {n // 2} {n - 4} {n - 1}")
    gone = set()
    if "delete_atoms" in command:
        ids = np.array(lmp.numpy.extract_atom("id"))[:n]
        x = np.array(lmp.numpy.extract_atom("x"))[:n]
        gone = {tuple(np.round(p, 9)) for t, p in zip(ids, x) if t in (3, 17, n // 2, n - 4, n - 1)}
    for c in command.splitlines():
        lmp.command(c)
    after = _bridges_by_position(lmp, tmp_path, "after.pairs")
    lmp.close()
    want = {b for b in before if not (b & gone)}
    assert len(before) > 100 and len(want) < len(before) or not gone
    assert after == want


def test_replicate_after_a_run_is_refused(prep):
    """Copies of atoms would carry copies of their partners' IDs: LAMMPS refuses replicate
    while our state fix stores per-atom data (the store also refuses duplicated IDs itself)."""
    lmp = new_lammps()
    lmp.command("comm_modify vel yes")
    lmp.command(f"read_restart {prep / 'prep.restart'}")
    lmp.command("fix 1 all nve/sphere")
    lmp.command("run 10")
    with pytest.raises(Exception, match="Cannot replicate with fixes that store per-atom quantities"):
        lmp.command("replicate 2 1 1")
    lmp.close()


RESTART_EVERY_DECK = """
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
newton ${newton}
read_restart ${restart_in}
pair_coeff * * young 1e4 poisson 0.3 friction 0.3 damping 0 capillary 0.1 1e-3
fix 1 all nve/sphere
if "${every} > 0" then "restart ${every} ${prefix}.*"
run ${nrun}
write_dump all custom ${out}.dump id x y z fx fy fz modify sort id format float %.17g
"""


@pytest.mark.parametrize("newton", ["off", "on"])
def test_periodic_restart_files_continue_exactly_on_two_ranks(prep, tmp_path, newton):
    """restart N during a run on 2 ranks, continued on 2 ranks: the unbroken run's positions."""
    deck = tmp_path / "every.in"
    deck.write_text(RESTART_EVERY_DECK)
    shutil.copy(prep / "prep.restart", tmp_path / "prep.restart")
    common = {"newton": newton, "prefix": "rst"}
    r = run_lmp(deck, {**common, "restart_in": "prep.restart", "every": 100, "nrun": 300, "out": "full"},
                nprocs=2, cwd=tmp_path)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    written = sorted(int(f.name.split(".")[1]) for f in tmp_path.glob("rst.*"))
    assert len(written) >= 2
    end = int((tmp_path / "full.dump").read_text().splitlines()[1])    # the full run's last step
    for step in [w for w in written if w < end]:
        r = run_lmp(deck, {**common, "restart_in": f"rst.{step}", "every": 0, "out": f"from{step}",
                           "nrun": end - step}, nprocs=2, cwd=tmp_path)
        assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
        cols, ref = read_dump(tmp_path / "full.dump")
        _, got = read_dump(tmp_path / f"from{step}.dump")
        x = [cols.index(c) for c in ("x", "y", "z")]
        assert np.abs(_min_image(got[:, x] - ref[:, x], PREP_BOX)).max() < 1e-10, step
