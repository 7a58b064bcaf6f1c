"""The reproduction study's names and small helpers shared by its script, figures and report:
its folder, its stages, the fixed windows of its fits, and how a P* is labelled."""

import math
from pathlib import Path

from granular_wet.formatting import value_with_error
from granular_wet.results import shear_points as _shear_points


STUDY = Path(__file__).resolve().parent
REPO = STUDY.parents[1]
CAMPAIGN = STUDY / "campaign.toml"

# a fixed range of the loading curve e(ln P*) for lambda, kept beside the steep-branch window
LAMBDA_RANGE = (1.0, 1e3)
# the steep branch: the levels around the steepest segment whose slope is at least this
# fraction of the steepest (fits.steep_branch)
STEEP_FRACTION = 0.5
# and the number of consecutive loading levels over which its steepest part is looked for
STEEPEST_WINDOW = 4
SHEAR_STAGES = ("shear_fast", "shear_mid", "shear_slow", "shear_vslow", "shear_xslow")
# the shear stages that vary one thing against the reference points
SENSITIVITY_STAGES = ("sensitivity", "shear_n1000", "shear_seeds", "shear_size")
# reruns of archived shear points with the current shear.in (stage -> the stage it repeats):
# their ages and lifetimes replace the older runs' in the lifetimes table, and each pair of
# runs, independent trajectories of one steady state, checks the error bars
RERUN_STAGES = {"shear_ages_fast": "shear_fast", "shear_ages_mid": "shear_mid", "shear_ages_slow": "shear_slow"}
# the published study: I from 1e-4 in factors of sqrt(10), and 0.562 at the top
PUBLISHED_SHEAR_I = (0.562,) + tuple(10.0 ** (k / 2) for k in range(-1, -9, -1))
NOT_RUN_REASON = ("not reached within the compute budget of the sessions so far (one or two runs "
                  "at a time, one core each, in the campaign file's order); `campaign run` "
                  "resumes with them")
# the quantities whose reruns check the error bars
RERUN_QUANTITIES = ("mu", "phi", "z_c", "z_d", "beta")


def _fmt(v, err=None, digits=4):
    return value_with_error(v, err, digits)


def _pstar_key(p):
    return math.inf if str(p) == "inf" else float(p)


def _pstar_label(p):
    return "∞" if not math.isfinite(p) else f"{p:g}"


def shear_points(done, stages=SHEAR_STAGES):
    """``results.shear_points`` of the report's shear stages."""
    return _shear_points(done, stages)


def _strain(run):
    return float(run.params.get("strain", 2.0))    # 2: shear.in's default


def _curves(levels):
    keys = sorted({(r["curve"], r["seed"]) for r in levels}, key=lambda c: (c[0] != "primary", c[0], c[1]))
    return [(c, sorted((r for r in levels if (r["curve"], r["seed"]) == c), key=lambda r: r["order"]))
            for c in keys]


RERUN_QUANTITIES = ("mu", "phi", "z_c", "z_d", "beta")


def _window(lo, hi, tau=float("nan")):
    if not math.isfinite(lo):
        return ""
    # a decay time longer than the window reaches is an extrapolation of a gentle slope
    return f"{lo:.2g}–{hi:.2g}" + (" (τ beyond it)" if tau > hi - lo else "")
