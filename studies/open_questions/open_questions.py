"""The options beyond the published model, used on its open questions (studies/open_questions/).

Reads what campaign.toml's runs left in the archive (steady shear at I = 0.01, P* = 1, N = 1000,
one state per seed: the viscous bridges, eta 0 / water / ten times water, and the rolling
resistance, mu_r 0.01 and 0.1 against the eta = 0 runs, which have none) and writes
tables/viscous.csv and tables/rolling.csv, one row per value: mu*, Phi, z_c and z_d over the
seeds (the standard error of their mean with two or more seeds, the run's own steady-state
error with one), and report.md with the same tables, the runs not done yet and their cost. The reproduction report
(studies/reproduction/) shows the table as its section on the options beyond the model.

  .venv/bin/python studies/open_questions/open_questions.py [--campaign FILE] [--out DIR]
"""

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from granular_wet import campaign
from granular_wet.formatting import value_with_error
from granular_wet.results import summarize_shear, write_table

HERE = Path(__file__).resolve().parent
QUANTITIES = ("mu", "phi", "z_c", "z_d")
LABELS = {"mu": "μ*", "phi": "Φ", "z_c": "z_c", "z_d": "z_d"}
# the cost of a run not done yet when none of its stage has finished: the campaign file's note
# for the shear; an N = 1000 assembly took 1.5 min (bench/pareto_i001.toml's)
MINUTES_PER_RUN = {"assemble": 1.5, "viscous": 15.0, "rolling": 15.0}
# the studies of the options: (stage, its parameter, the heading of its column, the report's
# section title)
OPTIONS = [("viscous", "eta", "η", "Viscous bridges in steady shear (I = 0.01, P* = 1, N = 1000)"),
           ("rolling", "mu_r", "μ_r", "Rolling resistance in steady shear (I = 0.01, P* = 1, N = 1000)")]


def _mean(values, errors):
    """Mean and its error: the spread over sqrt(n) with two or more values, not below what
    their own error bars give; with one value, its own error bar."""
    values, errors = np.asarray(values, float), np.asarray(errors, float)
    own = float(np.sqrt(np.sum(errors ** 2)) / values.size)
    if values.size == 1:
        return float(values[0]), own
    return float(values.mean()), max(float(values.std(ddof=1) / math.sqrt(values.size)), own)


def _summaries(done, stage, key, unreadable):
    """{value of key: {seed: summary}} of the finished runs of one stage."""
    by_value = {}
    for r, folder in done:
        if r.stage != stage:
            continue
        try:
            summary = summarize_shear(folder)
        except (OSError, ValueError, KeyError) as e:
            if unreadable is not None:
                unreadable.append(f"`{r.label}`: {e}")
            continue
        by_value.setdefault(float(r.params[key]), {})[str(r.params.get("seed", ""))] = summary
    return by_value


def option_rows(done, stage="viscous", key="eta", unreadable=None):
    """One row per value of `key` from (run, folder) of the finished runs of `stage`: each
    quantity's mean over the seeds, and its difference to the reference (the model without the
    option: eta = 0 of stage 'viscous') over the seeds that have both (d<q>: the seed-to-seed
    offset cancels), with their errors (see _mean). Runs whose outputs cannot be read are left
    out and named in `unreadable` (a list)."""
    by_value = _summaries(done, stage, key, unreadable)
    plain = _summaries(done, "viscous", "eta", None).get(0.0, {})
    rows = []
    for value in sorted(by_value):
        runs = by_value[value]
        row = {key: value, "seeds": len(runs), "steady": all(s["steady"] for s in runs.values())}
        common = [seed for seed in runs if seed in plain]
        for q in QUANTITIES:
            row[q], row[q + "_err"] = _mean([s[q] for s in runs.values()], [s[q + "_err"] for s in runs.values()])
            if value != 0.0 and common:
                row["d" + q], row["d" + q + "_err"] = _mean(
                    [runs[k][q] - plain[k][q] for k in common],
                    [math.hypot(runs[k][q + "_err"], plain[k][q + "_err"]) for k in common])
            else:
                row["d" + q] = row["d" + q + "_err"] = float("nan")
        rows.append(row)
    return rows


def table_lines(rows, key="eta", label="η"):
    """The Markdown table of `option_rows`, a line per value of key."""
    head = (f"| {label} | seeds | " + " | ".join(LABELS[q] for q in QUANTITIES) + " | "
            + " | ".join("Δ" + LABELS[q] for q in QUANTITIES) + " | steady |")
    out = [head, "|" + "---|" * (2 * len(QUANTITIES) + 3)]
    for r in rows:
        cells = [value_with_error(r[q], r[q + "_err"]) for q in QUANTITIES]
        cells += ["–" if math.isnan(r["d" + q]) else value_with_error(r["d" + q], r["d" + q + "_err"])
                  for q in QUANTITIES]
        out.append(f"| {r[key]:g} | {r['seeds']} | " + " | ".join(cells) + f" | {'yes' if r['steady'] else 'NO'} |")
    return out


def not_run_lines(runs, done):
    """The runs without results, with their cost on one core (from the finished runs of the same
    stage, else the campaign file's estimate)."""
    finished = {id(r) for r, _ in done}
    todo = [r for r in runs if id(r) not in finished]
    if not todo:
        return []
    walls = {}
    for r, f in done:
        walls.setdefault(r.stage, []).append(campaign_wall_seconds(f))
    out = []
    for stage in dict.fromkeys(r.stage for r in todo):
        names = [r.folder.name for r in todo if r.stage == stage]
        minutes = np.mean(walls[stage]) / 60 if stage in walls else MINUTES_PER_RUN.get(stage, float("nan"))
        out.append(f"- `{stage}`: {len(names)} run(s), about {minutes:.0f} min each on one core: "
                   + ", ".join(f"`{n}`" for n in names))
    return out


def campaign_wall_seconds(folder):
    import json

    return float(json.loads((Path(folder) / "done.json").read_text())["wall_seconds"])


def build(campaign_file=HERE / "campaign.toml", out=HERE):
    """tables/<stage>.csv and report.md from the campaign's archive; returns the report's path,
    the viscous table's path and rows ("table", "rows") and those of every option ("options")."""
    _, runs = campaign.load(campaign_file)
    done = [(r, r.results) for r in runs if r.complete]
    unreadable = []
    out = Path(out)
    (out / "tables").mkdir(parents=True, exist_ok=True)
    lines = ["# Open questions of Than et al. (2017), with the options beyond their model", "",
             "Generated by `studies/open_questions/open_questions.py` from `archive/` (do not edit).", "",
             "Means over the seeds, and Δ: the difference to the model without the option (η = 0, "
             "no rolling resistance) from the same assemblies, over the seeds that have both (the "
             "seed-to-seed offset cancels in it). Error bars: the spread over the seeds over √n, not "
             "below the runs' own steady-state errors (with one seed, those alone: no seed scatter in "
             "them). η in lj units (water with the paper's beads: 5.4e-3); μ_r the rolling moment's "
             "arm over R* (rolling damping 0.3, no twisting resistance)."]
    options = {}
    for stage, key, label, title in OPTIONS:
        if not any(r.stage == stage for r in runs):
            continue
        rows = option_rows(done, stage, key, unreadable)
        table = out / "tables" / f"{stage}.csv"
        if rows:
            write_table(table, rows)
        elif table.exists():
            table.unlink()
        options[stage] = {"table": table if rows else None, "rows": rows}
        lines += ["", f"## {title}", ""]
        lines += table_lines(rows, key, label) if rows else ["No run has finished yet."]
    if unreadable:
        lines += ["", "Runs whose outputs could not be read (left out):", ""] + [f"- {u}" for u in unreadable]
    missing = not_run_lines(runs, done)
    if missing:
        lines += ["", "## Not run yet", ""] + missing
    report = out / "report.md"
    report.write_text("\n".join(lines) + "\n")
    viscous = options.get("viscous", {"table": None, "rows": []})
    return {"table": viscous["table"], "report": report, "rows": viscous["rows"], "options": options}


def main(argv=None):
    p = argparse.ArgumentParser(prog="python studies/open_questions/open_questions.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--campaign", type=Path, default=HERE / "campaign.toml", help="the campaign file")
    p.add_argument("--out", type=Path, default=HERE, help="where tables/ and report.md go")
    a = p.parse_args(argv)
    res = build(a.campaign, a.out)
    print(f"report: {res['report']}" + (f"\ntable:  {res['table']}" if res["table"] else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
