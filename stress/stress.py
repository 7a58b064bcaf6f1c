"""Numerical-stability stress suite: the protocol decks pushed to the edges of their range.

Every case runs the real decks (inputs/*.in) on a small packing, with stress/diagnostics.include
hooked in (-var extra) to record the kinetic and Hertz energies, the largest overlap and the
largest speed. A case passes when it either
  * finishes with finite energies and the largest overlap below max_overlap (0.1 d), or
  * stops with one of the package's clear errors (too large an overlap, a non-finite force), as
    a too large time step must;
and fails on anything else: a non-zero exit without an ERROR line, LAMMPS's "Lost atoms", NaN
in the diagnostics, a time-out. Where the energy balance applies (a fixed cell, or shear at fixed
L_y; see stress/diagnostics.include) the table gives its error,
  max_t |B(t) - B(0)| / max(|E(0)|, W, D),   B = KE + KE_rot + stored + dissipated - W,
with E(0) = KE + KE_rot + stored at the start, W the work of the cell and D the dissipated energy
at the end. The two long runs (1e6 steps) must keep it below LONG_TOLERANCE.

  .venv/bin/python stress/stress.py                 all cases (make stress), table + CSV
  .venv/bin/python stress/stress.py --list          the case names
  .venv/bin/python stress/stress.py CASE [CASE ...] only those
"""

import argparse
import math
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from granular_wet.results import write_table
from granular_wet.session import lmp_command  # noqa: E402

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
INPUTS = REPO / "inputs"
N = 300
OUR_ERRORS = ("overlap by", "non-finite force")    # the clear stops a blow-up must give


def lmp(deck, variables, cwd, timeout):
    cmd = lmp_command(deck, {"inputs": INPUTS, "extra": HERE / "diagnostics.include", **variables},
                      log="log.lammps", options=["-nocite"])
    t0 = time.time()
    try:
        p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout,
                           env=dict(os.environ, OMP_NUM_THREADS="1"))
        return p.returncode, p.stdout + p.stderr, time.time() - t0
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode(errors="replace") if isinstance(e.stdout, bytes) else (e.stdout or "")
        return None, out, time.time() - t0


def assembled(work, **extra):
    """An assembled state of N grains (made once per set of variables)."""
    tag = "asm" + "".join(f"_{k}{v}" for k, v in sorted(extra.items()))
    restart = work / f"{tag}.restart"
    if not restart.exists():
        rc, out, _ = lmp(INPUTS / "assemble.in", {"N": N, "seed": 5, "out": tag, "diag_file": f"{tag}.diag",
                                                   **extra}, work, 900)
        if rc != 0:
            raise RuntimeError(f"assembly {tag} failed:\n" + "\n".join(out.splitlines()[-5:]))
    return restart.name


# name -> (what, function(work) -> list of (deck, variables)); the last run is the one judged
def _shear(asm=None, **v):
    """Shear from an assembled state (assembly variables asm; V goes to both decks)."""
    def make(work):
        a = dict(asm or {})
        if "V" in v:
            a["V"] = v["V"]
        state = assembled(work, **a)
        return [("shear.in", {"in": state, "I": 0.1, "strain": 0.5, "every": 50, **v})]
    return make


def _compress(P, **v):
    def make(work):
        state = assembled(work)
        return [("compress.in", {"in": state, "Pmin": P, "Pmax": P, "Imax": 0.01, "maxsteps": 20000,
                                 "chunk": 1000, **v})]
    return make


CASES = {}
for m in (0.5, 1, 2, 5, 10):
    CASES[f"shear_dt{m:g}"] = (f"shear I 0.1, dt = {m:g} x default", _shear(dtfrac=0.02 * m))
    CASES[f"compress_dt{m:g}"] = (f"compress P* 1, dt = {m:g} x default", _compress(1, dtfrac=0.02 * m))
CASES.update({
    "compress_Pstar1e-3": ("compress to P* = 1e-3 (loose)", _compress(1e-3)),
    # kappa is given at P* = 1 and scales as P*^(-2/3): the default 8400 makes kappa 18 at
    # P* = 1e4 (overlaps ~ 5 % of d, beyond Hertz: a clear stop is the right outcome); glass
    # beads (kappa 1.14e5 at P* = 1) give kappa 245 there
    "compress_Pstar1e4": ("compress to P* = 1e4, kappa 8400 at P* 1 (18 at 1e4)", _compress(1e4)),
    "compress_Pstar1e4_glass": ("compress to P* = 1e4, glass kappa (245 at 1e4)",
                                _compress(1e4, kappa=1.14e5)),
    "shear_I0.562": ("shear at I = 0.562", _shear(I=0.562)),
    "shear_kappa1e3": ("shear, kappa = 1e3", _shear(kappa=1e3)),
    "shear_kappa1e6": ("shear, kappa = 1e6", _shear(kappa=1e6, strain=0.05)),
    "shear_V1e-4": ("assemble + shear, V = 1e-4 a^3", _shear(V=1e-4)),
    "shear_V8e-3": ("assemble + shear, V = 8e-3 a^3", _shear(V=8e-3)),
    "shear_polydisperse3": ("assemble (phi0 0.1) + shear, diameters 0.5-1.5 (ratio 3)",
                            _shear(asm={"dratio": 3, "phi0": 0.1})),
    # the energy balance with every channel: wet, frictional, damped, bridges forming and
    # breaking, work done by the Lees-Edwards boundary (L_y fixed: gain 0)
    "shear_fixed_Ly": ("shear I 0.1 at fixed L_y (energy balance)", _shear(gain=0)),
})


# Velocity Verlet conserves a shadow energy: the Hertz energy errs by ~(dt/t_coll)^2 during
# each collision and the errors of the ~40 000 collisions of the 1e6-step run add up like a
# random walk. At dt = t_coll / 80 (about the decks' dtfrac 0.02) the measured worst deviation
# is 4e-4 of E0: the stated tolerance is 1e-3.
LONG_TOLERANCE = 1e-3


def energy_error(diag):
    """The balance error of a diagnostics file (NaN where the balance does not apply)."""
    if not diag.exists():
        return float("nan")
    try:
        d = np.loadtxt(diag, comments="#", ndmin=2)
    except ValueError:    # a line cut by a time-out or a crash: the run is judged on its own
        return float("nan")
    if d.shape[0] < 2 or d.shape[1] < 10 or not np.all(d[:, 9] == 1):
        return float("nan")
    ke, ke_rot, stored, dissipated, work = d[:, 1], d[:, 5], d[:, 6], d[:, 7], d[:, 8]
    balance = ke + ke_rot + stored + dissipated - work
    scale = max(abs(ke[0] + ke_rot[0] + stored[0]), abs(work[-1]), abs(dissipated[-1]))
    return float(np.max(np.abs(balance - balance[0])) / scale)


def long_sheared(work, steps):
    """A wet, frictional, damped packing sheared at fixed L_y for `steps` steps in one run."""
    state = assembled(work)
    # the decks' time step at P* = 1, kappa 8400 (granular_wet_params.include), so that the
    # strain below is `steps` steps at I = 0.1 (gdot = 0.1 with P = 1)
    etilde = 8400 ** 1.5
    overlap1 = (3.0 / etilde) ** (2 / 3)
    dt = 0.02 * math.pi * math.sqrt(0.5 / (etilde * math.sqrt(overlap1) / 2))
    strain = steps * 0.1 * dt
    rc, out, wall = lmp(INPUTS / "shear.in", {"in": str(work / state), "I": 0.1, "gain": 0, "strain": strain, "every": 1000, "out": "long_sheared",
                                              "diag_every": 1000, "diag_file": "long_sheared.diag"},
                        work, 3600)
    return rc, out, wall, work / "long_sheared.diag"


def long_run(work, steps):
    """Dry, frictionless, undamped grains in a periodic box: KE + Hertz energy must stay put.
    Impacts at speed ~1 (kT = 1) last t_coll = 0.0165; dt = 2e-4 = t_coll / 80."""
    deck = work / "long.in"
    deck.write_text(f"""
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
boundary p p p
region box block 0 3.2 0 3.2 0 3.2
create_box 1 box
create_atoms 1 random 20 77 NULL overlap 1.0 maxtry 1000
set type 1 diameter 1.0 density {6 / math.pi!r}
velocity all create 1.0 4 mom yes rot no
pair_style granular/wet
pair_coeff * * young {8400**1.5 * 0.91!r} poisson 0.3 friction 0 damping 0
neighbor 0.1 bin
neigh_modify every 1 delay 0 check yes
timestep 2e-4
fix 1 all nve/sphere
include {INPUTS / 'granular_wet_extra.include'}
thermo 100000
run {steps}
""")
    rc, out, wall = lmp(deck, {"diag_every": 1000, "diag_file": "long.diag"}, work, 1800)
    return rc, out, wall, work / "long.diag"


def judge(rc, out, diag):
    """(outcome, passed, max overlap / d, note)"""
    errors = [l for l in out.splitlines() if "ERROR" in l]
    overlap = float("nan")
    nan = False
    if diag.exists():
        data = np.loadtxt(diag, comments="#", ndmin=2)
        if data.size:
            overlap = float(np.nanmax(data[:, 3]))
            nan = not np.all(np.isfinite(data[:, 1:]))
    if rc is None:
        return "TIME-OUT", False, overlap, ""
    if "Lost atoms" in out:
        return "LOST ATOMS", False, overlap, errors[-1] if errors else ""
    if rc == 0:
        if nan:
            return "NaN in the diagnostics", False, overlap, ""
        if overlap >= 0.1:
            return "overlap beyond max_overlap", False, overlap, ""
        return "ok", True, overlap, ""
    if errors and any(k in errors[-1] for k in OUR_ERRORS):
        return "clear stop", True, overlap, errors[-1].split("ERROR")[-1].strip(": ")
    return f"exit {rc}", False, overlap, errors[-1] if errors else "(no ERROR line)"


def steps_of(out):
    return sum(int(s) for s in re.findall(r"^Loop time of \S+ on \d+ procs for (\d+) steps", out, re.M))


LONG = {"long_conservative": (long_run, "20 grains, dry frictionless undamped, fixed cell"),
        "long_sheared": (long_sheared, "300 wet grains, mu 0.3, zeta 0.8, sheared at fixed L_y")}


def run_case(name, work, long_steps=1_000_000):
    work.mkdir(parents=True, exist_ok=True)
    if name in LONG:
        run, what = LONG[name]
        rc, out, wall, diag = run(work, long_steps)
        outcome, passed, overlap, note = judge(rc, out, diag)
        err = energy_error(diag)
        totals = ""
        try:
            last = np.loadtxt(diag, comments="#", ndmin=2)[-1]
            totals = f" (work {last[8]:.4g}, dissipated {last[7]:.4g})"
        except (OSError, ValueError, IndexError):
            pass
        note = "; ".join(x for x in (note, f"energy balance error {err:.2e} over {long_steps} steps{totals}; "
                                           f"tolerance {LONG_TOLERANCE:g}") if x)
        if passed and not err < LONG_TOLERANCE:
            outcome, passed = "energy drift", False
        return {"case": name, "what": f"{long_steps} steps, {what}",
                "steps": steps_of(out), "outcome": outcome, "passed": passed,
                "max_overlap_over_d": overlap, "energy_error": err, "wall_s": round(wall, 1), "note": note}
    what, make = CASES[name]
    folder = work / name
    folder.mkdir(exist_ok=True)
    t0 = time.time()
    try:
        runs = make(work)
    except RuntimeError as e:
        return {"case": name, "what": what, "steps": 0, "outcome": "assembly failed", "passed": False,
                "max_overlap_over_d": float("nan"), "energy_error": float("nan"),
                "wall_s": round(time.time() - t0, 1), "note": str(e)[:160]}
    for deck, v in runs:
        restart = v.get("in")
        if restart:
            v = {**v, "in": str(work / restart)}
        rc, out, _ = lmp(INPUTS / deck, {**v, "out": "state", "diag_file": "diag.txt"}, folder, 1800)
    outcome, passed, overlap, note = judge(rc, out, folder / "diag.txt")
    return {"case": name, "what": what, "steps": steps_of(out), "outcome": outcome, "passed": passed,
            "max_overlap_over_d": overlap, "energy_error": energy_error(folder / "diag.txt"),
            "wall_s": round(time.time() - t0, 1), "note": note}


def main(argv=None):
    p = argparse.ArgumentParser(prog="python stress/stress.py", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("cases", nargs="*", help="case names (default: all)")
    p.add_argument("--list", action="store_true", help="list the cases and exit")
    p.add_argument("--work", type=Path, default=REPO / "build" / "stress")
    p.add_argument("--long-steps", type=int, default=1_000_000)
    p.add_argument("--csv", type=Path)
    a = p.parse_args(argv)
    names = list(CASES) + list(LONG)
    if a.list:
        for n in names:
            print(n)
        return 0
    bad = [c for c in a.cases if c not in names]
    if bad:
        p.error(f"unknown case(s) {', '.join(bad)}; --list shows them")
    rows = []
    for k, name in enumerate(a.cases or names):
        r = run_case(name, a.work, a.long_steps)
        rows.append(r)
        print(f"[{k + 1}/{len(a.cases or names)}] {name}: {r['outcome']} in {r['wall_s']} s",
              file=sys.stderr, flush=True)
    print(f"\n{'case':22s} {'steps':>9s} {'outcome':>13s} {'max ovl/d':>9s} {'E error':>9s} {'wall s':>7s}  note")
    for r in rows:
        print(f"{r['case']:22s} {r['steps']:9d} {r['outcome']:>13s} {r['max_overlap_over_d']:9.2e} "
              f"{r['energy_error']:9.2e} {r['wall_s']:7.1f}  {r['note'][:110]}")
    failed = [r["case"] for r in rows if not r["passed"]]
    print(f"\n{len(rows) - len(failed)}/{len(rows)} cases passed" + (f"; FAILED: {', '.join(failed)}" if failed else ""))
    if a.csv:
        write_table(a.csv, rows)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
