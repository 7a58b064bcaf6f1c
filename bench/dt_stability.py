"""The largest stable time step of each time order, on the dense damped packing of
bench/throughput.py: the state after a fixed time t = 0.3 (z_c, z_d) against dt. Where a time
order is stable the state is the dt -> 0 one (the packing barely moves: z_c and z_d agree to
all printed digits); past its limit the packing blows apart (z_c falls, z_d rises) or the run
stops on an overlap or non-finite error.

  .venv/bin/python bench/dt_stability.py [--natoms 4000] [--style wet] [--dt 0.00025 0.0005 ...]
"""

import argparse
import os
import re
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(HERE))

from throughput import packing_file  # noqa: E402

from granular_wet.session import lmp_command  # noqa: E402

DT = [0.00025, 0.0005, 0.0006, 0.0007, 0.0008, 0.0009, 0.0011, 0.0013, 0.0016]


def state_after(data, style, dt, order, time=0.3):
    """(z_c, z_d) at `time`, or None if the run failed; the deck is throughput.in with dt."""
    deck, n = re.subn(r"^timestep \S+$", f"timestep {dt}", (HERE / "throughput.in").read_text(), flags=re.M)
    if n != 1:
        raise RuntimeError("bench/throughput.in should set its time step in one 'timestep' line")
    work = REPO / "build" / "bench" / "dt_stability"
    work.mkdir(parents=True, exist_ok=True)
    (work / "in.dt").write_text(deck)
    steps = int(round(time / dt))
    cmd = lmp_command("in.dt", {"style": style, "packing": "data", "data": data, "warmup": steps, "steps": 1,
                                "time_order": order, "kernel": "block"})
    env = dict(os.environ, OMP_NUM_THREADS="1", LAMMPS_PLUGIN_PATH=str(REPO / "build"))
    p = subprocess.run(cmd, cwd=work, capture_output=True, text=True, env=env, timeout=600)
    rows = re.findall(rf"^\s*{steps}\s+(\S+)\s+(\S+)\s*$", p.stdout, re.M)
    if p.returncode or not rows:
        return None
    return float(rows[0][0]), float(rows[0][1])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--natoms", type=int, default=4000)
    p.add_argument("--style", default="wet", choices=["dry", "wet"])
    p.add_argument("--dt", type=float, nargs="+", default=DT)
    a = p.parse_args(argv)
    data = packing_file(a.natoms, REPO / "build" / "bench")
    print(f"N = {a.natoms} ({a.style}), state at t = 0.3")
    print(f"{'dt':>9} {'order 1: z_c':>13} {'z_d':>7} {'order 2: z_c':>13} {'z_d':>7}")
    for dt in a.dt:
        cells = []
        for order in (1, 2):
            s = state_after(data, a.style, dt, order)
            cells.append(f"{'failed':>13} {'':>7}" if s is None else f"{s[0]:13.4f} {s[1]:7.4f}")
        print(f"{dt:9.5f} " + " ".join(cells), flush=True)


if __name__ == "__main__":
    main()
