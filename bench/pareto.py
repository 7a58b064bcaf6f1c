"""Run time versus error of the shear protocol, from the runs of bench/pareto.toml.

For every run: wall time per unit strain (sum of the LAMMPS loop times / strain) and the
steady-state mu*, Phi and z_c with their correlated-error bars (granular_wet.results). Errors
are differences to a reference run of the same group, with the two error bars combined, so a
systematic error can be told from noise:
  *_dt (wet_dt, dry_dt, wet436_dt, ...)  reference: the smallest dtfrac of the group from the
                   same assembly (seed): the deviation is then a time-step error, not seed scatter
  *_dt_order1      the first-order integrator; reference: the smallest dtfrac of its *_dt group,
                   same seed
  wet_kappa        reference: the stiffest grains (largest kappa, wet_kappa or wet_dt default)
  wet_skin         reference: the default skin (wet_dt at dtfrac 0.02); skin changes only speed
The replicas (wet_replica, dry_replica: the default settings from other assemblies) and the skin
runs give the run-to-run scatter of a single run, printed as the standard deviation over them
and the default run, and drawn as a line: a deviation below it is not a resolved systematic
error.
With several seeds, a second table gives each setting's mean deviation over the seeds and its
standard error (from the seeds' spread; with one seed, that run's combined error bar).
Prints the tables, writes the first as CSV and draws wall time against |error| (PNG and SVG).
"""

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from granular_wet.figures import _plt, _save
from granular_wet.readers import run_footers
from granular_wet.campaign import unpacked
from granular_wet.results import summarize_shear, write_table

QUANTITIES = [("mu", "mu*"), ("phi", "Phi"), ("z_c", "z_c")]
DEFAULTS = {"dtfrac": 0.02, "kappa": 8400.0}


def loop_seconds(folder):
    """Sum of the 'Loop time' of every run in a LAMMPS output."""
    return sum(f.loop_time for f in run_footers((unpacked(folder) / "stdout.txt").read_text()))


def _seed(record, root):
    """The seed of the assembly a run starts from: its own parameter, or its parent run's (the
    folder its restart_in file is in, under root), or '' when neither says."""
    if "seed" in record.get("params", {}):
        return str(record["params"]["seed"])
    start = record.get("restart_in")
    if start:
        parent = Path(root) / Path(start).parent.parent.name / Path(start).parent.name / "done.json"
        if parent.exists():
            return str(json.loads(parent.read_text()).get("params", {}).get("seed", ""))
    return ""


def summarize(root):
    """One dict per finished shear run under root (stage folders of bench/pareto.toml; a run
    folder of the campaign, or its archive with gzipped outputs)."""
    rows = []
    for done in sorted(Path(root).glob("*/*/done.json")):
        folder = done.parent
        stage = folder.parent.name
        record = json.loads(done.read_text())
        if record.get("deck") != "shear.in":
            continue
        r = summarize_shear(unpacked(folder))
        r["stage"] = stage
        r["seed"] = _seed(record, root)
        r["dtfrac"] = float(r.get("dtfrac", DEFAULTS["dtfrac"]))
        r["kappa"] = float(r.get("kappa", DEFAULTS["kappa"]))
        r["skin"] = r.get("skin", "auto")
        r["seconds_per_strain"] = loop_seconds(folder) / r["strain"]
        rows.append(r)
    if not rows:
        raise SystemExit(f"error: no finished shear runs under {root}")
    return rows


def _reference(rows, r):
    def pick(cands, key, fn):
        cands = [c for c in cands if key(c) is not None]
        return fn(cands, key=key) if cands else None

    group = r["stage"].removesuffix("_order1")
    if group.endswith("_dt"):
        return pick([c for c in rows if c["stage"] == group and c.get("seed") == r.get("seed")],
                    lambda c: c["dtfrac"], min)
    default_wet = [c for c in rows if c["stage"] == "wet_dt" and c["dtfrac"] == DEFAULTS["dtfrac"]]
    if r["stage"] == "wet_kappa":
        return pick([c for c in rows if c["stage"] == "wet_kappa"] + default_wet,
                    lambda c: c["kappa"], max)
    if r["stage"] == "wet_skin":
        return default_wet[0] if default_wet else None
    return None    # replicas: reported as scatter, not as deviations


def replica_scatter(rows):
    """{'wet'|'dry': {q: sample standard deviation}} over the default run, its replicas and
    (wet) the skin runs: the skin changes only the order of the force sums, so a skin run is
    another realisation of the same physics from the same start."""
    out = {}
    for kind in ("wet", "dry"):
        group = [r for r in rows if r["stage"] in (f"{kind}_replica", f"{kind}_skin")] + [
            r for r in rows if r["stage"] == f"{kind}_dt" and r["dtfrac"] == DEFAULTS["dtfrac"]]
        if len(group) >= 2:
            out[kind] = {q: float(np.std([r[q] for r in group], ddof=1)) for q, _ in QUANTITIES}
            out[kind]["n"] = len(group)
    return out


def add_errors(rows):
    for r in rows:
        ref = _reference(rows, r)
        r["reference"] = f"{ref['stage']}/{ref['run']}" if ref else ""
        unreferenced = ref is None and r["stage"].removesuffix("_order1").endswith("_dt")
        for q, _ in QUANTITIES:
            if unreferenced:    # a time step whose seed has no run of its group: no deviation
                r[q + "_dev"], r[q + "_dev_err"] = float("nan"), float("nan")
            elif ref is None or ref is r:    # the reference itself, or a replica
                r[q + "_dev"], r[q + "_dev_err"] = 0.0, r[q + "_err"]
            else:
                r[q + "_dev"] = r[q] - ref[q]
                r[q + "_dev_err"] = math.hypot(r[q + "_err"], ref[q + "_err"])
    return rows


def over_seeds(rows):
    """One row per (stage, dtfrac) of the time-step groups that are not their reference: the
    number of seeds, and per quantity the mean deviation over them with its standard error (the
    seeds' spread over sqrt(n); one seed: its combined error bar)."""
    groups = {}
    for r in rows:
        if (r["stage"].removesuffix("_order1").endswith("_dt") and r["reference"]
                and r["reference"] != f"{r['stage']}/{r['run']}"):
            groups.setdefault((r["stage"], r["dtfrac"]), []).append(r)
    out = []
    for (stage, dtfrac), g in sorted(groups.items()):
        g = [r for r in g if not math.isnan(r["mu_dev"])]
        if not g:
            continue
        row = {"stage": stage, "dtfrac": dtfrac, "seeds": len(g),
               "seconds_per_strain": float(np.mean([r["seconds_per_strain"] for r in g]))}
        for q, _ in QUANTITIES:
            devs = np.array([r[q + "_dev"] for r in g])
            # the seeds' spread over sqrt(n), but not below what the runs' own error bars give
            # (two or three seeds make a spread with one or two degrees of freedom)
            own = math.sqrt(sum(r[q + "_dev_err"] ** 2 for r in g)) / devs.size
            row[q + "_dev"] = float(devs.mean())
            row[q + "_dev_err"] = (max(float(devs.std(ddof=1) / math.sqrt(devs.size)), own)
                                   if devs.size > 1 else own)
        out.append(row)
    return out


def print_over_seeds(rows, out=sys.stdout):
    head = f"{'group':13s} {'dtfrac':>7s} {'seeds':>5s} {'s/strain':>9s}"
    for _, name in QUANTITIES:
        head += f" {'d' + name:>17s}"
    print(head, file=out)
    for r in rows:
        line = f"{r['stage']:13s} {r['dtfrac']:7.3f} {r['seeds']:5d} {r['seconds_per_strain']:9.1f}"
        for q, _ in QUANTITIES:
            line += f" {r[q + '_dev']:+9.4f}±{r[q + '_dev_err']:.4f}"
        print(line, file=out)


def print_table(rows, out=sys.stdout):
    head = f"{'group':13s} {'seed':>5s} {'dtfrac':>7s} {'kappa':>7s} {'skin':>5s} {'s/strain':>9s}"
    for _, name in QUANTITIES:
        head += f" {name:>17s} {'d' + name:>17s}"
    print(head + "  steady", file=out)
    for r in rows:
        line = (f"{r['stage']:13s} {str(r.get('seed', '')):>5s} {r['dtfrac']:7.3f} {r['kappa']:7.0f} {str(r['skin']):>5s} "
                f"{r['seconds_per_strain']:9.1f}")
        for q, _ in QUANTITIES:
            line += (f" {r[q]:9.4f}±{r[q + '_err']:.4f} {r[q + '_dev']:+9.4f}±{r[q + '_dev_err']:.4f}")
        print(line + f"  {'yes' if r['steady'] else 'NO'}", file=out)


def print_scatter(scatter, out=sys.stdout):
    for kind, sc in scatter.items():
        print(f"run-to-run scatter at the defaults, {kind} ({sc['n']} runs): " +
              ", ".join(f"{name} {sc[q]:.4f}" for q, name in QUANTITIES), file=out)


def figure_pareto(rows, path, scatter=None):
    """Wall time per unit strain against |deviation| of mu*, Phi, z_c, one panel each."""
    plt = _plt()

    style = {"wet_dt": ("o", "C0", "wet, dt"), "dry_dt": ("s", "C1", "dry, dt"),
             "wet_dt_order1": ("o", "C4", "wet, dt, time_order 1"),
             "dry_dt_order1": ("s", "C5", "dry, dt, time_order 1"),
             "wet436_dt": ("v", "C6", "wet P* 0.436, dt"),
             "wet_kappa": ("^", "C2", "wet, kappa"), "wet_skin": ("D", "C3", "wet, skin")}
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    for ax, (q, name) in zip(axes, QUANTITIES):
        for stage, (m, c, label) in style.items():
            pts = [r for r in rows if r["stage"] == stage and r["reference"] != f"{stage}/{r['run']}"]
            if not pts:
                continue
            y = np.array([max(abs(p[q + "_dev"]), 1e-5) for p in pts])
            err = np.array([p[q + "_dev_err"] for p in pts])
            ax.errorbar([p["seconds_per_strain"] for p in pts], y,
                        yerr=[np.minimum(err, 0.9 * y), err], fmt=m, color=c, label=label,
                        capsize=3, ls="none")
            for p in pts:
                tag = {"wet_dt": f"{p['dtfrac']:g}", "dry_dt": f"{p['dtfrac']:g}", "wet436_dt": f"{p['dtfrac']:g}",
                       "wet_dt_order1": f"{p['dtfrac']:g}", "dry_dt_order1": f"{p['dtfrac']:g}",
                       "wet_kappa": f"{p['kappa']:g}", "wet_skin": f"{p['skin']}"}[stage]
                ax.annotate(tag, (p["seconds_per_strain"], abs(p[q + "_dev"])), fontsize=7,
                            xytext=(3, 3), textcoords="offset points")
        for kind, ls in (("wet", "--"), ("dry", ":")):
            if scatter and kind in scatter:
                ax.axhline(scatter[kind][q], color="gray", ls=ls, lw=1,
                           label=f"run-to-run scatter, {kind}")
        ax.set_xscale("log")
        ax.set_yscale("log")    # kappa (a change of the material) dwarfs the numerical errors
        ax.set_xlabel("wall time per unit strain [s]")
        ax.set_ylabel(f"|{name} - reference|")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    inertial = ", ".join(sorted({f"{float(r['I']):g}" for r in rows}))
    strain = max(float(r["strain"]) for r in rows)
    fig.suptitle(f"shear at I = {inertial}, strain {strain:.0f}: run time against deviation from "
                 "the reference (labels: dtfrac, kappa, skin; lower error bars clipped on the log "
                 "axis)", fontsize=10)
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    return _save(fig, path)    # PNG + SVG, as every figure of granular_wet.figures


def main(argv=None):
    p = argparse.ArgumentParser(prog="python bench/pareto.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runs", type=Path, help="the campaign folder (runs/pareto)")
    p.add_argument("--csv", type=Path, help="write the table here")
    p.add_argument("--figure", type=Path, help="write the figure here (PNG and SVG)")
    a = p.parse_args(argv)
    rows = add_errors(summarize(a.runs))
    scatter = replica_scatter(rows)
    print_table([r for r in rows if not r["stage"].endswith("_replica")])
    print_scatter(scatter)
    seeds = over_seeds(rows)
    if any(r["seeds"] > 1 for r in seeds):
        print("\nmean deviation over the seeds:")
        print_over_seeds(seeds)
    if a.csv:
        keys = ["stage", "run", "seed", "dtfrac", "kappa", "skin", "strain", "seconds_per_strain", "steady",
                "reference"] + [k for q, _ in QUANTITIES for k in (q, q + "_err", q + "_dev", q + "_dev_err")]
        write_table(a.csv, rows, keys)
        print(f"wrote {a.csv}")
    if a.figure:
        print(f"wrote {figure_pareto(rows, a.figure, scatter)}")


if __name__ == "__main__":
    main()
