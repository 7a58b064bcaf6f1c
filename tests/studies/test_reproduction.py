"""The reproduction report (studies/reproduction/reproduction.py) from a synthetic archive:
known lambda and mu*(I) laws must come back out of the tables, and missing runs must be listed
as not run."""

import json
import math
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from conftest import legend_of
from granular_wet import campaign
from granular_wet.protocols import SERIES_COLUMNS

# the study's script is not part of the library: import it from its folder
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "studies" / "reproduction"))
import reproduction  # noqa: E402

CAMPAIGN = textwrap.dedent('''\
    [campaign]
    name = "r"
    dir = "runs"
    archive = "archive"
    [stages.assemble]
    deck = "assemble.in"
    vars = { N = 4000 }
    grid = { seed = [1, 2] }
    [stages.load_1]
    deck = "compress.in"
    after = "assemble"
    from = { seed = [1] }
    inherit = ["seed"]
    vars = { Pstar = 1, direction = "load", Pmin = 1e-3, Pmax = 1 }
    [stages.load_2]
    deck = "compress.in"
    after = "load_1"
    inherit = ["seed"]
    vars = { Pstar = 1, direction = "load", Pmin = 1.78, Pmax = 1e4 }
    [stages.drying_1e0]
    deck = "compress.in"
    after = "load_1"
    inherit = ["seed"]
    vars = { Pstar = 1, direction = "unload", dry = "yes", Pmin = 0.562, Pmax = 1 }
    [stages.prepare]
    deck = "compress.in"
    after = "assemble"
    from = { seed = [1] }
    vars = { single = "yes" }
    grid = { Pstar = ["inf", 1] }
    [stages.shear_fast]
    deck = "shear.in"
    after = "prepare"
    inherit = ["Pstar"]
    grid = { I = [0.316, 0.1, 0.0316, 0.01] }
    [stages.shear_ages_fast]
    deck = "shear.in"
    after = "prepare"
    inherit = ["Pstar"]
    grid = { I = [0.316] }
    ''')
LAMBDA, E1 = 0.12, 0.9
# the archived runs' .levels header (decks before the bridged proportion)
OLD_LEVELS_HEADER = "# Pstar phase phi e z_c z_d bridged_fraction sNc/P sT/P sd/P sNe/P scap/P steps status\n"
MU0 = {"inf": 0.30, 1: 0.45}
C, ALPHA = 0.8, 0.9


def _done(folder, params):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "done.json").write_text(json.dumps({"params": params, "wall_seconds": 1.0,
                                                  "versions": {"git_commit": "abc"}}))


def _series(folder, mu, rng, strain0=0.0):
    rows = []
    for k in range(400):
        strain = strain0 + 0.02 * k
        vals = {c: 1.0 for c in SERIES_COLUMNS}
        vals.update(step=k, strain=strain, phi=0.58 - 0.1 * mu + 0.001 * rng.standard_normal(), z_c=4.0,
                    z_d=0.5, bridged_with_contacts=0.9, bridged_proportion=0.2, syycap=-0.2)
        vals["sxy"] = mu * (1 + 0.01 * rng.standard_normal())
        rows.append(" ".join(str(vals[c]) for c in SERIES_COLUMNS))
    (folder / "state.series").write_text("# " + " ".join(SERIES_COLUMNS) + "\n" + "\n".join(rows) + "\n")
    # homogeneous shear at gdot 0.1 in a cell of L_y 10 (stdout below): v_x = 0.1 L_y (y - 1/2)
    blocks = [f"{k} 10 4000\n" + "".join(f"  {c + 1} {(c + 0.5) / 10} 400 "
                                          f"{(c + 0.5 - 5) / 10 + 0.01 * rng.standard_normal()}\n"
                                          for c in range(10)) for k in range(40)]
    (folder / "state.profile").write_text("# Chunk-averaged data for fix profile and group all\n"
                                          "# Timestep Number-of-chunks Total-count\n"
                                          "# Chunk Coord1 Ncount vx\n" + "".join(blocks))


@pytest.fixture
def archive(tmp_path):
    spec = tmp_path / "r.toml"
    spec.write_text(CAMPAIGN)
    _, runs = campaign.load(spec)
    rng = np.random.default_rng(3)
    for r in runs:
        if r.stage == "assemble" and r.params["seed"] == 2:
            continue    # not run: must be listed as such
        _done(r.archive, r.params)
        if r.stage == "assemble":
            (r.archive / "stdout.txt").write_text(
                "ASSEMBLED status reached steps 1000 time 5 phi 0.3 z_c 3.9 z_d 0 clusters 1 maxF/F0 1e-5 maxT/aF0 1e-5\n")
        elif r.stage.startswith("load_"):    # one loading curve in two chained pieces
            p = 10.0 ** (np.arange(-12, 1) / 4) if r.stage == "load_1" else 10.0 ** (np.arange(1, 17) / 4)
            lines = [f"{q:.6g} load {1 / (1 + E1 - LAMBDA * np.log(q)):.6f} {E1 - LAMBDA * np.log(q):.6f} "
                     "5 0.5 0.9 1 0 0 1.1 -0.1 1000 ok" for q in p]
            (r.archive / "state.levels").write_text(OLD_LEVELS_HEADER + "\n".join(lines) + "\n")
        elif r.stage == "drying_1e0":    # the coordination compute says 1 without liquid
            (r.archive / "state.levels").write_text(OLD_LEVELS_HEADER + "1 dry 0.5 1.0 4 0 1.0 1 0 0 1 0 1000 ok\n"
                                                    "0.562341 unload_dry 0.5 1.0 4 0 1.0 1 0 0 1 0 1000 ok\n")
        elif r.stage == "prepare":
            (r.archive / "state.levels").write_text(OLD_LEVELS_HEADER + "1 load 0.55 0.8 4 1 0.9 1 0 0 1 0 1000 ok\n")
        else:
            mu = MU0[r.params["Pstar"]] + C * r.params["I"] ** ALPHA
            _series(r.archive, mu, rng)
            # lifetimes: exponential with tau = 0.1 strain below the 2-strain range, seen with the
            # exposure S - t of a shear of strain S, plus an overflow bin (lifetimes beyond the
            # range) that the fit must leave out
            S = float(r.params.get("strain", 2.0))
            centres = (np.arange(50) + 0.5) * 0.04
            counts = np.round(1e5 * np.exp(-centres / 0.1) * (1 - np.exp(-0.04 / 0.1)) * (S - centres))
            counts[-1] = 5000
            if r.params["I"] > 0.05 and r.stage == "shear_fast":
                # the older decks: the pairs born before the shear in the histograms, a hump at
                # lifetimes 1.3-1.8 on a slower decay (tau 0.4) whose counts after the hump fall
                # below the dip before it: the fit must stop at the dip
                slow = np.round(2e4 * np.exp(-centres / 0.4) * (1 - np.exp(-0.04 / 0.4)) * (S - centres))
                hump = slow + np.where((centres > 1.3) & (centres < 1.8), 300.0, 0.0)
                hump[-1] = 5000
                (r.archive / "state.ages").write_text("# lifetime_bin_centre(strain) bridges_broken contacts_ended\n" + "\n".join(
                    f"{c} {n} {n}" for c, n in zip(centres, hump)) + "\n")
            else:
                # compute granular/wet/ages: those pairs apart, and the ages of the existing ones
                # (bridges tau 0.3, contacts 0.1; mean counts per snapshot, not integers)
                # above S/2 the first snapshots cannot see them: the fit must stop at S/2
                bridge_age = 50.0 * np.exp(-centres / 0.3) * np.where(centres > S / 2, 0.3, 1.0)
                contact_age = 80.0 * np.exp(-centres / 0.1) * np.where(centres > S / 2, 0.3, 1.0)
                (r.archive / "state.ages").write_text(
                    "# lifetime_or_age_bin_centre(strain) bridges_broken contacts_ended bridges_existing contacts_existing\n"
                    "# born before the shear (not in the histograms): bridges_broken 7 contacts_ended 9 "
                    "bridges_existing 3.5 contacts_existing 0\n" + "\n".join(
                        f"{c} {n} {n} {b} {k}" for c, n, b, k in zip(centres, counts, bridge_age, contact_age)) + "\n")
            (r.archive / "stdout.txt").write_text("SHEARED I 0.1 gdot 0.1 ly 10\n")
    return spec, tmp_path


def test_known_laws_come_back_out(archive):
    spec, tmp = archive
    res = reproduction.build(out=tmp / "tables", docs=tmp / "doc.md", figures=tmp / "fig", campaign_file=spec)
    lam = np.genfromtxt(res["tables"]["lambda"], delimiter=",", names=True, dtype=None, encoding=None)
    lam = lam[lam["curve"] == "primary"][0]
    assert float(lam["lambda"]) == pytest.approx(LAMBDA, abs=1e-5)
    assert int(lam["n_levels"]) == 13    # P* 1 to 1e3, both pieces
    fits = {str(r["Pstar"]): r for r in np.genfromtxt(res["tables"]["mu_of_I_fits"], delimiter=",", names=True,
                                                       dtype=None, encoding=None)}
    assert float(fits["inf"]["mu0"]) == pytest.approx(MU0["inf"], abs=0.01)
    assert float(fits["1.0"]["mu0"]) == pytest.approx(MU0[1], abs=0.01)
    # one exponent for every P* (the synthetic laws share ALPHA): it and each mu0 come back
    assert float(fits["1.0"]["mu0_shared"]) == pytest.approx(MU0[1], abs=0.01)
    assert float(fits["inf"]["C_shared"]) == pytest.approx(C, rel=0.1)
    doc = (tmp / "doc.md").read_text()
    assert float(re.search(r"One exponent for every P\*: α = ([0-9.]+)", doc).group(1)) == pytest.approx(ALPHA, rel=0.05)
    assert float(re.search(r"μ0\^∞ = ([0-9.]+)", doc).group(1)) == pytest.approx(MU0["inf"], abs=0.01)
    assert "## Not run, and why" in doc and "`seed2`" in doc
    # the published rates outside the file, with a cost from the I = 0.01 runs (1 s, strain 2 in
    # the synthetic archive: 0.5 s per unit strain, x 0.01 / 0.001 x strain 4 = 20 s)
    assert "- I = 0.562: not attempted" in doc
    assert re.search(r"- I = 0\.001: about 0\.0 h per run", doc) and "- I = 0.0001:" in doc
    assert "- I = 0.01:" not in doc and "- I = 0.0316:" not in doc
    ages = np.genfromtxt(res["tables"]["lifetimes"], delimiter=",", names=True, dtype=None, encoding=None)
    assert np.all(ages["beyond_contact"] == 5000)
    # one row per point; at I = 0.316 the rerun's (with ages) replaces the older run's
    assert ages.size == 8 and len({(str(p), float(i)) for p, i in zip(ages["Pstar"], ages["I"])}) == 8
    fast = ages["I"].astype(float) == 0.316
    assert np.all(ages["stage"][fast] == "shear_ages_fast") and np.all(ages["pre_shear"][fast] == "apart")
    # the reruns are independent samples of the same law: z small, and mean z^2 reported
    reruns = np.genfromtxt(res["tables"]["reruns"], delimiter=",", names=True, dtype=None, encoding=None)
    assert reruns.size == 2 and np.all(np.abs(reruns["z_mu"].astype(float)) < 5)
    assert np.allclose(reruns["mu_rerun"].astype(float), reruns["mu"].astype(float), rtol=0.02)
    assert "### Reruns: a second trajectory" in doc and re.search(r"\| mu \| 2 \| [0-9.]+ ± 1\.0 \|", doc)
    new = ages["pre_shear"] == "apart"
    assert 0 < new.sum() < new.size
    for what in ("contact", "bridge"):
        assert np.allclose(ages[f"tau_{what}"][new].astype(float), 0.1, rtol=0.02)
        assert np.allclose(ages[f"tau_{what}"][~new].astype(float), 0.4, rtol=0.05)
    assert np.allclose(ages["tau_bridge_age"][new].astype(float), 0.3, rtol=0.02)
    assert np.allclose(ages["tau_contact_age"][new].astype(float), 0.1, rtol=0.02)
    assert np.all(ages["born_before_contact"][new].astype(float) == 9)
    levels = np.genfromtxt(res["tables"]["compression_levels"], delimiter=",", names=True, dtype=None,
                           encoding=None)
    drying = levels["stage"] == "drying_1e0"
    for k in ("bridged_with_contacts", "bridged_proportion"):
        assert drying.sum() == 2 and np.all(levels[k][drying] == 0)
    assert np.all(levels["bridged_with_contacts"][levels["stage"] == "load_1"] == 0.9)
    # the table of seed 1's levels, with the contact stress reached: Nc + T + d (1 + 0 + 0 in
    # the synthetic levels, = Ne + T + cap = 1.1 + 0 - 0.1)
    assert "Levels of `primary`, seed 1" in doc
    row = next(l for l in doc.splitlines() if l.startswith("| 1 | load"))
    assert [c.strip() for c in row.strip("|").split("|")][8] == "1"
    for name in ("compression", "coordination", "shear", "mu0", "stress_parts", "e0_eiso", "lifetimes", "profiles"):
        assert res["figures"][name].exists()
    shear = np.genfromtxt(res["tables"]["shear"], delimiter=",", names=True, dtype=None, encoding=None)
    assert np.allclose(shear["band_index"], 0.2, atol=0.02) and np.all(shear["band_index_err"] < 0.02)
    # the synthetic profiles are linear: their index is within noise of the uniform-shear reference
    assert np.all(shear["band_index_uniform"] >= 0.2 - 1e-9)
    assert np.all(np.abs(shear["band_index"] - shear["band_index_uniform"])
                  < 4 * np.hypot(shear["band_index_uniform_sd"], shear["band_index_err"]) + 1e-3)
    # ... and shear as fast across the periodic boundary as inside
    assert np.allclose(shear["boundary_rate"], 1.0, atol=5 * shear["boundary_rate_err"].max() + 1e-3)
    # b from the capillary stress (sigma22^cap / P = -0.2 in the synthetic series), not beta P*
    beta = np.genfromtxt(res["tables"]["beta"], delimiter=",", names=True, dtype=None, encoding=None)
    assert np.allclose(beta["b"], 0.2 * beta["Pstar"])
    runs = np.genfromtxt(res["tables"]["runs"], delimiter=",", names=True, dtype=None, encoding=None)
    assert runs.size == sum(1 for _ in campaign.load(spec)[1]) - 1 and np.all(runs["git_commit"] == "abc")
    assert "abc (" in doc and "runs.csv" in doc


def test_cli_reports_a_bad_campaign_file(tmp_path, capsys):
    assert reproduction.main(["--campaign", str(tmp_path / "none.toml")]) == 2
    assert "no such campaign file" in capsys.readouterr().err


def test_an_incomplete_run_is_listed_not_fatal(archive):
    spec, tmp = archive
    broken = next((tmp / "archive" / "shear_fast").iterdir())
    (broken / "state.series").unlink()
    res = reproduction.build(out=tmp / "tables", docs=tmp / "doc.md", figures=tmp / "fig", campaign_file=spec)
    doc = res["docs"].read_text()
    assert f"`shear_fast/{broken.name}`: results incomplete" in doc


def test_a_rerun_not_run_yet_is_costed_from_the_stage_it_repeats(archive):
    spec, tmp = archive
    for folder in (tmp / "archive" / "shear_ages_fast").iterdir():
        shutil.rmtree(folder)
    res = reproduction.build(out=tmp / "tables", docs=tmp / "doc.md", figures=tmp / "fig", campaign_file=spec)
    doc = res["docs"].read_text()
    assert "- `shear_ages_fast`: 2 run(s), about 0 min each on one core, 0.0 core-hours (from the runs of `shear_fast`" in doc
    assert "reruns" not in res["tables"] and "### Reruns" not in doc
    # without the rerun, the I = 0.316 rows of the lifetimes table are the older runs'
    ages = np.genfromtxt(res["tables"]["lifetimes"], delimiter=",", names=True, dtype=None, encoding=None)
    assert np.all(ages["stage"][ages["I"].astype(float) == 0.316] == "shear_fast")


def test_the_committed_campaign_archive_is_not_ignored_by_git():
    """The archive is the campaign's evidence, and the kept restart files carry its chains from
    one machine to the next: an ignore rule that matches them (as 'runs/' once did the archive)
    silently drops them from the commits."""
    repo = Path(__file__).resolve().parents[2]
    if shutil.which("git") is None or not (repo / ".git").exists():
        pytest.skip("not a git checkout")
    for toml in sorted((repo / "campaigns").glob("*.toml")) + sorted((repo / "studies").glob("**/campaign.toml")):
        settings, runs = campaign.load(toml)
        if "archive" not in settings:
            continue
        kept = [r.kept_restart for r in runs if r.kept_restart is not None]
        for probe in [r.archive / "done.json" for r in runs[:3] + runs[-3:]] + kept[:3] + kept[-3:]:
            probe = probe.relative_to(repo)
            r = subprocess.run(["git", "-C", str(repo), "check-ignore", "-v", str(probe)],
                               capture_output=True, text=True)
            assert r.returncode == 1, f"{toml.name}: {probe} is ignored by {r.stdout.strip()}"
    # and the runs folders themselves stay out of the commits
    r = subprocess.run(["git", "-C", str(repo), "check-ignore", "-q", "runs/reproduction/x"])
    assert r.returncode == 0


def test_lambda_also_on_the_steepest_levels():
    """A curve that collapses below P* = 1 (slope 0.8 from P* 0.1 to 1) and flattens above
    (slope 0.05): the fixed range [1, 1e3] gives the flat slope, the steepest four levels the
    collapse, wherever they are."""
    levels = []
    for k in range(-12, 13):
        lp = k / 4
        # slopes per unit of ln P* (lp is log10 P*)
        e = 2.0 - math.log(10) * (0.8 * (min(max(lp, -1), 0) + 1) + 0.05 * max(lp, 0))
        levels.append({"curve": "primary", "seed": 1, "phase": "load", "liquid": "wet", "Pstar": 10**lp, "e": e,
                       "status": "CAP_HIT" if lp < 0 else "ok", "order": k})
    fits = {f["curve"]: f for f in reproduction.lambda_fits(levels)}
    assert fits["primary"]["lambda"] == pytest.approx(0.05, abs=1e-9)
    # in equilibrium only from P* = 1 up: the flat part
    assert fits["primary (steepest in equilibrium; 4 levels)"]["lambda"] == pytest.approx(0.05, abs=1e-9)
    assert fits["primary (steepest in equilibrium; 4 levels)"]["pmin"] >= 0.999
    steep = fits["primary (steepest; 4 levels)"]
    assert steep["lambda"] == pytest.approx(0.8, abs=1e-9)
    assert 0.1 * 0.99 <= steep["pmin"] and steep["pmax"] <= 1.01 and steep["n_levels"] == 4
    assert steep["capped_levels"] == sum(1 for r in levels if 0.099 <= r["Pstar"] <= steep["pmax"] * 1.001
                                         and r["Pstar"] >= steep["pmin"] * 0.999 and r["status"] != "ok")
    # the steep branch: exactly the collapse, P* 0.1 to 1
    branch = fits["primary (steep branch)"]
    assert branch["lambda"] == pytest.approx(0.8, abs=1e-9) and branch["n_levels"] == 5
    assert branch["pmin"] == pytest.approx(0.1) and branch["pmax"] == pytest.approx(1.0)


def test_compression_figure_marks_the_stress_a_capped_level_reached(tmp_path, monkeypatch):
    from granular_wet import figures

    levels = [{"curve": "primary", "seed": 1, "phase": "load", "liquid": "wet", "Pstar": 10**lp,
               "e": 2.0 - 0.1 * lp, "status": "CAP_HIT" if lp < 0 else "ok", "stress": 0.5 if lp < 0 else 1.0,
               "order": k} for k, lp in enumerate((-2.0, -1.0, 0.0, 1.0))]
    saved = {}
    monkeypatch.setattr(figures, "_save", lambda fig, path: saved.setdefault("fig", fig) and path)
    reproduction.figure_compression(levels, tmp_path / "c")
    line = next(l for l in saved["fig"].axes[0].lines
                if l.get_label() == "the same level at the contact stress it reached")
    assert np.allclose(line.get_xdata(), np.array([-2.0, -1.0]) + np.log10(0.5))
    assert np.allclose(line.get_ydata(), [2.2, 2.1])


def test_steepest_window_away_from_pstar_1_reports_no_e_at_1():
    # the collapse between P* 0.01 and 0.1: a line through it extrapolated to P* = 1 would give
    # a negative void ratio
    levels = [{"curve": "dry", "seed": 1, "phase": "load", "liquid": "dry", "Pstar": 10 ** (k / 4),
               "e": 2.0 - 1.5 * math.log(10) * (min(max(k / 4, -2), -1) + 2), "status": "ok", "order": k}
              for k in range(-12, 5)]
    steep = next(f for f in reproduction.lambda_fits(levels) if f["curve"] == "dry (steepest; 4 levels)")
    assert steep["lambda"] == pytest.approx(1.5) and steep["pmax"] < 0.2
    assert math.isnan(steep["e1"]) and math.isnan(steep["e1_err"])


def test_ages_decay_error_covers_correlated_snapshots():
    # ages of the pairs that exist, averaged over snapshots 0.02 strain apart in the second half
    # of a shear of strain 4 (as shear.in writes them): the snapshots count the same pairs again,
    # so the residual scale of the fit alone understates the error of tau several times
    S, tau, alive = 4.0, 1.0, 1500
    edges = np.linspace(0, S, 51)
    centres = 0.5 * (edges[1:] + edges[:-1])
    young = int(np.searchsorted(edges[1:], S / 2 * (1 + 1e-9), side="right"))

    def mean_ages(rng):
        birth = rng.uniform(0, S, rng.poisson(alive / tau * S))
        death = birth + rng.exponential(tau, birth.size)
        snaps = np.arange(S / 2, S + 1e-9, 0.02)
        return sum(np.histogram(s - birth[(birth <= s) & (death > s)], bins=edges)[0]
                   for s in snaps) / snaps.size

    fits = {flag: [] for flag in (False, True)}
    for k in range(30):
        h = mean_ages(np.random.default_rng(k))
        for flag in fits:
            fits[flag].append(reproduction._decay_fit(centres, h, 0, young, snapshot_mean=flag)[:2])
    old, new = (np.array(fits[f]) for f in (False, True))
    scatter = new[:, 0].std()
    assert abs(new[:, 0].mean() - tau) < 3 * scatter / np.sqrt(len(new))
    assert old[:, 1].mean() < 0.5 * scatter
    assert 1.0 < new[:, 1].mean() / scatter < 4.0


def test_mu_fits_errors_not_below_the_points_error_bars():
    # four points exactly on mu0 + C I^alpha: the scatter about the curve is nil, yet each point
    # is only known to 0.01, so mu0 cannot be known much better than that
    I = np.array([0.316, 0.1, 0.0316, 0.01])
    rows = [{"Pstar": 1.0, "I": i, "mu": 0.5 + 0.6 * i**0.9, "mu_err": 0.01,
             "phi": 0.56 - 0.2 * i, "phi_err": 0.001} for i in I]
    (fit,) = reproduction.mu_fits(rows)
    assert fit["mu0"] == pytest.approx(0.5, abs=1e-6) and fit["note"] == ""
    assert 0.005 < fit["mu0_err"] < 0.05
    assert fit["phi0_err"] > 0.0005
    # a friction that only rises at the fastest point: the exponent runs to its bound
    flat = [dict(r, mu=0.9 + (0.3 if r["I"] > 0.3 else 0.0) + 0.001 * k) for k, r in enumerate(rows)]
    (fit,) = reproduction.mu_fits(flat)
    assert "bound" in fit["note"] and math.isnan(fit["C"]) and math.isnan(fit["alpha"])
    assert math.isfinite(fit["mu0"])


def test_dry_shear_rows_have_no_bridged_fraction(tmp_path, monkeypatch):
    monkeypatch.setattr(reproduction, "summarize_shear",
                        lambda folders: {"Pstar": folders[0].name, "I": 0.1, "bridged_with_contacts": 1.0,
                                         "bridged_with_contacts_err": 0.0, "bridged_proportion": 0.5,
                                         "bridged_proportion_err": 0.0})
    run = type("R", (), {"deck": "shear.in", "stage": "shear_fast", "params": {}, "after": None})
    rows = reproduction.shear_rows([(run, tmp_path / "inf"), (run, tmp_path / "1")])
    assert math.isnan(rows[0]["bridged_with_contacts"]) and rows[1]["bridged_with_contacts"] == 1.0
    assert math.isnan(rows[0]["bridged_proportion"]) and rows[1]["bridged_proportion"] == 0.5


def test_a_decay_time_beyond_its_window_is_flagged():
    assert reproduction._window(0.5, 1.9, 1.2) == "0.5–1.9"
    assert reproduction._window(0.5, 1.9, 1.5).endswith("(τ beyond it)")
    assert reproduction._window(float("nan"), float("nan")) == ""


def test_contact_friction_splits_mu_into_effective_pressure_and_capillary_shear():
    # P* = 1, I = 0.01 of the archive, rounded: the non-capillary stress is 0.675 / 1.975
    row = {"sxy": 0.5925, "sxycap": -0.0825, "syy": 1.0, "syycap": -0.975,
           "sxy_err": 0.003, "sxycap_err": 0.001, "syy_err": 0.001, "syycap_err": 0.002}
    out = reproduction._contact_friction(row)
    assert out["mu_contact"] == pytest.approx(0.675 / 1.975)
    beta = -row["syycap"] / row["syy"]
    assert (1 + beta) * out["mu_contact"] + out["mu_cap"] == pytest.approx(row["sxy"] / row["syy"])
    # relative errors of numerator (0.00316 / 0.675) and denominator (0.00224 / 1.975) in quadrature
    rel = math.hypot(math.hypot(0.003, 0.001) / 0.675, math.hypot(0.001, 0.002) / 1.975)
    assert out["mu_contact_err"] == pytest.approx(0.675 / 1.975 * rel, rel=1e-6)


CHAIN = textwrap.dedent('''\
    [campaign]
    name = "c"
    dir = "runs"
    archive = "archive"
    [stages.prepare]
    deck = "compress.in"
    vars = { single = "yes" }
    grid = { Pstar = [1] }
    [stages.shear_xslow]
    deck = "shear.in"
    after = "prepare"
    inherit = ["Pstar"]
    vars = { strain = 8 }
    grid = { I = [0.001] }
    [stages.shear_xslow_2]
    deck = "shear.in"
    after = "shear_xslow"
    inherit = ["Pstar", "I"]
    vars = { strain = 8, continue = "yes" }
    ''')


def test_a_restart_chain_is_one_shear_point(tmp_path):
    """Two pieces (-var continue yes) of one shear: one row, its series, profiles and lifetimes
    joined; the ages of the existing pairs from the last piece."""
    spec = tmp_path / "c.toml"
    spec.write_text(CHAIN)
    settings, runs = campaign.load(spec)
    rng = np.random.default_rng(5)
    S, tau = 16.0, 0.1
    centres = (np.arange(50) + 0.5) * 0.04
    lifetimes = 1e5 * np.exp(-centres / tau) * (1 - np.exp(-0.04 / tau)) * (S - centres)
    for r in runs:
        _done(r.archive, r.params)
        if r.stage == "prepare":
            (r.archive / "state.levels").write_text(OLD_LEVELS_HEADER + "1 load 0.55 0.8 4 1 0.9 1 0 0 1 0 1000 ok\n")
            continue
        second = r.stage == "shear_xslow_2"
        _series(r.archive, 0.5, rng, strain0=8.0 if second else 0.0)
        # each piece counts the pairs that ended during it: 30 % and 70 % of the whole shear's
        part = np.round(lifetimes * (0.7 if second else 0.3))
        ages = 50.0 * np.exp(-centres / 0.3) * (1.0 if second else 0.0)    # only the last piece's count
        (r.archive / "state.ages").write_text(
            "# lifetime_or_age_bin_centre(strain) bridges_broken contacts_ended bridges_existing contacts_existing\n"
            "# born before the shear (not in the histograms): bridges_broken 7 contacts_ended 9 "
            "bridges_existing 3.5 contacts_existing 0\n" + "\n".join(
                f"{c} {n} {n} {b} {b}" for c, n, b in zip(centres, part, ages)) + "\n")
        (r.archive / "stdout.txt").write_text("SHEARED I 0.1 gdot 0.1 ly 10\n")
    done, incomplete = reproduction.finished_runs(settings, runs)
    assert not incomplete
    rows = reproduction.shear_rows(done)
    assert len(rows) == 1
    row = rows[0]
    assert row["pieces"] == 2 and row["strain"] == pytest.approx(15.98) and row["wall_seconds"] == 2.0
    assert row["mu"] == pytest.approx(0.5, rel=0.01) and "continue" not in row
    ages = reproduction.lifetimes(done)
    assert len(ages) == 1 and ages[0]["strain"] == S
    assert ages[0]["tau_contact"] == pytest.approx(tau, rel=0.02)    # the exposure of the whole chain
    assert ages[0]["tau_bridge_age"] == pytest.approx(0.3, rel=0.02)
    assert ages[0]["born_before_bridge"] == 14
    # the profile figure reads the joined pieces
    assert reproduction.figure_velocity_profiles(done, tmp_path / "prof").exists()

    # a piece that does not go on from its predecessor's strain is refused, by name
    second = next(r for r in runs if r.stage == "shear_xslow_2")
    _series(second.archive, 0.5, rng)
    with pytest.raises(ValueError, match="not run with -var continue yes"):
        reproduction.shear_rows(done)
    # before the second piece has run: the point is the first piece, the second costed
    shutil.rmtree(second.archive)
    done, _ = reproduction.finished_runs(settings, runs)
    assert reproduction.shear_rows(done)[0]["pieces"] == 1
    res = reproduction.build(out=tmp_path / "tables", docs=tmp_path / "doc.md", figures=tmp_path / "fig",
                             campaign_file=spec)
    doc = res["docs"].read_text()
    # 1 s for strain 8 at I = 0.001: 0.125 s per unit strain, x 8
    assert re.search(r"- `shear_xslow_2`: 1 run\(s\), about 0 min each on one core, 0\.0 core-hours \(from "
                     r"strain 8 at the 0\.0 min per unit strain of the finished I = 0\.001 runs", doc), doc


def test_stages_not_run_are_costed_from_a_reference_campaign(archive, tmp_path):
    """Round 2 before its first run: each stage's cost in core-hours from round 1's runs of the
    same stage (the synthetic archive's runs take 1 s; 600 s here, so 10 min each)."""
    spec, tmp = archive
    for done in (tmp / "archive").glob("*/*/done.json"):
        d = json.loads(done.read_text())
        done.write_text(json.dumps(dict(d, wall_seconds=600.0)))
    empty = tmp_path / "round2.toml"
    empty.write_text(spec.read_text().replace('archive = "archive"', 'archive = "archive2"'))
    res = reproduction.build(out=tmp_path / "t2", docs=tmp_path / "d2.md", figures=tmp_path / "f2",
                             campaign_file=empty, cost_reference=spec)
    doc = res["docs"].read_text()
    assert re.search(r"- `assemble`: 2 run\(s\), about 10 min each on one core, 0\.3 core-hours \(from the "
                     r"runs of this stage in `r`", doc), doc
    assert "Together about" in doc


def test_the_shear_figure_marks_drifting_points_in_its_legend(tmp_path, monkeypatch):
    shear = [{"Pstar": p, "I": I, "mu": 0.3 + I, "mu_err": 0.01, "phi": 0.58 - I, "phi_err": 0.001,
              "z_c": 4.5, "z_c_err": 0.1, "z_d": 1.0, "z_d_err": 0.1, "beta": 0.2, "beta_err": 0.01,
              "steady": True} for p in (math.inf, 1.0) for I in (0.01, 0.1)]
    texts = legend_of(monkeypatch, lambda: reproduction.figure_shear(shear, tmp_path / "steady"))
    assert not any("still drifting" in t for t in texts)
    shear[1]["steady"] = False
    texts = legend_of(monkeypatch, lambda: reproduction.figure_shear(shear, tmp_path / "drifting"))
    assert any("still drifting" in t for t in texts)


def test_the_study_scripts_explain_their_use():
    study = Path(__file__).resolve().parents[2] / "studies" / "reproduction"
    for script in ("reproduction.py", "band_noise.py"):
        r = subprocess.run([sys.executable, str(study / script), "--help"], capture_output=True, text=True)
        assert r.returncode == 0 and "usage" in r.stdout, r.stderr


def test_a_stage_not_run_at_another_size_is_costed_per_grain():
    """A size series' run still to do (N 8000) costs its finished N 1000 run's wall time x 8,
    not the same time: the cost of a run scales with N."""
    import types

    import reproduction_report

    finished = types.SimpleNamespace(stage="shear_size", deck="shear.in", params={"N": 1000, "I": 0.01})
    todo = types.SimpleNamespace(stage="shear_size", deck="shear.in", params={"N": 8000, "I": 0.01})
    walls = {"shear_size": [300.0 * 4000 / 1000]}    # (as _walls keeps them: per grain, x 4000)
    minutes, source = reproduction_report._stage_cost(todo, walls, None)
    assert minutes == pytest.approx(8 * 300.0 / 60) and "N/4000" in source
    minutes, _ = reproduction_report._stage_cost(finished, walls, None)
    assert minutes == pytest.approx(300.0 / 60)
