"""Compression servos on a loose cohesive packing that yields (the collapse regime of protocol B).

Assembles N grains at glass stiffness (inputs/assemble.in, Phi0 = 0.3), then runs the same loading levels of
inputs/compress.in at glass stiffness with each servo (stiffness, the default, and adaptive) for
the same number of steps per level, and prints per level: the solid fraction reached, the contact
stress reached over its target (sigma/P = sNc + sT + sd), the status and, for the adaptive servo,
the largest boost it used. Wall times are of one run each, on a shared machine: compare them as a
ratio, not as absolute numbers.

  .venv/bin/python bench/servo_collapse.py [--natoms 150] [--levels 0.01 0.0316] [--steps 60000]
"""

import argparse
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
INPUTS = REPO / "inputs"

from granular_wet.protocols import read_levels  # noqa: E402
from granular_wet.session import lmp_command  # noqa: E402


def _lmp(deck, cwd, **variables):
    cmd = lmp_command(INPUTS / deck, {"inputs": INPUTS, **variables})
    t0 = time.time()
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{deck} failed:\n{r.stdout[-2000:]}{r.stderr[-2000:]}")
    return r.stdout, time.time() - t0


def main(argv=None):
    p = argparse.ArgumentParser(prog="python bench/servo_collapse.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--natoms", type=int, default=150)
    p.add_argument("--seed", type=int, default=7)
    p.add_argument("--levels", type=float, nargs=2, default=(0.01, 0.0316), metavar=("PMIN", "PMAX"),
                   help="first and last loading level P* (steps of 10^(1/4))")
    p.add_argument("--steps", type=int, default=60000, help="step cap per level (maxsteps)")
    p.add_argument("--kappa", type=float, default=1.14e5, help="stiffness number at P* = 1")
    a = p.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        _lmp("assemble.in", tmp, N=a.natoms, seed=a.seed, kappa=a.kappa, out="asm")
        rows, walls = {}, {}
        for servo in ("stiffness", "adaptive"):
            out, walls[servo] = _lmp("compress.in", tmp, **{"in": "asm.restart"}, out=servo, servo=servo,
                                     direction="load", Pmin=a.levels[0], Pmax=a.levels[1], kappa=a.kappa,
                                     Imax=0.01, quench=0.05, maxsteps=a.steps)
            lv = read_levels(Path(tmp) / f"{servo}.levels")
            boosts = dict(re.findall(r"SERVO level P\* (\S+) done: largest boost ([0-9.e+]+),", out))
            rows[servo] = [(f"{q:.4g}", f, s, st, boosts.get(f"{q:.6g}", "")) for q, f, s, st in
                           zip(lv["Pstar"], lv["phi"], lv["sNc"] + lv["sT"] + lv["sd"], lv["status"])]
    print(f"N = {a.natoms} (seed {a.seed}), kappa {a.kappa:g} at P* = 1, Imax 0.01, {a.steps} steps per level")
    print(f"{'servo':10s} {'P*':>8s} {'phi':>9s} {'sigma/P':>8s} {'status':>8s} {'boost':>6s}")
    for servo, rr in rows.items():
        for q, f, s, st, b in rr:
            print(f"{servo:10s} {q:>8s} {f:9.6f} {s:8.3f} {st:>8s} {b:>6s}")
    print(f"wall time adaptive / stiffness: {walls['adaptive'] / walls['stiffness']:.2f}")


if __name__ == "__main__":
    main()
