"""Collect a campaign's finished shear runs into one results table (CSV + JSON).

One row per shear run: its parameters, then for each quantity the steady-state mean and its
standard error (``stats.steady_mean``: transient cut, correlated-error bar), whether a steady
state was reached, and the shear-band index of the mean velocity profile.
"""

import csv
import json
from pathlib import Path

import numpy as np

from .protocols import read_series

QUANTITIES = ["sxy", "syy", "phi", "z_c", "z_d", "bridged", "sxyNc", "sxyT", "sxyd", "sxyNe", "sxycap",
              "syyNc", "syyT", "syyd", "syyNe", "syycap"]


def late_velocity_profiles(folder):
    """The velocity profiles of a shear.in run over the last half of its snapshots: (y / L_y of
    the bins, v_x per snapshot and bin, the Lees-Edwards velocity jump gamma_dot L_y)."""
    from .readers import read_ave_chunk

    prof = read_ave_chunk(folder / "state.profile")
    blocks, cols = prof.data, prof.columns
    late = blocks[len(blocks) // 2:]
    y = late[0][:, cols.index("Coord1")]    # reduced units: the period is 1
    sheared = [l.split() for l in (folder / "stdout.txt").read_text().splitlines()
               if l.startswith("SHEARED")][-1]
    info = dict(zip(sheared[1::2], sheared[2::2]))
    return y, late[:, :, cols.index("vx")], float(info["gdot"]) * float(info["ly"])


def summarize_shear(folder):
    """Steady-state summary of one shear run folder (files written by inputs/shear.in)."""
    from .stats import steady_mean

    folder = Path(folder)
    series = read_series(folder / "state.series")
    done = json.loads((folder / "done.json").read_text())
    row = {"run": folder.name, **{k: v for k, v in done["params"].items()}}
    strain = series["strain"]
    unsteady = []
    for q in QUANTITIES:
        s = steady_mean(strain, series[q])
        row[q] = s["mean"]
        row[q + "_err"] = s["stderr"]
        if not s["steady"]:
            unsteady.append(q)
        if q == "sxy":
            row["transient_strain"] = float(strain[s["start"]])
    row["steady"] = not unsteady
    row["unsteady"] = " ".join(unsteady)    # the quantities the detector found still drifting
    # mu* = <sigma12>/<sigma22>: the ratio of the mean stresses (a mean of the instantaneous
    # ratio is biased by the noise of the denominator)
    row["mu"] = row["sxy"] / row["syy"]
    row["mu_err"] = abs(row["mu"]) * np.hypot(row["sxy_err"] / row["sxy"], row["syy_err"] / row["syy"])
    # beta = -sigma22^cap / sigma22 (compression positive, capillary part negative)
    row["beta"] = -row["syycap"] / row["syy"]
    row["beta_err"] = abs(row["beta"]) * np.hypot(row["syycap_err"] / row["syycap"] if row["syycap"] else 0.0,
                                                   row["syy_err"] / row["syy"])
    row["strain"] = float(strain[-1])
    row["wall_seconds"] = done["wall_seconds"]
    row["git_commit"] = done["versions"].get("git_commit", "")
    try:
        from .fits import shear_band_index, uniform_shear_band_index

        y, late, jump = late_velocity_profiles(folder)
        row["band_index"] = float(shear_band_index(y, late.mean(axis=0), period=1.0, jump=jump))
        # error: the scatter of the index over four consecutive quarters of the averaged half
        parts = [shear_band_index(y, q.mean(axis=0), period=1.0, jump=jump)
                 for q in np.array_split(late, 4) if len(q)]
        row["band_index_err"] = float(np.std(parts, ddof=1) / np.sqrt(len(parts))) if len(parts) > 1 else float("nan")
        # what uniform shear would give with this profile's noise (each bin's error from the
        # scatter of its four quarter means)
        if len(parts) > 1:
            v_err = np.std([q.mean(axis=0) for q in np.array_split(late, 4)], axis=0, ddof=1) / 2
            row["band_index_uniform"], row["band_index_uniform_sd"] = uniform_shear_band_index(y, v_err, jump)
    except Exception as e:  # profile missing or unreadable: say so in the table
        row["band_index"] = float("nan")
        row["band_note"] = f"profile: {e}"
    return row


def write_table(path, rows, fieldnames=None):
    """Rows (dicts) as a CSV file; columns: fieldnames, or every key in first-seen order."""
    if fieldnames is None:
        fieldnames = []
        for r in rows:
            fieldnames += [k for k in r if k not in fieldnames]
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fieldnames, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    return path


def collect(settings, runs, deck="shear.in"):
    """Summaries of every finished run of `deck` (any stage); writes results.csv and .json."""
    rows = [{"stage": r.stage, **summarize_shear(r.results)} for r in runs if r.deck == deck and r.complete]
    if not rows:
        raise ValueError(f"campaign {settings['name']}: no finished {deck} runs to collect")
    out_dir = Path(settings["dir"])
    write_table(out_dir / "results.csv", rows)
    meta = {"campaign": settings["name"], "runs": rows}
    (out_dir / "results.json").write_text(json.dumps(meta, indent=1, default=str))
    return rows


# what the report and the figures read from a results table; each must be a number (P* may be inf)
REQUIRED = ["Pstar", "I", "mu", "mu_err", "phi", "phi_err", "z_c", "z_c_err", "z_d", "z_d_err",
            "beta", "beta_err"]


def read_results(path):
    """A results.csv as a list of dicts with numbers converted.

    Raises ValueError naming the file (and the line) for anything that is not a complete results
    table: undecodable bytes, missing columns, non-numeric or missing values, no rows."""
    rows = []
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            for line, r in enumerate(reader, start=2):
                if None in r or None in r.values():
                    raise ValueError(f"{path}, line {line}: row does not match the header (truncated?)")
                out = {}
                for k, v in r.items():
                    try:
                        out[k] = float(v)
                    except (TypeError, ValueError):
                        out[k] = v
                bad = [k for k in REQUIRED if not isinstance(out.get(k), float)]
                if bad:
                    what = "missing column" if any(k not in out for k in bad) else "not a number in column"
                    raise ValueError(f"{path}, line {line}: {what} {', '.join(bad)} "
                                     "(not a results table written by 'campaign collect'?)")
                rows.append(out)
    except UnicodeDecodeError as e:
        raise ValueError(f"{path}: not a text results table ({e.reason} at byte {e.start})") from None
    except csv.Error as e:
        raise ValueError(f"{path}: not a CSV results table ({e})") from None
    if not rows:
        raise ValueError(f"{path}: empty results table")
    return rows
