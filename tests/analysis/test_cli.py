"""Every subcommand of python -m granular_wet has --help; bad inputs give one error line."""

import subprocess
import sys

import pytest

CLI = [sys.executable, "-m", "granular_wet"]


@pytest.mark.parametrize("sub", [[], ["campaign"], ["report"], ["figures"], ["demo"], ["restitution"]])
def test_help(sub):
    r = subprocess.run(CLI + sub + ["--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "usage" in r.stdout.lower()


@pytest.mark.parametrize("args,message", [
    (["report", "/nonexistent.csv"], "No such file"),
    (["figures", "/nonexistent.csv"], "No such file"),
    (["campaign", "status", "/nonexistent.toml"], "no such campaign file"),
])
def test_missing_files(args, message):
    r = subprocess.run(CLI + args, capture_output=True, text=True)
    assert r.returncode == 2
    assert message in r.stderr and "Traceback" not in r.stderr


def test_empty_results_table(tmp_path):
    p = tmp_path / "empty.csv"
    p.write_text("")
    r = subprocess.run(CLI + ["report", str(p)], capture_output=True, text=True)
    assert r.returncode == 2 and "empty results table" in r.stderr
