"""Single-rank throughput of granular/wet against stock LAMMPS granular styles.

Runs bench/throughput.in for each style on the same dense sheared fcc packing, in interleaved
repeats (so machine noise hits every style alike), and prints particle-steps per second (median
of the repeats) and the ratios to the stock styles measured in the same run.
"""

import argparse
import csv
import os
import re
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
LMP = Path(sys.prefix) / "bin" / "lmp"
STYLES = ["dry", "wet", "frictionless", "undamped", "granular", "hertz"]
LABELS = {
    "dry": "granular/wet dry (Hertz-Mindlin, damped)",
    "wet": "granular/wet wet (V = 1e-3 a^3, P* = 1)",
    "frictionless": "granular/wet dry, friction 0",
    "undamped": "granular/wet dry, damping 0",
    "granular": "pair granular hertz/material + mindlin_rescale/force",
    "hertz": "gran/hertz/history",
}


def run(style, n, steps, warmup):
    cmd = [str(LMP), "-in", str(HERE / "throughput.in"), "-log", "none", "-var", "style", style,
           "-var", "n", str(n), "-var", "steps", str(steps), "-var", "warmup", str(warmup)]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, check=True).stdout
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on 1 procs for (\d+) steps with (\d+) atoms", out)
    t, nsteps, natoms = loops[-1]
    neigh = re.findall(r"Ave neighs/atom = ([0-9.]+)", out)[-1]
    return int(natoms) * int(nsteps) / float(t), float(neigh), int(natoms)


def main(argv=None):
    p = argparse.ArgumentParser(prog="python bench/throughput.py", description=__doc__)
    p.add_argument("--n", type=int, default=10, help="fcc cells per side (N = 4 n^3; default 10)")
    p.add_argument("--steps", type=int, default=2000, help="timed steps per run")
    p.add_argument("--warmup", type=int, default=300, help="untimed steps before")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--styles", nargs="+", default=STYLES, choices=STYLES)
    p.add_argument("--csv", type=Path, help="also write the table to this CSV file")
    a = p.parse_args(argv)

    rates = {s: [] for s in a.styles}
    info = {}
    for r in range(a.repeats):
        for s in a.styles:
            rate, neigh, natoms = run(s, a.n, a.steps, a.warmup)
            rates[s].append(rate)
            info[s] = (neigh, natoms)
            print(f"  repeat {r + 1}/{a.repeats} {s:13s} {rate / 1e6:6.2f} M particle-steps/s",
                  file=sys.stderr, flush=True)
    med = {s: statistics.median(v) for s, v in rates.items()}
    rows = []
    print(f"\nN = {info[a.styles[0]][1]}, {a.steps} steps, 1 rank, median of {a.repeats}")
    print(f"{'style':55s} {'M p-steps/s':>11s} {'min':>6s} {'max':>6s} {'neigh/atom':>10s}"
          f" {'vs granular':>11s} {'vs hertz':>9s}")
    for s in a.styles:
        vs_g = med[s] / med["granular"] if "granular" in med else float("nan")
        vs_h = med[s] / med["hertz"] if "hertz" in med else float("nan")
        rows.append([s, LABELS[s], med[s], min(rates[s]), max(rates[s]), info[s][0], vs_g, vs_h])
        print(f"{LABELS[s]:55s} {med[s] / 1e6:11.2f} {min(rates[s]) / 1e6:6.2f} "
              f"{max(rates[s]) / 1e6:6.2f} {info[s][0]:10.1f} {vs_g:11.2f} {vs_h:9.2f}")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["style", "label", "median_particle_steps_per_s", "min", "max",
                        "neighbours_per_atom", "ratio_vs_pair_granular", "ratio_vs_gran_hertz_history"])
            w.writerows(rows)


if __name__ == "__main__":
    main()
