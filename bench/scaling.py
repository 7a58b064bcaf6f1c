"""How the cost of the shear protocol grows with the system size N and the inertial number I.

Wall time per unit strain = (steps per unit strain) x (wall time per step):
  vs N  the time per step of the dry and wet kernels on the random packings of
        bench/throughput.py (N = 1000 ... 32000, 1 rank), times the steps per unit strain of
        shear.in at I = 0.0316 and the default time step; linear cost means a constant
        particle-steps/s, and the fitted exponent of time ~ N^b is printed.
  vs I  short runs of inputs/shear.in (wet, P* = 1, N = 1000) at several I from one sheared
        state (bench/pareto.toml's default run); at a fixed time step the steps per strain go
        as 1/I.
Prints both tables, writes a CSV and a two-panel figure (PNG and SVG).
"""

import argparse
import math
import subprocess
import sys
from pathlib import Path

import numpy as np

from granular_wet.figures import _plt, _save
from granular_wet.readers import run_footers
from granular_wet.results import write_table
from granular_wet.session import lmp_command  # noqa: E402

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(HERE))
import throughput  # noqa: E402



def steps_per_strain(I, kappa=8400.0, dtfrac=0.02):
    """Steps per unit strain of shear.in at P* = 1 or dry (lj units, a = m = P = 1): 1 / (I dt),
    dt = dtfrac t_c at the force F1 = max(F0, a^2 P) = 1 (granular_wet_params.include)."""
    Etilde = kappa**1.5
    overlap = (3 * 1.0 / Etilde) ** (2 / 3)
    tcoll = math.pi * math.sqrt(0.5 / (Etilde * math.sqrt(overlap) / 2))
    return 1.0 / (I * dtfrac * tcoll)


def start_state(work):
    """A 1000-grain wet state: the end of the Pareto campaign's default shear run (a steady
    state at I = 0.0316) if present, else an assembled state made here (loose: the first
    strain units are then compaction, cheaper per step than steady shear)."""
    ready = REPO / "runs" / "pareto" / "wet_dt" / "dtfrac0.02__seed11" / "state.restart"
    if ready.exists():
        return ready
    work.mkdir(parents=True, exist_ok=True)
    out = work / "assemble.restart"
    if not out.exists():
        print("  assembling 1000 grains", file=sys.stderr, flush=True)
        subprocess.run(lmp_command(REPO / "inputs" / "assemble.in", {"inputs": REPO / "inputs", "N": 1000,
                                                                     "seed": 11, "out": work / "assemble"}),
                       check=True, capture_output=True, cwd=work)
    return out


def shear_seconds_per_strain(state, I, strain, work):
    work.mkdir(parents=True, exist_ok=True)
    cmd = lmp_command(REPO / "inputs" / "shear.in", {"inputs": REPO / "inputs", "in": state, "I": repr(I),
                                                     "strain": repr(strain), "out": work / f"shear_I{I:g}"})
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=work).stdout
    footers = run_footers(out)
    loop = sum(f.loop_time for f in footers)
    steps = sum(f.nsteps for f in footers)
    return loop / strain, steps / strain


def figure_scaling(rows_n, rows_i, path):
    plt = _plt()

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for style, m in (("dry", "o"), ("wet", "s")):
        pts = [r for r in rows_n if r["style"] == style]
        n = np.array([r["natoms"] for r in pts], float)
        t = np.array([r["seconds_per_strain"] for r in pts])
        a1.loglog(n, t, m, label=f"{style} (measured)")
        a1.loglog(n, t[0] * n / n[0], ":", color="gray")
    a1.set_xlabel("N")
    a1.set_ylabel("wall time per unit strain [s], I = 0.0316")
    a1.legend(title="dotted: linear in N", fontsize=8)
    I = np.array([r["I"] for r in rows_i])
    t = np.array([r["seconds_per_strain"] for r in rows_i])
    a2.loglog(I, t, "o", label="wet, N = 1000 (measured)")
    a2.loglog(I, t[-1] * I[-1] / I, ":", color="gray", label="~ 1/I")
    a2.set_xlabel("I")
    a2.set_ylabel("wall time per unit strain [s]")
    a2.legend(fontsize=8)
    for a in (a1, a2):
        a.grid(alpha=0.3, which="both")
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    return _save(fig, path)    # PNG + SVG, as every figure of granular_wet.figures


def main(argv=None):
    p = argparse.ArgumentParser(prog="python bench/scaling.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--natoms", type=int, nargs="+", default=[1000, 4000, 13500, 32000])
    p.add_argument("--I", type=float, nargs="+", default=[0.316, 0.1, 0.0316, 0.01])
    p.add_argument("--strain", type=float, default=0.25, help="strain of each I run")
    p.add_argument("--steps", type=int, default=1000)
    p.add_argument("--repeats", type=int, default=2)
    p.add_argument("--work", type=Path, default=REPO / "build" / "bench")
    p.add_argument("--csv", type=Path)
    p.add_argument("--figure", type=Path)
    a = p.parse_args(argv)

    rows_n = []
    for n in a.natoms:
        data = throughput.packing_file(n, a.work)
        for style in ("dry", "wet"):
            rates = [throughput.run(style, data, 1, a.steps, 200)[0] for _ in range(a.repeats)]
            rate = float(np.median(rates))
            rows_n.append({"scan": "N", "style": style, "natoms": n, "I": 0.0316,
                           "particle_steps_per_s": rate,
                           "seconds_per_strain": steps_per_strain(0.0316) * n / rate})
            print(f"  N {n:6d} {style}: {rate / 1e6:.2f} M particle-steps/s", file=sys.stderr, flush=True)
    state = start_state(a.work)
    print(f"  shear runs start from {state}", file=sys.stderr, flush=True)
    rows_i = []
    for I in a.I:
        sec, steps = shear_seconds_per_strain(state, I, a.strain, a.work)
        rows_i.append({"scan": "I", "style": "wet", "natoms": 1000, "I": I, "steps_per_strain": steps,
                       "seconds_per_strain": sec})
        print(f"  I {I:g}: {sec:.1f} s per strain ({steps:.0f} steps)", file=sys.stderr, flush=True)

    print("\nwall time per unit strain vs N (I = 0.0316, dtfrac 0.02, 1 rank)")
    print(f"{'N':>6s} {'style':>5s} {'M p-steps/s':>11s} {'s/strain':>9s}")
    for r in rows_n:
        print(f"{r['natoms']:6d} {r['style']:>5s} {r['particle_steps_per_s'] / 1e6:11.2f} "
              f"{r['seconds_per_strain']:9.1f}")
    for style in ("dry", "wet"):
        pts = [r for r in rows_n if r["style"] == style]
        if len(pts) > 1:
            b = np.polyfit(np.log([r["natoms"] for r in pts]), np.log([r["seconds_per_strain"] for r in pts]), 1)[0]
            print(f"  {style}: time ~ N^{b:.3f}")
    print("\nwall time per unit strain vs I (wet, P* = 1, N = 1000, 1 rank)")
    print(f"{'I':>7s} {'steps/strain':>12s} {'s/strain':>9s} {'s/strain x I':>12s}")
    for r in rows_i:
        print(f"{r['I']:7.4f} {r['steps_per_strain']:12.0f} {r['seconds_per_strain']:9.1f} "
              f"{r['seconds_per_strain'] * r['I']:12.3f}")
    if a.csv:
        keys = ["scan", "style", "natoms", "I", "particle_steps_per_s", "steps_per_strain", "seconds_per_strain"]
        print(f"wrote {write_table(a.csv, rows_n + rows_i, keys)}")
    if a.figure:
        print(f"wrote {figure_scaling(rows_n, rows_i, a.figure)}")


if __name__ == "__main__":
    main()
