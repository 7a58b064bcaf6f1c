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

The study's own names (its stages, its fixes of older archives, the report's text) live here;
the library (granular_wet) knows nothing of them.
copied into the document. Runs of the campaign file with no archived results are listed as not
run, with the reason given in ``NOT_RUN_REASON``.
"""

import argparse
import json
import math
import re
import sys
from pathlib import Path

import numpy as np

from granular_wet import campaign
from granular_wet.formatting import value_with_error
from granular_wet.protocols import read_ages, read_levels, summary_line
from granular_wet.results import continues, summarize_shear, write_table
from granular_wet.results import shear_points as _shear_points

STUDY = Path(__file__).resolve().parent
REPO = STUDY.parents[1]
CAMPAIGN = STUDY / "campaign.toml"

# a fixed range of the loading curve e(ln P*) for lambda, kept beside the steep-branch window
LAMBDA_RANGE = (1.0, 1e3)
# the steep branch: the levels around the steepest segment whose slope is at least this
# fraction of the steepest (fits.steep_branch)
STEEP_FRACTION = 0.5
# and the number of consecutive loading levels over which its steepest part is looked for
STEEPEST_WINDOW = 4
SHEAR_STAGES = ("shear_fast", "shear_mid", "shear_slow", "shear_vslow", "shear_xslow")
# the shear stages that vary one thing against the reference points
SENSITIVITY_STAGES = ("sensitivity", "shear_n1000", "shear_seeds", "shear_size")
# reruns of archived shear points with the current shear.in (stage -> the stage it repeats):
# their ages and lifetimes replace the older runs' in the lifetimes table, and each pair of
# runs, independent trajectories of one steady state, checks the error bars
RERUN_STAGES = {"shear_ages_fast": "shear_fast", "shear_ages_mid": "shear_mid", "shear_ages_slow": "shear_slow"}
# the published study: I from 1e-4 in factors of sqrt(10), and 0.562 at the top
PUBLISHED_SHEAR_I = (0.562,) + tuple(10.0 ** (k / 2) for k in range(-1, -9, -1))
NOT_RUN_REASON = ("not reached within the compute budget of the sessions so far (one or two runs "
                  "at a time, one core each, in the campaign file's order); `campaign run` "
                  "resumes with them")


def _fmt(v, err=None, digits=4):
    return value_with_error(v, err, digits)


def _pstar_key(p):
    return math.inf if str(p) == "inf" else float(p)


def _pstar_label(p):
    return "∞" if not math.isfinite(p) else f"{p:g}"


def _check(run, folder):
    """Raise if the outputs a report needs from this run are missing or unreadable."""
    if run.deck == "assemble.in":
        if "ASSEMBLED" not in (folder / "stdout.txt").read_text():
            raise ValueError("no ASSEMBLED line in stdout.txt")
    elif run.deck == "compress.in":
        read_levels(folder / "state.levels")
    elif run.deck == "shear.in":
        if "SHEARED" not in (folder / "stdout.txt").read_text():
            raise ValueError("no SHEARED line in stdout.txt")
        summarize_shear(folder)
    json.loads((folder / "done.json").read_text())["wall_seconds"]


def shear_points(done, stages=SHEAR_STAGES):
    """``results.shear_points`` of the report's shear stages."""
    return _shear_points(done, stages)


def _strain(run):
    return float(run.params.get("strain", 2.0))    # 2: shear.in's default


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


def _curves(levels):
    keys = sorted({(r["curve"], r["seed"]) for r in levels}, key=lambda c: (c[0] != "primary", c[0], c[1]))
    return [(c, sorted((r for r in levels if (r["curve"], r["seed"]) == c), key=lambda r: r["order"]))
            for c in keys]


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


def figure_compression(levels, path):
    from granular_wet.figures import _plt, _save

    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    capped_label = "level at the step cap (not in equilibrium)"
    reached_label = "the same level at the contact stress it reached"
    for (curve, seed), rows in _curves(levels):
        lp = np.log10([r["Pstar"] for r in rows])
        e = np.array([r["e"] for r in rows])
        capped = np.array([r["status"] != "ok" for r in rows])
        if curve in ("primary", "dry"):
            ax = axes[0]
            ax.plot(lp, e, "o-" if curve == "primary" else "s--", ms=3, label=f"{curve}, seed {seed}")
            if curve == "primary" and seed == 1:
                axes[1].plot(lp, e, "-", color="0.7", lw=1, label="primary, seed 1")
        else:
            ax = axes[1]
            ax.plot(lp, e, "o-", ms=3, label=curve)
        if capped.any():
            ax.plot(lp[capped], e[capped], "kx", ms=6, label=capped_label)
            capped_label = None
            # where a capped level really was: its contact stress, short of the target
            reached = np.array([r.get("stress", float("nan")) for r in rows])[capped]
            ok = np.isfinite(reached) & (reached > 0)
            if ok.any():
                lr = lp[capped][ok] + np.log10(reached[ok])
                ax.plot(lr, e[capped][ok], "k+", ms=5, label=reached_label)
                for a, b, y in zip(lp[capped][ok], lr, e[capped][ok]):
                    ax.plot([a, b], [y, y], "-", color="0.5", lw=0.6)
                reached_label = None
    for ax, title in zip(axes, ["primary cycles (wet, each seed) and the dry curve",
                                "unload/reload sub-cycles and drying (seed 1)"]):
        ax.set_xlabel(r"$\log_{10} P^*$")
        ax.set_ylabel("void ratio e")
        ax.set_title(title, fontsize=10)
        if ax.lines:
            ax.legend(fontsize=7)
    return _save(fig, path)


def figure_primary_coordination(levels, path):
    """The seed-1 primary and dry cycles of the campaign's levels (figures.figure_compression_coordination)."""
    from granular_wet.figures import figure_compression_coordination as draw

    curves = {}
    for (curve, seed), rows in _curves(levels):
        if curve in ("primary", "dry") and seed == 1:
            curves[curve] = {k: np.array([r[k] for r in rows])
                             for k in ("Pstar", "phase", "z_c", "z_d", "bridged_proportion", "status")}
    return draw(curves, path, phases=("load", "unload"))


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


def figure_shear(shear, path, fits=()):
    """mu*, Phi, z_c and z_d, beta against I per P*; the fitted mu*(I) = mu0* + C I^alpha as
    lines (where the fit found a power law); beta on a log axis (it spans two decades). Points
    whose steady-state test failed are crossed."""
    from granular_wet.figures import _log_x, _plt, _save, steady

    plt = _plt()
    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    keys = [("mu", r"$\mu^*$"), ("phi", r"$\Phi$"), ("z_c", r"$z_c$ (filled), $z_d$ (open)"), ("beta", r"$\beta$")]
    pstars = sorted({r["Pstar"] for r in shear}, reverse=True)
    colours = {p: f"C{k % 10}" for k, p in enumerate(pstars)}    # one colour per P* in every panel
    for ax, (key, label) in zip(axes.flat, keys):
        for p in pstars:
            if key == "beta" and not math.isfinite(p):
                continue    # no liquid: beta = 0 has no place on a log axis
            rows = sorted((r for r in shear if r["Pstar"] == p), key=lambda r: r["I"])
            I = [r["I"] for r in rows]
            ax.errorbar(I, [r[key] for r in rows], yerr=[r[key + "_err"] for r in rows],
                        fmt="o" if key == "mu" else "o-", ms=4, capsize=2, color=colours[p],
                        label=f"$P^*$ = {_pstar_label(p)}")
            colour = colours[p]
            off = [r for r in rows if not steady(r)]    # crossed: the steady-state test failed
            if off:
                ax.plot([r["I"] for r in off], [r[key] for r in off], "x", color="k", ms=7, zorder=4)
            if key == "z_c":
                ax.errorbar(I, [r["z_d"] for r in rows], yerr=[r["z_d_err"] for r in rows], fmt="o--",
                            mfc="none", color=colour, ms=4, capsize=2)
            if key == "mu":
                fit = next((f for f in fits if f["Pstar"] == p and math.isfinite(f.get("alpha", float("nan")))), None)
                if fit is not None:
                    x = np.geomspace(min(I), max(I), 60)
                    ax.plot(x, fit["mu0"] + fit["C"] * x ** fit["alpha"], "-", lw=1, color=colour)
                else:
                    ax.plot(I, [r[key] for r in rows], ":", lw=1, color=colour)
        _log_x(ax)
        ax.set_xlabel("inertial number $I$")
        ax.set_ylabel(label)
    axes[1, 1].set_yscale("log")
    if any(not steady(r) for r in shear):
        axes[0, 0].plot([], [], "x", color="k", label="×: still drifting (not steady)")
    axes[0, 0].legend(fontsize=7)
    axes[0, 0].set_title(r"lines: fits $\mu_0^* + C I^\alpha$ (dotted: no power law)", fontsize=9)
    return _save(fig, path)


def figure_stress_parts(shear, path):
    """The parts of sigma_22 and of the shear stress (both decompositions) at the
    smallest I of each wet P*."""
    from granular_wet.figures import _plt, _save

    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    wet = sorted({r["Pstar"] for r in shear if math.isfinite(r["Pstar"])})
    rows = [min((r for r in shear if r["Pstar"] == p), key=lambda r: r["I"]) for p in wet]
    x = np.log10(wet)
    parts = (("Nc", r"$\sigma^{N,c}$"), ("T", r"$\sigma^T$"), ("d", r"$\sigma^d$"),
             ("Ne", r"$\sigma^{Ne}$"), ("cap", r"$\sigma^{cap}$"))
    for ax, comp, ylabel in ((axes[0], "syy", r"$\sigma_{22}$ part / P"),
                             (axes[1], "sxy", r"$-\sigma_{12}$ part / P")):
        for key, label in parts:
            ax.errorbar(x, [r[comp + key] for r in rows], yerr=[r[comp + key + "_err"] for r in rows],
                        fmt="o-", ms=4, capsize=2, label=label)
        ax.axhline(0, color="gray", lw=0.5)
        ax.set_xlabel(r"$\log_{10} P^*$ (smallest I of each)")
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7)
    return _save(fig, path)


def _mean_profile(folders):
    """(y / L_y, (v_x - mean) / jump) of a shear run's velocity profile (its folder, or its
    pieces' folders), averaged over the last half."""
    from granular_wet.results import late_velocity_profiles

    y, late, jump = late_velocity_profiles(folders)
    vx = late.mean(axis=0)
    return y, (vx - vx.mean()) / jump


def figure_velocity_profiles(done, path, stages=SHEAR_STAGES):
    """Mean velocity profiles: the smallest I of each P* (left) and every I at the smallest P*
    (right), against the linear profile of homogeneous shear."""
    from granular_wet.figures import _plt, _save

    runs = {}
    for r, chain in shear_points(done, stages):
        folders = [f for _, f in chain]
        if all(any((f / n).exists() for n in ("state.profile", "state.profile.gz")) for f in folders):
            runs[(_pstar_key(r.params["Pstar"]), float(r.params["I"]))] = folders
    if not runs:
        return None
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    pstars = sorted({p for p, _ in runs}, reverse=True)
    lowest = min(pstars)
    for p in pstars:
        I = min(i for q, i in runs if q == p)
        y, v = _mean_profile(runs[(p, I)])
        axes[0].plot(y, v, "o-", ms=3, label=f"P* = {_pstar_label(p)}, I = {I:g}")
    for I in sorted((i for q, i in runs if q == lowest), reverse=True):
        y, v = _mean_profile(runs[(lowest, I)])
        axes[1].plot(y, v, "o-", ms=3, label=f"I = {I:g}")
    for ax, title in ((axes[0], "smallest I of each P*"), (axes[1], f"P* = {_pstar_label(lowest)}")):
        ax.plot([0, 1], [-0.5, 0.5], "k--", lw=0.8, label="homogeneous shear")
        ax.set_xlabel(r"$y / L_y$")
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=7)
    axes[0].set_ylabel(r"$(v_x - \langle v_x \rangle) / (\dot\gamma L_y)$")
    return _save(fig, path)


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


RERUN_QUANTITIES = ("mu", "phi", "z_c", "z_d", "beta")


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


def rerun_summary(rows):
    """Per quantity: the number of pairs, mean z^2 (1 for right error bars; its own error is
    about sqrt(2/n)) and the largest |z|."""
    out = []
    for q in RERUN_QUANTITIES:
        z = np.array([r["z_" + q] for r in rows if math.isfinite(r.get("z_" + q, float("nan")))])
        if z.size:
            out.append({"quantity": q, "n": int(z.size), "mean_z2": float(np.mean(z ** 2)),
                        "mean_z2_err": float(math.sqrt(2.0 / z.size)), "max_abs_z": float(np.max(np.abs(z)))})
    return out


def _window(lo, hi, tau=float("nan")):
    if not math.isfinite(lo):
        return ""
    # a decay time longer than the window reaches is an extrapolation of a gentle slope
    return f"{lo:.2g}–{hi:.2g}" + (" (τ beyond it)" if tau > hi - lo else "")


# ---------------------------------------------------------------- the document
def _walls(done):
    """stage -> the wall seconds of its finished runs."""
    walls = {}
    for r, f in done:
        walls.setdefault(r.stage, []).append(json.loads((f / "done.json").read_text())["wall_seconds"])
    return walls


def _shear_minutes_per_strain(done):
    """(I, wall minutes per unit strain on one core) of the slowest shear rate that has finished
    runs, or None: the cost of a slower rate scales as 1/I."""
    runs = [(r, json.loads((f / "done.json").read_text())) for r, f in done
            if r.deck == "shear.in" and (r.stage in SHEAR_STAGES or continues(r))]
    if not runs:
        return None
    slowest = min(float(r.params["I"]) for r, _ in runs)
    return slowest, np.mean([d["wall_seconds"] / 60 / _strain(r) for r, d in runs
                             if abs(float(r.params["I"]) / slowest - 1) < 0.02])


def _stage_cost(run, walls, rate, reference=None):
    """(minutes per run on one core, where the estimate comes from) for `run`'s stage: the
    stage's finished runs (`walls`: stage -> wall seconds), those of the stage a rerun repeats,
    those of the same stage in the `reference` campaign (name, walls), or for a shear stage the
    per-strain `rate` of ``_shear_minutes_per_strain`` scaled to its I and strain; (None, why)
    when there is nothing to go on."""
    like = RERUN_STAGES.get(run.stage)
    if run.stage in walls:
        return np.mean(walls[run.stage]) / 60, "the finished runs of this stage"
    if like in walls:
        return np.mean(walls[like]) / 60, f"the runs of `{like}`, which it repeats"
    if reference and run.stage in reference[1] and run.deck != "shear.in":
        return (np.mean(reference[1][run.stage]) / 60,
                f"the runs of this stage in `{reference[0]}`, with its protocol")
    if rate and run.deck == "shear.in":
        slowest, per_strain, source = rate
        scale = float(run.params.get("N", 4000)) / 4000
        minutes = per_strain * slowest / float(run.params["I"]) * _strain(run) * scale
        return minutes, (f"strain {_strain(run):g} at the {per_strain:.1f} min per unit strain of the finished "
                         f"I = {slowest:.3g} runs{source}, × {slowest:.3g}/I" + (f" × N/4000" if scale != 1 else ""))
    return None, "no run of this stage has finished yet"


def shear_rates_not_run(campaign_runs, done):
    """Lines for the published study's inertial numbers that no shear stage of the campaign file runs,
    with their cost estimated from the slowest rate that did run (wall time per unit strain
    scales as 1/I)."""
    in_file = {float(r.params["I"]) for r in campaign_runs if r.deck == "shear.in" and r.stage in SHEAR_STAGES}
    finished = [r for r, _ in done if r.deck == "shear.in" and r.stage in SHEAR_STAGES]
    rate = _shear_minutes_per_strain(done)
    if not finished or rate is None:
        return []
    rates = {float(r.params["I"]) for r in finished}
    missing = [I for I in PUBLISHED_SHEAR_I if not any(abs(I / x - 1) < 0.02 for x in in_file | rates)]
    if not missing:
        return []
    slowest, per_strain = rate
    n_p = len({str(r.params["Pstar"]) for r in finished})
    out = ["Inertial numbers of the published study (1e-4 to 0.562) that the campaign file does not run:", ""]
    for I in missing:
        if I > max(rates):
            out.append(f"- I = {I:.3g}: not attempted. At I = 0.316 the start-up transient already blew the "
                       "packing up into a granular gas unless the dilation of L_y was capped (`ymax 0.25`, "
                       "see the notes); a faster rate is further into that regime.")
            continue
        hours = per_strain * slowest / I * 4 / 60
        out.append(f"- I = {I:.3g}: about {hours:.1f} h per run on one core at strain 4 ({n_p} P*: "
                   f"{n_p * hours:.0f} core-hours), from the {per_strain:.1f} min per unit strain of the "
                   f"finished I = {slowest:.3g} runs, × {slowest:.3g}/I; "
                   + ("longer than one ~2 h piece: it needs restart-chained pieces (`shear.in -var continue "
                      "yes`; the stages `shear_xslow*` run I = 0.001 so), not in the campaign file."
                      if hours > 2 else "not in the campaign file."))
    return out + [""]


def _table(rows, cols):
    head = "| " + " | ".join(h for _, h in cols) + " |\n|" + "---|" * len(cols) + "\n"
    body = ""
    for r in rows:
        cells = []
        for key, _ in cols:
            if isinstance(key, tuple):
                cells.append(_fmt(r.get(key[0], float("nan")), r.get(key[1], float("nan"))))
            else:
                v = r.get(key, "")
                cells.append(_pstar_label(v) if key == "Pstar" else (_fmt(v) if isinstance(v, float) else str(v)))
        body += "| " + " | ".join(cells) + " |\n"
    return head + body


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
                     reruns, reference)
    Path(docs).write_text(text)
    return {"tables": tables, "figures": figs, "docs": Path(docs)}


def _rel(path, docs):
    try:
        return str(Path(path).resolve().relative_to(Path(docs).resolve().parent))
    except ValueError:
        return str(path)


def _document(settings, runs, done, incomplete, asm, levels, lam, shear, fits, sens, ref, ages, beta_rows,
              mu0_inf, mohr, figs, docs, notes, tables_dir, figures_dir, runs_table=(), shared=None, mohr_shared=None, reruns=(),
              reference=None):
    n_done = len(done)
    by_commit = {}
    for row in runs_table:
        c = by_commit.setdefault(row["git_commit"][:10] or "–", {"runs": 0, "dirty": 0})
        c["runs"] += 1
        c["dirty"] += row["git_dirty"]
    commits = [f"{c} ({n['runs']} runs" + (f", {n['dirty']} from a work tree with uncommitted changes)"
                                            if n["dirty"] else ")") for c, n in sorted(by_commit.items())]
    versions = sorted({f"LAMMPS {row['lammps']}, Python {row['python']}" for row in runs_table})
    by_law = {}
    for row in runs_table:
        by_law[row["law"]] = by_law.get(row["law"], 0) + 1
    laws = ", ".join(f"{law} ({n} runs)" for law, n in sorted(by_law.items()))
    def rel(p):
        p = Path(p).resolve()
        return p.relative_to(REPO) if p.is_relative_to(REPO) else p

    tables = rel(tables_dir)
    t = [f"# Reproduction campaign `{settings['name']}`: protocols A–C at the reference size", "",
         "Generated by `make reproduction` (`studies/reproduction/reproduction.py`) from the",
         f"archived run outputs in `{rel(settings['archive'])}/` (tables in `{tables}/*.csv`).",
         f"The runs come from `granular_wet campaign run {rel(settings['file'])}`,",
         "which resumes where it stopped and skips every run already archived. Comparison with the published values",
         "is not made here. Error bars: steady-state standard errors with correlated samples",
         "(`granular_wet.stats.steady_mean`) for the shear points, linearised fit errors for the fits,",
         "the scatter over seeds where there are several (the assembly: standard deviation; λ of the",
         "primary curves, `mean of seeds`: standard error of the mean).", "",
         f"**Status:** {n_done} of {len(runs)} runs of the campaign file have results "
         f"(git commits of the runs: {', '.join(commits) or '–'}; {'; '.join(versions) or '–'}).",
         f"Capillary law of the runs: {laws or '–'} (`radius` is the default since round 2; dry runs count "
         "under the law their deck names). Per run: parameters, law, wall time, versions and commit in "
         f"`{tables}/runs.csv`.", ""]
    described = {"compression": "e(P*) of every compression curve (loading, unloading, sub-cycles, dryings, dry)",
                 "coordination": "z_c, z_d and the bridged fraction along the compression cycle",
                 "shear": "μ*(I) and Φ(I) per P*",
                 "stress_parts": "the parts of σ22 and σ12 at the slowest I of each P*",
                 "profiles": "mean velocity profiles (shear localisation)",
                 "mu0": "μ0* against 1/P*, the effective-pressure prediction (also with the capillary shear stress) and the Mohr–Coulomb line",
                 "e0_eiso": "the critical-state e0(P*) against the isotropic loading curve",
                 "lifetimes": "lifetime histograms of bridges and contacts at P* = 1"}
    shown = [f"[{described[k]}]({_rel(v, docs)})" for k, v in figs.items() if k in described]
    if shown:
        t += [f"**Figures** (all regenerated by the same command; PNG and SVG in `{rel(figures_dir)}/`): "
              + "; ".join(shown) + ".", ""]
    if notes.exists():    # hand-written, in the study folder
        t += ["## Observations", "", notes.read_text().strip(), ""]

    t += ["## A. Assembly (N = 4000, Φ0 = 0.3, V0/V* = 0.2, V = 1e-3 a³)", ""]
    if asm:
        t.append(_table(asm, [("stage", "stage"), ("N", "N"), ("seed", "seed"), ("kappa", "κ"),
                              ("status", "status"), ("e", "e"), ("z_c", "z_c"), ("z_d", "z_d"),
                              ("clusters", "clusters"), ("floppy_nonrattler", "floppy modes"),
                              ("volume_floppy", "volume floppy"), ("K_over_Kaff", "K/K_aff"),
                              ("steps", "steps"), ("wall_s", "wall s")]))
        if any("K_over_Kaff" in r for r in asm):
            t.append("Rigidity of the final contact networks (`granular_wet.rigidity`: unit springs, sliding "
                     "contacts keep their normal spring only): the floppy modes other than those of "
                     "rattlers, whether one of them changes the volume, and the bulk modulus over the "
                     "affine one. Runs of decks that did not write the network have no entry.\n")
        for stage in dict.fromkeys(r["stage"] for r in asm):
            big = [r for r in asm if r["N"] == 4000 and r["stage"] == stage]
            if len(big) > 1:
                zc = np.array([r["z_c"] for r in big])
                t.append(f"`{stage}`, over the {len(big)} seeds: z_c = {zc.mean():.3f} ± "
                         f"{zc.std(ddof=1):.3f} (sd), e = {big[0]['e']:.3f} (fixed cell).\n")
    t += ["## B. Isotropic compression", "",
          "Each level sets the stiffness of glass grains at its pressure: κ = (Ẽ/P)^(2/3) with Ẽ = 77 GPa and",
          "the reference grains, i.e. κ = 1.14e5 P*^(−2/3) (the κ of the campaign file is its value at",
          "P* = 1; the `assemble_glass` assemblies are made at that κ). The shear runs use κ = 8400 at",
          "every P*, so their coordinations are not those of the compression levels at the same P*.", ""]
    if levels:
        t += [f"![compression]({_rel(figs['compression'], docs)})", "",
              f"![coordination along the cycle]({_rel(figs['coordination'], docs)})", ""]
        if lam:
            t += [f"Compression index λ = −de/d ln P* (natural log, soil mechanics' λ) on the loading "
                  "branch: over the linear part of the steep branch (regime II; the run of levels around "
                  f"the steepest segment along which every segment's slope is at least {STEEP_FRACTION:g} of "
                  "the steepest, `fits.steep_branch`), over the fixed range of levels with P* in "
                  f"[{LAMBDA_RANGE[0]:g}, {LAMBDA_RANGE[1]:g}] that the run reached, over the steepest "
                  f"{STEEPEST_WINDOW} consecutive loading levels wherever they are, and over the steepest "
                  f"{STEEPEST_WINDOW} that all reached equilibrium (`fit_compression_index`; the error is the "
                  "fit's, from the scatter about the line):", "",
                  _table(lam, [("curve", "curve"), ("liquid", "liquid"), ("seed", "seed"),
                               ("pmin", "from P*"), ("pmax", "to P*"), ("n_levels", "levels"),
                               (("lambda", "lambda_err"), "λ"), (("e1", "e1_err"), "e at P* = 1"),
                               ("capped_levels", "of them at the step cap")])]
        n_capped = sum(r["status"] != "ok" for r in levels)
        t += [f"{n_capped} of {len(levels)} levels ended at the step cap without meeting the equilibrium and",
              "stress tolerances (marked × in the figure; status CAP_HIT in the table): their Φ is not a",
              "quasi-static value at that P*. The figure also places each of them, with +, at the contact",
              "stress it reached (σ/P × P*, joined to its target by a thin line): a packing that yields",
              "while the servo compresses it slowly holds less than the target, and this is where it was.", "",
              f"The levels are in `{tables}/compression_levels.csv` (Φ, e, z_c, z_d, bridged",
              "fraction, stress decomposition, steps, status per level). Their `sT` is 0 to rounding: a",
              "tangential force is normal to the branch vector of two spheres and adds nothing to the trace.", ""]
        for (curve, seed), rows in _curves(levels):
            if seed != 1:
                continue
            t += [f"Levels of `{curve}`, seed 1 (σ/P: the contact stress at the level's end over its "
                  "target; one state per level, so no error bar):", "",
                  _table(rows, [("Pstar", "P*"), ("phase", "phase"), ("phi", "Φ"), ("e", "e"), ("z_c", "z_c"),
                                ("z_d", "z_d"), ("bridged_proportion", "bridged proportion"),
                                ("bridged_with_contacts", "bridged with contacts"), ("stress", "σ/P"),
                                ("steps", "steps"), ("status", "status")])]
    else:
        t += ["No compression cycle has finished yet.", ""]
    t += ["## C. Steady shear (κ = 8400, μ = 0.3, V = 1e-3 a³)", ""]
    if shear:
        t += [f"![shear]({_rel(figs['shear'], docs)})", "",
              _table(shear, [("Pstar", "P*"), ("I", "I"), ("strain", "strain"), (("mu", "mu_err"), "μ*"),
                             (("syy", "syy_err"), "σ22/P"),
                             (("phi", "phi_err"), "Φ"), (("z_c", "z_c_err"), "z_c"), (("z_d", "z_d_err"), "z_d"),
                             (("beta", "beta_err"), "β"), (("band_index", "band_index_err"), "band index"),
                             (("band_index_uniform", "band_index_uniform_sd"), "uniform shear"),
                             (("boundary_rate", "boundary_rate_err"), "rate at y = 0"),
                             ("transient_strain", "transient"), ("unsteady", "still drifting")]),
              f"![parts of the stresses]({_rel(figs['stress_parts'], docs)})" if "stress_parts" in figs else "",
              "",
              f"![velocity profiles]({_rel(figs['profiles'], docs)})" if "profiles" in figs else "",
              "",
              "Velocity profiles (last half of each run), shifted to zero mean and scaled by the velocity",
              "jump γ̇ L_y of the Lees–Edwards cell. A profile flatter than the dashed line carries the rest",
              "of the jump across the periodic boundary y = 0 ≡ L_y: a band there.", "",
              "σ22/P: the normal stress the servo on L_y held, over its target; μ* = −σ12/σ22 and",
              "β = −σ22^cap/σ22 divide by the stress it held, while the row is labelled with the target P*.",
              "Band index: 0.2 for a linear velocity profile, near 1 for a shear band (`shear_band_index`,",
              "20 % window, last half of the run; error from its scatter over the four quarters of that",
              "half; the profiles are in the figure above). Uniform shear: the index that a linear profile",
              "would show with this profile's noise (each bin's error from its four quarter means; mean ±",
              "sd of 200 noisy lines, `uniform_shear_band_index`): only an index well above it means a band.",
              "Rate at y = 0: the shear rate between the two outermost bins, across the periodic boundary",
              "y = 0 ≡ L_y, over the imposed γ̇ (`periodic_boundary_shear_rate`; 1 for uniform shear;",
              "error from the four quarters).",
              "Transient: the strain cut before averaging.",
              "Still drifting: the quantities whose steady-state test (`detect_steady_state`) failed; their means are",
              "averages over a slow drift and the error bars understate it. Stress decompositions",
              "(σ^{Nc}, σ^T, σ^d, σ^{Ne}, σ^cap, xy and yy) are the `sxy*`/`syy*` columns of",
              f"`{tables}/shear.csv`.", ""]
        t += ["### Fits μ*(I) = μ0* + C I^α and Φ(I) per P* (four inertial numbers or more)", "",
              _table(fits, [("Pstar", "P*"), ("n_I", "I values"), ("I_min", "smallest I"),
                            (("mu0", "mu0_err"), "μ0*"), (("C", "C_err"), "C"), (("alpha", "alpha_err"), "α"),
                            (("phi0", "phi0_err"), "Φ0"), (("e0", "e0_err"), "e0"), ("note", "note")]),
              "Weighted by the points' error bars; each error is the larger of the one from the scatter",
              "about the curve (one degree of freedom with four points) and the one from the error bars.", ""]
        if mu0_inf is not None:
            t.append(f"μ0^∞ = {_fmt(mu0_inf['mu0'], mu0_inf['mu0_err'])}.\n")
        if mohr is not None:
            t.append(f"Mohr–Coulomb over P* ≥ 1 and the dry point (1/P* = 0): μ0* = {_fmt(mohr['mu1'], mohr['mu1_err'])} + "
                     f"({_fmt(mohr['c_reduced'], mohr['c_reduced_err'])}) / P*.\n")
        if shared is not None:
            out_ = (f"; left out: P* {', '.join(_pstar_label(p) for p in shared['left_out'])} (own α at its bound)"
                    if shared["left_out"] else "")
            t += [f"#### One exponent for every P*: α = {_fmt(shared['alpha'], shared['alpha_err'])}, "
                  f"χ²/dof = {shared['chi2']:.1f}/{shared['dof']} over {shared['n_sets']} P*{out_}", "",
                  _table([f for f in fits if "mu0_shared" in f],
                         [("Pstar", "P*"), (("mu0", "mu0_err"), "μ0* (own α)"),
                          (("mu0_shared", "mu0_shared_err"), "μ0* (shared α)"),
                          (("C_shared", "C_shared_err"), "C (shared α)")]),
                  "A cross-check: with one α the fits have many degrees of freedom, and μ0* no longer",
                  "trades off against a per-P* exponent. χ²/dof well above 1 means the exponents differ",
                  "between P* beyond the points' error bars. Errors: the larger of the scatter's and the",
                  "error bars' (as above).", ""]
            if mohr_shared is not None:
                t.append(f"Mohr–Coulomb on the shared-α μ0* (P* ≥ 1 and the dry point): μ0* = "
                         f"{_fmt(mohr_shared['mu1'], mohr_shared['mu1_err'])} + "
                         f"({_fmt(mohr_shared['c_reduced'], mohr_shared['c_reduced_err'])}) / P*.\n")
        if "mu0" in figs:
            t += [f"![mu0]({_rel(figs['mu0'], docs)})", ""]
        if beta_rows:
            t += ["### β = −σ22^cap/σ22 at the smallest I of each P*, the effective-pressure prediction",
                  "(1 + β) μ0^∞ (and with the capillary shear stress added, + σ12^cap/σ22) and the bracket",
                  "z_c Φ/π ≤ b ≤ z Φ/π for b = −σ22^cap a²/F0 (β ≈ b/P*)", "",
                  _table(beta_rows, [("Pstar", "P*"), ("I", "I"), (("beta", "beta_err"), "β"),
                                     (("b", "b_err"), "b"), (("b_low", "b_low_err"), "z_c Φ/π"),
                                     (("b_high", "b_high_err"), "z Φ/π"),
                                     (("mu0", "mu0_err"), "μ0* (fit)"),
                                     (("mu0_predicted", "mu0_predicted_err"), "(1 + β) μ0^∞"),
                                     (("mu0_predicted_cap", "mu0_predicted_cap_err"), "+ σ12^cap/σ22")]),
                  "Where the prediction errs: the friction of the non-capillary stress, μ_c = (σ12 − σ12^cap) /",
                  "(σ22 − σ22^cap), against the dry μ* at the same I, and the capillary shear stress σ12^cap/σ22;",
                  "μ* = (1 + β) μ_c + σ12^cap/σ22 holds term by term (errors propagated as independent).", "",
                  _table(beta_rows, [("Pstar", "P*"), ("I", "I"), (("mu_contact", "mu_contact_err"), "μ_c"),
                                     (("mu_dry", "mu_dry_err"), "dry μ* (same I)"),
                                     (("mu_cap", "mu_cap_err"), "σ12^cap/σ22")])]
        if "e0_eiso" in figs:
            t += [f"![e0 against e_iso]({_rel(figs['e0_eiso'], docs)})", "",
                  "e_iso: seed 1's primary loading at glass κ; e0 = 1/Φ0 − 1 from the shear fits at κ 8400.", ""]
        if ages:
            if "lifetimes" in figs:
                t += [f"![lifetimes]({_rel(figs['lifetimes'], docs)})", ""]
            t += ["### Lifetimes and ages (strain units): exponential decay times", "",
                  "Lifetimes of broken bridges and ended contacts (compute granular/wet/lifetimes), fitted",
                  "with the exposure S − t of a shear of strain S (a pair is seen to end with lifetime t only",
                  "if it was born before S − t), from the histogram's peak on (`fit`: the bins used). The last",
                  "bin (lifetimes ≥ 1.96) holds every longer lifetime: its count is `last bin`, and the fits",
                  "leave it out. `pre-shear` says where the pairs born before the shear are: the runs made",
                  "before compute granular/wet/ages existed (every run so far but those marked `apart`) count them",
                  "in the histograms, where they make a second hump at lifetimes of 0.5–2; there both fits stop",
                  "at the lowest point before the contacts' hump. The runs marked `apart` also give the ages of",
                  "the bridges and contacts that exist (mean histogram of snapshots in the last half, ages",
                  "below S/2, fitted from where the lifetimes' fit starts): for a steady population with",
                  "exponential lifetimes the age distribution decays with the same τ. Successive snapshots count",
                  "the same pairs again, so their error bars are at least the Poisson error of one snapshot: an",
                  "upper bound, about twice the scatter of τ in a simulated steady population.",
                  "Both models assume pairs born at a steady rate from the start of the shear, which the",
                  "start-up transient breaks (`lifetimes` in `granular_wet.reproduction`). –: nothing to fit, with",
                  "the reason in the `fit` column (no ages at all in the older files). An error larger than",
                  "its τ means the window does not determine the decay; \"τ beyond it\": τ is longer than",
                  "the fitted window, an extrapolation of its slope.", "",
                  _table(ages, [("Pstar", "P*"), ("I", "I"), (("tau_bridge", "tau_bridge_err"), "τ bridges"),
                                ("fit_bridge", "fit"), ("n_bridge", "bridges broken"), ("beyond_bridge", "last bin"),
                                (("tau_contact", "tau_contact_err"), "τ contacts"), ("fit_contact", "fit"),
                                ("n_contact", "contacts ended"), ("beyond_contact", "last bin"),
                                ("pre_shear", "pre-shear"),
                                (("tau_bridge_age", "tau_bridge_age_err"), "τ bridge ages"),
                                (("tau_contact_age", "tau_contact_age_err"), "τ contact ages"),
                                ("stage", "run")])]
            if any(a["stage"] in RERUN_STAGES for a in ages):
                t += ["`run`: the stage whose run gave the row; the reruns (`shear_ages_*`, below) replace the",
                      "older runs of their points here.", ""]
        if reruns:
            t += ["### Reruns: a second trajectory of the same points", "",
                  "The `shear_ages_*` stages repeat archived points with the current `shear.in` (for the ages",
                  "of the existing pairs). A rerun starts from the prepared state of its P* as recomputed on",
                  "2026-12-17 (Φ within 0.004 of the archived run's start; notes, \"Shear preparation\"), with",
                  "a later plugin and deck (`runs.csv` gives both commits): two independent samples of one steady",
                  "state. z = (rerun − archived) / (combined error bar) then scatters as a unit normal if",
                  "the error bars (`steady_mean`) are right: mean z² near 1 (within about √(2/n)); well above",
                  "1, the error bars are too small.", "",
                  _table(rerun_summary(reruns), [("quantity", "quantity"), ("n", "pairs"),
                                                 (("mean_z2", "mean_z2_err"), "mean z²"), ("max_abs_z", "largest |z|")]),
                  "Each cell: archived / rerun (z).", "",
                  _table([{"Pstar": r["Pstar"], "I": r["I"],
                           **{q: f"{_fmt(r[q])} / {_fmt(r[q + '_rerun'])} ({r['z_' + q]:+.1f})"
                              for q in RERUN_QUANTITIES if q in r}} for r in reruns],
                         [("Pstar", "P*"), ("I", "I"), ("mu", "μ*"), ("phi", "Φ"), ("z_c", "z_c"),
                          ("z_d", "z_d"), ("beta", "β")])]
    else:
        t += ["No shear run has finished yet.", ""]
    t += ["## Sensitivity (P* = 1, I = 0.0316)", ""]
    if ref or sens:
        t.append(_table(ref + sens, [("case", "case"), (("mu", "mu_err"), "μ*"), (("phi", "phi_err"), "Φ"),
                                     (("z_c", "z_c_err"), "z_c"), (("z_d", "z_d_err"), "z_d"),
                                     (("beta", "beta_err"), "β"), ("unsteady", "still drifting")]))
    else:
        t += ["Not run yet.", ""]
    missing = [r for r in runs if not r.complete and not (r.folder / "failed.json").exists()]
    failed = [r for r in runs if not r.complete and (r.folder / "failed.json").exists()]
    t += ["## Not run, and why", ""]
    for r in failed:
        t.append(f"- `{r.label}` FAILED: see `{r.folder / 'log.lammps'}` (it is retried by `campaign run`)")
    for r, why in incomplete:
        t.append(f"- `{r.label}`: results incomplete ({why}); delete its archive folder to rerun it")
    if failed or incomplete:
        t.append("")
    if missing:
        by_stage = {}
        for r in missing:
            by_stage.setdefault(r.stage, []).append(r.folder.name)
        t.append(f"{len(missing)} runs have no results: {NOT_RUN_REASON}.\n")
        walls, ref_walls = _walls(done), _walls(reference[1]) if reference else {}
        rate = _shear_minutes_per_strain(done)
        if rate is not None:
            rate = (*rate, "")
        elif reference and _shear_minutes_per_strain(reference[1]) is not None:
            rate = (*_shear_minutes_per_strain(reference[1]), f" of `{reference[0]}`")
        total = 0.0
        for stage, names in by_stage.items():
            minutes, source = _stage_cost(next(r for r in missing if r.stage == stage), walls, rate,
                                          (reference[0], ref_walls) if reference else None)
            if minutes is None:
                cost = source
            else:
                total += minutes * len(names) / 60
                cost = (f"about {minutes:.0f} min each on one core, {minutes * len(names) / 60:.1f} "
                        f"core-hours (from {source})")
            t.append(f"- `{stage}`: {len(names)} run(s), {cost}: " + ", ".join(f"`{n}`" for n in names))
        t.append("")
        t.append(f"Together about {total:.0f} core-hours for the stages with an estimate.")
        t.append("")
    else:
        t += ["Every run of the campaign file has results.", ""]
    without_ages = [a for a in ages if "tau_bridge_age" not in a]
    if without_ages:
        t += [f"Age distributions of the existing bridges and contacts: {len(without_ages)} of the "
              f"{len(ages)} shear points with lifetimes have only runs made before compute granular/wet/ages existed, so "
              "they have the lifetimes of the pairs that ended but not the ages of those that exist. The "
              "stages `shear_ages_*` rerun them with the current `shear.in` (above, if not run yet).", ""]
    t += shear_rates_not_run(runs, done if done or not reference else reference[1])
    pending = []
    if not lam:
        pending.append("λ and the compression curves: no compression cycle has finished")
    if not any(r["curve"] == "dry" for r in levels):
        pending.append("the dry comparison curve (stages `dry_*`)")
    if not any(r["curve"].startswith(("sub-cycle", "drying")) for r in levels):
        pending.append("unload/reload sub-cycles and drying (stages `subcycle_*`, `drying_*`)")
    if len({r["seed"] for r in levels if r["curve"] == "primary"}) < 3:
        pending.append("the primary cycles of seeds 2 and 3, hence the scatter of λ between samples")
    if not any("mu0" in f for f in fits):
        pending.append("μ0*, C, α, Φ0 per P* (four inertial numbers each, from 0.316 to 0.01), hence μ0^∞, "
                       "the effective-pressure prediction, the Mohr–Coulomb fit and e0(P*) against e_iso(P*)")
    if mohr is None and any("mu0" in f for f in fits):
        pending.append("the Mohr–Coulomb fit (needs μ0* at three P* ≥ 1)")
    if not sens:
        pending.append("the sensitivity checks (law, hysteresis, κ, N = 1000)")
    if pending:
        t += ["Derived results still missing, because their runs have not finished:", ""]
        t += [f"- {x}" for x in pending] + [""]
    return "\n".join(t) + "\n"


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
