"""The open-questions study's table (studies/open_questions/open_questions.py) from a synthetic
archive: per viscosity, the mean over the seeds and the standard error of that mean; a run not
done is listed with its cost."""

import json
import math
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from granular_wet import campaign
from granular_wet.protocols import SERIES_COLUMNS

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "studies" / "open_questions"))
import open_questions  # noqa: E402

CAMPAIGN = textwrap.dedent('''\
    [campaign]
    name = "oq"
    dir = "runs"
    archive = "archive"
    [stages.assemble]
    deck = "assemble.in"
    vars = { N = 1000 }
    grid = { seed = [21, 22] }
    [stages.viscous]
    deck = "shear.in"
    after = "assemble"
    inherit = ["seed"]
    vars = { Pstar = 1, I = 0.01, strain = 10.0 }
    grid = { eta = [0, 5.4e-3, 5.4e-2] }
    [stages.rolling]
    deck = "shear.in"
    after = "assemble"
    inherit = ["seed"]
    vars = { Pstar = 1, I = 0.01, strain = 10.0 }
    grid = { mu_r = [0.1] }
    ''')
# mu* of the synthetic runs: a seed offset on a linear rise with eta
MU = {21: 0.60, 22: 0.62}


def _run(folder, params, mu, rng):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "done.json").write_text(json.dumps({"params": params, "wall_seconds": 120.0,
                                                  "versions": {"git_commit": "abc"}}))
    rows = []
    for k in range(400):
        vals = {c: 1.0 for c in SERIES_COLUMNS}
        vals.update(step=k, strain=0.025 * k, phi=0.55, z_c=4.9, z_d=0.3)
        vals["sxy"] = mu * (1 + 0.001 * rng.standard_normal())
        rows.append(" ".join(str(vals[c]) for c in SERIES_COLUMNS))
    (folder / "state.series").write_text("# " + " ".join(SERIES_COLUMNS) + "\n" + "\n".join(rows) + "\n")


def test_the_table_gives_the_mean_over_seeds_and_its_error(tmp_path):
    spec = tmp_path / "oq.toml"
    spec.write_text(CAMPAIGN)
    _, runs = campaign.load(spec)
    rng = np.random.default_rng(5)
    for r in runs:
        if r.stage == "assemble":
            r.archive.mkdir(parents=True, exist_ok=True)
            (r.archive / "done.json").write_text(json.dumps({"params": r.params, "wall_seconds": 60.0}))
        elif r.stage == "rolling":    # mu* up by mu_r
            _run(r.archive, r.params, MU[r.params["seed"]] + r.params["mu_r"], rng)
        elif not (r.params["eta"] == 5.4e-2 and r.params["seed"] == 22):    # one not run
            _run(r.archive, r.params, MU[r.params["seed"]] + 2.0 * r.params["eta"], rng)
    res = open_questions.build(spec, tmp_path)
    rows = {r["eta"]: r for r in res["rows"]}
    assert sorted(rows) == [0.0, 5.4e-3, 5.4e-2]
    assert rows[0.0]["seeds"] == 2 and rows[5.4e-2]["seeds"] == 1
    # two seeds: their mean, and the standard error of the mean (|difference| / 2)
    assert rows[5.4e-3]["mu"] == pytest.approx(0.61 + 2 * 5.4e-3, rel=1e-3)
    assert rows[5.4e-3]["mu_err"] == pytest.approx(0.01, rel=0.05)
    # one seed: that run's own steady-state error (no seed scatter in it), and the difference
    # to eta 0 of the same seed, where the seed offset cancels: 2 x 0.054
    assert 0 < rows[5.4e-2]["mu_err"] < 1e-3
    assert rows[5.4e-2]["dmu"] == pytest.approx(2 * 5.4e-2, rel=2e-2)
    # two seeds: the difference is the same for both, so its error is the runs' own, not 0
    assert rows[5.4e-3]["dmu"] == pytest.approx(2 * 5.4e-3, rel=0.1)
    assert 0 < rows[5.4e-3]["dmu_err"] < 1e-3
    assert math.isnan(rows[0.0]["dmu"])
    assert not math.isnan(rows[0.0]["phi"])
    doc = res["report"].read_text()
    assert "| 0.054 | 1 |" in doc and "Δμ*" in doc
    assert "- `viscous`: 1 run(s), about 2 min each on one core: `eta0.054__seed22`" in doc
    # the rolling resistance against the runs without it (eta 0) from the same seeds
    rolling = res["options"]["rolling"]["rows"]
    assert [r["mu_r"] for r in rolling] == [0.1] and rolling[0]["seeds"] == 2
    assert rolling[0]["dmu"] == pytest.approx(0.1, rel=2e-2)
    assert "## Rolling resistance" in doc and "| 0.1 | 2 |" in doc
    assert (tmp_path / "tables" / "rolling.csv").exists()


def test_an_unreadable_run_is_named_not_fatal(tmp_path):
    spec = tmp_path / "oq.toml"
    spec.write_text(CAMPAIGN)
    _, runs = campaign.load(spec)
    for r in runs:
        r.archive.mkdir(parents=True, exist_ok=True)
        (r.archive / "done.json").write_text(json.dumps({"params": r.params, "wall_seconds": 60.0}))
        if r.stage == "viscous":
            (r.archive / "state.series").write_text("not a series\n")
    res = open_questions.build(spec, tmp_path)
    assert res["rows"] == [] and "could not be read" in res["report"].read_text()


def test_the_script_explains_its_use():
    assert "open_questions.py" in open_questions.__doc__
