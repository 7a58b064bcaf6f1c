"""Time-step error of a two-grain collision: restitution and peak overlap against the exact
solution of the contact law (granular_wet.restitution.collision), for a list of time steps given
as fractions of the duration t_coll of the UNDAMPED collision at that impact speed (damping makes
contacts last longer, not the elastic time scale shorter), undamped and damped, with the
pair style's second-order damping (time_order 2, the default: the full-step velocity) and
with the first-order one (time_order 1: the half-step velocity, as LAMMPS's granular styles). The last column is the order of convergence of the
peak overlap from the row before (log2 of the error ratio when dt halves).

Also gives each dt in the convention of the protocol decks, dtfrac = dt / t_c with
t_c = pi sqrt(m* / K_N) at the peak force of the collision (inputs/granular_wet_params.include).
"""

import argparse
import math
import re
import subprocess
from pathlib import Path

import numpy as np

from granular_wet.restitution import collision

from granular_wet.results import write_table
from granular_wet.session import lmp_command  # noqa: E402

HERE = Path(__file__).resolve().parent


def simulate(E, zeta, v, dt, nsteps, time_order=2):
    cmd = lmp_command(HERE / "collision.in", {"E": repr(E), "zeta": repr(zeta), "v": repr(v), "dt": repr(dt),
                                              "nsteps": nsteps, "time_order": time_order})
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    rows = re.findall(r"^\s*(\d+)\s+(\S+)\s+(\S+)\s*$", out, re.M)
    data = np.array([[float(x) for x in r] for r in rows])
    return data[:, 1], data[:, 2]    # gap, approach speed per step


def main(argv=None):
    p = argparse.ArgumentParser(prog="python bench/collision.py", description=__doc__)
    p.add_argument("--kappa", type=float, default=8400.0, help="Etilde = kappa^1.5 (lj units)")
    p.add_argument("--v", type=float, default=0.1, help="impact speed (a sqrt(P/rho) units)")
    p.add_argument("--zeta", type=float, nargs="+", default=[0.0, 0.3, 0.8])
    p.add_argument("--time-order", type=int, nargs="+", default=[2, 1], choices=[1, 2],
                   help="pair_style time_order values (default 2 1)")
    p.add_argument("--fractions", type=float, nargs="+",
                   default=[0.2, 0.1, 0.05, 0.02, 0.01, 0.005], help="dt / collision duration")
    p.add_argument("--csv", type=Path)
    a = p.parse_args(argv)

    nu = 0.3
    Etilde = a.kappa**1.5
    E = Etilde * (1 - nu**2)
    Estar, Rstar, mstar = Etilde / 2.0, 0.25, 0.5
    K = 4.0 / 3.0 * Estar * math.sqrt(Rstar)
    L = (mstar * a.v**2 / K) ** 0.4
    rows = []
    print(f"kappa {a.kappa:g}, impact speed {a.v:g}: length scale L = {L:.4g} a")
    print(f"{'order':>5s} {'zeta':>5s} {'dt/t_coll':>9s} {'dtfrac':>7s} {'e':>10s} {'e exact':>10s} "
          f"{'de':>9s} {'peak/L':>8s} {'exact':>8s} {'rel.err':>9s} {'order':>5s}")
    duration = collision(0.0)["duration"] * L / a.v
    cases = [(z, m) for z in a.zeta for m in (a.time_order if z > 0 else a.time_order[:1])]
    for zeta, mode in cases:
        exact = collision(zeta)
        previous = None
        peak_force = K * (exact["peak_overlap"] * L) ** 1.5
        t_c = math.pi * math.sqrt(mstar / (1.5 * K * math.sqrt(exact["peak_overlap"] * L)))
        for frac in a.fractions:
            dt = frac * duration
            nsteps = int(1.2 * exact["duration"] * L / a.v / dt) + 10
            gap, approach = simulate(E, zeta, a.v, dt, nsteps, mode)
            sep = np.nonzero(gap > 0)[0]
            sep = sep[sep > 1]
            e = approach[sep[0]] / -a.v if len(sep) else 0.0
            peak = -gap.min() / L
            row = {"time_order": mode, "zeta": zeta, "dt_over_collision": frac, "dtfrac_deck": dt / t_c,
                   "e": e, "e_exact": exact["e"], "e_error": e - exact["e"],
                   "peak_overlap_over_L": peak, "peak_exact": exact["peak_overlap"],
                   "peak_rel_error": peak / exact["peak_overlap"] - 1.0, "peak_force": peak_force}
            order = float("nan")
            if previous and previous[1] != 0 and row["peak_rel_error"] != 0:
                order = math.log(abs(previous[1] / row["peak_rel_error"])) / math.log(previous[0] / frac)
            row["peak_order"] = order
            previous = (frac, row["peak_rel_error"])
            rows.append(row)
            print(f"{mode:5d} {zeta:5.2f} {frac:9.3f} {row['dtfrac_deck']:7.4f} {e:10.6f} {exact['e']:10.6f} "
                  f"{row['e_error']:+9.2e} {peak:8.5f} {exact['peak_overlap']:8.5f} "
                  f"{row['peak_rel_error']:+9.2e} {order:5.2f}")
    if a.csv:
        write_table(a.csv, rows)
        print(f"wrote {a.csv}")


if __name__ == "__main__":
    main()
