"""Cost of the shear protocol's sampling: shear.in with -var sample 1 (every step) against
-var sample S, the same trajectory, interleaved (1, S, 1, S, ...) so that machine noise hits both.

The means of the .series rows are taken over every S-th step; the stress, coordination and
velocity-profile computes run only on those steps (the servo still reads the pressure on every
step). Prints the median LAMMPS loop time of each and the ratio, and the Pair / Modify split;
then, for each quantity of the .series rows, the spread of (row mean of sample S - row mean of
sample 1) as a fraction of the row-to-row scatter: what thinning adds to the noise of a row.
The start is a compressed state written by compress.in or the campaign (a restart file).

  .venv/bin/python bench/sampling.py --state runs/reproduction/prepare/Pstar1__seed1/state.restart
"""

import argparse
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
import numpy as np

from granular_wet.protocols import read_series
from granular_wet.readers import run_footers
from granular_wet.session import lmp_command


QUANTITIES = ("mu", "syy", "phi", "z_c", "z_d", "sxyNc", "sxyT", "sxyd", "sxy")


def run(state, sample, strain, pstar, inertial, every, cwd):
    cmd = lmp_command(REPO / "inputs" / "shear.in", {
        "inputs": REPO / "inputs", "in": state, "Pstar": pstar, "I": inertial,
        "strain": strain, "every": every, "sample": sample, "out": f"s{sample}"})
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"error: shear.in -var sample {sample} failed:\n{r.stdout[-2000:]}{r.stderr[-2000:]}")
    last = run_footers(r.stdout)[-1]
    nan = float("nan")
    return last.loop_time, last.sections.get("Pair", nan), last.sections.get("Modify", nan)


def main(argv=None):
    p = argparse.ArgumentParser(prog="python bench/sampling.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--state", type=Path, required=True, help="restart file of a compressed state")
    p.add_argument("--sample", type=int, default=10, help="steps between samples to compare with 1")
    p.add_argument("--Pstar", default="1", help="P* of the state (default 1)")
    p.add_argument("--I", default="0.01", help="inertial number (default 0.01)")
    p.add_argument("--strain", type=float, default=0.02, help="strain of each run (default 0.02)")
    p.add_argument("--every", type=int, default=100, help="steps per .series row (default 100)")
    p.add_argument("--repeats", type=int, default=5)
    a = p.parse_args(argv)
    if not a.state.is_file():
        p.error(f"no such restart file: {a.state}")
    if a.every % a.sample:
        p.error(f"--every {a.every} must be a multiple of --sample {a.sample}")
    times = {1: [], a.sample: []}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(a.repeats):
            for s in times:
                times[s].append(run(a.state.resolve(), s, a.strain, a.Pstar, a.I, a.every, tmp))
                print(f"  repeat {r + 1}/{a.repeats} sample {s}: loop {times[s][-1][0]:.2f} s",
                      file=sys.stderr, flush=True)
        every_step = read_series(Path(tmp) / "s1.series")
        thinned = read_series(Path(tmp) / f"s{a.sample}.series")
    print(f"shear.in from {a.state}, P* {a.Pstar}, I {a.I}, strain {a.strain}, "
          f"{a.repeats} interleaved repeats")
    med = {}
    for s, rows in times.items():
        med[s] = [statistics.median(c) for c in zip(*rows)]
        loop, pair, modify = med[s]
        print(f"sample {s:3d}: loop {loop:.2f} s (Pair {pair:.2f}, Modify {modify:.2f})")
    ratios = [b[0] / o[0] for o, b in zip(times[1], times[a.sample])]
    print(f"loop time, sample {a.sample} / sample 1: median {statistics.median(ratios):.3f} "
          f"(min {min(ratios):.3f}, max {max(ratios):.3f}, paired)")
    print(f"{len(every_step['mu'])} rows of {a.every} steps; sd(row of sample {a.sample} - row of "
          "sample 1) / row-to-row scatter:")
    for q in QUANTITIES:
        scatter = np.std(np.diff(every_step[q])) / np.sqrt(2)    # (drift removed)
        print(f"  {q:6s} {np.std(thinned[q] - every_step[q]) / scatter:.3f}")


if __name__ == "__main__":
    main()
