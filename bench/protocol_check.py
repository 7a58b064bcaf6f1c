"""Old against new protocols at N = 1000: the table of the round-2 corrections.

Runs the decks of a git reference (OLD, default the last commit before the corrections) and the
current ones side by side, in one work folder (resumable: a step whose outputs exist is not run
again), and prints one table:

* assembly (kappa 8400, seeds 1-3; glass kappa, seed 1): steps, time, z_c and the rigidity of the
  final network (granular_wet.rigidity: floppy modes that are not rattlers', whether one changes
  the volume, K/K_aff), and when the drag started;
* compression from the glass assembly of seed 1, loading P* 1e-3 -> 0.1: e and status per level,
  for the old protocol and for the new assembly with each servo variant given;
* compression_k8400: the old protocol's row of bench/servo_study.py's kappa 8400 compression
  (its assembly of seed 1, loading P* 1e-3 -> 1, the same compress.in variables);
* shear at kappa 8400 (seed 1, one level prepared at P*): mu* = <sigma12>/<sigma22> and Phi
  (steady means, granular_wet.results.summarize_shear) at I = 0.01, and the shear rate across
  the periodic boundary over the imposed one at I = 0.1.

  .venv/bin/python bench/protocol_check.py --work runs/protocol_check [--old REF] [--csv FILE]
      [--only assembly,compression,compression_k8400,shear]

The old decks come from `git archive OLD inputs`; both use the current plugin (the decks pass
the law explicitly: the old ones used 'paper', the new ones use 'radius').
"""

import argparse
import csv
import json
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
sys.path.insert(0, str(REPO / "analysis"))

from granular_wet.protocols import summary_line  # noqa: E402
from granular_wet.session import lmp_command  # noqa: E402

N = 1000
GLASS = 1.14e5
COMPRESS = {"Pstar": 1, "kappa": GLASS, "direction": "load", "Pmin": 1e-3, "Pmax": 0.1, "Imax": 0.01,
            "quench": 0.05, "maxsteps": 200000}
# servo variants of the new protocol: name -> compress.in variables over COMPRESS
VARIANTS = {"adaptive": {"servo": "adaptive"},
            "adaptive, drag when held": {"servo": "adaptive", "quench_when": "held"}}


def decks(work, ref):
    """The inputs/ of git reference `ref` (None: the work tree's), as a folder."""
    if ref is None:
        return REPO / "inputs"
    out = work / f"inputs-{ref}"
    if not out.exists():
        out.mkdir(parents=True)
        archive = subprocess.run(["git", "-C", str(REPO), "archive", ref, "inputs"], check=True,
                                 capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(out), "--strip-components", "1"], input=archive, check=True)
    return out


def run(inputs, deck, folder, params, restart_in=None):
    """Run a deck in `folder` (outputs state.*), as the campaign runner does; skipped when
    done.json is there. Returns the folder."""
    folder.mkdir(parents=True, exist_ok=True)
    if (folder / "done.json").exists():
        return folder
    cmd = lmp_command(inputs / deck, {"inputs": inputs, "out": "state",
                                      **({"in": restart_in} if restart_in else {}), **params}, log="log.lammps")
    t0 = time.time()
    with open(folder / "stdout.txt", "w") as log:
        p = subprocess.run(cmd, cwd=folder, stdout=log, stderr=subprocess.STDOUT)
    if p.returncode:
        raise RuntimeError(f"{folder}: {deck} failed (exit {p.returncode}), see {folder / 'stdout.txt'}")
    (folder / "done.json").write_text(json.dumps({"params": params, "wall_seconds": time.time() - t0,
                                                  "versions": {}, "deck": deck}))
    print(f"  {folder.relative_to(folder.parents[2])}: {time.time() - t0:.0f} s", flush=True)
    return folder


def network(folder, new_inputs):
    """Rigidity of a state's final network (from the assembly's dumps, or written from its
    restart file by the current network.in)."""
    from granular_wet.rigidity import from_dumps

    if not (folder / "state.grains").exists():
        subprocess.run(lmp_command(new_inputs / "network.in", {"inputs": new_inputs, "in": "state.restart",
                                                               "out": "state"}),
                       cwd=folder, check=True, capture_output=True)
    return from_dumps(folder / "state.grains", folder / "state.pairs", friction=0.3)


def assemblies(work, old, new, rows):
    for kappa, seeds in ((8400, (1, 2, 3)), (GLASS, (1,))):
        for seed in seeds:
            for label, inputs in (("old", old), ("new", new)):
                f = run(inputs, "assemble.in", work / label / f"assemble_k{kappa:g}_s{seed}",
                        {"N": N, "seed": seed, "kappa": kappa})
                s, rig = summary_line(f / "stdout.txt", "ASSEMBLED"), network(f, new)
                rows.append({"part": "assembly", "protocol": label, "kappa": kappa, "seed": seed,
                             "steps": int(s["steps"]), "time": float(s["time"]), "z_c": float(s["z_c"]),
                             "quench": s.get("quench_reason", "at percolation"),
                             "floppy_nonrattler": rig.n_floppy_nonrattler, "rattlers": rig.n_rattlers,
                             "volume_floppy": rig.volume_floppy, "K_over_Kaff": rig.bulk_ratio})


def compressions(work, old, new, rows):
    from granular_wet.protocols import read_levels

    cases = [("old", old, "assemble_k114000_s1", {})] + \
            [(f"new ({name})", new, "assemble_k114000_s1", v) for name, v in VARIANTS.items()]
    for label, inputs, asm, extra in cases:
        parent = work / label.split()[0] / asm
        f = run(inputs, "compress.in", work / "compress" / label.replace(" ", "_").replace(",", ""),
                {**COMPRESS, **extra}, parent / "state.restart")
        lv = read_levels(f / "state.levels")
        for k in range(len(lv["Pstar"])):
            rows.append({"part": "compression", "protocol": label, "Pstar": float(lv["Pstar"][k]),
                         "e": float(lv["e"][k]), "z_c": float(lv["z_c"][k]), "steps": int(lv["steps"][k]),
                         "status": str(lv["status"][k])})


def compressions_k8400(work, old, new, rows):
    from granular_wet.protocols import read_levels

    asm = run(old, "assemble.in", work / "old" / "assemble_k8400_s1", {"N": N, "seed": 1, "kappa": 8400})
    f = run(old, "compress.in", work / "compress" / "old_k8400", {**COMPRESS, "kappa": 8400, "Pmax": 1},
            asm / "state.restart")
    lv = read_levels(f / "state.levels")
    for k in range(len(lv["Pstar"])):
        rows.append({"part": "compression", "protocol": "old, kappa 8400", "Pstar": float(lv["Pstar"][k]),
                     "e": float(lv["e"][k]), "phi": float(lv["phi"][k]), "z_c": float(lv["z_c"][k]),
                     "steps": int(lv["steps"][k]), "status": str(lv["status"][k])})


def shears(work, old, new, rows):
    from granular_wet.results import summarize_shear

    for label, inputs in (("old", old), ("new", new)):
        asm = work / label / "assemble_k8400_s1"
        for pstar, rates in (("inf", (0.1,)), (1, (0.1, 0.01)), (0.436, (0.01,))):
            prep_vars = {"single": "yes", "Pstar": pstar, "kappa": 8400, "quench": 0.05, "Imax": 0.01,
                         "maxsteps": 400000}
            prep = run(inputs, "compress.in", work / label / f"prepare_P{pstar}", prep_vars, asm / "state.restart")
            for I in rates:
                strain = 6 if I >= 0.1 else 4
                every = 200 if I >= 0.1 else 1000
                f = run(inputs, "shear.in", work / label / f"shear_P{pstar}_I{I}",
                        {"Pstar": pstar, "kappa": 8400, "I": I, "strain": strain, "every": every},
                        prep / "state.restart")
                s = summarize_shear(f)
                rows.append({"part": "shear", "protocol": label, "Pstar": pstar, "I": I,
                             "mu": s["mu"], "mu_err": s["mu_err"], "phi": s["phi"], "phi_err": s["phi_err"],
                             "boundary_rate": s.get("boundary_rate", float("nan")),
                             "boundary_rate_err": s.get("boundary_rate_err", float("nan")),
                             "steady": s["steady"]})


def _print(rows):
    for part in ("assembly", "compression", "shear"):
        sel = [r for r in rows if r["part"] == part]
        if not sel:
            continue
        keys = [k for k in sel[0] if k != "part"]
        print(f"\n{part}:\n" + "  ".join(f"{k:>12}" for k in keys))
        for r in sel:
            print("  ".join(f"{v:12.5g}" if isinstance(v, float) else f"{str(v):>12}" for v in (r[k] for k in keys)))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--work", type=Path, default=REPO / "runs" / "protocol_check")
    p.add_argument("--old", default="a01bf92", help="git reference of the old decks (default a01bf92)")
    p.add_argument("--only", default="assembly,compression,shear",
                   help="parts to run, comma-separated, of assembly, compression, compression_k8400, shear")
    p.add_argument("--csv", type=Path, help="write the rows here too")
    a = p.parse_args(argv)
    a.work = a.work.resolve()
    a.work.mkdir(parents=True, exist_ok=True)
    old, new = decks(a.work, a.old), decks(a.work, None)
    rows = []
    parts = {"assembly": assemblies, "compression": compressions, "compression_k8400": compressions_k8400,
             "shear": shears}
    for name in a.only.split(","):
        print(f"[{name}]", flush=True)
        parts[name](a.work, old, new, rows)
    _print(rows)
    if a.csv:
        a.csv.parent.mkdir(parents=True, exist_ok=True)
        keys = list(dict.fromkeys(k for r in rows for k in r))
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            w.writerows(rows)
    return rows


if __name__ == "__main__":
    main()
