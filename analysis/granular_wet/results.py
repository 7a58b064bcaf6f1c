"""Collect a campaign's finished shear runs into one results table (CSV + JSON).

One row per shear run: its parameters, then for each quantity the steady-state mean and its
standard error (``stats.steady_mean``: transient cut, correlated-error bar), whether a steady
state was reached, and the shear-band index of the mean velocity profile. A shear run in
restart-chained pieces (``shear.in -var continue yes``) is one run: its folders are given in
order and their outputs joined.
"""

import csv
import json
from pathlib import Path

import numpy as np

from .protocols import STRESS_PARTS, read_model, read_series, summary_line

QUANTITIES = ["sxy", "syy", "phi", "z_c", "z_d", "bridged_with_contacts", "bridged_proportion",
              *(f"sxy{x}" for x in STRESS_PARTS), *(f"syy{x}" for x in STRESS_PARTS)]


def pieces(folders):
    """The folders of one shear run, in order: one folder, or the pieces of a restart chain."""
    return [Path(folders)] if isinstance(folders, (str, Path)) else [Path(f) for f in folders]


def output_prefix(folder, prefix=None):
    """The ``-var out`` prefix of the shear.in run in `folder`: `prefix` if given, else
    ``state`` (the campaign runner's), else the one prefix with a ``.series`` file there.
    Raises ValueError naming the folder when there is none, or several to choose from."""
    folder = Path(folder)
    if prefix is not None:
        if not (folder / f"{prefix}.series").exists():
            raise ValueError(f"{folder}: no {prefix}.series (shear.in -var out {prefix})")
        return prefix
    if (folder / "state.series").exists():
        return "state"
    found = sorted(f.stem for f in folder.glob("*.series"))
    if len(found) == 1:
        return found[0]
    if not found:
        raise ValueError(f"{folder}: no .series file (not a shear.in run folder?)")
    raise ValueError(f"{folder}: several shear.in outputs ({', '.join(found)}): say which with prefix=")


def screen_output(folder):
    """The file holding a run's screen output: the campaign's stdout.txt, else log.lammps."""
    for name in ("stdout.txt", "log.lammps"):
        if (Path(folder) / name).exists():
            return Path(folder) / name
    raise ValueError(f"{folder}: neither stdout.txt nor log.lammps (the SHEARED line is there)")


def late_velocity_profiles(folders, prefix=None):
    """The velocity profiles of a shear.in run (one folder, or the pieces of a restart chain in
    order) over the last half of its snapshots: (y / L_y of the bins, v_x per snapshot and bin,
    the Lees-Edwards velocity jump gamma_dot L_y at the end)."""
    from .readers import read_ave_chunk

    folders = pieces(folders)
    profiles = [read_ave_chunk(f / f"{output_prefix(f, prefix)}.profile") for f in folders]
    cols = profiles[0].columns
    blocks = np.concatenate([p.data for p in profiles])
    late = blocks[len(blocks) // 2:]
    y = late[0][:, cols.index("Coord1")]    # reduced units: the period is 1
    info = summary_line(screen_output(folders[-1]), "SHEARED")
    return y, late[:, :, cols.index("vx")], float(info["gdot"]) * float(info["ly"])


def joined_series(folders, prefix=None):
    """The .series of a shear run's pieces as one series (the strain of a continued piece goes
    on from its predecessor's); raises ValueError if a piece does not continue the one before
    it."""
    folders = pieces(folders)
    parts = [read_series(f / f"{output_prefix(f, prefix)}.series") for f in folders]
    for prev, cur, f in zip(parts, parts[1:], folders[1:]):
        if not cur["strain"][0] > prev["strain"][-1]:
            raise ValueError(f"{f}: its strain starts at {cur['strain'][0]:.4g}, not after the "
                             f"{prev['strain'][-1]:.4g} of the piece before (not run with -var continue yes?)")
    if len(parts) == 1:
        return parts[0]
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def _run_record(folder, prefix):
    """What the campaign runner's done.json says of a run; for a run made by hand (no
    done.json), its parameters from the outputs: the ``# model`` line of its series and the
    rate of its SHEARED line, with no wall time."""
    folder = Path(folder)
    if (folder / "done.json").exists():
        return json.loads((folder / "done.json").read_text())
    params = read_model(folder / f"{prefix}.series")
    params["I"] = summary_line(screen_output(folder), "SHEARED")["I"]
    return {"params": params, "wall_seconds": float("nan"), "versions": {}}


def summarize_shear(folders, prefix=None):
    """Steady-state summary of one shear run (files written by inputs/shear.in): a folder, or
    the folders of a restart chain's pieces in order (parameters from the first; wall time the
    sum; ``pieces`` their number). prefix: the run's ``-var out`` (default: ``state``, or the
    one prefix with a .series file in the folder). A folder without the campaign runner's
    done.json takes its parameters from the outputs themselves."""
    from .stats import steady_mean

    folders = pieces(folders)
    series = joined_series(folders, prefix)
    dones = [_run_record(f, output_prefix(f, prefix)) for f in folders]
    done = dones[0]
    row = {"run": folders[0].name, **{k: v for k, v in done["params"].items() if k != "continue"}}
    strain = series["strain"]
    unsteady = []
    for q in QUANTITIES:
        if np.all(np.isnan(series[q])):    # a column that files of older decks lack
            row[q] = row[q + "_err"] = float("nan")
            continue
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
    row["wall_seconds"] = sum(d["wall_seconds"] for d in dones)
    commits = [d["versions"].get("git_commit", "") for d in dones]
    row["git_commit"] = " ".join(dict.fromkeys(commits))    # each commit once, in order
    row["pieces"] = len(folders)
    try:
        from .fits import periodic_boundary_shear_rate, shear_band_index, uniform_shear_band_index

        y, late, jump = late_velocity_profiles(folders, prefix)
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
        # where the jump goes: the rate across the periodic boundary over the imposed one
        row["boundary_rate"] = periodic_boundary_shear_rate(y, late.mean(axis=0), jump)
        rates = [periodic_boundary_shear_rate(y, q.mean(axis=0), jump) for q in np.array_split(late, 4) if len(q)]
        row["boundary_rate_err"] = float(np.std(rates, ddof=1) / np.sqrt(len(rates))) if len(rates) > 1 else float("nan")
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


def continues(run):
    """A shear.in run that goes on with its parent's shear: a later piece of a restart chain
    (``-var continue yes``), part of the point its first piece starts."""
    return run.deck == "shear.in" and str(run.params.get("continue", "no")) == "yes"


def shear_points(done, stages=None):
    """One entry per finished shear point (of `stages`, or of any stage): (its first run,
    [(run, folder) of that run and of the pieces that continue it, in order]), from `done`, the
    (run, folder) of the finished campaign runs; a chain has the pieces finished so far."""
    next_piece = {id(r.after): (r, f) for r, f in done if continues(r) and r.after is not None}
    out = []
    for r, f in done:
        if r.deck != "shear.in" or (stages is not None and r.stage not in stages) or continues(r):
            continue
        chain = [(r, f)]
        while id(chain[-1][0]) in next_piece:
            chain.append(next_piece[id(chain[-1][0])])
        out.append((r, chain))
    return out


def collect(settings, runs):
    """Summaries of every finished shear.in run (any stage; a restart chain as one); writes
    results.csv and .json."""
    done = [(r, r.results) for r in runs if r.complete]
    rows = [{"stage": r.stage, **summarize_shear([f for _, f in chain])} for r, chain in shear_points(done)]
    if not rows:
        raise ValueError(f"campaign {settings['name']}: no finished shear.in runs to collect")
    out_dir = Path(settings["dir"])
    write_table(out_dir / "results.csv", rows)
    meta = {"campaign": settings["name"], "runs": rows}
    (out_dir / "results.json").write_text(json.dumps(meta, indent=1, default=str))
    return rows


# what the report and the figures read from a results table; each must be a number (P* may be inf)
REQUIRED = ["Pstar", "I", "mu", "mu_err", "phi", "phi_err", "z_c", "z_c_err", "z_d", "z_d_err",
            "beta", "beta_err"]


# how csv.DictWriter writes Python's booleans
FLAGS = {"True": True, "False": False}


def read_results(path):
    """A results.csv as a list of dicts with numbers and the flags (True/False) converted.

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
                        out[k] = FLAGS.get(v, v)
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
