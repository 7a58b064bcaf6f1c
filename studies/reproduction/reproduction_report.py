"""The reproduction study's report: the Markdown document of the tables, fits and figures
(report.md), and the cost of the stages not run yet."""

import json
import math
from pathlib import Path

import numpy as np

from granular_wet.results import continues

from reproduction_common import (
    LAMBDA_RANGE, NOT_RUN_REASON, PUBLISHED_SHEAR_I, REPO, RERUN_QUANTITIES, RERUN_STAGES,
    SHEAR_STAGES, STEEPEST_WINDOW, STEEP_FRACTION, _curves, _fmt, _pstar_key, _pstar_label, _strain,
)


OPEN_QUESTIONS = REPO / "studies" / "open_questions" / "report.md"


def open_questions_section(report=OPEN_QUESTIONS):
    """The section on the options beyond the model: the body of the open-questions study's own
    report (studies/open_questions/open_questions.py writes it), its headings one level down."""
    t = ["## Beyond the reference model: its open questions", "",
         "The options of the pair style that Than et al. (2017) do not have, used on the questions "
         "they leave open: so far viscous bridges (the tangential dashpot is in the pair style, no "
         "study uses it yet; rolling resistance and a conserved liquid volume are not in it yet). "
         "From `studies/open_questions/report.md`.", ""]
    if not report.exists():
        return t + ["Not run yet.", ""]
    body = report.read_text().splitlines()
    first = next((k for k, line in enumerate(body) if line.startswith("## ")), len(body))
    return t + [("#" + line if line.startswith("## ") else line) for line in body[first:]] + [""]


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


# ---------------------------------------------------------------- the document
def _walls(done):
    """stage -> the wall seconds of its finished runs, each per grain and times 4000 (the cost
    of a run scales with N; the campaign's runs are N = 4000 unless stated)."""
    walls = {}
    for r, f in done:
        seconds = json.loads((f / "done.json").read_text())["wall_seconds"]
        walls.setdefault(r.stage, []).append(seconds * 4000 / float(r.params.get("N", 4000)))
    return walls


def _n_scale(run):
    """The factor N/4000 of `run`, and its note in the cost's source."""
    scale = float(run.params.get("N", 4000)) / 4000
    return scale, (" × N/4000" if scale != 1 else "")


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
    scale, note = _n_scale(run)
    if run.stage in walls:
        return np.mean(walls[run.stage]) / 60 * scale, "the finished runs of this stage, per grain (roughly)" + note
    if like in walls:
        return np.mean(walls[like]) / 60 * scale, f"the runs of `{like}`, which it repeats, per grain" + note
    if reference and run.stage in reference[1] and run.deck != "shear.in":
        return (np.mean(reference[1][run.stage]) / 60 * scale,
                f"the runs of this stage in `{reference[0]}`, with its protocol" + note)
    if rate and run.deck == "shear.in":
        slowest, per_strain, source = rate
        minutes = per_strain * slowest / float(run.params["I"]) * _strain(run) * scale
        return minutes, (f"strain {_strain(run):g} at the {per_strain:.1f} min per unit strain of the finished "
                         f"I = {slowest:.3g} runs{source}, × {slowest:.3g}/I" + note)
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


def _rel(path, docs):
    try:
        return str(Path(path).resolve().relative_to(Path(docs).resolve().parent))
    except ValueError:
        return str(path)


def _document(settings, runs, done, incomplete, asm, levels, lam, shear, fits, sens, ref, ages, beta_rows,
              mu0_inf, mohr, figs, docs, notes, tables_dir, figures_dir, runs_table=(), shared=None, mohr_shared=None, reruns=(),
              reference=None, with_open_questions=False):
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
    t += ["## Sensitivity, seeds and system size", "",
          "Each variation against the reference run of the campaign's defaults at its P* and I.", ""]
    if ref or sens:
        rows = sorted(ref + sens, key=lambda r: (-_pstar_key(r["Pstar"]), r["I"], not r["case"].startswith("reference")))
        t.append(_table(rows, [("Pstar", "P*"), ("I", "I"), ("case", "case"), (("mu", "mu_err"), "μ*"), (("phi", "phi_err"), "Φ"),
                                     (("z_c", "z_c_err"), "z_c"), (("z_d", "z_d_err"), "z_d"),
                                     (("beta", "beta_err"), "β"), ("unsteady", "still drifting")]))
    else:
        t += ["Not run yet.", ""]
    if with_open_questions:
        t += open_questions_section()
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
