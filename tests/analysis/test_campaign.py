"""The campaign runner: dependency order, resume after an interruption, each run exactly once."""

import io
import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from granular_wet import campaign
from granular_wet.campaign import REPO

STUB = textwrap.dedent('''\
    #!/usr/bin/env python3
    """Stands in for lmp: writes the files a deck would, logs each start, sleeps."""
    import sys, time, os
    args = sys.argv[1:]
    v = {args[i + 1]: args[i + 2] for i in range(len(args)) if args[i] == "-var"}
    with open(os.environ["STUB_LOG"], "a") as f:
        f.write(os.getcwd() + "\\n")
    if "in" in v and not os.path.exists(v["in"]):
        print("ERROR: no input state", v["in"]); sys.exit(1)
    time.sleep(float(os.environ.get("STUB_SLEEP", "0.2")))
    open("state.restart", "w").write("stub")
    with open("state.series", "w") as f:
        f.write("# step strain mu* syy/P phi z_c z_d bridged sxyNc sxyT sxyd sxyNe sxycap syyNc syyT syyd syyNe syycap sxy\\n")
        for k in range(200):
            vals = [k, 0.02 * k] + [0.5 + 0.001 * ((k * 7919) % 13 - 6)] * 17
            f.write(" ".join(str(x) for x in vals) + "\\n")
    open("state.profile", "w").write("")
    if any(a.endswith("compress.in") for a in args):    # one level, status from STUB_STATUS
        with open("state.levels", "w") as f:
            f.write("# Pstar phase phi e z_c z_d bridged_with_contacts sNc/P sT/P sd/P sNe/P scap/P steps status\\n")
            f.write("1 load 0.5 1 4 0 0.9 1 0 0 1 0 400000 " + os.environ.get("STUB_STATUS", "ok") + "\\n")
    ''')


@pytest.fixture
def sweep(tmp_path):
    stub = tmp_path / "lmp_stub"
    stub.write_text(STUB)
    stub.chmod(0o755)
    spec = tmp_path / "sweep.toml"
    spec.write_text(textwrap.dedent('''\
        [campaign]
        name = "t"
        dir = "out"
        jobs = 2
        [stages.assemble]
        deck = "assemble.in"
        grid = { seed = [1, 2] }
        [stages.shear]
        deck = "shear.in"
        after = "assemble"
        grid = { Pstar = ["inf", 1], I = [0.1] }
        '''))
    log = tmp_path / "starts.log"
    env = dict(os.environ, GRANULAR_WET_LMP=str(stub), STUB_LOG=str(log))
    return spec, log, env


def _starts(log):
    return log.read_text().splitlines() if log.exists() else []


def test_dependency_order_and_each_run_once(sweep, monkeypatch, capsys):
    spec, log, env = sweep
    for k, v in env.items():
        monkeypatch.setenv(k, v)
    settings, runs = campaign.load(spec)
    assert [r.stage for r in runs] == ["assemble"] * 2 + ["shear"] * 4
    assert campaign.execute(settings, runs) == 0
    starts = _starts(log)
    assert len(starts) == len(set(starts)) == 6
    # every shear run read the restart of its own assembly
    for r in runs[2:]:
        assert json.loads((r.folder / "done.json").read_text())["restart_in"].startswith(str(r.after.folder))
    assert campaign.execute(settings, runs) == 0  # nothing left: nothing rerun
    assert len(_starts(log)) == 6


def test_a_terminal_gets_a_progress_bar_and_a_log_file_plain_lines(sweep, monkeypatch):
    import io

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    spec, log, env = sweep
    for k, v in env.items():
        monkeypatch.setenv(k, v)
    settings, runs = campaign.load(spec)
    tty, plain = Terminal(), io.StringIO()
    assert campaign.execute(settings, runs[:3], out=tty) == 0
    text = tty.getvalue()
    assert "[start] " in text and "\r" in text and "3/3" in text and "ETA" in text
    assert campaign.execute(settings, runs, out=plain) == 0     # the other three, to a file
    lines = plain.getvalue().splitlines()
    assert "\r" not in plain.getvalue() and lines[-1].startswith("[6/6] ")


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_interrupt_and_resume_runs_each_case_once(sweep, sig):
    spec, log, env = sweep
    env["STUB_SLEEP"] = "1.0"
    cmd = [sys.executable, "-m", "granular_wet", "campaign", "run", str(spec)]
    # a shell that starts pytest in the background ignores SIGINT, and the child would inherit
    # that: restore the default so that Python turns the signal into KeyboardInterrupt
    p = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    t0 = time.time()
    out_dir = spec.parent / "out"

    def finished():
        return len(list(out_dir.glob("*/*/done.json")))

    # both assemblies done and a shear started (on a loaded machine the second assembly can
    # still be running when the first shear starts)
    while (finished() < 2 or len(_starts(log)) < 3) and time.time() - t0 < 30:
        time.sleep(0.05)
    p.send_signal(sig)
    out = p.communicate(timeout=30)[0]
    assert p.returncode != 0 and "interrupted" in out
    settings, runs = campaign.load(spec)
    done_before = sum(r.done for r in runs)
    assert 2 <= done_before < 6
    r = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=60)
    assert "already done" in r.stdout
    settings, runs = campaign.load(spec)
    assert all(r.done for r in runs)
    starts = _starts(log)
    # finished runs never restart; only the runs stopped mid-way start a second time
    finished_first = {str(r.folder) for r in runs} & set(starts[:done_before])
    assert all(starts.count(f) == 1 for f in finished_first)
    assert len(set(starts)) == 6


def test_bad_campaign_files(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[campaign\nname=")
    with pytest.raises(ValueError, match="not a valid campaign file"):
        campaign.load(bad)
    bad.write_text('[stages.x]\ndeck = "nosuch.in"\n')
    with pytest.raises(ValueError, match="no deck inputs/nosuch.in"):
        campaign.load(bad)
    bad.write_text('[stages.x]\ndeck = "shear.in"\nafter = "y"\n')
    with pytest.raises(ValueError, match="unknown or later stage"):
        campaign.load(bad)
    r = subprocess.run([sys.executable, "-m", "granular_wet", "campaign", "status", str(tmp_path / "none.toml")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "no such campaign file" in r.stderr


@pytest.mark.parametrize("stage,message", [
    ('deck = "assemble.in"\ngrid = { seed = [1, 1] }', r"runs assemble/seed1 and assemble/seed1 would share"),
    ('deck = "assemble.in"\nvars = { Nn = 500 }', r"inputs/assemble.in has no variable 'Nn'"),
    ('deck = "shear.in"\ngrid = { case = [{ I = 0.1 }, { Ii = 0.2 }] }', r"inputs/shear.in has no variable 'Ii'"),
    ('deck = "assemble.in"\ngrid = { seed = 1 }', r"grid.seed must be a non-empty list, got 1"),
    ('deck = "assemble.in"\nvars = 3', r"'vars' must be a table, got 3"),
    ('deck = "assemble.in"\ninherit = "seed"', r"'inherit' must be a list of names"),
    ('deck = "assemble.in"\nkeep_restarts = true', r"unknown key 'keep_restarts'"),
])
def test_campaign_file_mistakes_are_one_error_naming_the_key(tmp_path, stage, message):
    """Duplicate grid values (two runs, one folder), misspelled deck variables (silently
    ignored by LAMMPS) and wrong TOML types are refused with one line naming them."""
    bad = tmp_path / "bad.toml"
    bad.write_text("[stages.assemble]\n" + stage + "\n")
    with pytest.raises(ValueError, match=message):
        campaign.load(bad)


def test_every_campaign_file_of_the_repository_loads():
    files = [*(REPO / "campaigns").glob("*.toml"), *(REPO / "bench").glob("*.toml"),
             *(REPO / "studies").glob("**/campaign.toml")]
    assert len(files) >= 4
    for f in files:
        settings, runs = campaign.load(f)
        assert runs, f


def test_from_picks_parents_and_inherit_copies_their_parameters(tmp_path):
    spec = tmp_path / "c.toml"
    spec.write_text(textwrap.dedent('''\
        [stages.assemble]
        deck = "assemble.in"
        grid = { seed = [1, 2, 3] }
        [stages.prepare]
        deck = "compress.in"
        after = "assemble"
        from = { seed = [1, 3] }
        grid = { Pstar = ["inf", 0.436] }
        [stages.shear]
        deck = "shear.in"
        after = "prepare"
        inherit = ["Pstar"]
        vars = { strain = 2 }
        grid = { I = [0.1, 0.01] }
        '''))
    settings, runs = campaign.load(spec)
    prepare = [r for r in runs if r.stage == "prepare"]
    shear = [r for r in runs if r.stage == "shear"]
    assert sorted(r.after.params["seed"] for r in prepare) == [1, 1, 3, 3]
    assert len(shear) == 8
    for r in shear:
        assert r.params["Pstar"] == r.after.params["Pstar"]
        assert r.params["strain"] == 2
        assert r.restart_in == str(r.after.folder / "state.restart")
    assert len({r.folder for r in shear}) == 8
    bad = tmp_path / "bad.toml"
    bad.write_text(spec.read_text().replace("seed = [1, 3]", "seed = [7]"))
    with pytest.raises(ValueError, match="no run of stage 'assemble' matches"):
        campaign.load(bad)
    bad.write_text(spec.read_text().replace('inherit = ["Pstar"]', 'inherit = ["kappa"]'))
    with pytest.raises(ValueError, match="cannot inherit 'kappa'"):
        campaign.load(bad)


def test_archive_keeps_small_outputs_and_recomputes_only_needed_parents(sweep, monkeypatch):
    spec, log, env = sweep
    for k, v in env.items():
        monkeypatch.setenv(k, v)
    spec.write_text(spec.read_text().replace('dir = "out"', 'dir = "out"\narchive = "kept"'))
    settings, runs = campaign.load(spec)
    assert campaign.execute(settings, runs) == 0
    kept = spec.parent / "kept"
    for r in runs:
        assert r.archive == kept / r.stage / r.folder.name and r.archived
        names = {f.name for f in r.archive.iterdir()}
        assert "done.json" in names and "state.series" in names and "state.restart" not in names
    # a new machine: the run folders are gone, the archive is committed
    import shutil
    shutil.rmtree(settings["dir"])
    settings, runs = campaign.load(spec)
    assert all(r.complete and not r.done for r in runs)
    assert campaign.execute(settings, runs) == 0
    assert len(_starts(log)) == 6    # nothing to do: nothing rerun, not even the assemblies
    # one shear run's results are lost: it reruns, and so does its assembly (for the restart);
    # the recomputed assembly is compared with its archive (here altered: a warning)
    lost = runs[3]
    shutil.rmtree(lost.archive)
    parent_series = lost.after.archive / "state.series"
    parent_series.write_text(parent_series.read_text() + "# altered\n")
    settings, runs = campaign.load(spec)
    import io
    out = io.StringIO()
    assert campaign.execute(settings, runs, out=out) == 0
    again = _starts(log)[6:]
    assert sorted(again) == sorted([str(lost.folder), str(lost.after.folder)])
    assert (lost.archive / "done.json").exists()
    assert f"[warning] {lost.after.label}: recomputed outputs differ" in out.getvalue()
    assert not list(kept.glob("*/*.partial"))


def test_kept_restart_files_spare_recomputing_the_parents(sweep, monkeypatch):
    import gzip
    import io
    import shutil

    spec, log, env = sweep
    for k, v in env.items():
        monkeypatch.setenv(k, v)
    text = spec.read_text().replace('dir = "out"', 'dir = "out"\narchive = "kept"\nrestarts = "states"')
    spec.write_text(text.replace('grid = { seed = [1, 2] }', 'grid = { seed = [1, 2] }\nkeep_restart = true'))
    settings, runs = campaign.load(spec)
    assert campaign.execute(settings, runs) == 0
    states = spec.parent / "states"
    for r in runs:    # only the stage that asks keeps its restart files
        kept = states / r.stage / r.folder.name / "state.restart.gz"
        assert kept.exists() == (r.stage == "assemble")
        assert r.kept_restart == (kept if r.stage == "assemble" else None)
    assert gzip.decompress((states / "assemble" / "seed1" / "state.restart.gz").read_bytes()) == b"stub"
    # a new machine, one shear run lost: it reruns from its assembly's kept restart file
    shutil.rmtree(settings["dir"])
    lost = runs[3]
    shutil.rmtree(lost.archive)
    settings, runs = campaign.load(spec)
    out = io.StringIO()
    campaign.status(settings, runs, out=out)
    assert f"kept     {lost.after.label}" in out.getvalue() and f"todo     {lost.label}" in out.getvalue()
    out = io.StringIO()
    assert campaign.execute(settings, runs, out=out) == 0
    assert _starts(log)[6:] == [str(lost.folder)]
    assert f"[restore] {lost.after.label}" in out.getvalue()
    parent = lost.after.folder
    assert (parent / "state.restart").read_bytes() == b"stub" and (parent / "done.json").exists()
    assert (parent / "state.series").read_text() == (lost.after.archive / "state.series").read_text()
    assert not list(settings["dir"].glob("*/*.partial"))
    # without a kept file the parent is recomputed, as before
    shutil.rmtree(settings["dir"])
    shutil.rmtree(lost.archive)
    (states / lost.after.stage / lost.after.folder.name / "state.restart.gz").unlink()
    settings, runs = campaign.load(spec)
    assert campaign.execute(settings, runs) == 0
    assert sorted(_starts(log)[7:]) == sorted([str(lost.folder), str(lost.after.folder)])
    kept = states / lost.after.stage / lost.after.folder.name / "state.restart.gz"
    assert kept.exists()
    # a parent recomputed (its archive lost) to another state replaces its kept file, and says so
    shutil.rmtree(settings["dir"])
    shutil.rmtree(lost.archive)
    shutil.rmtree(lost.after.archive)
    kept.write_bytes(gzip.compress(b"older state"))
    settings, runs = campaign.load(spec)
    out = io.StringIO()
    assert campaign.execute(settings, runs, out=out) == 0
    assert f"[warning] {lost.after.label}: recomputed restart file differs from the kept one" in out.getvalue()
    assert gzip.decompress(kept.read_bytes()) == b"stub"
    # keep_restart needs both folders
    spec.write_text(text.replace('restarts = "states"\n', '').replace(
        'grid = { seed = [1, 2] }', 'grid = { seed = [1, 2] }\nkeep_restart = true'))
    with pytest.raises(ValueError, match="stage 'assemble': keep_restart needs restarts"):
        campaign.load(spec)


def test_large_archived_files_are_gzipped_and_read_back_unpacked(tmp_path):
    import gzip

    run_dir, arch = tmp_path / "runs" / "s" / "r", tmp_path / "kept" / "s" / "r"
    run_dir.mkdir(parents=True)
    big = "".join(f"{k} {k * 0.5}\n" for k in range(20000))
    (run_dir / "state.series").write_text(big)
    (run_dir / "state.ages").write_text("0 1 2\n")
    (run_dir / "state.restart").write_text("binary")
    (run_dir / "done.json").write_text("{}")
    run = campaign.Run("s", "shear.in", {}, run_dir, archive=arch)
    campaign.archive(run)
    assert sorted(f.name for f in arch.iterdir()) == ["done.json", "state.ages", "state.series.gz"]
    first = (arch / "state.series.gz").read_bytes()
    campaign.archive(run)    # the same content gives the same bytes (no spurious git change)
    assert (arch / "state.series.gz").read_bytes() == first
    assert gzip.decompress(first).decode() == big
    view = campaign.unpacked(arch)
    assert (view / "state.series").read_text() == big and (view / "state.ages").read_text() == "0 1 2\n"
    assert view.name == "r"    # tables label a run by its folder's name, unpacked or not
    assert campaign.unpacked(run_dir) == run_dir


def _live(pattern):
    r = subprocess.run(["pgrep", "-f", pattern], capture_output=True, text=True)
    return [int(p) for p in r.stdout.split()]


def _runner_with_two_runs(sweep, sleep):
    """A campaign runner started in the background, once two of its (stub) runs have started."""
    spec, log, env = sweep
    env["STUB_SLEEP"] = str(sleep)
    cmd = [sys.executable, "-m", "granular_wet", "campaign", "run", str(spec)]
    p = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    t0 = time.time()
    while len(_starts(log)) < 2 and time.time() - t0 < 30:
        time.sleep(0.05)
    return cmd, p


def test_a_killed_runner_leaves_no_orphan_and_no_duplicate(sweep):
    """SIGKILL of the runner mid-run: its lmp children live on in their own sessions. The resume
    stops them before it runs their runs again (never two copies in one folder), loses nothing,
    and leaves no process behind."""
    spec, log, env = sweep
    cmd, p = _runner_with_two_runs(sweep, sleep=3.0)
    stub = str(spec.parent / "lmp_stub")
    p.kill()
    p.wait(timeout=10)
    orphans = _live(stub)
    assert orphans, "the killed runner's runs should still be running"
    assert len(list((spec.parent / "out").glob("*/*/running.lock"))) == len(orphans)
    r = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.count("[orphan]") == len(orphans)
    assert not _live(stub)
    settings, runs = campaign.load(spec)
    assert all(r.done for r in runs)
    assert not list((spec.parent / "out").glob("*/*/running.lock"))


def test_a_second_runner_does_not_start_a_run_in_use(sweep):
    spec, log, env = sweep
    cmd, first = _runner_with_two_runs(sweep, sleep=2.0)
    second = subprocess.run(cmd + ["--jobs", "2"], env=env, capture_output=True, text=True, timeout=120)
    assert second.stdout.count("[busy]") == 2, second.stdout
    first.communicate(timeout=120)
    starts = _starts(log)
    assert len(starts) == len(set(starts)) == 6    # every run started once, by one runner


PREPARE_AND_SHEAR = """
[campaign]
name = "t"
dir = "out"
jobs = 1
[stages.prepare]
deck = "compress.in"
grid = { Pstar = [1] }
[stages.shear]
deck = "shear.in"
after = "prepare"
inherit = ["Pstar"]
vars = { strain = 2.0 }
grid = { I = [0.1, 0.01] }
"""


@pytest.mark.parametrize("status,required", [("ok", False), ("CAP_HIT", False), ("CAP_HIT", True)])
def test_a_parent_out_of_equilibrium_is_named_or_refused(sweep, monkeypatch, status, required):
    import io

    spec, log, env = sweep
    for k, v in env.items():
        monkeypatch.setenv(k, v)
    monkeypatch.setenv("STUB_STATUS", status)
    text = PREPARE_AND_SHEAR + ("require_converged = true\n" if required else "")
    spec.write_text(text)
    settings, runs = campaign.load(spec)
    out = io.StringIO()
    failed = campaign.execute(settings, runs, out=out)
    text = out.getvalue()
    if status == "ok":
        assert failed == 0 and "[warn]" not in text and len(_starts(log)) == 3
    elif not required:
        assert failed == 0 and len(_starts(log)) == 3
        assert text.count("[warn] shear/") == 2 and "ended out of equilibrium (CAP_HIT at P* 1)" in text
    else:
        assert failed == 2 and len(_starts(log)) == 1 and text.count("[refuse] shear/") == 2
        assert "require_converged = true" in text


def test_the_eta_scales_with_strain_over_i():
    r = campaign.Run("s", "shear.in", {"I": 0.01, "strain": 4.0}, Path("x"))
    assert campaign.cost(r) == pytest.approx(400.0)
    assert campaign.cost(campaign.Run("s", "shear.in", {"I": 0.1, "strain": 2.0}, Path("y"))) == pytest.approx(20.0)
    assert campaign.cost(campaign.Run("a", "assemble.in", {}, Path("z"))) == 1.0


def test_costs_come_from_the_finished_runs(sweep):
    spec, _, _ = sweep
    settings, runs = campaign.load(spec)
    for r, seconds in zip(runs, (300, 330, 120, 240)):    # 2 assemblies, 2 of the 4 shears
        r.folder.mkdir(parents=True)
        (r.folder / "done.json").write_text(json.dumps({"wall_seconds": seconds}))
    out = io.StringIO()
    rows = campaign.costs(settings, runs, out)
    assert [r["run"] for r in rows] == [r.label for r in runs[:4]]
    shear = rows[2]
    # strain 2 (shear.in's default), I 0.1: 2 min is 1 min per unit strain, 0.1 times I
    assert shear["minutes"] == pytest.approx(2.0) and shear["per_strain"] == pytest.approx(1.0)
    assert shear["per_strain_times_I"] == pytest.approx(0.1)
    assert "per_strain" not in rows[0]
    text = out.getvalue()
    assert "assemble                   2 runs,     5.2 min" in text
    assert "shear                      2 runs,     3.0 min, 0.150 min per unit strain x I" in text
