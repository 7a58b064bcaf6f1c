"""Every example of examples/ runs on 1 and 2 ranks and reproduces its reference log's thermo
output (examples/log.*.NAME.g++.N, read with the wheel's lammps.formats.LogFile), and the
bridge example's force is the law computed by hand."""

import shutil
from pathlib import Path

import numpy as np
import pytest

from helpers import run_lmp

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
NAMES = sorted(p.name[3:] for p in EXAMPLES.glob("in.*"))


def _reference(name, nprocs):
    logs = sorted(EXAMPLES.glob(f"log.*.{name}.g++.{nprocs}"))
    assert logs, f"examples/ has no reference log for in.{name} on {nprocs} rank(s)"
    return logs[-1]


def _thermo(path):
    from lammps.formats import LogFile

    log = LogFile(str(path))
    assert not log.errors, log.errors
    return log.runs


def test_every_example_has_reference_logs_for_one_and_two_ranks():
    assert len(NAMES) >= 3
    for name in NAMES:
        for n in (1, 2):
            _reference(name, n)


def _run(name, nprocs, cwd):
    shutil.copy(EXAMPLES / f"in.{name}", cwd)
    r = run_lmp(cwd / f"in.{name}", nprocs=nprocs, cwd=cwd, timeout=300)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    return _thermo(cwd / "log.lammps")


@pytest.mark.parametrize("nprocs", [1, 2])
@pytest.mark.parametrize("name", NAMES)
def test_example_reproduces_its_reference_log(tmp_path, name, nprocs):
    got, ref = _run(name, nprocs, tmp_path), _thermo(_reference(name, nprocs))
    assert len(got) == len(ref)
    for run_got, run_ref in zip(got, ref):
        assert list(run_got) == list(run_ref)
        for key in run_ref:
            # the logs print 6 to 8 digits: agreement to the printed precision
            np.testing.assert_allclose(np.array(run_got[key], float), np.array(run_ref[key], float),
                                       rtol=2e-6, atol=1e-12, err_msg=f"in.{name}: {key}")


def test_the_bridge_example_follows_the_law(tmp_path):
    runs = _run("bridge_force", 1, tmp_path)
    pull = runs[-1]
    gap, force, law = (np.array(pull[k], float) for k in ("v_gap", "v_force", "v_maugis"))
    bridged = (gap > 0) & (gap <= 0.1)
    assert bridged.sum() > 20
    np.testing.assert_allclose(force[bridged], law[bridged], rtol=1e-6)
    assert np.all(force[gap > 0.1] == 0), "the bridge breaks at the rupture distance"
    approach = runs[0]
    apart = np.array(approach["v_gap"], float) > 0
    assert np.all(np.array(approach["v_force"], float)[apart] == 0), "no bridge before the first contact"


def test_the_tangential_dashpot_example_follows_the_law(tmp_path):
    """The slide of in.tangential_dashpot: the force on grain 2 is spring plus dashpot, by hand
    in the deck, and stays at the Coulomb bound once it reaches it."""
    (slide,) = _run("tangential_dashpot", 1, tmp_path)
    force, by_hand = (np.array(slide[k], float) for k in ("v_force", "v_by_hand"))
    moving = np.array(slide["Step"]) > 0
    np.testing.assert_allclose(force[moving], by_hand[moving], rtol=1e-9)
    # the dashpot is a good part of the force at first; then the bound, which the sum reaches
    assert force[0] > 0.1 and force[0] > 0.1 * force.max()
    assert np.sum(force == force.max()) >= 3 and np.sum(force < 0.99 * force.max()) >= 3


def test_the_viscous_bridge_example_follows_the_law(tmp_path):
    """The pull of in.viscous_bridge: the force on grain 2 is the capillary law plus the viscous
    force of the bridge, both by hand in the deck; the viscous part is not negligible."""
    pull = _run("viscous_bridge", 1, tmp_path)[-1]
    gap, force, by_hand, viscous = (np.array(pull[k], float) for k in ("v_gap", "v_force", "v_by_hand", "v_viscous"))
    bridged = (gap > 0) & (gap <= 0.1)
    assert bridged.sum() > 20
    np.testing.assert_allclose(force[bridged], by_hand[bridged], rtol=1e-6)
    assert np.abs(viscous[bridged]).max() > 0.5 * np.abs(force[bridged]).max()
    assert np.all(force[gap > 0.1] == 0)
