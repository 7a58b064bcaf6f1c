"""How long granular_wet.readers.read_dump_atoms takes against MDAnalysis alone on one dump.

Writes a synthetic dump custom file (FRAMES frames of N atoms, id type x y z vx vy vz radius
at %.17g, a triclinic box) unless --dump names one, then times, in this process, our reader
(which checks every row and returns float64 values) and a bare MDAnalysis pass over the same
frames (Universe(path, format="LAMMPSDUMP") and one iteration of its trajectory, float32, no
checks). Prints the medians of --repeats runs and their ratio.

  .venv/bin/python bench/read_dump.py [--frames 31] [--atoms 4096] [--repeats 3] [--dump FILE]
"""

import argparse
import statistics
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

from granular_wet.readers import read_dump_atoms


def write_dump(path, frames, atoms, seed=1):
    rng = np.random.default_rng(seed)
    with open(path, "w") as f:
        for t in range(frames):
            f.write(f"ITEM: TIMESTEP\n{t * 1000}\nITEM: NUMBER OF ATOMS\n{atoms}\n"
                    "ITEM: BOX BOUNDS xy xz yz pp pp pp\n0 20 0.5\n0 20 0\n0 20 0\n"
                    "ITEM: ATOMS id type x y z vx vy vz radius\n")
            ids = rng.permutation(atoms) + 1
            x, v = rng.random((atoms, 3)) * 20, rng.normal(size=(atoms, 3))
            f.writelines(f"{ids[k]} 1 {x[k, 0]:.17g} {x[k, 1]:.17g} {x[k, 2]:.17g} {v[k, 0]:.17g} "
                         f"{v[k, 1]:.17g} {v[k, 2]:.17g} 0.5\n" for k in range(atoms))


def mdanalysis_pass(path):
    import MDAnalysis

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = MDAnalysis.Universe(str(path), format="LAMMPSDUMP")
        for ts in u.trajectory:
            ts.positions.sum()


def median_seconds(fn, repeats):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--frames", type=int, default=31)
    p.add_argument("--atoms", type=int, default=4096)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--dump", type=Path, help="time this dump instead of a synthetic one")
    a = p.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        path = a.dump
        if path is None:
            path = Path(tmp) / "atoms.dump"
            write_dump(path, a.frames, a.atoms)
        ours = median_seconds(lambda: read_dump_atoms(path), a.repeats)
        mda = median_seconds(lambda: mdanalysis_pass(path), a.repeats)
    print(f"{path.name if a.dump else f'{a.frames} frames x {a.atoms} atoms'}: read_dump_atoms "
          f"{ours:.2f} s, MDAnalysis alone {mda:.2f} s (ratio {ours / mda:.2f}; median of {a.repeats})")


if __name__ == "__main__":
    main()
