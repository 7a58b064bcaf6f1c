"""granular_wet.readers on the outputs of real (tiny) LAMMPS runs, and on damaged copies of them.

The decks run once per session (about 1 s in all): a 108-grain wet packing sheared in a
triclinic cell over five runs (the last one stopped by fix halt error hard), two grains that
meet (dump local snapshots without entries, box away from the origin), an LJ deck for the
thermo styles, and the protocol decks inputs/assemble.in, shear.in, compress.in at toy sizes.
"""

import os
import random
import re
import signal
import subprocess
import warnings
from contextlib import contextmanager

import MDAnalysis
import numpy as np
import pytest

from conftest import LMP, REPO
from granular_wet import readers as R
from granular_wet.protocols import read_levels, read_model, read_model_line, read_series
from scenes import WET_FCC_PACKING

# --------------------------------------------------------------------------------------------
# decks

SHEARED = WET_FCC_PACKING + """fix 1 all nve/sphere
fix guard all granular/wet/pbc
fix 2 all deform 1 xy erate 0.5 remap v flip yes
compute pp all granular/wet/pairs
# number of local rows = sum(id_i) / mean(id_i)
compute s all reduce sum c_pp[1] c_pp[7] c_pp[8] inputs local
compute a all reduce ave c_pp[1] inputs local
variable n equal ternary(c_a>0,round(c_s[1]/c_a),0)
compute co all granular/wet/coordination
compute st all granular/wet/stress
variable phi equal atoms*PI/6/vol
variable xy equal xy
thermo_style custom step time v_phi c_co[1] c_co[2] xy lx ke v_n c_s[2] c_s[3]
thermo_modify format float %.17g norm no
thermo 10
fix printed all print 10 "$(step) $(time:%.17g) $(v_phi:%.17g) $(c_co[1]:%.17g) $(xy:%.17g) $(lx:%.17g) $(c_st[1][1]:%.17g) $(c_st[5][4]:%.17g)" file printed.txt screen no
fix at all ave/time 1 1 20 v_phi c_co[1] v_xy format " %.17g" file at.txt
fix av all ave/time 1 1 20 c_st[1] c_st[2] c_st[3] c_st[4] mode vector format " %.17g" file av.txt
compute layers all chunk/atom bin/1d y lower 0.25 units reduced
fix ch all ave/chunk 1 20 20 layers vx file ch.txt format " %.17g"
dump dl all local 50 local.txt c_pp[1] c_pp[2] c_pp[3] c_pp[7] c_pp[8]
dump_modify dl format float %.17g
dump da all custom 50 atoms.dump id type mass x y z vx vy vz
dump_modify da format float %.17g sort id
run 100
print "AFTER1 $(step) $(xy:%.17g)"
run 60 post no
fix soft all halt 20 v_phi > 0.0 error soft
run 100
unfix soft
timer timeout off
run 40
fix hard all halt 20 v_phi > 0.0 error hard
run 100
"""
# run lengths (the third stops at step 180 on the soft halt, the fifth on the hard one at 240)
SHEARED_RUNS = [100, 60, 20, 40, None]

TWO_GRAINS = """
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
boundary p p p
region box block 1 6.5 -2 3.5 0.5 6 units box
create_box 1 box
create_atoms 1 single 2.0 1.0 3.0 units box
create_atoms 1 single 3.6 1.02 3.0 units box
set type 1 diameter 1.0 density 1.909859
velocity all set 0 0 0
set atom 1 vx 0.5
set atom 2 vx -0.5
pair_style granular/wet
pair_coeff * * young 1e4 poisson 0.3 friction 0.3 damping 0.3 capillary 0.1 1e-3
neighbor 0.15 bin
neigh_modify every 1 delay 0 check yes
timestep 0.001
fix 1 all nve/sphere
compute pp all granular/wet/pairs
compute s all reduce sum c_pp[1] c_pp[7] inputs local
compute a all reduce ave c_pp[1] inputs local
variable n equal ternary(c_a>0,round(c_s[1]/c_a),0)
thermo_style custom step v_n c_s[2]
thermo_modify norm no
thermo 100
dump dl all local 100 local.txt c_pp[1] c_pp[2] c_pp[3] c_pp[7] c_pp[8]
dump_modify dl format float %.17g
dump xs all custom 400 both.dump id x y z xs ys zs
dump_modify xs format float %.17g
dump so all custom 400 scaled.dump id xs ys zs
dump_modify so format float %.17g
dump tm all custom 400 time.dump id x y z
dump_modify tm time yes
run 800
"""

# thermo styles; 'run N pre no' cannot be used with granular/wet, so this deck is plain LJ
STYLES = """
units lj
atom_style atomic
lattice fcc 0.8442
region box block 0 3 0 3 0 3
create_box 1 box
create_atoms 1 box
mass 1 1.0
velocity all create 1.0 87287 loop geom
pair_style lj/cut 2.5
pair_coeff 1 1 1.0 1.0 2.5
fix 1 all nve
thermo_style custom step pe ke
thermo 5
run 10
run 10 pre no
thermo_style custom pe ke
run 10
thermo_style custom step pe ke
log multi.log
thermo_modify line multi
run 10
log yaml.log
thermo_modify line yaml
run 10
"""


def lmp(cwd, deck, variables=None, log="log.lammps", ok=True):
    """Run a deck (text, or a path) with .venv/bin/lmp in cwd; the plugin auto-loads."""
    cwd.mkdir(parents=True, exist_ok=True)
    if isinstance(deck, str):
        (cwd / "in.deck").write_text(deck)
        deck = cwd / "in.deck"
    cmd = [str(LMP), "-in", str(deck), "-log", log, "-nocite", "-screen", "none"]
    for k, v in (variables or {}).items():
        cmd += ["-var", k, str(v)]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=120)
    if ok and p.returncode != 0:
        tail = (cwd / log).read_text()[-2000:] if (cwd / log).exists() else ""
        raise RuntimeError(f"lmp failed ({p.returncode}) in {cwd}:\n{p.stderr}\n{tail}")
    return p


@pytest.fixture(scope="session")
def runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("readers")
    lmp(base / "sheared", SHEARED, ok=False)          # ends on the fix halt ERROR
    log = (base / "sheared" / "log.lammps").read_text()
    assert "ERROR: Fix halt condition for fix-id hard met on step 240" in log, log[-3000:]
    lmp(base / "two", TWO_GRAINS)
    lmp(base / "styles", STYLES)
    proto = base / "proto"
    inputs = REPO / "inputs"
    lmp(proto, inputs / "assemble.in", {"inputs": inputs, "N": 60, "chunk": 200,
                                         "maxchunks": 2, "out": "asm"}, log="asm.log")
    lmp(proto, inputs / "shear.in", {"inputs": inputs, "in": "asm.restart", "strain": 0.02,
                                      "every": 20, "nbins": 4,
                                      "out": "sh"}, log="sh.log")
    lmp(proto, inputs / "compress.in", {"inputs": inputs, "in": "asm.restart", "Pmin": 1,
                                         "Pmax": 1.8, "chunk": 100, "maxsteps": 200,
                                         "out": "cmp"}, log="cmp.log")
    return base


def thermo_rows(runs_):
    """All thermo rows of a list of runs, concatenated in order: dict column -> array."""
    return {k: np.concatenate([r[k] for r in runs_]) for k in runs_[0]}


def first_at(steps, values, wanted):
    """values at the first occurrence of each wanted step."""
    steps = np.asarray(steps)
    return np.array([values[np.flatnonzero(steps == s)[0]] for s in wanted])


# --------------------------------------------------------------------------------------------
# read_thermo_log


def test_thermo_log_runs_flags_and_values(runs):
    d = runs / "sheared"
    out = R.read_thermo_log(d / "log.lammps")
    assert len(out) == 5
    assert [r.complete for r in out] == [True, True, True, True, False]
    assert [r.nsteps for r in out] == SHEARED_RUNS
    assert all(r.natoms == 108 and r.nprocs == 1 for r in out[:4])
    assert [list(r["Step"][[0, -1]]) for r in out] == [[0, 100], [100, 160], [160, 180],
                                                        [180, 220], [220, 230]]
    assert out[0]["Step"].dtype == np.int64 and out[0]["Time"].dtype == np.float64
    assert list(out[0]) == ["Step", "Time", "v_phi", "c_co[1]", "c_co[2]", "Xy", "Lx",
                            "KinEng", "v_n", "c_s[2]", "c_s[3]"]
    assert any(m.startswith("Fix halt condition for fix-id soft") for m in out[2].messages)
    assert out[4].error.startswith("ERROR: Fix halt condition for fix-id hard met on step 240")
    assert out[4].partial_line is None
    lines = (d / "log.lammps").read_text().split("\n")
    assert all(lines[r.line - 1].split()[0] == "Step" for r in out)

    # fix print wrote the same quantities every 10 steps, on the first step of each run too:
    # its rows are the thermo rows in order (plus step 240, printed before the halt)
    printed = np.loadtxt(d / "printed.txt")
    th = thermo_rows(out)
    n = len(th["Step"])
    assert n == 11 + 7 + 3 + 5 + 2 and len(printed) == n + 1 and printed[-1, 0] == 240
    assert np.array_equal(printed[:n, 0], th["Step"])
    for j, name in [(1, "Time"), (3, "c_co[1]"), (4, "Xy"), (5, "Lx")]:
        assert np.array_equal(printed[:n, j], th[name]), name
    # $(v_phi) in an immediate variable and the thermo v_phi differ in the last bits
    assert np.allclose(printed[:n, 2], th["v_phi"], rtol=1e-15, atol=0)
    assert th["Xy"][-1] > 0.4 and np.all(np.diff(th["Xy"]) >= 0)


def test_run_footers_equal_the_thermo_runs_and_add_up(runs):
    text = (runs / "sheared" / "log.lammps").read_text()
    footers = R.run_footers(text)
    complete = [r for r in R.read_thermo_log(runs / "sheared" / "log.lammps") if r.complete]
    assert [(f.loop_time, f.nprocs, f.nsteps, f.natoms) for f in footers] == \
        [(r.loop_time, r.nprocs, r.nsteps, r.natoms) for r in complete]
    # the second run is 'post no': no timing breakdown
    assert [bool(f.sections) for f in footers] == [True, False, True, True]
    for f in footers[:1] + footers[2:]:
        assert {"Pair", "Neigh", "Comm", "Output", "Modify", "Other"} <= set(f.sections)
        # the rows of the breakdown are the loop time split (printed to 5 significant digits)
        assert sum(f.sections.values()) == pytest.approx(f.loop_time, rel=1e-3, abs=1e-4)
    garbled = text.replace("Loop time of ", "Loop time of x", 1)
    with pytest.raises(ValueError, match="garbled 'Loop time' line"):
        R.run_footers(garbled)


def test_model_of_the_screen_equals_the_model_of_the_outputs(runs, tmp_path):
    proto = runs / "proto"
    for log, table in [("sh.log", "sh.series"), ("asm.log", "asm.series"), ("cmp.log", "cmp.levels")]:
        model = read_model(proto / table)
        assert model.get("law") == "radius" and "kappa" in model, model
        assert read_model_line(proto / log) == model, log
    dry = tmp_path / "dry.txt"
    dry.write_text("MODEL radius V 0.001\nMODEL dry mu 0.3 kappa 8400\n")
    assert read_model_line(dry) == {"law": "none", "mu": "0.3", "kappa": "8400"}
    assert read_model_line(tmp_path / "absent.txt") == {}


def test_thermo_log_styles(runs):
    d = runs / "styles"
    out = R.read_thermo_log(d / "log.lammps")
    assert [list(r) for r in out] == [["Step", "PotEng", "KinEng"]] * 2 + [["PotEng", "KinEng"]]
    assert all(r.complete for r in out) and [len(r["PotEng"]) for r in out] == [3, 3, 3]
    lines = (d / "log.lammps").read_text().split("\n")
    # 'run 10 pre no' prints its header without the memory line: found by its Step word
    assert not lines[out[1].line - 2].startswith("Per MPI rank memory")
    assert list(out[1]["Step"]) == [10, 15, 20]
    with pytest.raises(ValueError, match=r"multi\.log:\d+: thermo_modify line multi"):
        R.read_thermo_log(d / "multi.log")
    with pytest.raises(ValueError, match=r"yaml\.log:\d+: thermo_modify line yaml"):
        R.read_thermo_log(d / "yaml.log")


def test_thermo_log_killed_mid_line(runs, tmp_path):
    src = (runs / "sheared" / "log.lammps").read_text()
    full = R.read_thermo_log(runs / "sheared" / "log.lammps")
    lines = src.split("\n")
    k = full[1].line + 2                       # third row of the second run (0-based index)
    cut = "\n".join(lines[:k]) + "\n" + lines[k][:25]
    (tmp_path / "cut.log").write_text(cut)
    out = R.read_thermo_log(tmp_path / "cut.log")
    assert len(out) == 2 and out[0].complete and not out[1].complete
    assert out[1].partial_line == lines[k][:25] and out[1].nsteps is None
    assert list(out[1]["Step"]) == list(full[1]["Step"][:2])


def test_thermo_log_errors(tmp_path, runs):
    p = tmp_path / "none.log"
    p.write_text("LAMMPS (22 Jul 2025 - Update 4)\nunits lj\nTotal wall time: 0:00:00\n")
    with pytest.raises(ValueError, match="no thermo output"):
        R.read_thermo_log(p)
    src = (runs / "sheared" / "log.lammps").read_text()
    # a print inside a run (fix print ... screen yes) is not supported: it is reported
    lines = src.split("\n")
    k = R.read_thermo_log(runs / "sheared" / "log.lammps")[0].line + 1
    lines.insert(k, "some text printed during the run")
    p.write_text("\n".join(lines))
    with pytest.raises(ValueError, match=rf"none\.log:{k + 1}: unexpected line inside the thermo"):
        R.read_thermo_log(p)


# --------------------------------------------------------------------------------------------
# fix ave/time, fix ave/chunk


def test_ave_time_scalar_equals_thermo(runs):
    d = runs / "sheared"
    at = R.read_ave_time(d / "at.txt")
    assert list(at) == ["TimeStep", "v_phi", "c_co[1]", "v_xy"]
    assert at["TimeStep"].dtype == np.int64
    assert list(at["TimeStep"]) == list(range(0, 241, 20))
    th = thermo_rows(R.read_thermo_log(d / "log.lammps"))
    steps = at["TimeStep"][:-1]                # step 240 has no thermo row (the halt)
    for a, t in [("v_phi", "v_phi"), ("c_co[1]", "c_co[1]"), ("v_xy", "Xy")]:
        assert np.array_equal(at[a][:-1], first_at(th["Step"], th[t], steps)), a


def test_ave_time_vector_equals_print(runs):
    d = runs / "sheared"
    av = R.read_ave_time(d / "av.txt")
    assert isinstance(av, R.AveTimeBlocks)
    assert av.columns == ["Row", "c_st[1]", "c_st[2]", "c_st[3]", "c_st[4]"]
    assert list(av.steps) == list(range(0, 241, 20)) and av.data.shape == (13, 6, 5)
    assert np.array_equal(av.data[:, :, 0], np.tile(np.arange(1.0, 7.0), (13, 1)))
    printed = np.loadtxt(d / "printed.txt")
    c11 = first_at(printed[:, 0], printed[:, 6], av.steps)
    c54 = first_at(printed[:, 0], printed[:, 7], av.steps)
    assert np.array_equal(av.data[:, 0, 1], c11)       # row 1, c_st[1] = c_st[1][1]
    assert np.array_equal(av.data[:, 4, 4], c54)       # row 5, c_st[4] = c_st[5][4]


def test_ave_chunk(runs):
    ch = R.read_ave_chunk(runs / "sheared" / "ch.txt")
    assert ch.columns == ["Chunk", "Coord1", "Ncount", "vx"]
    assert list(ch.steps) == list(range(20, 241, 20)) and ch.data.shape == (12, 4, 4)
    assert np.array_equal(ch.data[0, :, 1], [0.125, 0.375, 0.625, 0.875])
    assert np.allclose(ch.data[:, :, 2].sum(axis=1), 108, rtol=1e-13)
    assert np.allclose(ch.total_count, 108, rtol=1e-13)


def test_protocol_deck_outputs(runs):
    d = runs / "proto"
    # shear.in: a 'run 0' (the velocity ramp needs its computes current), then one run, a fix
    # ave/time series with a custom title2, a profile
    th = R.read_thermo_log(d / "sh.log")
    assert len(th) == 2 and all(r.complete for r in th)
    assert "v_mustar" not in th[0] and th[0]["Step"].size == 1
    assert "v_mustar" in th[1] and th[-1]["Xy"][-1] > th[1]["Xy"][0]
    # the series: a '# model' line, the header, one row per 'every' steps (fix print), each row
    # once although the shear runs in chunks; mu* is the ratio of the row's mean stresses
    text = (d / "sh.series").read_text().splitlines()
    assert text[0].startswith("# model law radius hysteresis yes")
    assert text[1].split()[1:5] == ["step", "strain", "mu", "syy"]
    # the generic reader of LAMMPS's 2-header-line files names the columns as read_series does
    generic = R.read_ave_time(d / "sh.series")
    assert set(generic) == set(read_series(d / "sh.series"))
    raw = np.loadtxt(d / "sh.series")
    series = read_series(d / "sh.series")
    assert raw.shape == (len(series["step"]), len(text[1].split()) - 1)
    assert np.array_equal(series["step"], raw[:, 0]) and np.array_equal(series["syy"], raw[:, 3])
    assert np.array_equal(series["sxy"], raw[:, 18]) and np.array_equal(series["bridged_proportion"], raw[:, 19])
    assert np.allclose(raw[:, 2], raw[:, 18] / raw[:, 3], rtol=1e-7) and np.allclose(series["mu"], raw[:, 2], rtol=1e-7)
    assert np.all(np.diff(series["step"]) == 20)
    assert np.all(series["step"] % 20 == 0) and len(series["step"]) > 10
    prof = R.read_ave_chunk(d / "sh.profile")
    assert prof.data.shape[1:] == (4, 4) and np.array_equal(prof.steps, series["step"])
    assert np.allclose(prof.data[:, :, 2].sum(axis=1), 60) and np.allclose(prof.total_count, 60)
    # compress.in: runs of 'chunk' steps with post no; the levels file counts them
    levels = read_levels(d / "cmp.levels")
    cth = R.read_thermo_log(d / "cmp.log")
    assert len(cth) == int(levels["steps"].sum()) // 100 and all(r.complete for r in cth)
    assert all(r.nsteps == 100 for r in cth)
    assert np.allclose([r["v_Ptarget"][0] for r in cth][::2], levels["Pstar"])


# --------------------------------------------------------------------------------------------
# dump local


def test_dump_local_counts_equal_reduce(runs):
    d = runs / "sheared"
    snaps = R.read_dump_local(d / "local.txt")
    assert [s for s, _ in snaps] == [0, 50, 100, 150, 200]
    th = thermo_rows(R.read_thermo_log(d / "log.lammps"))
    steps = [s for s, _ in snaps]
    nrows = first_at(th["Step"], th["v_n"], steps)
    bridges = first_at(th["Step"], th["c_s[2]"], steps)
    contacts = first_at(th["Step"], th["c_s[3]"], steps)
    tilt = first_at(th["Step"], th["Xy"], steps)
    for k, (step, e) in enumerate(snaps):
        assert list(e) == ["c_pp[1]", "c_pp[2]", "c_pp[3]", "c_pp[7]", "c_pp[8]"]
        assert len(e["c_pp[1]"]) == nrows[k] > 400
        assert e["c_pp[7]"].sum() == bridges[k] and e["c_pp[8]"].sum() == contacts[k]
        assert set(np.unique(e["c_pp[1]"])) <= set(range(1, 109))
        assert e.box["triclinic"] and e.box["tilt"][0] == tilt[k]


def test_dump_local_atom_ids_are_integers(runs, tmp_path):
    d = runs / "sheared"
    step, e = R.read_dump_local(d / "local.txt", ids=("c_pp[1]", "c_pp[2]"))[1]
    assert e["c_pp[1]"].dtype == np.int64 and e["c_pp[2]"].dtype == np.int64
    assert e["c_pp[3]"].dtype == np.float64
    named = tmp_path / "named.txt"    # as dump_modify colname names them
    named.write_text((d / "local.txt").read_text().replace("ENTRIES c_pp[1] c_pp[2]", "ENTRIES id_i id_j"))
    _, e = R.read_dump_local(named)[1]
    assert e["id_i"].dtype == np.int64 and set(e["id_i"]) <= set(range(1, 109))
    with pytest.raises(ValueError, match="column c_pp.3. holds atom IDs"):
        R.read_dump_local(d / "local.txt", ids=("c_pp[3]",))


def test_dump_local_empty_snapshots(runs):
    d = runs / "two"
    snaps = R.read_dump_local(d / "local.txt")
    th = R.read_thermo_log(d / "log.lammps")[0]
    assert [s for s, _ in snaps] == list(th["Step"])
    assert [len(e["c_pp[1]"]) for _, e in snaps] == list(th["v_n"])
    assert list(th["v_n"]) == [0] * 7 + [1, 1]
    _, empty = snaps[0]
    assert list(empty) == ["c_pp[1]", "c_pp[2]", "c_pp[3]", "c_pp[7]", "c_pp[8]"]
    assert all(v.shape == (0,) and v.dtype == np.float64 for v in empty.values())
    _, last = snaps[-1]
    assert sorted([last["c_pp[1]"][0], last["c_pp[2]"][0]]) == [1.0, 2.0]
    # the grains bounced: bridged (flag 1), apart (gap > 0, contact flag 0) but within D0 = 0.1
    assert last["c_pp[7]"][0] == 1.0 and last["c_pp[8]"][0] == 0 and 0 < last["c_pp[3]"][0] < 0.1
    assert any(e["c_pp[8]"][0] == 1 and e["c_pp[3]"][0] < 0 for _, e in snaps[7:])
    assert np.array_equal(last.box["lo"], [1, -2, 0.5]) and not last.box["triclinic"]


# --------------------------------------------------------------------------------------------
# dump custom through MDAnalysis


def parse_atoms(path):
    """Independent plain parse of a dump custom file: list of (step, columns, rows sorted by id)."""
    lines = path.read_text().split("\n")
    out, k = [], 0
    while k < len(lines) and lines[k]:
        step, n = int(lines[k + 1]), int(lines[k + 3])
        cols = lines[k + 8].split()[2:]
        rows = np.array([[float(v) for v in l.split()] for l in lines[k + 9:k + 9 + n]])
        out.append((step, cols, rows[np.argsort(rows[:, 0])]))
        k += 9 + n
    return out


def test_dump_atoms_triclinic(runs):
    d = runs / "sheared"
    frames = R.read_dump_atoms(d / "atoms.dump")
    ref = parse_atoms(d / "atoms.dump")
    th = thermo_rows(R.read_thermo_log(d / "log.lammps"))
    assert [f["step"] for f in frames] == [0, 50, 100, 150, 200]
    tilt = first_at(th["Step"], th["Xy"], [f["step"] for f in frames])
    lx = first_at(th["Step"], th["Lx"], [f["step"] for f in frames])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = MDAnalysis.Universe(str(d / "atoms.dump"), format="LAMMPSDUMP")
        mda_dims = [ts.dimensions.copy() for ts in u.trajectory]
    for k, (f, (step, cols, rows)) in enumerate(zip(frames, ref)):
        assert f["step"] == step
        assert np.array_equal(f["ids"], np.arange(1, 109))
        assert np.array_equal(f["positions"], rows[:, 3:6])          # exact, in LAMMPS coords
        assert np.array_equal(f["velocities"], rows[:, 6:9])
        assert "forces" not in f
        assert sorted(f["columns"]) == ["mass", "type"]
        assert np.array_equal(f["columns"]["mass"], rows[:, 2])
        assert f["tilt"][0] == tilt[k] and f["tilt"][1] == f["tilt"][2] == 0
        assert f["hi"][0] - f["lo"][0] == lx[k] and f["boundary"] == ("pp", "pp", "pp")
        # same cell as MDAnalysis' (float32) lengths and angles
        assert np.allclose(f["dimensions"], mda_dims[k], rtol=2e-6, atol=1e-4)
    assert frames[-1]["tilt"][0] > 0.09 and frames[-1]["dimensions"][5] < 89


def test_mdanalysis_positions_are_float32_and_shifted(runs):
    """Why read_dump_atoms takes x y z through additional_columns: MDAnalysis' own positions
    are single precision and measured from the box corner lo."""
    d = runs / "sheared"
    ref = parse_atoms(d / "atoms.dump")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = MDAnalysis.Universe(str(d / "atoms.dump"), format="LAMMPSDUMP")
        u.trajectory[2]
        pos = u.atoms.positions
    assert pos.dtype == np.float32
    err = np.abs(pos - ref[2][2][:, 3:6]).max()
    assert 1e-9 < err < 1e-5                                   # %.17g in the file, ~1e-7 out
    two = runs / "two"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = MDAnalysis.Universe(str(two / "both.dump"), format="LAMMPSDUMP")
    lo = np.array([1.0, -2.0, 0.5])
    x = parse_atoms(two / "both.dump")[0][2][:, 1:4]
    assert np.allclose(u.atoms.positions, x - lo, atol=1e-6)    # shifted by lo
    f = R.read_dump_atoms(two / "both.dump")[0]
    assert np.array_equal(f["positions"], x) and np.array_equal(f["lo"], lo)


def test_mdanalysis_shifts_scaled_coordinates(runs):
    """Why scaled coordinates are refused: MDAnalysis 2.11 subtracts lo from xs * L, which
    already starts at 0, so the atoms land at x - 2 lo."""
    two = runs / "two"
    x = parse_atoms(two / "both.dump")[0][2][:, 1:4]
    lo = np.array([1.0, -2.0, 0.5])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = MDAnalysis.Universe(str(two / "scaled.dump"), format="LAMMPSDUMP")
        assert u.trajectory.lammps_coordinate_convention == "scaled"
        pos = u.atoms.positions
    assert np.allclose(pos, x - 2 * lo, atol=1e-5)
    assert not np.allclose(pos, x - lo, atol=0.1)
    with pytest.raises(ValueError, match=r"scaled\.dump:9: dump needs unscaled positions"):
        R.read_dump_atoms(two / "scaled.dump")


def test_mdanalysis_drops_a_truncated_frame(runs, tmp_path):
    """Why read_dump_atoms checks the whole file first: MDAnalysis silently loses a cut frame."""
    text = (runs / "sheared" / "atoms.dump").read_text()
    cut = tmp_path / "cut.dump"
    cut.write_text("\n".join(text.split("\n")[:-6]) + "\n")        # five atoms short
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = MDAnalysis.Universe(str(cut), format="LAMMPSDUMP")
        assert len(u.trajectory) == 4                               # of 5, without a word
    with pytest.raises(ValueError, match=r"cut\.dump:\d+: file ends inside the snapshot of "
                                         r"step 200 .*expected 108 rows, found 103"):
        R.read_dump_atoms(cut)


def test_dump_atoms_refusals(runs, tmp_path):
    with pytest.raises(ValueError, match=r"time\.dump:1: dump_modify time/units yes"):
        R.read_dump_atoms(runs / "two" / "time.dump")
    text = (runs / "sheared" / "atoms.dump").read_text()
    lines = text.split("\n")
    # an atom of the second frame replaced by another id
    k = lines.index("ITEM: TIMESTEP", 1) + 9
    lines[k] = "999" + lines[k][lines[k].index(" "):]
    p = tmp_path / "other.dump"
    p.write_text("\n".join(lines))
    with pytest.raises(ValueError, match="holds other atoms than the first frame"):
        R.read_dump_atoms(p)
    p.write_text(text.replace("ITEM: ATOMS id type", "ITEM: ATOMS ident type"))
    with pytest.raises(ValueError, match="no 'id' column"):
        R.read_dump_atoms(p)


# --------------------------------------------------------------------------------------------
# damaged files: truncations, deleted lines, mutated bytes (fixed seed)

BAD_CHARS = "#@x%!?;:&Q~"


@contextmanager
def deadline(seconds):
    def fail(*_):
        raise AssertionError(f"reader still running after {seconds} s")

    old = signal.signal(signal.SIGALRM, fail)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def canon(obj):
    """Nested values of a reader result, without names (strings) and without attributes."""
    if isinstance(obj, R.ThermoRun):
        return ("run", obj.complete, tuple(canon(v) for v in obj.values()))
    if isinstance(obj, dict):
        return tuple(canon(v) for v in obj.values())
    if isinstance(obj, np.ndarray):
        return ("a", obj.shape, obj.dtype.str, obj.tobytes())
    if isinstance(obj, (list, tuple)):
        return tuple(canon(v) for v in obj if not isinstance(v, str))
    if isinstance(obj, str):
        return None
    return obj


NUMERIC_LINE = re.compile(r"[ \t]*(?:%s)(?:[ \t]+(?:%s))*[ \t]*" % ((R._NUM,) * 2))

KINDS = {
    # name: (reader, output file of the session's runs)
    "log": (R.read_thermo_log, "sheared/log.lammps"),
    "ave_time_scalar": (R.read_ave_time, "sheared/at.txt"),
    "ave_time_vector": (R.read_ave_time, "sheared/av.txt"),
    "ave_chunk": (R.read_ave_chunk, "sheared/ch.txt"),
    "dump_local": (R.read_dump_local, "two/local.txt"),
    "dump_local_big": (R.read_dump_local, "sheared/local.txt"),
    "dump_atoms": (R.read_dump_atoms, "sheared/atoms.dump"),
}


def log_tables(lines):
    """(header, rows, end) of each thermo table of a log; end is the Loop/ERROR line or None."""
    tables, k = [], 0
    while k < len(lines):
        if lines[k].split()[:1] == ["Step"]:
            rows, j = [], k + 1
            while j < len(lines) and not lines[j].startswith(("Loop time", "ERROR")):
                if NUMERIC_LINE.fullmatch(lines[j]):
                    rows.append(j)
                j += 1
            tables.append((k, rows, j if j < len(lines) else None))
            k = j
        k += 1
    return tables


def without_row(kind, orig, lines, d):
    """The expected result when the data line d is deleted, or None when it must raise."""
    if kind == "ave_time_scalar":
        if d < 2:
            return None
        return {k: np.delete(v, d - 2) for k, v in orig.items()}
    if kind != "log":
        return None
    for t, (h, rows, end) in enumerate(log_tables(lines)):
        if d == h or d == end:
            return None
        if d in rows:
            p = rows.index(d)
            if orig[t].complete and p in (0, len(rows) - 1):
                return None
            new = []
            for j, r in enumerate(orig):
                if j == t:
                    c = R.ThermoRun({k: np.delete(v, p) for k, v in r.items()}, r.line)
                    c.complete = r.complete
                    r = c
                new.append(r)
            return new
    return orig


def prefix_ok(kind, res, orig):
    """Is res what a clean cut between two records of orig gives?"""
    if kind == "log":
        m = len(res)
        if canon(res[:m - 1]) != canon(orig[:m - 1]):
            return False
        last, ref = res[-1], orig[m - 1]
        if last.complete:
            return canon(last) == canon(ref)
        return all(np.array_equal(a, b[:len(a)]) for a, b in zip(last.values(), ref.values()))
    if kind == "ave_time_scalar":
        n = len(next(iter(res.values())))
        return canon(res) == canon({k: v[:n] for k, v in orig.items()})
    if kind in ("ave_time_vector", "ave_chunk"):
        if isinstance(res, dict):       # cut after two header lines: an empty scalar-mode file
            return kind == "ave_time_vector" and all(len(v) == 0 for v in res.values())
        m = len(res.steps)
        data = orig.data[:m] if m else np.empty((0, 0, orig.data.shape[2]))
        rest = [orig.total_count[:m]] if kind == "ave_chunk" else []
        return canon(res) == canon(type(orig)(orig.steps[:m], data, orig.columns, *rest))
    return canon(res) == canon(orig[:len(res)])


def check(kind, reader, path, must_raise, allowed, what, may_raise=True):
    """Read path: it must raise ValueError naming the file (must_raise), or give a result
    accepted by allowed(res); with may_raise=False it must not raise."""
    try:
        with deadline(20), warnings.catch_warnings():
            warnings.simplefilter("error")       # no silent warnings from the readers either
            res = reader(path)
    except ValueError as e:
        assert str(e).startswith(str(path)), f"{what}: message does not name the file: {e}"
        assert may_raise, f"{what}: {kind} raised: {e}"
        return "raised"
    assert not must_raise, f"{what}: no ValueError for damaged {kind}"
    assert allowed(res), f"{what}: {kind} read to a wrong result without an error"
    return "accepted"


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_damaged_files(kind, runs, tmp_path):
    reader, rel = KINDS[kind]
    src = (runs / rel).read_bytes()
    orig = reader(runs / rel)
    text = src.decode()
    assert text.endswith("\n")
    lines = text.split("\n")[:-1]
    offsets = np.cumsum([0] + [len(l) + 1 for l in lines])     # byte offset of each line
    if kind == "log":
        tables = log_tables(lines)
        data_lines = sorted({k for h, rows, end in tables
                             for k in [h, *rows, *([end] if end is not None else [])]})
        numeric = {k for _, rows, _ in tables for k in rows}
        numeric |= {end for _, _, end in tables if end is not None
                    and lines[end].startswith("Loop time")}
        headers = {h for h, _, _ in tables}
    else:
        data_lines = list(range(len(lines)))
        numeric = {k for k in data_lines if NUMERIC_LINE.fullmatch(lines[k])}
    # line indices where a record (snapshot, block) starts: clean cuts there lose whole records
    if kind.startswith("dump"):
        starts = [k for k, l in enumerate(lines) if l == "ITEM: TIMESTEP" and k > 0]
    elif kind == "ave_time_vector":
        starts = [k for k, l in enumerate(lines) if k > 3 and len(l.split()) == 2]
    elif kind == "ave_chunk":
        starts = [k for k, l in enumerate(lines) if k > 3 and not l.startswith((" ", "#"))]
    else:
        starts = list(range(1, len(lines)))
    rng = random.Random(f"readers-{kind}")
    ncase = 25 if kind in ("dump_atoms", "dump_local_big") else 60
    p = tmp_path / f"damaged.{kind}"
    tally = {"raised": 0, "accepted": 0}

    for _ in range(ncase):
        # 1. cut at a random byte (a quarter at a record start, a quarter at a line end)
        u = rng.random()
        if u < 0.25:
            b = int(offsets[rng.choice(starts)])
        elif u < 0.5:
            b = int(offsets[rng.randrange(1, len(lines))])
        else:
            b = rng.randrange(1, len(src) - 1)
        p.write_bytes(src[:b])
        clean = src[b - 1:b] == b"\n"
        if kind == "log":
            # the runs read so far come back (the last one flagged); raises only when the
            # cut leaves no thermo row at all
            first_row = tables[0][0] + 1
            tally[check(kind, reader, p, False, lambda r: prefix_ok(kind, r, orig),
                        f"cut at byte {b}", may_raise=b <= offsets[first_row])] += 1
        else:
            tally[check(kind, reader, p, not clean, lambda r: prefix_ok(kind, r, orig),
                        f"cut at byte {b}")] += 1

        # 2. delete one line (for logs, mostly table lines)
        d = rng.choice(data_lines) if rng.random() < 0.8 else rng.randrange(len(lines))
        p.write_text("\n".join(lines[:d] + lines[d + 1:]) + "\n")
        expected = without_row(kind, orig, lines, d)
        if kind == "log" and d not in data_lines:
            expected = orig
        tally[check(kind, reader, p, expected is None,
                    lambda r: expected is not None and canon(r) == canon(expected),
                    f"line {d + 1} deleted")] += 1

        # 3. one byte of a (mostly data) line replaced by a character no number contains
        k = rng.choice(data_lines) if rng.random() < 0.8 else rng.randrange(len(lines))
        b = int(offsets[k]) + rng.randrange(len(lines[k]) + 1)       # the newline included
        bad = src[:b] + rng.choice(BAD_CHARS).encode() + src[b + 1:]
        p.write_bytes(bad)
        # a changed column name (ITEM: ATOMS, a thermo header: 'St#p' is no longer Step)
        # changes what the columns mean: anything goes
        names = lines[k].startswith("ITEM: ATOMS") or (kind == "log" and k in headers)
        tally[check(kind, reader, p, k in numeric,
                    lambda r: names or canon(r) == canon(orig),
                    f"byte {b} (line {k + 1}) replaced")] += 1
    assert tally["raised"] > ncase                 # most damage is seen


def test_error_messages_name_file_and_line(runs, tmp_path):
    lines = (runs / "sheared" / "at.txt").read_text().split("\n")
    lines[5] = lines[5].replace("0.7", "0_7", 1)        # numpy and Python would read 0_7 as 7
    p = tmp_path / "at.txt"
    p.write_text("\n".join(lines))
    with pytest.raises(ValueError, match=r"at\.txt:6: expected 4 numbers \(fix ave/time row\)"):
        R.read_ave_time(p)
    p.write_bytes(b"# Time-averaged data for fix at\n# TimeStep v_a\n0 1\xff\n")
    with pytest.raises(ValueError, match=r"at\.txt:3: not UTF-8"):
        R.read_ave_time(p)
    p.write_text("")
    for reader in (R.read_ave_time, R.read_ave_chunk, R.read_dump_local, R.read_dump_atoms):
        with pytest.raises(ValueError, match="empty file"):
            reader(p)
    p.write_text((runs / "sheared" / "ch.txt").read_text())
    with pytest.raises(ValueError, match="expected 2 header comment lines .* found 3"
                                         "|expected a block header"):
        R.read_ave_time(p)            # an ave/chunk file is not a vector-mode ave/time file


@pytest.mark.parametrize("damage,message", [
    (lambda t: t.rsplit(" ", 3)[0] + "\n", r"line 4: expected 15 columns, got 12"),
    (lambda t: t.replace("0.5385", "0.53x5"), r"line 3: column bridged_proportion is not a number: '0.53x5'"),
    (lambda t: "\n".join(l for l in t.splitlines() if not l.startswith("# Pstar")) + "\n",
     r"line 2: data before the header line '# Pstar \.\.\.'"),
    (lambda t: "\n".join(t.splitlines()[:2]) + "\n", r"no data rows"),
    (lambda t: t.replace("# Pstar phase phi", "# Pstar phase phee"), r"its header has no column phi"),
])
def test_protocol_readers_name_the_file_and_line_of_damage(tmp_path, damage, message):
    levels = ("# model law radius hysteresis yes\n"
              "# Pstar phase phi e z_c z_d bridged_with_contacts sNc/P sT/P sd/P sNe/P scap/P steps status bridged_proportion\n"
              "1 load 0.497944 1.008258 4.8360 0.7980 0.8917 1.0702 0 -0.070249 1.8364 -0.83643 47000 ok 0.5385\n"
              "1.77828 load 0.51 0.96 4.9 0.8 0.89 1.07 0 -0.07 1.8 -0.8 1000 ok 0.54\n")
    f = tmp_path / "c.levels"
    f.write_text(damage(levels))
    with pytest.raises(ValueError, match=str(f).replace(".", r"\.") + ".*" + message):
        read_levels(f)


def test_summary_line_of_a_deck(tmp_path):
    from granular_wet.protocols import summary_line

    out = ("ASSEMBLED status chunk steps 10\nSHEARED gdot 0.1 ly 12.5\n"
           "ASSEMBLED status reached steps 2000 z_c 4.07\n")
    assert summary_line(out, "ASSEMBLED") == {"status": "reached", "steps": "2000", "z_c": "4.07"}
    f = tmp_path / "stdout.txt"
    f.write_text(out)
    assert summary_line(f, "SHEARED") == {"gdot": "0.1", "ly": "12.5"}
    # a tag must be the whole first word, and a missing line names the file
    with pytest.raises(ValueError, match="stdout.txt: no SHEAR line"):
        summary_line(f, "SHEAR")


def test_read_ages_by_its_header(runs, tmp_path):
    """protocols.read_ages: the columns of shear.in's .ages by the header's names, the pre-shear
    counts from the comment line; files of older decks (three columns, pre-shear pairs in the
    histograms) read too; a damaged row is an error naming the file and the line."""
    from granular_wet.protocols import read_ages

    path = runs / "proto" / "sh.ages"
    table, before = read_ages(path)
    assert np.array_equal(table, np.loadtxt(path, comments="#", ndmin=2))
    assert table.shape[1] == 5 and set(before) == {"bridges_broken", "contacts_ended",
                                                    "bridges_existing", "contacts_existing"}
    old = tmp_path / "old.ages"
    old.write_text("# lifetime_bin_centre(strain) bridges_broken contacts_ended\n0.1 3 4\n0.3 1 2\n")
    table, before = read_ages(old)
    assert before is None and np.array_equal(table, [[0.1, 3, 4], [0.3, 1, 2]])
    old.write_text("# lifetime_bin_centre(strain) bridges_broken contacts_ended\n0.1 3 4\n0.3 1\n")
    with pytest.raises(ValueError, match=r"old.ages, line 3: expected 3 columns, got 2"):
        read_ages(old)


def test_why_not_lammps_formats_logfile(tmp_path):
    """The wheel's lammps.formats.LogFile would do the job of read_thermo_log, but not strictly
    enough: on a log with a NaN row and an unfinished last run (a crash), it drops both
    silently. Ours keeps the row (NaN) and the unfinished run (flagged incomplete). If LogFile
    ever reads these right, switch to it."""
    from lammps.formats import LogFile

    log = tmp_path / "log.lammps"
    log.write_text("LAMMPS (22 Jul 2025)\nStep Temp E_pair\n       0   0   -1.5\n      10   0.5   -1.4\n"
                   "      20   nan   -1.3\n      30   0.7   -1.25\n"
                   "Loop time of 0.1 on 1 procs for 30 steps with 10 atoms\n"
                   "Step Temp E_pair\n      30   0.7   -1.2\n      40   0.8   -1.1\n")
    theirs = LogFile(str(log)).runs
    assert len(theirs) == 1 and theirs[0]["Step"] == [0.0, 10.0, 30.0]     # row 20 and run 2 gone
    ours = R.read_thermo_log(log)
    assert len(ours) == 2 and ours[0].complete and not ours[1].complete
    assert np.array_equal(ours[0]["Step"], [0, 10, 20, 30]) and np.isnan(ours[0]["Temp"][2])
    assert np.array_equal(ours[1]["E_pair"], [-1.2, -1.1])
