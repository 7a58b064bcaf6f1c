"""The benchmark scripts run from a fresh build and report sane physics (no timing checks)."""

import csv
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PY = sys.executable


def _rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_throughput_on_a_small_random_packing(tmp_path):
    out = tmp_path / "t.csv"
    r = subprocess.run([PY, str(REPO / "bench" / "throughput.py"), "--natoms", "400", "--steps", "50",
                        "--warmup", "10", "--repeats", "1", "--styles", "dry", "wet", "tally", "hertz",
                        "--data-dir", str(tmp_path), "--csv", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    rows = {row["style"]: row for row in _rows(out)}
    assert set(rows) == {"dry", "wet", "tally", "hertz"}
    for s in ("dry", "wet", "tally"):
        assert float(rows[s]["median_particle_steps_per_s"]) > 0
        assert 4.0 < float(rows[s]["z_c"]) < 8.0          # a jammed random packing
    assert float(rows["dry"]["z_d"]) == 0.0               # no liquid, no distant bridges
    assert int(rows["hertz"]["natoms"]) == 400
    assert (tmp_path / "packing_400.data").exists()     # cached for the next call


def test_collision_converges_to_the_exact_contact_law(tmp_path):
    out = tmp_path / "c.csv"
    r = subprocess.run([PY, str(REPO / "bench" / "collision.py"), "--zeta", "0", "0.8",
                        "--fractions", "0.04", "0.02", "0.01", "--csv", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    rows = _rows(out)
    by = {(int(x["time_order"]), float(x["zeta"]), float(x["dt_over_collision"])): x for x in rows}
    assert (1, 0.0, 0.01) not in by    # undamped and frictionless: the time order does not matter

    def error(mode, zeta, frac, key="peak_rel_error"):
        return abs(float(by[(mode, zeta, frac)][key]))

    for mode, zeta in ((2, 0.0), (2, 0.8), (1, 0.8)):
        # the errors shrink with dt, and at dt = t_coll / 100 they are small
        assert error(mode, zeta, 0.01) < error(mode, zeta, 0.04)
        assert error(mode, zeta, 0.01) < 0.01
        assert error(mode, zeta, 0.01, "e_error") < 2e-3
    assert error(2, 0.0, 0.01, "e_error") < 1e-5   # elastic: energy is conserved
    # the damped collision is second order in the peak overlap at time_order 2, first at 1
    for frac in (0.02, 0.01):
        assert error(2, 0.8, 2 * frac) / error(2, 0.8, frac) > 3.0
        assert 1.4 < error(1, 0.8, 2 * frac) / error(1, 0.8, frac) < 2.5
    assert error(2, 0.8, 0.02) < 0.2 * error(1, 0.8, 0.02)


def test_pareto_scaling_ab_and_profile_scripts_explain_their_use():
    for script in ("pareto.py", "scaling.py", "ab.py", "profile.py", "servo_collapse.py", "boundary_shear.py",
                   "read_dump.py"):
        r = subprocess.run([PY, str(REPO / "bench" / script), "--help"], capture_output=True, text=True)
        assert r.returncode == 0 and "usage" in r.stdout


def test_pareto_without_runs_is_a_clear_error(tmp_path):
    r = subprocess.run([PY, str(REPO / "bench" / "pareto.py"), str(tmp_path)], capture_output=True, text=True)
    assert r.returncode != 0 and "no finished shear runs" in r.stderr


def test_ab_refuses_a_missing_plugin(tmp_path):
    r = subprocess.run([PY, str(REPO / "bench" / "ab.py"), str(tmp_path / "old.so"), str(tmp_path / "new.so")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "no such plugin file" in r.stderr


def test_boundary_shear_names_the_missing_state():
    r = subprocess.run([PY, str(REPO / "bench" / "boundary_shear.py"), "--pstar", "7"], capture_output=True, text=True)
    assert r.returncode != 0 and "no prepared state for P* 7" in r.stderr and "give --state" in r.stderr


def test_pareto_pairs_each_run_with_the_reference_of_its_own_seed():
    """With several assemblies, a time step's deviation is taken against the smallest step of the
    same seed (seed scatter is not a time-step error), and the mean over the seeds comes with the
    standard error of the seeds' deviations."""
    sys.path.insert(0, str(REPO / "bench"))
    import pareto

    def row(stage, seed, dtfrac, mu):
        r = {"stage": stage, "run": f"dtfrac{dtfrac}__seed{seed}", "seed": str(seed), "dtfrac": dtfrac,
             "seconds_per_strain": 1.0 / dtfrac}
        for q in ("mu", "phi", "z_c"):
            r[q], r[q + "_err"] = (mu, 0.001) if q == "mu" else (0.5, 0.001)
        return r

    # seed 12 sits 0.05 above seed 11 at every step; the step error is -0.01 and -0.03 per seed
    rows = [row("dry_dt", 11, 0.01, 0.30), row("dry_dt", 11, 0.04, 0.29),
            row("dry_dt", 12, 0.01, 0.35), row("dry_dt", 12, 0.04, 0.32),
            row("dry_dt_order1", 12, 0.04, 0.34)]
    pareto.add_errors(rows)
    devs = {(r["stage"], r["seed"], r["dtfrac"]): r["mu_dev"] for r in rows}
    assert devs[("dry_dt", "11", 0.04)] == pytest.approx(-0.01)
    assert devs[("dry_dt", "12", 0.04)] == pytest.approx(-0.03)
    assert devs[("dry_dt_order1", "12", 0.04)] == pytest.approx(-0.01)
    (mean,) = [r for r in pareto.over_seeds(rows) if r["stage"] == "dry_dt"]
    assert mean["seeds"] == 2 and mean["mu_dev"] == pytest.approx(-0.02)
    assert mean["mu_dev_err"] == pytest.approx(0.01)    # std of (-0.01, -0.03) / sqrt(2)
