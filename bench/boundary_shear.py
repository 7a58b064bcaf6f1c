"""Shear across the Lees-Edwards boundary, with and without the servo on L_y (protocol C).

shear.in holds sigma_22 = P with fix granular/wet/servo, which rescales every grain's y with
L_y. Its earlier servo (fix deform ... y variable ... remap v) did not move the grains, so every
change of L_y happened at the periodic boundary y = 0 = L_y, and at I >= 0.1 the first
reproduction runs sheared 8-30 % faster across that boundary than the imposed rate
(studies/reproduction/round1_paper_law_early_quench/tables/shear.csv, column boundary_rate). This check shears one state at one I
until it is steady, then continues it twice from the same restart file for the same strain
(shear.in -var continue yes): once with the servo (the deck's own ymax), once with L_y fixed
(ymax 0). If the boundary excess comes from the servo's dilation at the boundary, it goes away
with L_y fixed. Prints, per continuation, the shear rate across the boundary over the imposed
one (periodic_boundary_shear_rate; error from four quarters of the run), the band index, and
the means of sigma_22/P and Phi. Wall times: one run each on a shared machine.

  .venv/bin/python bench/boundary_shear.py [--state FILE] [--pstar inf] [--I 0.1]
      [--warmup 3] [--strain 2] [--ymax 1] [--csv results/bench/boundary_shear.csv]

Without --state it uses the campaign's prepared state at that P* (runs/reproduction/prepare/,
or its kept restart file in studies/reproduction/restarts/prepare/).
"""

import argparse
import gzip
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
INPUTS = REPO / "inputs"

from granular_wet.fits import periodic_boundary_shear_rate, shear_band_index  # noqa: E402
from granular_wet.protocols import read_series, summary_line  # noqa: E402
from granular_wet.readers import read_ave_chunk  # noqa: E402
from granular_wet.results import write_table  # noqa: E402
from granular_wet.session import lmp_command  # noqa: E402


def _state(pstar):
    tag = f"Pstar{pstar}__seed1"
    here = REPO / "runs" / "reproduction" / "prepare" / tag / "state.restart"
    if here.exists():
        return here
    kept = REPO / "studies" / "reproduction" / "restarts" / "prepare" / tag / "state.restart.gz"
    if not kept.exists():
        sys.exit(f"no prepared state for P* {pstar}: neither {here} nor {kept}; give --state")
    out = Path(tempfile.mkdtemp(prefix="boundary_shear_")) / "prepared.restart"
    out.write_bytes(gzip.decompress(kept.read_bytes()))
    return out


def _shear(cwd, out, **variables):
    cmd = lmp_command(INPUTS / "shear.in", {"inputs": INPUTS, "out": out, **variables})
    t0 = time.time()
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"shear.in {out} failed:\n" + "\n".join((p.stdout + p.stderr).splitlines()[-8:]))
    return summary_line(p.stdout, "SHEARED"), time.time() - t0


def measure(cwd, out, info):
    """Boundary rate (and its error), band index, sigma_22/P and Phi of one continuation."""
    prof = read_ave_chunk(cwd / f"{out}.profile")
    cols = prof.columns
    v = prof.data[:, :, cols.index("vx")]
    y = prof.data[0][:, cols.index("Coord1")]
    jump = float(info["gdot"]) * float(info["ly"])
    rate = periodic_boundary_shear_rate(y, v.mean(axis=0), jump)
    quarters = [periodic_boundary_shear_rate(y, q.mean(axis=0), jump) for q in np.array_split(v, 4)]
    s = read_series(cwd / f"{out}.series")
    return {"boundary_rate": rate, "boundary_rate_err": float(np.std(quarters, ddof=1) / 2),
            "band_index": float(shear_band_index(y, v.mean(axis=0), period=1.0, jump=jump)),
            "syy": float(s["syy"].mean()), "phi": float(s["phi"].mean())}


def main(argv=None):
    p = argparse.ArgumentParser(prog="python bench/boundary_shear.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--state", type=Path, help="restart file of a compressed state (default: the campaign's)")
    p.add_argument("--pstar", default="inf", help="P* of the state and the shear (default inf)")
    p.add_argument("--I", type=float, default=0.1, help="inertial number (default 0.1)")
    p.add_argument("--warmup", type=float, default=3.0, help="strain to a steady state first (default 3)")
    p.add_argument("--strain", type=float, default=2.0, help="strain of each continuation (default 2)")
    p.add_argument("--ymax", type=float, default=1.0, help="the servo's dilation cap in the servo run (default 1)")
    p.add_argument("--every", type=int, default=200, help="output interval in steps (default 200)")
    p.add_argument("--csv", type=Path, help="write the rows here too")
    a = p.parse_args(argv)
    state = a.state or _state(a.pstar)
    common = {"Pstar": a.pstar, "I": a.I, "kappa": 8400, "every": a.every}
    with tempfile.TemporaryDirectory() as tmp:
        cwd = Path(tmp)
        print(f"warm-up: strain {a.warmup} from {state}", flush=True)
        _, wall = _shear(cwd, "warm", **{"in": state, "strain": a.warmup, "ymax": a.ymax, **common})
        print(f"  {wall:.0f} s", flush=True)
        rows = []
        for label, ymax in (("servo on L_y", a.ymax), ("L_y fixed", 0)):
            info, wall = _shear(cwd, label.split()[0], **{"in": cwd / "warm.restart", "continue": "yes",
                                                           "strain": a.strain, "ymax": ymax, **common})
            row = {"case": label, "Pstar": a.pstar, "I": a.I, "ymax": ymax, "strain": a.strain,
                   **measure(cwd, label.split()[0], info), "wall_s": round(wall, 1)}
            rows.append(row)
            print(f"{label:13s} rate across y = 0: {row['boundary_rate']:.3f} ± {row['boundary_rate_err']:.3f}  "
                  f"band index {row['band_index']:.3f}  σ22/P {row['syy']:.3f}  Φ {row['phi']:.4f}  "
                  f"({wall:.0f} s)", flush=True)
    if a.csv:
        write_table(a.csv, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
