"""Instruction profile of the pair kernels under callgrind (valgrind), noise-free.

Runs bench/throughput.in (fcc packing, 4000 grains) under `valgrind --tool=callgrind
--branch-sim=yes` for each style, with the generic x86-64 build of the plugin (valgrind does not
decode AVX-512; `make bench` builds it in build/generic), and prints, per pair evaluated, the
instructions and the mispredicted conditional branches of the pair-style function, and its share
of all instructions. Pairs evaluated = neighbours per atom x N x steps.

  .venv/bin/python bench/profile.py [--styles dry hertz] [--steps 200]
"""

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import throughput  # noqa: E402

from granular_wet.session import lmp_command, plugin_env, wheel_lmp  # noqa: E402

KERNEL = {"granular": r"PairGranular::compute|Granular_NS::", "hertz": r"PairGranHertzHistory::compute"}


def profile(style, steps, warmup, work):
    out = work / f"{style}.callgrind"
    cmd = ["valgrind", "--tool=callgrind", "--branch-sim=yes", f"--callgrind-out-file={out}",
           *lmp_command(HERE / "throughput.in", {"style": style, "steps": steps, "warmup": warmup},
                        executable=wheel_lmp())]
    env = plugin_env(throughput.REPO / "build" / "generic")
    run = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=work)
    if run.returncode != 0:
        raise SystemExit(f"error: valgrind run of {style} failed:\n{run.stderr[-1500:]}")
    neigh = float(re.findall(r"Ave neighs/atom = ([0-9.]+)", run.stdout)[-1])
    natoms = int(re.findall(r"with (\d+) atoms", run.stdout)[-1])
    ann = subprocess.run(["callgrind_annotate", "--show=Ir,Bcm", str(out)], capture_output=True,
                         text=True).stdout
    total = int(re.search(r"^\s*([\d,]+) \([^)]*\)\s+[\d,]+ \([^)]*\)\s+PROGRAM TOTALS", ann, re.M)
                .group(1).replace(",", ""))
    # ours: the pair loop, the block law and the force application (every function of the kernel
    # since the law runs on blocks of contacts, not eval alone)
    pattern = KERNEL.get(style, r"PairGranularWet::(eval|apply_pending|apply_grain)<|granular_wet::contact_block<")
    ir = bcm = 0
    for line in ann.splitlines():
        m = re.match(r"^\s*([\d,]+) \([^)]*\)\s+([\d,.]+)", line)
        if m and re.search(pattern, line):
            ir += int(m.group(1).replace(",", ""))
            bcm += int(m.group(2).replace(",", "").replace(".", "0"))
    pairs = neigh * natoms * (steps + warmup + 1)
    return ir / pairs, bcm / pairs, ir / total


def main(argv=None):
    p = argparse.ArgumentParser(prog="python bench/profile.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--styles", nargs="+", default=["dry", "wet", "granular", "hertz"],
                   choices=["dry", "wet", "frictionless", "undamped", "granular", "hertz"])
    p.add_argument("--steps", type=int, default=200)
    p.add_argument("--warmup", type=int, default=20)
    a = p.parse_args(argv)
    if shutil.which("valgrind") is None or shutil.which("callgrind_annotate") is None:
        p.error("needs valgrind and callgrind_annotate (apt-get install valgrind)")
    if not (throughput.REPO / "build" / "generic" / "granularwetplugin.so").exists():
        p.error("needs build/generic/granularwetplugin.so: run 'make bench' (or make build/generic/granularwetplugin.so)")
    print(f"{'style':10s} {'instructions/pair':>17s} {'mispredicts/pair':>16s} {'share of all':>12s}")
    with tempfile.TemporaryDirectory() as tmp:
        for s in a.styles:
            ipp, mpp, share = profile(s, a.steps, a.warmup, Path(tmp))
            print(f"{s:10s} {ipp:17.0f} {mpp:16.2f} {share:12.1%}", flush=True)


if __name__ == "__main__":
    main()
