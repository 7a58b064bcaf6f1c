"""Throughput of granular/wet against stock LAMMPS granular styles, and of its feature variants.

Runs bench/throughput.in for each style on the same dense sheared packing, in interleaved
repeats (so that machine noise hits every style alike), and prints particle-steps per second
(median of the repeats, with min and max) and the ratios to the stock styles measured in the
same run. Packings: random ones written once by bench/packing.in into build/bench/ (default), or
the fcc lattice of the deck (--packing fcc). Variants:
  dry, wet, frictionless, undamped   granular/wet with features on or off
  dry_order1, wet_order1             dry and wet with time_order 1 (the cost of the second order)
  dry_pair, wet_pair                 dry and wet with kernel pair (the law one pair at a time
                                     instead of a vectorised block of contacts)
  tally                              dry plus the stress tallies on every step
  ledger                             wet plus the energy ledger (compute granular/wet/energy)
  rolling                            dry plus rolling and twisting resistance (rolling 0.1 0.3
                                     twisting marshall)
  generic                            dry with the plugin built without -march=native
                                     (build/generic, made by 'make bench')
  granular, hertz                    pair granular (hertz/material + mindlin_rescale/force) and
                                     gran/hertz/history with the same stiffness, friction, dt
--ranks 1 2 adds the parallel efficiency t(1 rank) / (k t(k ranks)) of each style.
"""

import argparse
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

from granular_wet.readers import run_footers
from granular_wet.results import write_table
from granular_wet.session import lmp_command, plugin_env, wheel_lmp

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
STYLES = ["dry", "wet", "frictionless", "undamped", "tally", "ledger", "generic", "granular", "hertz",
          "dry_order1", "wet_order1", "dry_pair", "wet_pair", "viscous", "tangential", "rolling"]
LABELS = {
    "dry": "granular/wet dry (Hertz-Mindlin, damped)",
    "wet": "granular/wet wet (V = 1e-3 a^3, P* = 1)",
    "frictionless": "granular/wet dry, friction 0",
    "undamped": "granular/wet dry, damping 0",
    "tally": "granular/wet dry + stress tallies every step",
    "ledger": "granular/wet wet + energy ledger (compute granular/wet/energy)",
    "generic": "granular/wet dry, generic x86-64 build",
    "granular": "pair granular hertz/material + mindlin_rescale/force",
    "hertz": "gran/hertz/history",
    "dry_order1": "granular/wet dry, time_order 1 (first-order damping and spring)",
    "wet_order1": "granular/wet wet, time_order 1",
    "dry_pair": "granular/wet dry, kernel pair (law one pair at a time)",
    "wet_pair": "granular/wet wet, kernel pair",
    "viscous": "granular/wet wet + viscous bridges (viscosity 0.01, h_min 1e-3 a)",
    "tangential": "granular/wet dry + tangential dashpot (tangential_damping 0.5)",
    "rolling": "granular/wet dry + rolling and twisting resistance (rolling 0.1 0.3 twisting marshall)",
}


def plugin_dir(style):
    return REPO / "build" / ("generic" if style == "generic" else "")


def packing_file(natoms, out_dir):
    """Random dense packing of natoms grains, made once with bench/packing.in."""
    path = out_dir / f"packing_{natoms}.data"
    if not path.exists():
        out_dir.mkdir(parents=True, exist_ok=True)
        print(f"  making the random packing of {natoms} grains ({path})", file=sys.stderr, flush=True)
        cmd = lmp_command(HERE / "packing.in", {"N": natoms, "out": path})
        subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=out_dir)
    return path


def deck_variables(style, data, steps, warmup, n_fcc=10):
    """The variables of bench/throughput.in for one benchmark style."""
    deck_style = {"tally": "dry", "generic": "dry", "ledger": "wet", "dry_order1": "dry",
                  "wet_order1": "wet", "dry_pair": "dry", "wet_pair": "wet"}.get(style, style)
    return {"style": deck_style, "packing": "fcc" if data == "fcc" else "data", "data": data,
            "n": n_fcc, "steps": steps, "warmup": warmup,
            "tally": "yes" if style == "tally" else "no",
            "ledger": "yes" if style == "ledger" else "no",
            "time_order": "1" if style.endswith("_order1") else "2",
            "kernel": "pair" if style.endswith("_pair") else "block"}


def run(style, data, ranks, steps, warmup, n_fcc=10, plugin=None):
    """One run; returns particle-steps/s of the timed run, neighbours/atom, natoms, z_c, z_d.
    plugin: the folder to load granularwetplugin.so from (default: that of the style)."""
    cmd = lmp_command(HERE / "throughput.in", deck_variables(style, data, steps, warmup, n_fcc),
                      nprocs=ranks, executable=wheel_lmp())
    proc = subprocess.run(cmd, capture_output=True, text=True, env=plugin_env(plugin or plugin_dir(style)))
    if proc.returncode != 0:
        tail = (proc.stdout + proc.stderr).strip().splitlines()[-5:]
        raise RuntimeError(f"{style} on {ranks} rank(s) failed:\n  " + "\n  ".join(tail))
    out = proc.stdout
    last = run_footers(out)[-1]
    t, nsteps, natoms = last.loop_time, last.nsteps, last.natoms
    neigh = float(re.findall(r"Ave neighs/atom = ([0-9.]+)", out)[-1])
    zc = zd = float("nan")
    thermo = re.findall(r"^\s*\d+\s+([0-9.eE+-]+)\s+([0-9.eE+-]+)\s*$", out, re.M)
    if thermo and style not in ("granular", "hertz"):
        zc, zd = map(float, thermo[-1])
    return natoms * nsteps / t, neigh, natoms, zc, zd


def main(argv=None):
    p = argparse.ArgumentParser(prog="python bench/throughput.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--packing", choices=["random", "fcc"], default="random")
    p.add_argument("--natoms", type=int, nargs="+", default=[4000],
                   help="grains of the random packings (default 4000); fcc uses --n")
    p.add_argument("--n", type=int, default=10, help="fcc cells per side (N = 4 n^3; default 10)")
    p.add_argument("--steps", type=int, default=2000, help="timed steps per run")
    p.add_argument("--warmup", type=int, default=300, help="untimed steps before")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--ranks", type=int, nargs="+", default=[1])
    p.add_argument("--styles", nargs="+", default=STYLES, choices=STYLES)
    p.add_argument("--data-dir", type=Path, default=REPO / "build" / "bench",
                   help="where the random packings are cached")
    p.add_argument("--csv", type=Path, help="also write the table to this CSV file")
    a = p.parse_args(argv)
    if "generic" in a.styles and not (plugin_dir("generic") / "granularwetplugin.so").exists():
        p.error("style 'generic' needs build/generic/granularwetplugin.so: run 'make bench' "
                "(or cmake -S . -B build/generic -DGRANULAR_WET_NATIVE=OFF)")

    if a.packing == "fcc":
        cases = [("fcc", "fcc")]
    else:
        cases = [(str(n), packing_file(n, a.data_dir)) for n in a.natoms]
    rates, info = {}, {}
    t0 = time.time()
    total = a.repeats * len(cases) * len(a.ranks) * len(a.styles)
    done = 0
    for r in range(a.repeats):
        for case, data in cases:
            for k in a.ranks:
                for s in a.styles:
                    rate, neigh, natoms, zc, zd = run(s, data, k, a.steps, a.warmup, a.n)
                    rates.setdefault((case, k, s), []).append(rate)
                    info[(case, k, s)] = (neigh, natoms, zc, zd)
                    done += 1
                    eta = (time.time() - t0) / done * (total - done)
                    print(f"  [{done}/{total}, ETA {eta:.0f} s] repeat {r + 1} N={natoms} "
                          f"ranks={k} {s:12s} {rate / 1e6:6.2f} M particle-steps/s",
                          file=sys.stderr, flush=True)

    med = {key: statistics.median(v) for key, v in rates.items()}
    rows = []
    for case, _ in cases:
        for k in a.ranks:
            natoms = info[(case, k, a.styles[0])][1]
            print(f"\nN = {natoms} ({a.packing}), {a.steps} steps, {k} rank(s), median of {a.repeats}")
            print(f"{'style':48s} {'M p-steps/s':>11s} {'min':>6s} {'max':>6s} {'neigh':>6s} "
                  f"{'z_c':>5s} {'z_d':>5s} {'vs dry':>6s} {'vs granular':>11s} {'vs hertz':>8s} "
                  f"{'par.eff':>7s}")
            for s in a.styles:
                key = (case, k, s)
                ref = lambda name: med.get((case, k, name), float("nan"))
                one = med.get((case, 1, s))
                eff = med[key] / (k * one) if one else float("nan")
                neigh, _, zc, zd = info[key]
                row = {"packing": a.packing, "natoms": natoms, "ranks": k, "style": s,
                       "label": LABELS[s], "median_particle_steps_per_s": med[key],
                       "min": min(rates[key]), "max": max(rates[key]), "repeats": a.repeats,
                       "steps": a.steps, "neighbours_per_atom": neigh, "z_c": zc, "z_d": zd,
                       "ratio_vs_dry": med[key] / ref("dry"),
                       "ratio_vs_pair_granular": med[key] / ref("granular"),
                       "ratio_vs_gran_hertz_history": med[key] / ref("hertz"),
                       "parallel_efficiency": eff}
                rows.append(row)
                print(f"{LABELS[s]:48s} {med[key] / 1e6:11.2f} {row['min'] / 1e6:6.2f} "
                      f"{row['max'] / 1e6:6.2f} {neigh:6.1f} {zc:5.2f} {zd:5.2f} "
                      f"{row['ratio_vs_dry']:6.2f} {row['ratio_vs_pair_granular']:11.2f} "
                      f"{row['ratio_vs_gran_hertz_history']:8.2f} {eff:7.2f}")
    if a.csv:
        write_table(a.csv, rows)
        print(f"\nwrote {a.csv}")


if __name__ == "__main__":
    main()
