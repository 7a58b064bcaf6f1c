"""The reproduction study: tables, figures and report.md from a campaign's archive.

A study folder holds a campaign file (``campaign.toml``), the archive of every finished run's
small outputs (``archive/STAGE/RUN/``, the campaign file's ``archive``), hand-written notes
(``notes.md``) and what this script writes from them: ``tables/*.csv`` (assembly, compression
levels, lambda fits, shear points, mu*(I) fits, sensitivity, lifetimes), ``figures/repro_*``
(PNG and SVG) and ``report.md``. It reads the archive (or a run's own folder under ``runs/``
where it is still there), so the whole report regenerates from committed files:

    .venv/bin/python studies/reproduction/reproduction.py [--campaign FILE] [--archive DIR]
        [--out DIR] [--docs FILE] [--figures DIR] [--cost-reference FILE]

The notes are copied into the report. Runs of the campaign file with no archived results are
listed as not run, with the reason given in ``NOT_RUN_REASON``. ``make reproduction`` writes the
reports of both rounds (this folder and round1_paper_law_early_quench/).

The study's own names (its stages, its fixes of older archives, the report's text) live in this
folder; the library (granular_wet) knows nothing of them. This script reads the archive into
tables and fits and writes them; the names shared by its parts are in reproduction_common.py,
the figures in reproduction_figures.py, the document (report.md) in reproduction_report.py.
"""

import argparse
import json
import math
import re
import sys
from pathlib import Path

import numpy as np

from granular_wet import campaign
from granular_wet.protocols import read_ages, read_levels, summary_line
from granular_wet.results import summarize_shear, write_table

from reproduction_common import (
    CAMPAIGN, LAMBDA_RANGE, RERUN_QUANTITIES, RERUN_STAGES, SENSITIVITY_STAGES, SHEAR_STAGES,
    STEEPEST_WINDOW, STEEP_FRACTION, _curves, _pstar_key, _strain, _window, shear_points,
)
from reproduction_figures import (
    figure_compression, figure_primary_coordination, figure_shear, figure_stress_parts,
    figure_velocity_profiles,
)
from reproduction_report import _document


def _check(run, folder):
    """Raise if the outputs a report needs from this run are missing or unreadable."""
    if run.deck == "assemble.in":
        summary_line(folder / "stdout.txt", "ASSEMBLED")
    elif run.deck == "compress.in":
        read_levels(folder / "state.levels")
    elif run.deck == "shear.in":
        summary_line(folder / "stdout.txt", "SHEARED")
        summarize_shear(folder)
    json.loads((folder / "done.json").read_text())["wall_seconds"]


def finished_runs(settings, runs):
    """(runs with usable results as (run, folder), runs whose results are incomplete as
    (run, reason)): a run that finished but lost a file is reported, not fatal."""
    done, incomplete = [], []
    for r in runs:
        if not r.complete:
            continue
        try:
            _check(r, r.results)
            done.append((r, r.results))
        except (ValueError, OSError, KeyError, IndexError) as e:
            incomplete.append((r, str(e)))
    return done, incomplete


def law_of_run(done_record):
    """The capillary law a run used: from its done.json model record (the deck's MODEL line), else
    the -var law it was given, else 'paper', the decks' default before the MODEL line existed."""
    return done_record.get("model", {}).get("law") or done_record.get("params", {}).get("law") or "paper"


def provenance(done):
    """One row per archived run: its parameters, wall time, software versions and the git commit
    the runner recorded at its start (``git_dirty``: the work tree then had uncommitted
    changes, so the commit alone does not identify the code that ran)."""
    rows = []
    for r, folder in done:
        d = json.loads((folder / "done.json").read_text())
        v = d.get("versions", {})
        rows.append({"stage": r.stage, "run": folder.name, "deck": d.get("deck", r.deck),
                     "params": " ".join(f"{k}={val}" for k, val in d.get("params", {}).items()),
                     "law": law_of_run(d),
                     "wall_seconds": d.get("wall_seconds", float("nan")),
                     **{k: v.get(k, "") for k in ("lammps", "python", "numpy", "scipy")},
                     "git_commit": v.get("git_commit", ""), "git_dirty": bool(v.get("git_dirty", False))})
    return rows


# ---------------------------------------------------------------- assembly
def rigidity_of(folder, cache, friction=0.3):
    """The rigidity of an assembled state's final network (granular_wet.rigidity, from the
    state.grains and state.pairs the deck writes), kept in `cache` (a dict from a CSV table:
    about 10 s per state at N = 4000). None for runs of decks that did not write the network."""
    key = str(folder.name) + "@" + str(folder.parent.name)
    if key in cache:
        return cache[key]
    if not (folder / "state.grains").exists():
        return None
    from granular_wet.rigidity import from_dumps

    r = from_dumps(folder / "state.grains", folder / "state.pairs", friction)
    cache[key] = {"key": key, "floppy_nonrattler": r.n_floppy_nonrattler, "rattlers": r.n_rattlers,
                  "volume_floppy": r.volume_floppy, "K_over_Kaff": r.bulk_ratio}
    return cache[key]


def assembly_table(done, rigidity_cache=None):
    rigidity_cache = {} if rigidity_cache is None else rigidity_cache
    rows = []
    for r, folder in done:
        if r.deck != "assemble.in":
            continue
        info = summary_line(folder / "stdout.txt", "ASSEMBLED")
        phi = float(info["phi"])
        rows.append({"stage": r.stage, "N": r.params.get("N"), "seed": r.params.get("seed"),
                     "kappa": r.params.get("kappa", "8400 (deck default)"),
                     "status": info["status"], "steps": int(info["steps"]), "time": float(info["time"]),
                     "phi": phi, "e": 1 / phi - 1, "z_c": float(info["z_c"]), "z_d": float(info["z_d"]),
                     "clusters": int(float(info["clusters"])), "maxF_over_F0": float(info["maxF/F0"]),
                     "wall_s": json.loads((folder / "done.json").read_text())["wall_seconds"]})
        rig = rigidity_of(folder, rigidity_cache, float(r.params.get("mu", 0.3)))
        if rig:
            rows[-1].update({k: rig[k] for k in ("floppy_nonrattler", "rattlers", "volume_floppy", "K_over_Kaff")})
    return rows


# ---------------------------------------------------------------- compression
def curve_of(run):
    """Which compression curve a compress.in run belongs to: the pieces of one chain (stages
    load_N / unload_N, seeds_..., dry_...) make one curve; sub-cycles and drying are their own."""
    stage = run.stage
    if re.fullmatch(r"(seeds_)?(load|unload)_\d+", stage) or stage in ("cycle", "cycle_seeds"):
        return "primary"
    if stage.startswith("dry_") or stage == "cycle_dry":
        return "dry"
    if stage.startswith("subcycle"):
        return f"sub-cycle from {run.params.get('Pmax', run.params.get('reload_from'))}"
    if stage.startswith("drying"):
        return f"drying at {run.params.get('Pmax', run.params.get('dry_at'))}"
    return stage


def _seed(run):
    while run is not None:
        if "seed" in run.params:
            return run.params["seed"]
        run = run.after
    return None


def compression_levels(done):
    """Every level of every compress.in run but the shear preparations, one row each, with the
    curve it belongs to and its place along it (run order in the campaign file, then level)."""
    rows = []
    for index, (r, folder) in enumerate(done):
        if r.deck != "compress.in" or r.params.get("single") == "yes":
            continue
        lv = read_levels(folder / "state.levels")
        curve = curve_of(r)
        # the round-1 plugin's coordination compute counted every contact as bridged, so the
        # packings without liquid archived with it say 1: there it is 0
        dry_run = str(r.params.get("Pstar")) == "inf"
        no_liquid = dry_run | np.isin(lv["phase"], ["dry", "unload_dry"])
        for k in ("bridged_with_contacts", "bridged_proportion"):
            lv[k] = np.where(no_liquid, 0.0, lv[k])
        for k in range(len(lv["Pstar"])):
            rows.append({"curve": curve, "seed": _seed(r), "stage": r.stage, "run": r.label,
                         "liquid": "dry" if dry_run else "wet",
                         "order": index * 1000 + k,
                         **{c: (lv[c][k] if c in ("phase", "status") else float(lv[c][k])) for c in lv},
                         "steps": int(lv["steps"][k]),
                         # the contact stress the level ended at, in units of its target P: rows
                         # Nc + T + d of compute granular/wet/stress (= Ne + T + cap)
                         "stress": float(lv["sNc"][k] + lv["sT"][k] + lv["sd"][k])})
    return rows


def lambda_fits(levels, pmin=LAMBDA_RANGE[0], pmax=LAMBDA_RANGE[1]):
    """lambda on the loading branch of each curve and seed, over the levels in [pmin, pmax]."""
    from granular_wet.fits import fit_compression_index, steep_branch

    out = []
    for (curve, seed), rows in _curves(levels):
        rows = [r for r in rows if r["phase"] == "load"]
        p = np.array([r["Pstar"] for r in rows])
        e = np.array([r["e"] for r in rows])
        sel = (p >= pmin * 0.999) & (p <= pmax * 1.001)
        if sel.sum() < 3:
            continue
        f = fit_compression_index(p, e, pmin=pmin * 0.999, pmax=pmax * 1.001)
        out.append({"curve": curve, "seed": seed, "liquid": rows[0]["liquid"],
                    "pmin": float(p[sel].min()), "pmax": float(p[sel].max()),
                    "n_levels": f["n"], "lambda": f["lambda"], "lambda_err": f["lambda_err"], "e1": f["e1"],
                    "e1_err": f["e1_err"],
                    "capped_levels": int(sum(r["status"] != "ok" for r, inside in zip(rows, sel) if inside))})
    # the linear part of the steep branch, by the criterion of fits.steep_branch
    for (curve, seed), rows in _curves(levels):
        rows = [r for r in rows if r["phase"] == "load"]
        if len(rows) < 3:
            continue
        sel = steep_branch([r["Pstar"] for r in rows], [r["e"] for r in rows], STEEP_FRACTION)
        if sel.sum() < 3:
            continue
        win = [r for r, inside in zip(rows, sel) if inside]
        f = fit_compression_index([r["Pstar"] for r in win], [r["e"] for r in win])
        covers = win[0]["Pstar"] <= 1.0 + 1e-9 and win[-1]["Pstar"] >= 1.0 - 1e-9
        out.append({"curve": f"{curve} (steep branch)", "seed": seed, "liquid": win[0]["liquid"],
                    "pmin": win[0]["Pstar"], "pmax": win[-1]["Pstar"], "n_levels": f["n"],
                    "lambda": f["lambda"], "lambda_err": f["lambda_err"],
                    "e1": f["e1"] if covers else float("nan"), "e1_err": f["e1_err"] if covers else float("nan"),
                    "capped_levels": int(sum(r["status"] != "ok" for r in win))})
    # the fixed range may miss the steep part of a curve (a collapse below P* = 1): the steepest
    # run of STEEPEST_WINDOW consecutive loading levels, wherever it lies, is reported too, and
    # the steepest among the runs whose levels all reached equilibrium
    for (curve, seed), rows in _curves(levels):
        rows = [r for r in rows if r["phase"] == "load"]
        best = {}
        for k in range(len(rows) - STEEPEST_WINDOW + 1):
            win = rows[k:k + STEEPEST_WINDOW]
            f = fit_compression_index([r["Pstar"] for r in win], [r["e"] for r in win])
            kinds = ["steepest"] + (["steepest in equilibrium"] if all(r["status"] == "ok" for r in win) else [])
            for kind in kinds:
                if kind not in best or f["lambda"] > best[kind][0]["lambda"]:
                    best[kind] = (f, win)
        for kind, (f, win) in best.items():
            # e at P* = 1 only where the window covers it: an extrapolated line means nothing
            covers = win[0]["Pstar"] <= 1.0 + 1e-9 and win[-1]["Pstar"] >= 1.0 - 1e-9
            out.append({"curve": f"{curve} ({kind}; {STEEPEST_WINDOW} levels)", "seed": seed,
                        "liquid": win[0]["liquid"], "pmin": win[0]["Pstar"], "pmax": win[-1]["Pstar"],
                        "n_levels": f["n"], "lambda": f["lambda"], "lambda_err": f["lambda_err"],
                        "e1": f["e1"] if covers else float("nan"), "e1_err": f["e1_err"] if covers else float("nan"),
                        "capped_levels": int(sum(r["status"] != "ok" for r in win))})
    wet = [f for f in out if f["curve"] == "primary"]
    if len(wet) > 1:    # the scatter between samples
        lam = np.array([f["lambda"] for f in wet])
        out.append({"curve": "primary (mean of seeds)", "seed": "", "liquid": "wet", "pmin": pmin, "pmax": pmax,
                    "n_levels": "", "lambda": float(lam.mean()), "lambda_err": float(lam.std(ddof=1) / np.sqrt(len(lam))),
                    "e1": float(np.mean([f["e1"] for f in wet])),
                    "e1_err": float(np.std([f["e1"] for f in wet], ddof=1) / np.sqrt(len(wet))), "capped_levels": ""})
    return out


# ---------------------------------------------------------------- shear
def shear_rows(done, stages=SHEAR_STAGES):
    rows = []
    for r, chain in shear_points(done, stages):
        row = {"stage": r.stage, **summarize_shear([f for _, f in chain])}
        row["Pstar"] = _pstar_key(row["Pstar"])
        if not math.isfinite(row["Pstar"]):
            # no liquid, no bridge: the plugins of the archived runs wrote a bridged fraction
            # of 1 for dry contacts (fixed since); it has no meaning here
            for k in ("bridged_with_contacts", "bridged_proportion"):
                row[k] = row[k + "_err"] = float("nan")
        rows.append(row)
    return sorted(rows, key=lambda r: (-r["Pstar"], -r["I"]))


def _fit_with_error_floor(fit, I, y, yerr):
    """``fit`` (fit_mu_of_I or fit_phi_of_I) whose errors are never below those the points' own
    error bars give: with four points and three parameters the residual scale rests on one
    degree of freedom and can shrink the errors below the error of every point."""
    f = fit(I, y, yerr)
    if yerr is not None:
        floor = fit(I, y, yerr, absolute_sigma=True)
        for k in [k for k in f if k.endswith("_err")]:
            f[k] = max(f[k], floor[k])
    return f


def mu_fits(shear):
    """mu*(I) = mu0 + C I^alpha and Phi(I) per P* with at least four inertial numbers. Where the
    exponent ends at its bound the fit has not found a power law: its amplitude and exponent
    are left out (NaN) and ``note`` says so."""
    from granular_wet.fits import fit_mu_of_I, fit_phi_of_I

    out = []
    for p in sorted({r["Pstar"] for r in shear}, reverse=True):
        rows = [r for r in shear if r["Pstar"] == p]
        row = {"Pstar": p, "n_I": len(rows), "I_min": min(r["I"] for r in rows)}
        if len(rows) >= 4:    # three parameters: at least one degree of freedom
            I = np.array([r["I"] for r in rows])

            def err(key):    # weights only where every point has a usable error bar
                e = np.array([r[key + "_err"] for r in rows], dtype=float)
                return e if np.all(np.isfinite(e) & (e > 0)) else None

            fm = _fit_with_error_floor(fit_mu_of_I, I, np.array([r["mu"] for r in rows]), err("mu"))
            fp = _fit_with_error_floor(fit_phi_of_I, I, np.array([r["phi"] for r in rows]), err("phi"))
            row.update({k: fm[k] for k in ("mu0", "mu0_err", "C", "C_err", "alpha", "alpha_err")})
            row.update({"phi0": fp["phi0"], "phi0_err": fp["phi0_err"]})
            notes = []
            if fm["at_bound"]:
                notes.append(f"μ*: α at its bound ({fm['alpha']:.3g}), no power law; C and α left out")
                row.update({k: float("nan") for k in ("C", "C_err", "alpha", "alpha_err")})
            if fp["at_bound"]:
                notes.append(f"Φ: α' at its bound ({fp['alpha']:.3g}), no power law")
            row["note"] = "; ".join(notes)
            row["e0"] = 1 / fp["phi0"] - 1
            row["e0_err"] = fp["phi0_err"] / fp["phi0"] ** 2
        out.append(row)
    return out


def shared_alpha_fit(shear, fits):
    """mu*(I) = mu0_k + C_k I^alpha with one alpha for every P* whose own fit found a power law:
    a cross-check of the per-P* fits, whose residual scale rests on one or two degrees of freedom.
    Writes ``mu0_shared``, ``C_shared`` (and errors) into those rows of ``fits``; returns alpha,
    its error, chi2, dof and the P* left out, or None with fewer than two usable P*."""
    from granular_wet.fits import fit_mu_of_I_shared_alpha

    used = [f for f in fits if "mu0" in f and math.isfinite(f.get("alpha", float("nan")))]
    left_out = [f["Pstar"] for f in fits if "mu0" in f and f not in used]
    if len(used) < 2:
        return None
    sets = {}
    for f in used:
        rows = [r for r in shear if r["Pstar"] == f["Pstar"]]
        e = np.array([r["mu_err"] for r in rows], dtype=float)
        sets[f["Pstar"]] = (np.array([r["I"] for r in rows]), np.array([r["mu"] for r in rows]), e)
    if not all(np.all(np.isfinite(s[2]) & (s[2] > 0)) for s in sets.values()):
        sets = {k: s[:2] for k, s in sets.items()}
    fit = fit_mu_of_I_shared_alpha(sets)
    floor = fit_mu_of_I_shared_alpha(sets, absolute_sigma=True) if len(next(iter(sets.values()))) == 3 else fit
    for k, f in enumerate(used):
        f["mu0_shared"], f["C_shared"] = float(fit["mu0"][k]), float(fit["C"][k])
        f["mu0_shared_err"] = float(max(fit["mu0_err"][k], floor["mu0_err"][k]))
        f["C_shared_err"] = float(max(fit["C_err"][k], floor["C_err"][k]))
    return {"alpha": fit["alpha"], "alpha_err": max(fit["alpha_err"], floor["alpha_err"]),
            "chi2": fit["chi2"], "dof": fit["dof"], "n_sets": len(used), "left_out": left_out,
            "at_bound": fit["at_bound"]}


def _contact_friction(row):
    """The friction of the non-capillary stress, (sigma12 - sigma12^cap) / (sigma22 - sigma22^cap):
    what the effective-pressure picture takes to be the dry friction. With it,
    mu* = (1 + beta) mu_contact + sigma12^cap / sigma22 holds exactly, and the prediction
    (1 + beta) mu0^inf errs by the capillary shear stress and by mu_contact - mu_dry. Errors
    propagated as if the four means were independent."""
    num = row["sxy"] - row["sxycap"]
    den = row["syy"] - row["syycap"]
    val = num / den
    err = abs(val) * math.hypot(math.hypot(row["sxy_err"], row["sxycap_err"]) / abs(num),
                                math.hypot(row["syy_err"], row["syycap_err"]) / abs(den))
    return {"mu_contact": val, "mu_contact_err": err,
            "mu_cap": row["sxycap"] / row["syy"], "mu_cap_err": row["sxycap_err"] / abs(row["syy"])}


def chain_ages(chain):
    """The ``.ages`` of a shear point ([(run, folder)] of its pieces, see ``shear_points``) as one:
    (table, born_before, its strain S, the strain of its first age snapshot). The pieces'
    lifetimes add up (each piece bins the pairs that ended during it, by their age since the
    shear began); the ages of the existing pairs are the last piece's, from the last half of it.
    None if a piece has no ``.ages`` file."""
    files = [f / "state.ages" for _, f in chain]
    if not all(f.exists() for f in files):
        return None
    parts = [read_ages(f) for f in files]
    strain = sum(_strain(r) for r, _ in chain)
    d, before = parts[-1][0].copy(), parts[-1][1]
    if len(parts) > 1:
        if any(b is None for _, b in parts):
            raise ValueError(f"{files[0].parent}: a piece of a restart chain without the pre-shear counts")
        d[:, 1:3] = sum(t[:, 1:3] for t, _ in parts)
        before = dict(before)
        for key in ("bridges_broken", "contacts_ended"):
            before[key] = sum(b[key] for _, b in parts)
    return d, before, strain, strain - _strain(chain[-1][0]) / 2


def _peak(counts):
    """The bin a decay fit starts from: the histogram's peak, and at least the second bin."""
    return max(int(np.argmax(counts)), 1)


def _hump_start(counts, start):
    """For the older files, whose histograms also hold the pairs born before the shear: the
    first significant rise of the 3-bin running mean after `start` (above its lowest value so
    far by a tenth of it plus 4 Poisson standard deviations). Returns the bin after that lowest
    point, where the fit must end; counts.size if there is no such rise."""
    smooth = np.convolve(counts, np.ones(3) / 3, mode="same")
    low, at = np.inf, counts.size - 1
    for j in range(start + 1, counts.size - 1):
        if smooth[j] < low:
            low, at = smooth[j], j
        elif smooth[j] > 1.1 * low + 4 * np.sqrt(max(low, 1.0) / 3):
            return at + 1
    return counts.size


def _decay_fit(centres, counts, start, stop, exposure=None, snapshot_mean=False):
    """Poisson fit of exp(-t/tau) to the bins [start, stop) of a histogram (without its overflow
    bin). Returns (tau, tau_err, fitted from, fitted to, why): NaN and the reason in ``why`` if
    there is nothing to fit, otherwise ``why`` is empty.

    ``snapshot_mean``: the counts are a mean over snapshots of the pairs that exist (the ages).
    Snapshots closer than the pairs' lifetimes count the same pairs again, so the mean's scatter
    between bins (the residual scale of the fit) understates tau's error by up to the square
    root of the number of snapshots. The error is then not allowed below the pure Poisson error
    of one snapshot: exact when the snapshots are fully correlated, an upper bound otherwise."""
    nan = (float("nan"),) * 4
    c = counts[start:stop]
    if not c.any():
        return (*nan, "none in the window")
    if stop - start < 4 or (c > 0).sum() < 4:
        return (*nan, "under 4 non-empty bins")
    from granular_wet.fits import fit_exponential_decay
    fit = lambda absolute: fit_exponential_decay(  # noqa: E731
        centres[start:stop], c, exposure=None if exposure is None else exposure[start:stop],
        absolute_sigma=absolute)
    try:
        f = fit(False)
        if snapshot_mean:
            f["tau_err"] = max(f["tau_err"], fit(True)["tau_err"])
    except (ValueError, RuntimeError, OverflowError, FloatingPointError) as e:
        return (*nan, f"fit failed ({type(e).__name__})")
    lo, hi = float(centres[start]), float(centres[stop - 1])
    # no decay inside the window (flat or rising counts): a tau far beyond it means nothing
    if not (math.isfinite(f["tau_err"]) and f["tau"] < 10 * (hi - lo)):
        return (*nan, f"no decay over {lo:.2g}–{hi:.2g}")
    return f["tau"], f["tau_err"], lo, hi, ""


def lifetimes(done, stages=SHEAR_STAGES + tuple(RERUN_STAGES)):
    """Exponential decay times (strain units) per shear run, from its ``.ages`` file
    (compute granular/wet/lifetimes and granular/wet/ages of shear.in):

    * lifetimes of broken bridges and ended contacts: a pair born at a steady rate during a
      shear of strain S is seen to end with a lifetime t only if it was born before S - t, so
      the fit weights each bin by its exposure S - t (``fit_exponential_decay``);
    * ages of the bridges and contacts that exist (snapshots in the last half, S/2 <= s <= S,
      of pairs born during the shear, all younger than S/2 within the histogram's range): the
      survival function of the lifetimes, exp(-t/tau) for exponential ones, without exposure.
      In a restart chain (``chain_ages``) S is the whole chain's strain and the snapshots are
      those of the last piece.

    The last bin holds every lifetime or age beyond the range and is left out. Files of the
    older decks count the pairs born before the shear in the histograms, where they make a
    second hump at long lifetimes: there both fits stop at the lowest point before the contacts'
    hump (the same preparation puts the pre-shear bridges there too; ``pre_shear``)."""
    out = []
    for r, chain in shear_points(done, stages):
        joined = chain_ages(chain)
        if joined is None:
            continue
        d, before, strain, first_snapshot = joined
        centres = d[:-1, 0]
        width = centres[1] - centres[0] if centres.size > 1 else 0.0
        row = {"stage": r.stage, "Pstar": _pstar_key(r.params["Pstar"]), "I": float(r.params["I"]),
               "strain": strain, "pre_shear": "in the histograms" if before is None else "apart"}
        # a lifetime t is only seen if t < S: the exposure S - t must stay positive
        seen = int(np.searchsorted(centres + width / 2, strain * (1 - 1e-9), side="right"))
        stop = min(centres.size, seen)
        if before is None:    # the pre-shear pairs' hump, in the contacts where it shows best
            contacts = d[:-1, 2]
            stop = min(stop, _hump_start(contacts, _peak(contacts)))
        starts = {}
        for k, what in ((1, "bridge"), (2, "contact")):
            counts = d[:-1, k]
            row[f"n_{what}"] = int(d[:, k].sum())
            row[f"beyond_{what}"] = int(d[-1, k])
            starts[what] = _peak(counts)
            tau, err, lo, hi, why = _decay_fit(centres, counts, starts[what], stop, exposure=strain - centres)
            row.update({f"tau_{what}": tau, f"tau_{what}_err": err, f"fit_{what}": why or _window(lo, hi, tau)})
            if before is not None:
                row[f"born_before_{what}"] = int(before["bridges_broken" if k == 1 else "contacts_ended"])
        if before is not None and d.shape[1] >= 5:
            # ages above S/2 cannot be reached at the first snapshots (taken from S/2 on):
            # under-counted. The ages start where the lifetimes' fit does: below it the lifetimes
            # are not exponential, and neither is their survival curve.
            young = int(np.searchsorted(centres + width / 2, first_snapshot * (1 + 1e-9), side="right"))
            for k, what, life in ((3, "bridge_age", "bridge"), (4, "contact_age", "contact")):
                tau, err, lo, hi, why = _decay_fit(centres, d[:-1, k], starts[life], min(young, centres.size),
                                              snapshot_mean=True)
                row.update({f"tau_{what}": tau, f"tau_{what}_err": err, f"fit_{what}": why or _window(lo, hi, tau)})
        out.append(row)
    # one row per point: a rerun's (with the ages, pre-shear pairs apart) over the older run's
    best = {}
    for row in out:
        key = (row["Pstar"], row["I"])
        if key not in best or row["stage"] in RERUN_STAGES:
            best[key] = row
    return sorted(best.values(), key=lambda r: (-r["Pstar"], -r["I"]))


def rerun_check(done, shear):
    """Each rerun (RERUN_STAGES) against the archived run of its point: the difference of the
    steady means in units of their combined error, z = (rerun - archived) / hypot(err, err).
    The runs start from the same state but part at round-off and sample the steady state
    independently, so z should scatter as a unit normal if the error bars are right."""
    out = []
    for r, folder in done:
        if r.deck != "shear.in" or r.stage not in RERUN_STAGES:
            continue
        again = summarize_shear(folder)
        p, I = _pstar_key(r.params["Pstar"]), float(r.params["I"])
        old = next((s for s in shear if s["stage"] == RERUN_STAGES[r.stage] and s["Pstar"] == p
                    and abs(s["I"] - I) <= 1e-9 * I), None)
        if old is None:
            continue
        row = {"stage": r.stage, "Pstar": p, "I": I}
        for q in RERUN_QUANTITIES:
            if not math.isfinite(p) and q in ("z_d", "beta"):
                continue    # nil in the dry material
            row[q] = old[q]
            row[q + "_rerun"] = again[q]
            comb = math.hypot(old[q + "_err"], again[q + "_err"])
            row["z_" + q] = (again[q] - old[q]) / comb if comb > 0 else float("nan")
        out.append(row)
    return sorted(out, key=lambda r: (-r["Pstar"], -r["I"]))


def build(archive=None, out=None, docs=None, figures=None, campaign_file=CAMPAIGN, cost_reference=None):
    """Tables, figures and the document of a campaign's archive; by default in the campaign
    file's folder (tables/, report.md, figures/), with that folder's notes.md. `cost_reference`:
    another campaign file whose finished runs estimate the cost of the stages not run yet (round
    1 for round 2)."""
    study = Path(campaign_file).resolve().parent
    out = Path(out) if out is not None else study / "tables"
    docs = Path(docs) if docs is not None else study / "report.md"
    figures = Path(figures) if figures is not None else study / "figures"
    from granular_wet.fits import b_bracket, effective_pressure_prediction, fit_mohr_coulomb

    reference = None
    if cost_reference is not None:
        ref_settings, ref_runs = campaign.load(cost_reference)
        reference = (ref_settings["name"], finished_runs(ref_settings, ref_runs)[0])
    settings, runs = campaign.load(campaign_file)
    if archive is not None:
        for r in runs:
            r.archive = Path(archive) / r.stage / r.folder.name
    done, incomplete = finished_runs(settings, runs)
    out, figures = Path(out), Path(figures)
    out.mkdir(parents=True, exist_ok=True)
    figures.mkdir(parents=True, exist_ok=True)
    tables, figs = {}, {}

    cache_file = out / "rigidity.csv"
    cache = {}
    if cache_file.exists():
        import csv

        with open(cache_file, newline="") as fh:
            for row in csv.DictReader(fh):
                cache[row["key"]] = {**row, "floppy_nonrattler": int(row["floppy_nonrattler"]),
                                     "rattlers": int(row["rattlers"]), "volume_floppy": row["volume_floppy"] == "True",
                                     "K_over_Kaff": float(row["K_over_Kaff"])}
    asm = assembly_table(done, cache)
    if cache:
        write_table(cache_file, list(cache.values()))
    levels = compression_levels(done)
    lam = lambda_fits(levels)
    shear = shear_rows(done)
    fits = mu_fits(shear)
    shared = shared_alpha_fit(shear, fits)
    sens = shear_rows(done, stages=SENSITIVITY_STAGES)
    # the reference points: the campaign's own defaults at the P* and I of the variations
    varied = {(r["Pstar"], round(r["I"], 9)) for r in sens}
    ref = [dict(r, case="reference (the campaign's defaults), N 4000, seed 1") for r in shear
           if (r["Pstar"], round(r["I"], 9)) in varied]
    for r in sens:
        if r["stage"] in ("shear_n1000", "shear_size"):
            r["case"] = f"N = {r.get('N', 1000)}"
        elif r["stage"] == "shear_seeds":
            r["case"] = f"seed {r.get('seed')}"
        else:
            r["case"] = ", ".join(f"{k} {r[k]}" for k in ("law", "hysteresis", "kappa", "V") if k in r and r[k] != "")
    ages = lifetimes(done)
    reruns = rerun_check(done, shear)
    runs_table = provenance(done)
    for name, rows in (("runs", runs_table), ("assembly", asm), ("compression_levels", levels), ("lambda", lam), ("shear", shear),
                       ("mu_of_I_fits", fits), ("sensitivity", ref + sens), ("lifetimes", ages),
                       ("reruns", reruns)):
        if rows:
            tables[name] = write_table(out / f"{name}.csv", rows)
    if levels:
        figs["compression"] = figure_compression(levels, figures / "repro_compression")
        figs["coordination"] = figure_primary_coordination(levels, figures / "repro_compression_coordination")
    if shear:
        figs["shear"] = figure_shear(shear, figures / "repro_shear", fits)
    mu0_inf = next((f for f in fits if not math.isfinite(f["Pstar"]) and "mu0" in f), None)
    mohr = None
    fitted = [f for f in fits if "mu0" in f]
    if sum(1 for f in fitted if f["Pstar"] >= 1) >= 3:
        mohr = fit_mohr_coulomb(np.array([f["Pstar"] for f in fitted]), np.array([f["mu0"] for f in fitted]),
                                pmin=1.0, mu0_err=np.array([f["mu0_err"] for f in fitted]))
    mohr_shared = None
    if shared is not None and sum(1 for f in fitted if "mu0_shared" in f and f["Pstar"] >= 1) >= 3:
        with_shared = [f for f in fitted if "mu0_shared" in f]
        mohr_shared = fit_mohr_coulomb(np.array([f["Pstar"] for f in with_shared]),
                                       np.array([f["mu0_shared"] for f in with_shared]), pmin=1.0,
                                       mu0_err=np.array([f["mu0_shared_err"] for f in with_shared]))
    if fitted:
        from granular_wet.figures import figure_mu0_vs_inverse_pstar

        beta_slow, cap_slow = {}, {}
        for p in {r["Pstar"] for r in shear if math.isfinite(r["Pstar"])}:
            slow = min((r for r in shear if r["Pstar"] == p), key=lambda r: r["I"])
            beta_slow[p] = slow["beta"]
            cap_slow[p] = _contact_friction(slow)["mu_cap"]
        figs["mu0"] = figure_mu0_vs_inverse_pstar(
            {f["Pstar"]: (f["mu0"], f["mu0_err"]) for f in fitted}, figures / "repro_mu0",
            mu0_inf=mu0_inf["mu0"] if mu0_inf else None, beta=beta_slow, mohr_coulomb=mohr,
            capillary_shear=cap_slow)
    if any(math.isfinite(r["Pstar"]) for r in shear):
        figs["stress_parts"] = figure_stress_parts(shear, figures / "repro_stress_parts")
    profiles = figure_velocity_profiles(done, figures / "repro_velocity_profiles")
    if profiles is not None:
        figs["profiles"] = profiles
    primary = [r for r in levels if r["curve"] == "primary" and r["seed"] == 1]
    e0 = {f["Pstar"]: (f["e0"], f["e0_err"]) for f in fitted if "e0" in f}
    if primary and any(math.isfinite(p) for p in e0):
        from granular_wet.figures import figure_e0_vs_eiso

        iso = {c: np.array([r[c] for r in primary]) for c in ("Pstar", "e")}
        iso["phase"] = np.array([r["phase"] for r in primary])
        iso["status"] = np.array([r["status"] for r in primary])
        figs["e0_eiso"] = figure_e0_vs_eiso(e0, iso, figures / "repro_e0_eiso")
    slowest_p1 = [r for r in shear if r["Pstar"] == 1]
    if slowest_p1 and any(a["Pstar"] == 1 for a in ages):
        from granular_wet.figures import figure_lifetimes

        point = min((a for a in ages if a["Pstar"] == 1), key=lambda a: a["I"])
        chain = next(c for r, c in shear_points(done, (point["stage"],))
                     if _pstar_key(r.params["Pstar"]) == 1 and float(r.params["I"]) == point["I"])
        # no model line: the decay times (fitted from the peak, without the last bin) are in the table
        figs["lifetimes"] = figure_lifetimes(chain_ages(chain)[0],
                                             figures / "repro_lifetimes",
                                             title=f"P* = 1, I = {point['I']:g} (last bin: all lifetimes ≥ 1.96)")

    # per P*: the slowest shear point's beta, its effective-pressure prediction and the b bracket
    beta_rows = []
    for p in sorted({r["Pstar"] for r in shear if math.isfinite(r["Pstar"])}, reverse=True):
        slow = min((r for r in shear if r["Pstar"] == p), key=lambda r: r["I"])
        lo, hi = b_bracket(slow["z_c"], slow["z_c"] + slow["z_d"], slow["phi"])
        # b = -sigma22^cap a^2 / F0 = (-sigma22^cap / P) P*: from the capillary stress itself,
        # so that a servo that held sigma22 away from P does not move it
        rel_phi = slow["phi_err"] / slow["phi"]
        row = {"Pstar": p, "I": slow["I"], "beta": slow["beta"], "beta_err": slow["beta_err"],
               "b": -slow["syycap"] * p, "b_err": slow["syycap_err"] * p,
               "b_low": lo, "b_low_err": lo * math.hypot(slow["z_c_err"] / slow["z_c"], rel_phi),
               "b_high": hi, "b_high_err": hi * math.hypot(math.hypot(slow["z_c_err"], slow["z_d_err"])
                                                           / (slow["z_c"] + slow["z_d"]), rel_phi)}
        if mu0_inf is not None:
            pred, err = effective_pressure_prediction(mu0_inf["mu0"], slow["beta"], mu0_inf["mu0_err"], slow["beta_err"])
            row.update({"mu0_predicted": pred, "mu0_predicted_err": err})
            cap = _contact_friction(slow)
            row.update({"mu0_predicted_cap": pred + cap["mu_cap"],
                        "mu0_predicted_cap_err": math.hypot(err, cap["mu_cap_err"])})
        fit = next((f for f in fitted if f["Pstar"] == p), None)
        if fit:
            row.update({"mu0": fit["mu0"], "mu0_err": fit["mu0_err"]})
        row.update(_contact_friction(slow))
        dry = next((r for r in shear if not math.isfinite(r["Pstar"]) and abs(r["I"] - slow["I"]) < 1e-9 * slow["I"]),
                   None)
        if dry is not None:
            row.update({"mu_dry": dry["mu"], "mu_dry_err": dry["mu_err"]})
        beta_rows.append(row)
    if beta_rows:
        tables["beta"] = write_table(out / "beta.csv", beta_rows)

    text = _document(settings, runs, done, incomplete, asm, levels, lam, shear, fits, sens, ref, ages, beta_rows,
                     mu0_inf, mohr, figs, docs, study / "notes.md", out, figures, runs_table, shared, mohr_shared,
                     reruns, reference,
                     with_open_questions=Path(campaign_file).resolve() == Path(CAMPAIGN).resolve())
    Path(docs).write_text(text)
    return {"tables": tables, "figures": figs, "docs": Path(docs)}


def main(argv=None):
    p = argparse.ArgumentParser(prog="studies/reproduction/reproduction.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--campaign", type=Path, default=CAMPAIGN, help="campaign file (default: %(default)s)")
    p.add_argument("--archive", type=Path, help="archive folder (default: the campaign file's)")
    p.add_argument("--out", type=Path, help="tables folder (default: tables/ beside the campaign file)")
    p.add_argument("--docs", type=Path, help="document to write (default: report.md beside the campaign file)")
    p.add_argument("--figures", type=Path, help="figures folder (default: figures/ beside the campaign file)")
    p.add_argument("--cost-reference", type=Path, default=None,
                   help="campaign file whose finished runs estimate the cost of what has not run")
    a = p.parse_args(argv)
    try:
        res = build(a.archive, a.out, a.docs, a.figures, a.campaign, a.cost_reference)
    except (ValueError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    for name, path in res["tables"].items():
        print(f"table  {name}: {path}")
    for name, path in res["figures"].items():
        print(f"figure {name}: {path}")
    print(f"docs: {res['docs']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
