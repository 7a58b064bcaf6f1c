"""The recipes of docs/visualisation.md, run as written on a small sheared wet packing: the
LAMMPS lines write the dumps, the Python blocks read them (MDAnalysis and the package's
readers). The OVITO block is not run (no OVITO here)."""

import os
import re
import subprocess
from pathlib import Path

import numpy as np
from scenes import WET_FCC_PACKING

from granular_wet.session import lmp_command

REPO = Path(__file__).resolve().parents[2]
DOC = REPO / "docs" / "visualisation.md"

SCENE = WET_FCC_PACKING + """
fix 1 all nve/sphere
fix 2 all deform 1 xy erate 0.5 remap v flip yes
"""


def _blocks(kind):
    return re.findall(rf"```{kind}\n(.*?)```", DOC.read_text(), re.S)


def test_the_documented_recipes_run(tmp_path):
    (lammps,) = _blocks("lammps")
    # the doc's dump interval, shortened for the test
    deck = SCENE + lammps.replace(" 1000 ", " 100 ") + "run 300\n"
    (tmp_path / "in.scene").write_text(deck)
    p = subprocess.run(lmp_command("in.scene", options=("-nocite", "-screen", "none")),
                       cwd=tmp_path, capture_output=True, text=True, timeout=300,
                       env=dict(os.environ, OMP_NUM_THREADS="1"))
    assert p.returncode == 0, p.stderr
    blocks = _blocks("python")
    assert len(blocks) == 2
    here = os.getcwd()
    os.chdir(tmp_path)
    try:
        scope = {}
        exec(blocks[0], scope)              # MDAnalysis: the last frame's radii
        assert np.allclose(scope["radius"], 0.5) and len(scope["radius"]) == 108
        exec(blocks[1], scope)
    finally:
        os.chdir(here)
    # the indices point at the right grains, the flags are the pairs' own
    entries, frame = scope["entries"], scope["frame"]
    assert len(entries["id_i"]) > 0 and entries["id_i"].dtype == np.int64
    assert np.array_equal(frame["ids"][scope["i"]], entries["id_i"])
    assert np.array_equal(frame["ids"][scope["j"]], entries["id_j"])
    assert scope["distant"].sum() <= scope["bridged"].sum()
    assert np.all(entries["gap"][scope["distant"]] > 0)
    assert np.allclose(scope["radius"], 0.5)
