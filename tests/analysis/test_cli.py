"""Every subcommand of python -m granular_wet has --help; bad inputs give one error line."""

import subprocess
import sys

import pytest

CLI = [sys.executable, "-m", "granular_wet"]


@pytest.mark.parametrize("sub", [[], ["campaign"], ["report"], ["figures"], ["demo"], ["restitution"]])
def test_help(sub):
    r = subprocess.run(CLI + sub + ["--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "usage" in r.stdout.lower()


def test_version_is_the_installed_package_version():
    from importlib.metadata import version

    import granular_wet

    r = subprocess.run(CLI + ["--version"], capture_output=True, text=True)
    assert r.returncode == 0
    assert r.stdout.strip() == f"granular_wet {version('granular-wet')}" == f"granular_wet {granular_wet.__version__}"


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


GOOD_ROW = ("run,Pstar,I,mu,mu_err,phi,phi_err,z_c,z_c_err,z_d,z_d_err,beta,beta_err,steady\n"
            "a,1,0.1,0.6,0.01,0.55,0.001,4.7,0.01,1.4,0.01,0.2,0.01,True\n")


@pytest.mark.parametrize("content", [
    b"\x00\x9f\xff garbage \x01\x02\n\xfe\xfe",                      # binary junk
    b"a,b\n1,2\n",                                                     # not a results table
    GOOD_ROW.encode()[:-30],                                           # cut mid-row
    b"run,Pstar,I,mu\nx,1,0.1,not-a-number\n",                         # wrong types
])
@pytest.mark.parametrize("sub", ["report", "figures"])
def test_garbled_results_give_one_error_line_and_keep_good_outputs(tmp_path, sub, content):
    bad = tmp_path / "results.csv"
    bad.write_bytes(content)
    out = tmp_path / "out"
    out.mkdir()
    keep = out / "report.md"
    keep.write_text("a good report from an earlier run\n")
    r = subprocess.run(CLI + [sub, str(bad), "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:") and "results.csv" in lines[0]
    assert keep.read_text() == "a good report from an earlier run\n"
    assert sorted(p.name for p in out.iterdir()) == ["report.md"]    # nothing half-written
