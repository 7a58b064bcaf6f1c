"""The fast part of the stability stress suite (the whole suite: make stress)."""

import importlib.util
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("stress", REPO / "stress" / "stress.py")
stress = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(stress)


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("stress")


@pytest.mark.slow
def test_ten_times_the_time_step_stops_with_a_clear_error(work):
    r = stress.run_case("shear_dt10", work)
    assert r["passed"] and r["outcome"] == "clear stop", r
    assert "overlap by" in r["note"] and "time step is too large" in r["note"]


def test_default_time_step_shears_with_small_overlaps(work):
    r = stress.run_case("shear_dt1", work)
    assert r["passed"] and r["outcome"] == "ok", r
    assert 0 < r["max_overlap_over_d"] < 0.01


# 1e5 steps of the two 1e6-step runs of make stress: dry frictionless undamped grains in a fixed
# cell, and wet, frictional, damped grains (bridges forming and breaking) sheared at fixed L_y
@pytest.mark.parametrize("case", ["long_conservative", pytest.param("long_sheared", marks=pytest.mark.slow)])
def test_long_runs_keep_their_energy_balance(work, case):
    r = stress.run_case(case, work, long_steps=100_000)
    assert r["passed"] and r["outcome"] == "ok", r
    assert r["steps"] == 100_000
    assert r["energy_error"] < stress.LONG_TOLERANCE


def test_judge_flags_silent_failures(tmp_path):
    diag = tmp_path / "d.txt"
    diag.write_text("# step ke pe max_overlap_over_d max_speed\n0 1 0 0.001 1\n100 nan 0 0.001 1\n")
    assert stress.judge(0, "", diag)[:2] == ("NaN in the diagnostics", False)
    assert stress.judge(1, "ERROR: Lost atoms: original 300 current 299", diag)[:2] == ("LOST ATOMS", False)
    assert stress.judge(1, "Segmentation fault", diag)[1] is False
    assert stress.judge(None, "", diag)[:2] == ("TIME-OUT", False)


def test_energy_error_only_where_the_balance_applies(tmp_path):
    diag = tmp_path / "d.txt"
    head = "# step ke pe max_overlap_over_d max_speed ke_rot stored dissipated work balance_applies\n"
    diag.write_text(head + "0 10 0 0 1 0 -1 0 0 1\n100 4 0 0 1 0.5 -2 6.5 0 1\n")
    assert stress.energy_error(diag) == 0.0
    diag.write_text(head + "0 10 0 0 1 0 -1 0 0 1\n100 4 0 0 1 0.5 -2 6.4 0 1\n")
    assert abs(stress.energy_error(diag) - 0.1 / 9.0) < 1e-12
    diag.write_text(head + "0 10 0 0 1 0 -1 0 0 0\n100 4 0 0 1 0.5 -2 6.5 0 0\n")
    assert stress.energy_error(diag) != stress.energy_error(diag)    # NaN: does not apply
    diag.write_text(head + "0 10 0 0 1 0 -1 0 0 1\n100 4 0 0 1 0.5 -2 6")    # cut short
    assert stress.energy_error(diag) != stress.energy_error(diag)
