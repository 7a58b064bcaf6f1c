"""The options beyond the published model, used on its open questions (studies/open_questions/).

Reads what campaign.toml's runs left in the archive (so far the viscous bridges: steady shear at
I = 0.01, P* = 1, N = 1000, one state per seed, eta 0 / water / ten times water) and writes
tables/viscous.csv, one row per viscosity: mu*, Phi, z_c and z_d over the seeds (the standard
error of their mean with two or more seeds, the run's own steady-state error with one), and
report.md with the same table, the runs not done yet and their cost. The reproduction report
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
MINUTES_PER_RUN = {"assemble": 1.5, "viscous": 15.0}


def _mean(values, errors):
    """Mean and its error: the spread over sqrt(n) with two or more values, not below what
    their own error bars give; with one value, its own error bar."""
    values, errors = np.asarray(values, float), np.asarray(errors, float)
    own = float(np.sqrt(np.sum(errors ** 2)) / values.size)
    if values.size == 1:
        return float(values[0]), own
    return float(values.mean()), max(float(values.std(ddof=1) / math.sqrt(values.size)), own)


def viscous_rows(done, unreadable=None):
    """One row per viscosity from (run, folder) of the finished runs of stage 'viscous': each
    quantity's mean over the seeds, and its difference to eta = 0 over the seeds that have both
    (d<q>: the seed-to-seed offset cancels), with their errors (see _mean). Runs whose outputs
    cannot be read are left out and named in `unreadable` (a list)."""
    by_eta = {}
    for r, folder in done:
        if r.stage != "viscous":
            continue
        try:
            summary = summarize_shear(folder)
        except (OSError, ValueError, KeyError) as e:
            if unreadable is not None:
                unreadable.append(f"`{r.label}`: {e}")
            continue
        by_eta.setdefault(float(r.params["eta"]), {})[str(r.params.get("seed", ""))] = summary
    plain = by_eta.get(0.0, {})
    rows = []
    for eta in sorted(by_eta):
        runs = by_eta[eta]
        row = {"eta": eta, "seeds": len(runs), "steady": all(s["steady"] for s in runs.values())}
        common = [seed for seed in runs if seed in plain]
        for q in QUANTITIES:
            row[q], row[q + "_err"] = _mean([s[q] for s in runs.values()], [s[q + "_err"] for s in runs.values()])
            if eta != 0.0 and common:
                row["d" + q], row["d" + q + "_err"] = _mean(
                    [runs[k][q] - plain[k][q] for k in common],
                    [math.hypot(runs[k][q + "_err"], plain[k][q + "_err"]) for k in common])
            else:
                row["d" + q] = row["d" + q + "_err"] = float("nan")
        rows.append(row)
    return rows


def table_lines(rows):
    """The Markdown table of `viscous_rows`, a line per viscosity."""
    head = ("| η | seeds | " + " | ".join(LABELS[q] for q in QUANTITIES) + " | "
            + " | ".join("Δ" + LABELS[q] for q in QUANTITIES) + " | steady |")
    out = [head, "|" + "---|" * (2 * len(QUANTITIES) + 3)]
    for r in rows:
        cells = [value_with_error(r[q], r[q + "_err"]) for q in QUANTITIES]
        cells += ["–" if math.isnan(r["d" + q]) else value_with_error(r["d" + q], r["d" + q + "_err"])
                  for q in QUANTITIES]
        out.append(f"| {r['eta']:g} | {r['seeds']} | " + " | ".join(cells) + f" | {'yes' if r['steady'] else 'NO'} |")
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
    """tables/viscous.csv and report.md from the campaign's archive; returns their paths and rows."""
    _, runs = campaign.load(campaign_file)
    done = [(r, r.results) for r in runs if r.complete]
    unreadable = []
    rows = viscous_rows(done, unreadable)
    out = Path(out)
    (out / "tables").mkdir(parents=True, exist_ok=True)
    table = out / "tables" / "viscous.csv"
    if rows:
        write_table(table, rows)
    elif table.exists():
        table.unlink()
    lines = ["# Open questions of Than et al. (2017), with the options beyond their model", "",
             "Generated by `studies/open_questions/open_questions.py` from `archive/` (do not edit).", "",
             "## Viscous bridges in steady shear (I = 0.01, P* = 1, N = 1000)", ""]
    if rows:
        lines += ["Means over the seeds, and Δ: the difference to η = 0 from the same assemblies, "
                  "over the seeds that have both (the seed-to-seed offset cancels in it). Error bars: "
                  "the spread over the seeds over √n, not below the runs' own steady-state errors "
                  "(with one seed, those alone: no seed scatter in them). η in lj units (water with "
                  "the paper's beads: 5.4e-3).", ""]
        lines += table_lines(rows)
    else:
        lines.append("No run has finished yet.")
    if unreadable:
        lines += ["", "Runs whose outputs could not be read (left out):", ""] + [f"- {u}" for u in unreadable]
    missing = not_run_lines(runs, done)
    if missing:
        lines += ["", "## Not run yet", ""] + missing
    report = out / "report.md"
    report.write_text("\n".join(lines) + "\n")
    return {"table": table if rows else None, "report": report, "rows": rows}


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
