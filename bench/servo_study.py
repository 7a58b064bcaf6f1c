"""Which compression servo brings the levels of a compression to equilibrium?

From one rigid assembly at glass stiffness (N = 1000, kappa 1.14e5 at P* = 1, seed 1), load
P* 1e-3 -> PMAX with compress.in under each servo variant below, and print one row per level:
void ratio, steps, status and the three residuals of the deck's equilibrium test at the level's
end (max force / F1, max torque / (a F1), max |sigma_aa / P - 1|), which say what a CAP_HIT
missed. Where levels yield (regime II), the variants that halve and double Imax and the servo
band show whether the state a level reaches depends on the servo: compare Phi at the level's end.
The variants named k8400_* start from an assembly at kappa 8400 instead (the stiffness of the
shear preparations and of the protocol tests) and load to P* = 1: they decide the deck's
default servo.

  .venv/bin/python bench/servo_study.py [--work runs/servo_study] [--variants a,b] [--csv F]
      [--figure PREFIX] [--existing] [--include-csv OLD.csv]

--existing runs nothing and reports the levels the work folder has, those of a variant stopped
part-way included (its last level may be missing). --include-csv adds the rows of an earlier
--csv (variants run in another work folder, e.g. on another machine) to the table and figure,
ahead of this call's variants.

The decks and the plugin (build/granularwetplugin.so) are copied into the work folder on the
first call, and every run uses those copies: a later edit of inputs/ or rebuild of the plugin
does not change a study under way. Each run is skipped when its done.json exists (resumable).
"""

import argparse
import csv
import os
import shutil
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(REPO / "analysis"))

from granular_wet.protocols import summary_line  # noqa: E402
from protocol_check import GLASS, run  # noqa: E402

N = 1000
SOFT = 8400
FROM = "from"  # a variant that starts from another variant's final state instead of the assembly
PMAX = 0.1
BASE = {"Pstar": 1, "kappa": GLASS, "direction": "load", "Pmin": 1e-3, "Pmax": PMAX, "Imax": 0.01,
        "quench": 0.05, "maxsteps": 200000}
# name -> compress.in variables over BASE. At glass kappa the band is set by servo_steps (4):
# its stiffness bound servo_steps M edot dt is above P / gain at every level below P* ~ 1.
VARIANTS = {
    "stiffness": {"servo": "stiffness"},
    "adaptive": {"servo": "adaptive"},
    "adaptive_held": {"servo": "adaptive", "quench_when": "held"},
    "rate": {"servo": "rate"},
    "adaptive_held_drag0.5": {"servo": "adaptive", "quench_when": "held", "quench": 0.5},
    "adaptive_held_Imax0.005": {"servo": "adaptive", "quench_when": "held", "Imax": 0.005},
    "adaptive_held_Imax0.02": {"servo": "adaptive", "quench_when": "held", "Imax": 0.02},
    "adaptive_held_band0.5": {"servo": "adaptive", "quench_when": "held", "servo_steps": 2},
    "adaptive_held_band2": {"servo": "adaptive", "quench_when": "held", "servo_steps": 8},
    "hybrid": {"servo": "hybrid"},
    "hybrid_held": {"servo": "hybrid", "quench_when": "held"},
    # (to P* 0.0316 only: two of them fit one session side by side)
    "hybrid_Imax0.02": {"servo": "hybrid", "Imax": 0.02, "Pmax": 0.0316},
    # Regime II from one state: the hybrid servo's state at the end of P* 3.16e-3 (regime I,
    # where every level ends ok), then P* 5.62e-3 -> 0.0316 under each variant, so that the
    # variants differ only in the levels that yield.
    "hybrid_regime1": {"servo": "hybrid", "Pmax": 0.00316228},
    "hybrid_regime2": {"servo": "hybrid", "Pmin": 0.00562341, "Pmax": 0.0316, FROM: "hybrid_regime1"},
    "hybrid_regime2_Imax0.005": {"servo": "hybrid", "Imax": 0.005, "Pmin": 0.00562341, "Pmax": 0.0316,
                                 FROM: "hybrid_regime1"},
    "hybrid_regime2_band0.5": {"servo": "hybrid", "servo_steps": 2, "Pmin": 0.00562341, "Pmax": 0.0316,
                               FROM: "hybrid_regime1"},
    "hybrid_regime2_band2": {"servo": "hybrid", "servo_steps": 8, "Pmin": 0.00562341, "Pmax": 0.0316,
                             FROM: "hybrid_regime1"},
    # kappa 8400 (the shear preparations' and the protocol tests' stiffness), P* 1e-3 -> 1
    "k8400_stiffness": {"kappa": SOFT, "servo": "stiffness", "Pmax": 1},
    "k8400_hybrid": {"kappa": SOFT, "servo": "hybrid", "Pmax": 1},
    # the default servo's own rate and band halved and doubled, through the yielding levels
    "k8400_stiffness_Imax0.005": {"kappa": SOFT, "servo": "stiffness", "Imax": 0.005, "Pmax": 0.178},
    "k8400_stiffness_Imax0.02": {"kappa": SOFT, "servo": "stiffness", "Imax": 0.02, "Pmax": 0.178},
    "k8400_stiffness_band0.5": {"kappa": SOFT, "servo": "stiffness", "servo_steps": 2, "Pmax": 0.178},
    "k8400_stiffness_band2": {"kappa": SOFT, "servo": "stiffness", "servo_steps": 8, "Pmax": 0.178},
}


def frozen_inputs(work):
    """The decks this study runs: a copy of inputs/ made on the first call."""
    out = work / "inputs"
    if not out.exists():
        shutil.copytree(REPO / "inputs", out)
    return out


def frozen_plugin(work):
    """The plugin this study runs (a copy of build/'s made on the first call), for the decks'
    lmp through GRANULAR_WET_PLUGIN_DIR."""
    out = work / "plugin"
    if not (out / "granularwetplugin.so").exists():
        out.mkdir(parents=True, exist_ok=True)
        shutil.copy(REPO / "build" / "granularwetplugin.so", out)
    os.environ["GRANULAR_WET_PLUGIN_DIR"] = str(out)
    return out


def assembly(work, inputs, kappa=GLASS):
    """The assembly the variants at this kappa start from (seed 1)."""
    name = "assemble" if kappa == GLASS else f"assemble_k{kappa:g}"
    folder = run(inputs, "assemble.in", work / name, {"N": N, "seed": 1, "kappa": kappa})
    s = summary_line(folder / "stdout.txt", "ASSEMBLED")
    print(f"assembly at kappa {kappa:g}: z_c {s['z_c']}, steps {s['steps']}, drag from "
          f"{s.get('quench_reason', '?')}", flush=True)
    return folder


def levels(work, inputs, name, existing=False):
    """The level rows of a variant, run first unless done; existing: only the levels its folder
    has (a variant stopped part-way included), running nothing."""
    from granular_wet.protocols import read_levels

    folder = work / name
    if existing:
        if not (folder / "state.levels").exists():
            return []
    else:
        params = {**BASE, **VARIANTS[name]}
        start = assembly(work, inputs, params["kappa"]) / "state.restart"
        if FROM in params:
            parent = params.pop(FROM)
            levels(work, inputs, parent)
            start = work / parent / "state.restart"
        run(inputs, "compress.in", folder, params, start)
    lv = read_levels(folder / "state.levels")
    return [{"variant": name, "Pstar": float(lv["Pstar"][k]), "phi": float(lv["phi"][k]),
             "e": float(lv["e"][k]), "z_c": float(lv["z_c"][k]), "steps": int(lv["steps"][k]),
             "status": str(lv["status"][k]), "maxF": float(lv["force_residual"][k]),
             "maxT": float(lv["torque_residual"][k]), "maxdev": float(lv["stress_residual"][k])}
            for k in range(len(lv["Pstar"]))]


def read_rows(path):
    """The rows of an earlier --csv, with the types levels() gives."""
    kinds = {"Pstar": float, "phi": float, "e": float, "z_c": float, "steps": int, "maxF": float,
             "maxT": float, "maxdev": float}
    with open(path, newline="") as f:
        return [{k: kinds.get(k, str)(v) for k, v in r.items()} for r in csv.DictReader(f)]


def plot_levels(rows, path):
    """Void ratio against P* for each variant; open markers: the level ended CAP_HIT."""
    import numpy as np
    from granular_wet.figures import _plt, _save

    fig, ax = _plt().subplots(figsize=(6, 4.5))
    for k, name in enumerate(dict.fromkeys(r["variant"] for r in rows)):
        sel = [r for r in rows if r["variant"] == name]
        p = np.array([r["Pstar"] for r in sel])
        e = np.array([r["e"] for r in sel])
        ok = np.array([r["status"] == "ok" for r in sel])
        line, = ax.plot(p, e, "-", lw=0.8, label=name)
        ax.plot(p[ok], e[ok], "o", color=line.get_color(), ms=5)
        ax.plot(p[~ok], e[~ok], "o", mfc="none", color=line.get_color(), ms=5)
    ax.plot([], [], "ko", mfc="none", label="open: CAP_HIT (not in equilibrium)")
    ax.set_xscale("log")
    ax.set_xlabel(r"$P^* = a^2 P / F_0$")
    ax.set_ylabel(r"void ratio $e$")
    ax.set_title(f"compress.in servos, N = {N}")
    ax.legend(fontsize=7)
    return _save(fig, path)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--work", type=Path, default=REPO / "runs" / "servo_study")
    p.add_argument("--variants", default=",".join(VARIANTS), help="comma-separated, of: " + ", ".join(VARIANTS))
    p.add_argument("--csv", type=Path, help="write the rows here too")
    p.add_argument("--figure", type=Path, help="write the e(P*) figure here (PNG and SVG)")
    p.add_argument("--existing", action="store_true",
                   help="run nothing: tables and figure from the levels the work folder has")
    p.add_argument("--include-csv", type=Path, help="rows of an earlier --csv to report too")
    a = p.parse_args(argv)
    names = a.variants.split(",")
    unknown = [n for n in names if n not in VARIANTS]
    if unknown:
        p.error(f"unknown variant {', '.join(unknown)} (known: {', '.join(VARIANTS)})")
    work = a.work.resolve()
    work.mkdir(parents=True, exist_ok=True)
    inputs = frozen_inputs(work)
    frozen_plugin(work)
    rows = read_rows(a.include_csv) if a.include_csv else []
    for name in names:
        rows += levels(work, inputs, name, a.existing)
        if not rows:
            continue
        keys = list(rows[0])
        print("  ".join(f"{k:>10}" for k in keys))
        for r in (r for r in rows if r["variant"] == name):
            print("  ".join(f"{v:10.4g}" if isinstance(v, float) else f"{str(v):>10}" for v in r.values()), flush=True)
    if a.csv:
        a.csv.parent.mkdir(parents=True, exist_ok=True)
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    if a.figure:
        print("figure:", plot_levels(rows, a.figure))
    return rows


if __name__ == "__main__":
    main()
