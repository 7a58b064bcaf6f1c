"""`make demo`: a small complete pipeline through the three protocol decks.

Assembles N wet grains (protocol A), runs a short isotropic compression cycle (B) and a short
steady shear at P* = 1 (C), then prints a summary table and writes figures to --out.
"""

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from .figures import plot_compression, plot_shear
from .protocols import read_levels, read_series, summary_line
from .session import lmp_command

REPO = Path(__file__).resolve().parents[2]


def run_deck(deck, out_dir, variables, label):
    cmd = lmp_command(REPO / "inputs" / deck, {"inputs": REPO / "inputs", **variables}, log=f"{label}.log")
    t0 = time.time()
    print(f"[demo] {label}: {' '.join(cmd[3:])}", flush=True)
    r = subprocess.run(cmd, cwd=out_dir, capture_output=True, text=True,
                       env=dict(os.environ, OMP_NUM_THREADS="1"))
    if r.returncode != 0:
        sys.exit(f"[demo] {label} failed:\n{r.stdout[-3000:]}{r.stderr[-2000:]}")
    print(f"[demo] {label} done in {time.time() - t0:.0f} s", flush=True)
    return r.stdout


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m granular_wet demo", description=__doc__)
    p.add_argument("--out", type=Path, default=REPO / "build" / "demo", help="output folder")
    p.add_argument("--N", type=int, default=500, help="number of grains (default 500)")
    p.add_argument("--Pmax", type=float, default=10.0, help="top of the compression cycle")
    p.add_argument("--strain", type=float, default=2.0, help="shear strain")
    a = p.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)

    out = run_deck("assemble.in", a.out, {"N": a.N, "out": "assembled"}, "assemble")
    assembled = summary_line(out, "ASSEMBLED")
    run_deck("compress.in", a.out, {"in": "assembled.restart", "out": "compression", "Pmin": 0.1,
                                    "Pmax": a.Pmax, "Imax": 0.01, "maxsteps": 20000, "quench": 0.05},
             "compress")
    levels = read_levels(a.out / "compression.levels")
    run_deck("shear.in", a.out, {"in": "compression.restart", "out": "shear", "I": 0.1,
                                 "strain": a.strain}, "shear")
    series = read_series(a.out / "shear.series")

    print("\nProtocol A (assembly):")
    print(f"  status {assembled['status']}, Phi {float(assembled['phi']):.3f}, "
          f"z_c {float(assembled['z_c']):.2f}, z_d {float(assembled['z_d']):.2f}, "
          f"clusters {assembled['clusters']}, max force/F0 {float(assembled['maxF/F0']):.1e}")
    print("\nProtocol B (compression cycle):")
    print(f"  {'P*':>8} {'phase':>7} {'Phi':>6} {'e':>6} {'z_c':>5} {'z_d':>5} {'steps':>6} status")
    for k in range(len(levels["Pstar"])):
        print(f"  {levels['Pstar'][k]:8.3g} {levels['phase'][k]:>7} {levels['phi'][k]:6.3f} "
              f"{levels['e'][k]:6.3f} {levels['z_c'][k]:5.2f} {levels['z_d'][k]:5.2f} "
              f"{int(levels['steps'][k]):6d} {levels['status'][k]}")
    half = series["strain"] >= 0.5 * series["strain"].max()
    print("\nProtocol C (shear, I = 0.1, P* = 1), means over the second half of the strain:")
    print(f"  {'mu*':>11} {series['sxy'][half].mean() / series['syy'][half].mean():8.4f}"
          "  (<sigma12>/<sigma22>)")
    for name, key in [("sigma_yy/P", "syy"), ("Phi", "phi"), ("z_c", "z_c"),
                      ("z_d", "z_d"), ("bridged", "bridged_proportion")]:
        v = series[key][half]
        print(f"  {name:>11} {v.mean():8.4f} +- {v.std(ddof=1) / np.sqrt(max(len(v) - 1, 1)):.4f}"
              f"  (naive error of {len(v)} samples)")
    f1 = plot_compression(levels, a.out / "compression.png", f"N = {a.N}")
    f2 = plot_shear(series, a.out / "shear.png", f"N = {a.N}, I = 0.1, P* = 1")
    print(f"\nfigures: {f1}\n         {f2}")


if __name__ == "__main__":
    main()
