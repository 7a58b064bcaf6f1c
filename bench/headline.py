"""Wall time per unit strain of the shear protocol: an older build with its own decks and
defaults (A) against this one (B), from the same state, interleaved A, B, A, B, ...

Each side runs its own inputs/shear.in with its own plugin and only the variables given here
(P*, I, strain, every, and --set for B): every other setting is that side's default (time
order, dtfrac, sampling). --set time_order=1 dtfrac=0.04 times B at another setting, e.g. one
the time-step study shows to be as accurate. The start is a restart file both builds read (restart format 2 is read by every
build since it: e.g. a round-1 prepared state). Prints the median loop time per unit strain of
each and the paired ratio A/B, the speed-up of B. The accuracy side of "equal error" is the
time-step study (bench/pareto.py): both sides here run at the dtfrac of their defaults.
Build the old side with
  git worktree add /tmp/old REV && cmake -S /tmp/old -B /tmp/old/build -DCMAKE_BUILD_TYPE=Release \\
      -DGRANULAR_WET_VENV=$PWD/.venv && cmake --build /tmp/old/build --target granularwetplugin

  .venv/bin/python bench/headline.py --old /tmp/old --state STATE.restart [--strain 0.02]
"""

import argparse
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from granular_wet.readers import run_footers
from granular_wet.session import lmp_command, plugin_env, wheel_lmp

REPO = Path(__file__).resolve().parents[1]


def shear(tree, state, pstar, inertial, strain, every, cwd, extra=()):
    """Loop seconds per unit strain of `tree`'s shear.in with `tree`/build's plugin; extra:
    more (name, value) deck variables."""
    variables = {"inputs": tree / "inputs", "in": state, "out": "s", "Pstar": pstar, "I": inertial,
                 "strain": strain, "every": every, **dict(extra)}
    cmd = lmp_command(tree / "inputs" / "shear.in", variables, executable=wheel_lmp())
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=plugin_env(tree / "build"))
    if r.returncode != 0:
        raise SystemExit(f"error: {tree}/inputs/shear.in failed:\n{r.stdout[-2000:]}{r.stderr[-1000:]}")
    loop = sum(f.loop_time for f in run_footers(r.stdout))
    return loop / strain


def main(argv=None):
    p = argparse.ArgumentParser(prog="python bench/headline.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--old", type=Path, required=True, help="the older tree (inputs/ and build/)")
    p.add_argument("--state", type=Path, required=True, help="restart file both builds read")
    p.add_argument("--Pstar", default="1")
    p.add_argument("--I", default="0.01")
    p.add_argument("--strain", type=float, default=0.02)
    p.add_argument("--every", type=int, default=100, help="steps per .series row (default 100)")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--set", nargs="*", default=[], metavar="NAME=VALUE",
                   help="deck variables of B's runs (e.g. time_order=1 dtfrac=0.04)")
    a = p.parse_args(argv)
    if any("=" not in s for s in a.set):
        p.error(f"--set takes NAME=VALUE, got {' '.join(a.set)}")
    extra = [tuple(s.split("=", 1)) for s in a.set]
    for what, path in (("plugin", a.old / "build" / "granularwetplugin.so"), ("deck", a.old / "inputs" / "shear.in"),
                       ("state", a.state)):
        if not path.is_file():
            p.error(f"no {what} file {path}")
    sides = {"A (old)": a.old.resolve(), "B (this tree)": REPO}
    times = {k: [] for k in sides}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(a.repeats):
            for key, tree in sides.items():
                times[key].append(shear(tree, a.state.resolve(), a.Pstar, a.I, a.strain, a.every, tmp,
                                        extra if tree == REPO else ()))
                print(f"  repeat {r + 1}/{a.repeats} {key}: {times[key][-1]:.1f} s per strain",
                      file=sys.stderr, flush=True)
    print(f"shear.in from {a.state}, P* {a.Pstar}, I {a.I}, strain {a.strain}, {a.repeats} interleaved repeats"
          + (f", B with {' '.join(a.set)}" if a.set else ""))
    for key, tree in sides.items():
        print(f"{key} {tree}: median {statistics.median(times[key]):.1f} s of loop per unit strain")
    ratios = [o / n for o, n in zip(*times.values())]
    print(f"A / B (speed-up): median {statistics.median(ratios):.3f} (min {min(ratios):.3f}, "
          f"max {max(ratios):.3f}, paired)")


if __name__ == "__main__":
    main()
