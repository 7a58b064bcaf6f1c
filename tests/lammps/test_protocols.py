"""The protocol decks A-C on tiny packings: each does what docs/model.md, section 5, says and reports honestly."""

import re
from pathlib import Path

import numpy as np
import pytest

from granular_wet.protocols import read_levels, read_series, summary_line
from helpers import run_lmp

INPUTS = Path(__file__).resolve().parents[2] / "inputs"
N = 150


def _deck(name, cwd, nprocs=1, **variables):
    v = {"inputs": INPUTS}
    v.update(variables)
    return run_lmp(INPUTS / name, v, nprocs=nprocs, cwd=cwd, timeout=900)


@pytest.fixture(scope="module")
def assembled(tmp_path_factory):
    d = tmp_path_factory.mktemp("protocols")
    r = _deck("assemble.in", d, N=N, seed=7, out="asm")
    assert r.returncode == 0, r.stdout[-3000:]
    return d, summary_line(r.stdout, "ASSEMBLED")


@pytest.fixture(scope="module")
def compressed(assembled):
    d, _ = assembled
    # (the drag of the demo: without it the first level, where the loose assembly collapses,
    # takes about 200 000 steps, with it 100 000)
    r = _deck("compress.in", d, **{"in": "asm.restart", "out": "cmp", "Pmin": 0.1, "Pmax": 1,
                                   "Imax": 0.01, "maxsteps": 200000, "quench": 0.05})
    assert r.returncode == 0, r.stdout[-3000:]
    return d, read_levels(d / "cmp.levels")


def test_assembly_is_one_cluster_in_equilibrium(assembled):
    d, f = assembled
    assert f["status"] == "reached"
    assert float(f["clusters"]) == 1
    assert float(f["maxF/F0"]) < 1e-4 and float(f["maxT/aF0"]) < 1e-4
    assert float(f["phi"]) == pytest.approx(0.3, rel=1e-9)  # fixed cell
    series = np.loadtxt(d / "asm.series")
    assert series[0, 4] > series[-1, 4] == 1  # clusters merge over time
    assert (d / "asm.restart").exists()


@pytest.mark.parametrize("extra,phases", [
    ({"reload_from": 0.316, "reload_to": 0.178},
     ["load", "load", "load", "unload_sub", "reload", "unload", "unload"]),
    ({"dry_at": 0.178}, ["load", "load", "dry", "unload_dry"]),
])
def test_each_level_reports_its_progress(assembled, tmp_path, extra, phases):
    """LEVEL k/n lines: the count n known from the start, each level's status and a time left."""
    d, _ = assembled
    r = _deck("compress.in", tmp_path, **{"in": d / "asm.restart", "Pmin": 0.1, "Pmax": 0.316,
                                          "maxsteps": 1000, "chunk": 1000, **extra})
    assert r.returncode == 0, r.stdout[-3000:]
    lines = [l for l in r.stdout.splitlines() if l.startswith("LEVEL ")]
    n = len(phases)
    assert [l.split()[1] for l in lines] == [f"{k}/{n}" for k in range(1, n + 1)]
    assert [l.split()[4].rstrip(":") for l in lines] == phases
    assert all("CAP_HIT after 1000 steps" in l and "s left at this pace" in l for l in lines)
    assert lines[-1].split("about ")[1].startswith("0 s left")


def test_compression_cycle(compressed):
    _, lv = compressed
    load = lv["phase"] == "load"
    unload = lv["phase"] == "unload"
    assert load.sum() == 5 and unload.sum() == 4
    assert np.all(lv["status"] == "ok"), lv["status"]
    assert np.all(np.diff(lv["phi"][load]) > 0), "solid fraction must rise with P* on loading"
    assert np.all(np.diff(lv["Pstar"][load]) > 0) and np.all(np.diff(lv["Pstar"][unload]) < 0)
    assert np.allclose(np.diff(np.log10(lv["Pstar"][load])), 0.25)
    # unloading from the top is nearly reversible: far less change than on loading
    de_unload = abs(lv["e"][unload][-1] - lv["e"][load][-1])
    de_load = abs(lv["e"][load][0] - lv["e"][load][-1])
    assert de_unload < 0.1 * de_load
    # the decomposition is of the stress that was reached: sum of parts ~ P (kinetic part small)
    total = lv["sNc"] + lv["sT"] + lv["sd"]
    assert np.allclose(total, 1.0, atol=2e-3)
    assert np.allclose(lv["sNe"] + lv["scap"], total, atol=1e-3)  # printed to 5 digits


@pytest.mark.slow
def test_servo_holds_stiff_grains_at_small_pstar(compressed, tmp_path):
    """Glass stiffness at P* = 0.0316: one step at the rate cap moves the stress by about P, so
    the servo of relative gain (servo rate) oscillates about the target and never meets tolP;
    the default servo widens its band to the stiffness and settles the level."""
    d, _ = compressed
    common = {"in": d / "cmp.restart", "direction": "load", "Pmin": 0.0316, "Pmax": 0.0316,
              "kappa": 1.14e5, "Imax": 0.01, "tolF": 1e-3, "maxsteps": 60000, "quench": 0.05}
    status = {}
    for servo in ["stiffness", "adaptive", "hybrid", "rate"]:
        r = _deck("compress.in", tmp_path, out=servo, servo=servo, **common)
        assert r.returncode == 0, r.stdout[-3000:]
        lv = read_levels(tmp_path / f"{servo}.levels")
        status[servo] = lv["status"][0]
        if servo == "stiffness":
            assert lv["sNc"][0] + lv["sT"][0] + lv["sd"][0] == pytest.approx(1.0, abs=2e-3)
            # the SERVO line against the Hertz contact carrying F1 = F0 = 1 (units lj, P* = 1
            # grains): M = K_N / a, one capped step moves the stress by M Imax sqrt(P) dt
            step, band = map(float, re.search(r"SERVO level P\* 0.0316228: one step at the rate cap moves "
                                              r"the stress by (\S+) P; band (\S+) P", r.stdout).groups())
            P, Etilde = 10**-1.5, 1.14e5**1.5
            K_N = Etilde * np.sqrt((3 / Etilde) ** (2 / 3)) / 2
            dt = 0.02 * np.pi * np.sqrt(0.5 / K_N)
            assert step == pytest.approx(K_N * 0.01 * np.sqrt(P) * dt / P, rel=1e-3)
            assert band == pytest.approx(max(0.1, 4 * step), rel=1e-3)
    # a rigid packing: the boosted servos must not boost themselves into the oscillation of servo rate
    assert status == {"stiffness": "ok", "adaptive": "ok", "hybrid": "ok", "rate": "CAP_HIT"}
    r = _deck("compress.in", tmp_path, **{**common, "servo": "pid"})
    assert r.returncode != 0 and "-var servo must be stiffness, adaptive, hybrid or rate, got pid" in r.stdout


@pytest.mark.slow
def test_adaptive_servo_compacts_a_yielding_packing_faster(assembled, tmp_path):
    """The loose assembly (made at kappa 8400) compressed at glass stiffness and P* = 0.1
    yields while it is compressed (regime II: the assembly, rigid since its drag waits for the
    network to settle, no longer yields at P* = 0.01): the stiffness servo holds a steady
    deficit and crawls; the adaptive one raises its gain until the box moves at the rate cap, so
    the packing compacts more and carries more of P in the same number of steps."""
    d, _ = assembled
    common = {"in": d / "asm.restart", "direction": "load", "Pmin": 0.1, "Pmax": 0.1, "kappa": 1.14e5,
              "Imax": 0.01, "quench": 0.05, "maxsteps": 30000}
    lv, out = {}, {}
    for servo in ("stiffness", "adaptive", "hybrid"):
        r = _deck("compress.in", tmp_path, out=servo, servo=servo, **common)
        assert r.returncode == 0, r.stdout[-3000:]
        lv[servo], out[servo] = read_levels(tmp_path / f"{servo}.levels"), r.stdout
    gain = {k: v["phi"][0] - 0.3 for k, v in lv.items()}
    # (1.95 x at P* 0.1 from the settled assembly; the loose, early-quenched one gave over 2 x)
    assert gain["adaptive"] > 1.5 * gain["stiffness"] > 0
    # the hybrid servo is the adaptive one while the stress is far from its target
    assert gain["hybrid"] > 1.5 * gain["stiffness"]
    stress = {k: v["sNc"][0] + v["sT"][0] + v["sd"][0] for k, v in lv.items()}
    assert stress["adaptive"] > stress["stiffness"] and stress["hybrid"] > stress["stiffness"]
    boost = float(re.search(r"SERVO level P\* 0.1 done: largest boost ([0-9.e+]+),", out["adaptive"]).group(1))
    assert boost > 1


@pytest.fixture(scope="module")
def sheared(compressed):
    d, _ = compressed
    r = _deck("shear.in", d, **{"in": "cmp.restart", "out": "sh", "I": 0.1, "strain": 2.0})
    assert r.returncode == 0, r.stdout[-3000:]
    return d, r.stdout


def test_shear_holds_normal_stress_with_linear_profile(sheared):
    d, _ = sheared
    s = read_series(d / "sh.series")
    late = s["strain"] > 1.0
    assert s["syy"][late].mean() == pytest.approx(1.0, abs=0.05)
    assert s["mu"][late].mean() > 0.1
    # velocity profile from fix ave/chunk: Chunk Coord1 Ncount vx, last block
    rows = [l.split() for l in (d / "sh.profile").read_text().splitlines()
            if l.strip() and not l.startswith("#")]
    blocks, cur = [], []
    for row in rows:
        if len(row) == 3:
            if cur:
                blocks.append(cur)
            cur = []
        else:
            cur.append([float(v) for v in row])
    blocks.append(cur)
    prof = np.mean([np.array(b) for b in blocks[len(blocks) // 2:]], axis=0)
    y, vx = prof[:, 1], prof[:, 3]
    slope, icpt = np.polyfit(y, vx, 1)
    resid = vx - (slope * y + icpt)
    assert slope > 0
    assert 1 - resid.var() / vx.var() > 0.9, "mean velocity profile should be linear"


def test_shear_ages_file_counts_the_existing_pairs(sheared):
    d, _ = sheared
    text = (d / "sh.ages").read_text()
    before = dict(zip(*[iter(re.search(r"# born before the shear \(not in the histograms\): (.*)",
                                       text).group(1).split())] * 2))
    h = np.loadtxt(d / "sh.ages", comments="#")
    s = read_series(d / "sh.series")
    late = s["strain"] > 1.0                  # the snapshots of the existing pairs: last half
    n = N
    contacts = h[:, 4].sum() + float(before["contacts_existing"])
    bridges = h[:, 3].sum() + float(before["bridges_existing"])
    # every contact of the wet packing holds a bridge; the series averages every 'sample'-th
    # step, the histogram every 'every' steps: the same means within a percent or two
    assert contacts == pytest.approx(s["z_c"][late].mean() * n / 2, rel=0.03)
    assert bridges == pytest.approx((s["z_c"][late] + s["z_d"][late]).mean() * n / 2, rel=0.03)
    assert h[:, 3].sum() > 0 and h[:, 4].sum() > 0, "pairs should form during the shear"
    # pairs born during the shear are younger than its strain (2.0 = the histogram's range)
    assert h[-1, 3] + h[-1, 4] < 0.01 * (h[:, 3].sum() + h[:, 4].sum())
    assert float(before["contacts_ended"]) > 0


def test_shear_sampled_every_step_and_every_tenth_step_agree(compressed, tmp_path):
    """-var sample only thins the samples of the means: the trajectory is the same to the last
    bit, and the row means differ by far less than they scatter from row to row (the stresses
    are correlated over a collision, tens of steps)."""
    d, _ = compressed
    common = {"in": d / "cmp.restart", "I": 0.1, "strain": 0.4, "every": 100}
    runs = {}
    for sample in (1, 10):
        r = _deck("shear.in", tmp_path, **common, out=f"s{sample}", sample=sample)
        assert r.returncode == 0, r.stdout[-3000:]
        runs[sample] = (read_series(tmp_path / f"s{sample}.series"), summary_line(r.stdout, "SHEARED"))
    (one, end_one), (ten, end_ten) = runs[1], runs[10]
    assert end_one["ly"] == end_ten["ly"]    # the same trajectory
    np.testing.assert_array_equal(one["step"], ten["step"])    # the same rows
    for q in ("mu", "syy", "phi", "z_c", "sxyNc", "sxyT"):
        scatter = np.std(np.diff(one[q])) / np.sqrt(2)    # row-to-row, drift removed
        assert np.std(ten[q] - one[q]) < 0.5 * scatter, q
    r = _deck("shear.in", tmp_path, **common, out="bad", sample=30)
    assert r.returncode != 0
    assert "-var every (100) must be a multiple of -var sample (30 steps between samples)" in r.stdout


def test_shear_with_viscous_bridges(compressed, tmp_path):
    """-var eta gives the bridges a viscosity (pair_coeff ... viscosity ETA HMIN a), named in the
    MODEL line and the outputs' headers; a liquid this viscous (at I = 0.1) resists the shear:
    the shear stress is higher than with eta 0 from the same start under the same imposed motion."""
    d, _ = compressed
    common = {"in": d / "cmp.restart", "I": 0.1, "strain": 0.2, "every": 100}
    r = _deck("shear.in", tmp_path, **common, out="visc", eta=0.5, hmin=2e-3)
    assert r.returncode == 0, r.stdout[-3000:]
    model = [l for l in r.stdout.splitlines() if l.startswith("MODEL ")][-1]
    assert model.startswith("MODEL law radius hysteresis yes") and model.endswith("eta 0.5 hmin 0.002")
    assert "eta 0.5 hmin 0.002" in (tmp_path / "visc.series").read_text().splitlines()[0]
    plain = _deck("shear.in", tmp_path, **common, out="plain")
    assert plain.returncode == 0 and "eta 0 hmin 1e-3" in plain.stdout
    # the viscous bridges resist the shear: a higher shear stress in the first output interval,
    # where the two runs from the same start differ by the viscous forces alone (later the
    # servo on sigma_yy and the disorder take them apart: the run means are one realisation
    # each, and moved from 1.63 against 0.58 to 0.15 against 0.67 with a change of rounding
    # only; measured first rows 3.36 against 1.44)
    viscous, inviscid = read_series(tmp_path / "visc.series"), read_series(tmp_path / "plain.series")
    assert viscous["sxy"][0] > 1.5 * inviscid["sxy"][0] > 0


def _option_reaches_the_shear(compressed, tmp_path, option, model_tail, error):
    """A shear.in option (-var NAME VALUE in `option`) is named at the end of the MODEL line and
    in the outputs' headers only when it is on; it reaches the pair style (the run leaves the one
    without it from the same start); without friction it is an error that names it."""
    d, _ = compressed
    common = {"in": d / "cmp.restart", "I": 0.1, "strain": 0.05, "every": 100}
    r = _deck("shear.in", tmp_path, **common, out="with", **option)
    assert r.returncode == 0, r.stdout[-3000:]
    model = [l for l in r.stdout.splitlines() if l.startswith("MODEL ")][-1]
    assert model.endswith(model_tail)
    assert model_tail in (tmp_path / "with.series").read_text().splitlines()[0]
    plain = _deck("shear.in", tmp_path, **common, out="plain")
    first = next(iter(option))
    assert plain.returncode == 0 and f" {first} " not in plain.stdout.split("MODEL ")[-1].splitlines()[0]
    on, off = read_series(tmp_path / "with.series"), read_series(tmp_path / "plain.series")
    assert not np.array_equal(on["mu"], off["mu"])
    bad = _deck("shear.in", tmp_path, **common, out="bad", **option, mu=0)
    assert bad.returncode != 0 and error in bad.stdout


def test_shear_with_a_tangential_dashpot(compressed, tmp_path):
    """-var zeta_t gives the contacts a tangential dashpot (pair_coeff ... tangential_damping)."""
    _option_reaches_the_shear(compressed, tmp_path, {"zeta_t": 0.5}, "zeta_t 0.5", "-var zeta_t needs friction")


def test_shear_with_rolling_resistance(compressed, tmp_path):
    """-var mu_r and -var twisting give the contacts rolling and twisting resistance (pair_coeff
    ... rolling MU_R ZETA_R twisting marshall), also from a state written without them (its
    records grow to the rolling size on reading; that the springs start unloaded is checked by
    the store, not here)."""
    _option_reaches_the_shear(compressed, tmp_path, {"mu_r": 0.1, "twisting": "marshall"},
                              "mu_r 0.1 zeta_r 0.3 twisting marshall", "-var mu_r and -var twisting need friction")


def test_shear_continues_in_restart_chained_pieces(compressed, tmp_path):
    """Two pieces of strain 0.2 (-var continue yes) against one of 0.4: the second piece goes on
    with the first one's velocities, strain and pair ages, so it follows the unbroken run until
    round-off (the restart reorders the sums) makes the chaotic trajectories part."""
    d, _ = compressed
    common = {"I": 0.1, "every": 100, "agemax": 0.4}

    def piece(out, start, strain, **v):
        r = _deck("shear.in", tmp_path, **{"in": start, "out": out, "strain": strain, **common, **v})
        assert r.returncode == 0, r.stdout[-3000:]
        return read_series(tmp_path / f"{out}.series"), r.stdout

    whole, _ = piece("whole", d / "cmp.restart", 0.4)
    first, out1 = piece("first", d / "cmp.restart", 0.2)
    second, out2 = piece("second", tmp_path / "first.restart", 0.2, **{"continue": "yes"})
    # no new streaming profile: the 'run 0' that measures the profile is skipped
    assert out1.count("Setting up Verlet run") == 2 and out2.count("Setting up Verlet run") == 1
    # the strain goes on from the first piece's
    assert second["strain"][0] > first["strain"][-1]
    assert second["strain"][-1] == pytest.approx(whole["strain"][-1], rel=1e-9)
    # the first averages after the restart: the unbroken run's, to round-off growth
    k = int(np.searchsorted(whole["strain"], second["strain"][0] - 1e-9))
    assert whole["strain"][k] == pytest.approx(second["strain"][0], rel=1e-9)
    for q in ("syy", "phi", "z_c", "z_d", "sxyNc"):
        assert second[q][0] == pytest.approx(whole[q][k], rel=1e-4), q

    def born_before(name):
        text = (tmp_path / f"{name}.ages").read_text()
        line = re.search(r"# born before the shear \(not in the histograms\): (.*)", text).group(1).split()
        return {k: float(v) for k, v in zip(line[::2], line[1::2])}

    # 'since' the start of the first piece: the pairs born before the shear are the only ones
    # counted apart, and their number can only fall (none is born any more)
    b1, b2 = born_before("first"), born_before("second")
    assert b2["bridges_existing"] <= b1["bridges_existing"]
    assert b2["contacts_ended"] < 0.5 * b1["contacts_ended"]
    ages = np.loadtxt(tmp_path / "second.ages", comments="#")
    assert ages[ages[:, 0] > 0.2, 3].sum() > 0, "bridges born in the first piece are older than the second"
    # the chain's record: the start time, rate and point it continues
    shear = (tmp_path / "second.restart.shear").read_text().splitlines()
    assert "variable shear_I index 0.1" in shear
    assert shear[1:] == (tmp_path / "first.restart.shear").read_text().splitlines()[1:]

    r = _deck("shear.in", tmp_path, **{"in": d / "cmp.restart", "continue": "yes", **common})
    assert r.returncode != 0 and "-var continue yes needs" in r.stdout and "cmp.restart.shear" in r.stdout
    r = _deck("shear.in", tmp_path, **{"in": tmp_path / "first.restart", **common, "I": 0.05, "continue": "yes"})
    assert r.returncode != 0 and "was sheared at I 0.1 Pstar 1, this run asks for I 0.05 Pstar 1" in r.stdout
    r = _deck("shear.in", tmp_path, **{"in": tmp_path / "first.restart", **common, "continue": "maybe"})
    assert r.returncode != 0 and "-var continue must be yes or no, got maybe" in r.stdout


def _positions_of(restart):
    from helpers import new_lammps

    lmp = new_lammps()
    lmp.command(f"read_restart {restart}")
    n = lmp.get_natoms()
    ids = np.array(lmp.numpy.extract_atom("id")[:n], copy=True)
    x = np.array(lmp.numpy.extract_atom("x")[:n], copy=True)[np.argsort(ids)]
    box = lmp.extract_box()
    lmp.close()
    return x, np.array([*box[0], *box[1], box[2]])


@pytest.mark.parametrize("nprocs", [1, 2])
def test_shear_continues_exactly_from_its_restart_every_files(compressed, tmp_path, nprocs):
    """shear.in -var restart_every K writes restart files during its one run; continued from
    one with -var continue yes, the shear ends where the unbroken one does, to round-off
    (damped, under the sigma_yy servo, positions and box)."""
    d, _ = compressed
    common = {"I": 0.1, "every": 20, "agemax": 0.2}
    r = _deck("shear.in", tmp_path, nprocs, **{"in": d / "cmp.restart", "out": "whole", "strain": 0.1,
                                               "restart_every": 40, **common})
    assert r.returncode == 0, r.stdout[-3000:]
    shear = summary_line(r.stdout, "SHEAR:")
    gdot, dt, steps = float(shear["gdot"]), float(shear["dt"]), int(shear["steps"])
    start = int(r.stdout.split("Current step  :")[-1].split()[0])
    files = sorted(tmp_path.glob("whole.restart.[0-9]*"), key=lambda f: int(f.suffix[1:]))
    assert len(files) >= 2
    mid = files[len(files) // 2]
    left = start + steps - int(mid.suffix[1:])
    r = _deck("shear.in", tmp_path, nprocs, **{"in": mid, "out": "rest", "continue": "yes",
                                               "shear_file": tmp_path / "whole.restart.shear",
                                               "strain": repr(left * gdot * dt), **common})
    assert r.returncode == 0, r.stdout[-3000:]
    x_whole, box_whole = _positions_of(tmp_path / "whole.restart")
    x_rest, box_rest = _positions_of(tmp_path / "rest.restart")
    assert np.allclose(box_rest, box_whole, rtol=0, atol=1e-12)
    assert np.abs(x_rest - x_whole).max() < 1e-9


def test_time_order_is_set_on_a_state_and_kept_by_its_restart_files(compressed, tmp_path):
    """-var time_order re-issues the pair style on a continued state: with the order the state
    has (2) the shear is the default one to round-off (coefficients and per-pair state kept);
    with 1 it is another trajectory; and a piece continued from a restart file of that run keeps
    order 1 without being told."""
    d, _ = compressed
    common = {"in": d / "cmp.restart", "I": 0.1, "every": 20, "agemax": 0.2, "strain": 0.1}
    runs = {}
    for name, extra in (("default", {}), ("two", {"time_order": 2}),
                        ("one", {"time_order": 1, "restart_every": 40})):
        r = _deck("shear.in", tmp_path, **{**common, "out": name, **extra})
        assert r.returncode == 0, r.stdout[-3000:]
        runs[name] = r.stdout
    x = {name: _positions_of(tmp_path / f"{name}.restart")[0] for name in runs}
    assert np.abs(x["two"] - x["default"]).max() < 1e-12
    assert np.abs(x["one"] - x["default"]).max() > 1e-9
    shear = summary_line(runs["one"], "SHEAR:")
    gdot, dt, steps = float(shear["gdot"]), float(shear["dt"]), int(shear["steps"])
    start = int(runs["one"].split("Current step  :")[-1].split()[0])
    files = sorted(tmp_path.glob("one.restart.[0-9]*"), key=lambda f: int(f.suffix[1:]))
    mid = files[len(files) // 2]
    left = start + steps - int(mid.suffix[1:])
    r = _deck("shear.in", tmp_path, **{**common, "in": mid, "out": "rest", "continue": "yes",
                                       "shear_file": tmp_path / "one.restart.shear",
                                       "strain": repr(left * gdot * dt)})
    assert r.returncode == 0, r.stdout[-3000:]
    assert np.abs(_positions_of(tmp_path / "rest.restart")[0] - x["one"]).max() < 1e-9


def test_campaign_summary_of_a_shear_run(sheared, tmp_path):
    import json
    import shutil

    from granular_wet.results import summarize_shear

    d, stdout = sheared
    for ext in ("series", "profile", "ages"):
        shutil.copy(d / f"sh.{ext}", tmp_path / f"state.{ext}")
    (tmp_path / "stdout.txt").write_text(stdout)
    (tmp_path / "done.json").write_text(json.dumps({"params": {"Pstar": 1, "I": 0.1}, "wall_seconds": 1,
                                                    "versions": {}}))
    row = summarize_shear(tmp_path)
    assert "band_note" not in row, row.get("band_note")
    # a homogeneous shear: the band index of a linear profile is 0.2 (the 20 % window), that of
    # a band about 1; the noise of 150 grains raises the former by about 2 sigma_v / jump
    # (measured 0.30 with time_order 2, 0.2-0.3 before)
    assert 0.15 < row["band_index"] < 0.45
    assert 0 < row["band_index_err"] < 0.1
    assert row["syy"] == pytest.approx(1.0, abs=0.1) and row["mu"] > 0.1

    # a run made by hand (shear.in -var out sh, no campaign runner): the same numbers, the
    # parameters from its outputs, its prefix found
    by_hand = tmp_path / "by_hand"
    by_hand.mkdir()
    for ext in ("series", "profile"):
        shutil.copy(d / f"sh.{ext}", by_hand / f"sh.{ext}")
    (by_hand / "log.lammps").write_text(stdout)
    again = summarize_shear(by_hand)
    assert again["I"] == "0.1" and again["Pstar"] == "1" and again["law"] == "radius"
    for k in ("mu", "mu_err", "syy", "phi", "z_c", "band_index"):
        assert again[k] == row[k], k
    with pytest.raises(ValueError, match="several shear.in outputs"):
        shutil.copy(d / "sh.series", by_hand / "other.series")
        summarize_shear(by_hand)
    assert summarize_shear(by_hand, prefix="sh")["mu"] == row["mu"]
    with pytest.raises(ValueError, match=r"empty: no \.series file"):
        (tmp_path / "empty").mkdir()
        summarize_shear(tmp_path / "empty")


@pytest.mark.parametrize("deck", ["compress.in", "shear.in"])
def test_decks_need_their_input_state(tmp_path, deck):
    r = _deck(deck, tmp_path)
    assert r.returncode != 0
    assert f"ERROR: {deck} needs -var in FILE" in r.stdout


def test_assembly_of_dry_grains_is_refused(tmp_path):
    r = _deck("assemble.in", tmp_path, Pstar="inf", N=20)
    assert r.returncode != 0
    assert "needs a wet material" in r.stdout


@pytest.mark.slow
def test_reload_subcycle_and_drying(assembled, tmp_path):
    d, _ = assembled
    # the order of the phases, not equilibrium (test_compression_cycle): short levels
    common = {"in": "asm.restart", "Imax": 0.01, "maxsteps": 10000, "tolF": 1e-3}
    r = _deck("compress.in", d, out="rl", Pmin=0.1, Pmax=1, reload_from=0.562, reload_to=0.178,
              **common)
    assert r.returncode == 0, r.stdout[-3000:]
    lv = read_levels(d / "rl.levels")
    phases = [f"{p}:{q:.3g}" for p, q in zip(lv["phase"], lv["Pstar"])]
    assert phases == ["load:0.1", "load:0.178", "load:0.316", "load:0.562", "unload_sub:0.316",
                      "unload_sub:0.178", "reload:0.316", "reload:0.562", "load:1",
                      "unload:0.562", "unload:0.316", "unload:0.178", "unload:0.1"], phases
    r = _deck("compress.in", d, out="dry", Pmin=0.316, Pmax=1, dry_at=0.562, **common)
    assert r.returncode == 0, r.stdout[-3000:]
    lv = read_levels(d / "dry.levels")
    phases = [f"{p}:{q:.3g}" for p, q in zip(lv["phase"], lv["Pstar"])]
    assert phases == ["load:0.316", "load:0.562", "dry:0.562", "unload_dry:0.316"], phases
    wet, dried = lv["phase"] == "load", np.isin(lv["phase"], ["dry", "unload_dry"])
    assert np.all(lv["scap"][wet] < 0) and np.all(lv["scap"][dried] == 0)
    assert np.all(lv["z_d"][dried] == 0)


@pytest.mark.slow
@pytest.mark.parametrize("pstar", [0.436, "inf"])
def test_single_level_prepares_a_state_at_exactly_that_pstar(assembled, tmp_path, pstar):
    d, _ = assembled
    r = _deck("compress.in", tmp_path, **{"in": d / "asm.restart", "out": "one", "Pstar": pstar,
                                          "single": "yes", "Imax": 0.01,
                                          "maxsteps": 100000, "tolF": 1e-3})
    assert r.returncode == 0, r.stdout[-3000:]
    lv = read_levels(tmp_path / "one.levels")
    assert list(lv["phase"]) == ["load"] and lv["status"][0] == "ok"
    assert lv["Pstar"][0] == pytest.approx(1 if pstar == "inf" else pstar, rel=1e-5)
    # the level is the pressure scale shear.in holds at this P*: the parts add up to it
    assert lv["sNc"][0] + lv["sT"][0] + lv["sd"][0] == pytest.approx(1.0, abs=2e-3)
    assert (lv["scap"][0] < 0) == (pstar != "inf")


@pytest.mark.slow
def test_cycle_in_chained_pieces(assembled, tmp_path):
    """direction load / unload / subcycle / unload + dry: bounded runs that chain through their
    restart files, with the levels and phases of one cycle."""
    d, _ = assembled
    # the chain and its phases, not equilibrium (test_compression_cycle): short levels
    common = {"Imax": 0.01, "maxsteps": 10000, "tolF": 1e-3}

    def piece(out, start, **v):
        r = _deck("compress.in", tmp_path, **{"in": start, "out": out, **common, **v})
        assert r.returncode == 0, r.stdout[-3000:]
        lv = read_levels(tmp_path / f"{out}.levels")
        return [f"{ph}:{q:.3g}" for ph, q in zip(lv["phase"], lv["Pstar"])], lv

    up, lv_up = piece("up", d / "asm.restart", direction="load", Pmin=0.1, Pmax=0.316)
    assert up == ["load:0.1", "load:0.178", "load:0.316"]
    sub, _ = piece("sub", tmp_path / "up.restart", direction="subcycle", Pmin=0.178, Pmax=0.316)
    assert sub == ["unload_sub:0.316", "unload_sub:0.178", "reload:0.316"]
    down, lv_down = piece("down", tmp_path / "up.restart", direction="unload", Pmin=0.1, Pmax=0.178)
    assert down == ["unload:0.178", "unload:0.1"]
    # the chain continues the same sample: unloading keeps most of the compaction
    assert lv_down["phi"][-1] >= lv_up["phi"][0] - 1e-3
    dried, lv_dry = piece("dried", tmp_path / "up.restart", direction="unload", dry="yes", Pmin=0.178,
                          Pmax=0.316)
    assert dried == ["dry:0.316", "unload_dry:0.178"]
    assert np.all(lv_dry["scap"] == 0) and np.all(lv_dry["z_d"] == 0)
    r = _deck("compress.in", tmp_path, **{"in": d / "asm.restart", "direction": "sideways"})
    assert r.returncode != 0 and "-var direction must be cycle, load, unload or subcycle" in r.stdout
    r = _deck("compress.in", tmp_path, **{"in": d / "asm.restart", "dry": "yes"})
    assert r.returncode != 0 and "-var dry yes needs -var direction unload" in r.stdout


def test_boosted_servo_starts_between_chunk_multiples(assembled, tmp_path):
    """The boosted servos (here hybrid) read chunk means that fix ave/time gives on multiples of the
    chunk. From a restart written between two multiples, compress.in first runs up to the next
    one and then whole chunks: the level's steps bring the run back onto the multiples."""
    d, _ = assembled
    level = {"direction": "load", "Pmin": 0.1, "Pmax": 0.1, "tolF": 1e-9}
    r = _deck("compress.in", tmp_path, **{"in": d / "asm.restart", "out": "odd", "servo": "stiffness",
                                          "chunk": 300, "maxsteps": 300, **level})
    assert r.returncode == 0, r.stdout[-3000:]
    start = int(r.stdout.split("Current step  :")[-1].split()[0]) + 300
    assert start % 1000 != 0
    r = _deck("compress.in", tmp_path, **{"in": "odd.restart", "out": "hyb", "servo": "hybrid",
                                          "maxsteps": 3000, **level})
    assert r.returncode == 0, r.stdout[-3000:]
    lv = read_levels(tmp_path / "hyb.levels")
    assert lv["status"][0] == "CAP_HIT"        # (tolF 1e-9: every chunk runs)
    steps = int(lv["steps"][0])
    assert (start + steps) % 1000 == 0 and steps >= 3000 and steps - 3000 < 1000
    assert re.search(r"SERVO level P\* 0.1 done: largest boost [0-9.e+]+,", r.stdout)


def test_si_variant_is_the_same_dimensionless_run(tmp_path):
    """assemble.in, then compress.in and shear.in from its state, in units si (glass beads in
    water) against units lj with the same kappa: the same run in other units."""
    kappa = (77e9 / (3.141592653589793 * 0.073 / 1.15e-4)) ** (2 / 3)
    runs = {}
    for units in ("lj", "si"):
        r = _deck("assemble.in", tmp_path, units=units, kappa=kappa, N=100, chunk=500,
                  maxchunks=2, out=f"u{units}")
        assert r.returncode == 0, r.stdout[-2000:]
        runs[units] = (np.loadtxt(tmp_path / f"u{units}.series"), summary_line(r.stdout, "ASSEMBLED"))
    lj, si = runs["lj"][0], runs["si"][0]
    a, m = 1.15e-4, 2500 * np.pi / 6 * 1.15e-4**3
    F0 = np.pi * 0.073 * a
    t0 = np.sqrt(m * a / F0)
    assert np.allclose(si[:, 0] / t0, lj[:, 0], rtol=1e-6)          # time in sqrt(m a / F0)
    assert np.allclose(si[:, 1:5], lj[:, 1:5], rtol=1e-9)           # phi, z_c, z_d, clusters
    assert np.allclose(si[:, 5:7], lj[:, 5:7], rtol=1e-3, atol=1e-9)  # force/torque ratios
    assert np.allclose(si[:, 7] / (F0 * a), lj[:, 7], rtol=1e-3)    # kinetic energy

    # two compression levels (P* 1 and 1.78) from each state, then a short shear: the pressure
    # must be P* F0 / a^2, the strain rate I sqrt(P a / m) and the skin a multiple of a, or
    # the two units differ
    levels, series, shear = {}, {}, {}
    for units in ("lj", "si"):
        r = _deck("compress.in", tmp_path, units=units, kappa=kappa, **{"in": f"u{units}.restart"},
                  out=f"c{units}", direction="load", Pmin=1, Pmax=1.78, quench=0.05, Imax=0.01,
                  maxsteps=2000)
        assert r.returncode == 0, r.stdout[-2000:]
        levels[units] = read_levels(tmp_path / f"c{units}.levels")
        r = _deck("shear.in", tmp_path, units=units, kappa=kappa, **{"in": f"c{units}.restart"},
                  out=f"s{units}", I=0.1, strain=0.02, every=20)
        assert r.returncode == 0, r.stdout[-2000:]
        series[units] = read_series(tmp_path / f"s{units}.series")
        shear[units] = r.stdout.split("SHEAR:")[1].split()
    lj, si = levels["lj"], levels["si"]
    assert list(lj["Pstar"]) == list(si["Pstar"]) == pytest.approx([1, 10**0.25])
    assert list(lj["steps"]) == list(si["steps"])
    for k in ("phi", "z_c", "z_d", "bridged_with_contacts", "bridged_proportion"):
        assert np.allclose(si[k], lj[k], rtol=1e-6), k
    for k in ("sNc", "sT", "sd", "sNe", "scap"):     # stress parts in units of P
        assert np.allclose(si[k], lj[k], rtol=1e-3, atol=1e-6), k
    gdot = {u: float(shear[u][shear[u].index("gdot") + 1]) for u in shear}
    assert gdot["si"] * t0 == pytest.approx(gdot["lj"], rel=1e-9)
    assert shear["si"][shear["si"].index("steps") + 1] == shear["lj"][shear["lj"].index("steps") + 1]
    # the first half of the shear, before rounding differences grow in the collisions; the
    # stresses (in units of P), not mu*, which is ill-conditioned where sigma_yy nears 0
    n = len(series["lj"]["strain"]) // 2
    for k in ("strain", "syy", "sxy", "phi"):
        assert np.allclose(series["si"][k][:n], series["lj"][k][:n], rtol=1e-3, atol=1e-4), k
    for deck in ("compress.in", "shear.in"):    # a state in si read as lj
        r = _deck(deck, tmp_path, units="lj", kappa=kappa, **{"in": "usi.restart"})
        assert r.returncode != 0 and f"ERROR: {deck}: the grains of usi.restart have diameter" in r.stdout


@pytest.mark.parametrize("pstar", ["0.436", "1e-3", "inf"])
def test_parameters_for_non_integer_and_infinite_pstar(tmp_path, pstar):
    """The parameter include must accept P* such as 0.436 (a LAMMPS 'if' on x0.436 fails)."""
    deck = tmp_path / "p.in"
    deck.write_text(f"include {INPUTS / 'granular_wet_params.include'}\n"
                    "print \"PARAMS wet ${wet} Gamma $(v_Gamma:%.12g) F0 $(v_F0:%.12g)\"\n")
    r = run_lmp(deck, {"Pstar": pstar}, cwd=tmp_path)
    assert r.returncode == 0, r.stdout[-2000:]
    f = summary_line(r.stdout, "PARAMS")
    if pstar == "inf":
        assert f["wet"] == "no" and float(f["Gamma"]) == 0.0
    else:
        assert f["wet"] == "yes"
        assert float(f["Gamma"]) == pytest.approx(1.0 / (np.pi * float(pstar)), rel=1e-10)
        assert float(f["F0"]) == pytest.approx(1.0 / float(pstar), rel=1e-10)    # F0 / (a^2 P)


def test_shear_takes_a_numeric_skin(assembled, tmp_path):
    d, _ = assembled
    r = _deck("shear.in", d, **{"in": "asm.restart", "out": "skin", "I": 0.3, "strain": 0.02,
                                "skin": 0.15, "every": 10})
    assert r.returncode == 0, r.stdout[-2000:]
    # largest diameter 1 + rupture distance D0 = 0.1 + skin
    assert "master list distance cutoff = 1.25" in r.stdout


@pytest.mark.parametrize("deck,variables,message", [
    ("assemble.in", {"Pstar": -1}, "-var Pstar (P* = a^2 P / F0) must be > 0 or inf, got -1"),
    ("assemble.in", {"Pstar": 0}, "-var Pstar (P* = a^2 P / F0) must be > 0 or inf, got 0"),
    ("assemble.in", {"dtfrac": 0}, "-var dtfrac (time step over the collision time) must be > 0, got 0"),
    ("assemble.in", {"N": 1}, "-var N (number of grains) must be at least 2, got 1"),
    ("assemble.in", {"V": -1e-3}, "-var V (bridge volume, in a^3) must be > 0"),
    ("assemble.in", {"law": "maugis"}, "-var law must be radius, paper or willett, got maugis"),
    ("assemble.in", {"hysteresis": "maybe"}, "-var hysteresis must be yes or no, got maybe"),
    ("assemble.in", {"eta": -1}, "-var eta (bridge liquid viscosity) must be >= 0, got -1"),
    ("shear.in", {"hmin": 0}, "-var hmin (smallest gap of the viscous force, in a) must be > 0, got 0"),
    ("shear.in", {"time_order": 3}, "-var time_order must be 1, 2 or state, got 3"),
    ("assemble.in", {"phi0": 0.8}, "-var phi0 (solid fraction of the insertion) must be in (0, 0.64)"),
    ("shear.in", {"I": 0}, "-var I (inertial number) must be > 0, got 0"),
    ("shear.in", {"strain": -2}, "-var strain must be > 0, got -2"),
    ("compress.in", {"Pmin": 0}, "-var Pmin must be > 0, got 0"),
    ("compress.in", {"Pmin": 10, "Pmax": 1}, "-var Pmax (1) must be at least -var Pmin (10)"),
])
def test_decks_refuse_inputs_out_of_range_by_name(tmp_path, deck, variables, message):
    """dtfrac 0 used to finish with exit 0 after an assembly in which nothing moved, and
    P* <= 0, I <= 0 or N < 2 gave errors about something else."""
    (tmp_path / "x.restart").write_text("")    # shear.in and compress.in check their input first
    r = _deck(deck, tmp_path, **{"in": "x.restart", **variables})
    assert r.returncode == 1, r.stdout[-2000:]
    assert "ERROR" in r.stdout and message in r.stdout, r.stdout[-2000:]
