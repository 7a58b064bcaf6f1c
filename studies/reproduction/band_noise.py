"""Is the fast runs' band index above the uniform-shear reference noise? (notes.md, band indices)

For every archived shear_fast/_slow/_vslow run of the reproduction campaign: the band index of
the mean profile (last half), the uniform-shear reference with each bin's error from 2, 4, 8
and 16 batch means (fewer batches: the largest error estimate), the z of the index above it,
and the correlation between the two halves' deviations from a straight line (near 1: the
same non-uniform shape in both halves, not noise).

  .venv/bin/python studies/reproduction/band_noise.py
"""

import argparse
import sys

import numpy as np

import reproduction
from granular_wet import campaign
from granular_wet.fits import shear_band_index, uniform_shear_band_index
from granular_wet.results import late_velocity_profiles


def main(argv=None):
    argparse.ArgumentParser(prog="studies/reproduction/band_noise.py", description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args(argv)
    settings, runs = campaign.load(reproduction.CAMPAIGN)
    stages = ("shear_fast", "shear_slow", "shear_vslow")
    done, _ = reproduction.finished_runs(settings, [r for r in runs if r.stage in stages])
    for r, f in done:
        y, late, jump = late_velocity_profiles(f)
        idx = shear_band_index(y, late.mean(0), period=1.0, jump=jump)
        out = [f"{r.stage[6:]:5s} P* {str(r.params['Pstar']):6s} I {r.params['I']:<7} index {idx:.3f}"]
        for nb in (2, 4, 8, 16):
            v_err = np.std([q.mean(0) for q in np.array_split(late, nb)], axis=0, ddof=1) / np.sqrt(nb)
            u, sd = uniform_shear_band_index(y, v_err, jump)
            out.append(f"{nb:2d} batches: ref {u:.3f} ± {sd:.3f} z {(idx - u) / sd:5.1f}")
        dev = [h.mean(0) - h.mean() - jump * (y - 0.5) for h in np.array_split(late, 2)]
        out.append(f"halves corr {np.corrcoef(dev[0], dev[1])[0, 1]:+.2f}")
        print(" | ".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
