"""Normal restitution of a damped Hertz contact, the reference for the `damping` keyword.

The granular/wet normal force during an impact is F = K d^(3/2) + 2 zeta sqrt(m* dF/dd) d',
so in units where m* = K = impact speed = 1 the overlap obeys
    d'' = -d^(3/2) - 2 zeta sqrt(1.5 sqrt(d)) d',
whose solution, and hence the restitution e = -d'(end)/d'(0), depends on zeta alone.
"""

import argparse
import math

import numpy as np
from scipy.integrate import solve_ivp


def collision(zeta, t_max=100.0):
    """A head-on collision in units m* = K = impact speed = 1 (F = K d^(3/2)).

    Returns a dict: e (restitution, 0 if the grains never separate), peak_overlap and
    duration (of the contact). Physical values: overlap x L and time x L / v with
    L = (m* v^2 / K)^(2/5), K = (4/3) E* sqrt(R*).
    """

    def rhs(t, y):
        d, v = y
        dp = max(d, 0.0)
        return [v, -dp**1.5 - 2.0 * zeta * math.sqrt(1.5 * math.sqrt(dp)) * v]

    def separated(t, y):
        return y[0]

    def deepest(t, y):
        return y[1]

    separated.terminal, separated.direction = True, -1
    deepest.direction = -1
    sol = solve_ivp(rhs, [1e-9, t_max], [0.0, 1.0], events=[separated, deepest], rtol=1e-11,
                    atol=1e-13, max_step=0.01)
    peak = float(sol.y_events[1][0][0]) if len(sol.t_events[1]) else float(np.max(sol.y[0]))
    if len(sol.t_events[0]) == 0:
        return {"e": 0.0, "peak_overlap": peak, "duration": math.inf}
    return {"e": float(-sol.y_events[0][0][1]), "peak_overlap": peak,
            "duration": float(sol.t_events[0][0])}


def restitution(zeta, t_max=100.0):
    """Restitution coefficient for damping ratio ``zeta`` (0 if the grains never separate)."""
    return collision(zeta, t_max)["e"]


def main(argv=None):
    p = argparse.ArgumentParser(
        prog="python -m granular_wet restitution",
        description="Print the normal restitution coefficient of the granular/wet Hertz contact "
        "for a list of damping ratios zeta.")
    p.add_argument("zeta", nargs="*", type=float,
                   default=[0.0, 0.1, 0.2, 0.3, 0.5, 0.6, 0.7, 0.8, 0.9])
    args = p.parse_args(argv)
    print("| zeta | e |")
    print("|---|---|")
    for z in args.zeta:
        print(f"| {z:g} | {restitution(z):.4f} |")


if __name__ == "__main__":
    main()
