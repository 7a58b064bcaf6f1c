"""A/B timing of two builds of the plugin on the same throughput run, interleaved.

Each plugin .so is copied into its own folder and loaded through LAMMPS_PLUGIN_PATH by the
wheel's lmp binary; the runs alternate A, B, A, B, ... so that machine noise hits both alike.
Prints min and median loop time and the ratio B/A. For kernel work: build the old version
(e.g. `git worktree add /tmp/old REV && cmake -S /tmp/old -B /tmp/old/build ...`) and compare.

  .venv/bin/python bench/ab.py OLD.so NEW.so [--style dry] [--natoms 4000] [--repeats 7]
"""

import argparse
import shutil
import statistics
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import throughput  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(prog="python bench/ab.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("a", type=Path, help="plugin .so, A (reference)")
    p.add_argument("b", type=Path, help="plugin .so, B")
    p.add_argument("--style", default="dry", choices=["dry", "wet", "frictionless", "undamped"])
    p.add_argument("--natoms", type=int, default=4000, help="random packing size")
    p.add_argument("--steps", type=int, default=600)
    p.add_argument("--repeats", type=int, default=7)
    a = p.parse_args(argv)
    for so in (a.a, a.b):
        if not so.is_file():
            p.error(f"no such plugin file: {so}")
    data = throughput.packing_file(a.natoms, throughput.REPO / "build" / "bench")
    rates = {"A": [], "B": []}
    with tempfile.TemporaryDirectory() as tmp:
        dirs = {}
        for key, so in (("A", a.a), ("B", a.b)):
            d = Path(tmp) / key
            d.mkdir()
            shutil.copy(so, d / "granularwetplugin.so")
            dirs[key] = d
        for r in range(a.repeats):
            for key in ("A", "B"):
                rate = throughput.run(a.style, data, 1, a.steps, 100, plugin=dirs[key])[0]
                rates[key].append(rate)
                print(f"  repeat {r + 1}/{a.repeats} {key} {rate / 1e6:.3f} M particle-steps/s",
                      file=sys.stderr, flush=True)
    med = {k: statistics.median(v) for k, v in rates.items()}
    best = {k: max(v) for k, v in rates.items()}
    print(f"style {a.style}, N {a.natoms}, {a.steps} steps, {a.repeats} interleaved repeats")
    for k, so in (("A", a.a), ("B", a.b)):
        print(f"{k} {so}: median {med[k] / 1e6:.3f}, best {best[k] / 1e6:.3f} M particle-steps/s")
    print(f"B / A: median {med['B'] / med['A']:.3f}, best {best['B'] / best['A']:.3f}")


if __name__ == "__main__":
    main()
