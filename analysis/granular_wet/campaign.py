"""Campaign runner: a sweep of protocol decks described in one small TOML file.

A campaign file looks like::

    [campaign]
    name = "small"
    dir = "runs/small"        # relative to the campaign file
    nprocs = 1                # MPI ranks per run (mpirun -np)
    jobs = 2                  # runs at a time; jobs x nprocs is capped at the core count

    [stages.assemble]         # one run per combination of its grid
    deck = "assemble.in"
    vars = { N = 500, V = 1e-3 }
    grid = { seed = [1] }

    [stages.shear]
    deck = "shear.in"
    after = "assemble"        # runs from the restart of every run of that stage
    vars = { strain = 2.0 }
    grid = { Pstar = ["inf", 1], I = [0.1, 0.0316] }

    [stages.shear_seed1]      # optional: only some runs of the 'after' stage, and
    deck = "shear.in"         # parameters copied from the run it starts from
    after = "prepare"
    from = { seed = [1] }
    inherit = ["Pstar"]
    grid = { I = [0.1] }

Every run gets its own folder named from its parameters. A run that finished writes
``done.json`` (parameters, wall time, return code, versions, git commit); ``run`` skips those,
so an interrupted campaign resumes where it stopped and never repeats a finished run. A run
that failed writes ``failed.json`` and is retried on the next ``run``.

``archive = "DIR"`` (relative to the campaign file) keeps a copy of each finished run's small
outputs (everything but restart files and log.lammps; files over 32 kB gzipped) in
DIR/STAGE/RUN, for committing. A run
found there counts as finished on another machine too; it is recomputed only when a run still
to do needs its restart file.

``restarts = "DIR"`` with ``keep_restart = true`` in a stage keeps the restart files of that
stage's runs too, gzipped, in DIR/STAGE/RUN/state.restart.gz, for committing: a run still to do
that starts from one of them then starts from the kept file instead of recomputing its parent
(meant for the pieces of a chain too long for one sitting, whose later pieces would otherwise
recompute every earlier one).

A run that starts from a parent that ended out of equilibrium (a compression level with status
CAP_HIT, an assembly that did not reach its criterion) is started with a ``[warn]`` line naming
the parent and what it missed; with ``require_converged = true`` in its stage it is refused
instead (``[refuse]``, counted as failed, so that the campaign ends non-zero).

The ETA scales each run still to do by its cost: a shear.in run by strain / I (its number of
steps at a given P*), any other run as one unit; the time per unit comes from the runs of the
same deck finished in this call.

Environment: ``GRANULAR_WET_LMP`` runs another LAMMPS executable (an in-tree build) and
``GRANULAR_WET_MPIRUN`` its MPI launcher (granular_wet.session.lmp_command),
``GRANULAR_WET_INPUTS`` takes the decks from another folder (a frozen copy for a long campaign).
"""

import itertools
import json
import os
import platform
import shutil
import signal
import statistics
import subprocess
import sys
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
INPUTS = REPO / "inputs"


@dataclass(eq=False)
class Run:
    stage: str
    deck: str
    params: dict
    folder: Path
    after: "Run | None" = None
    restart_in: str | None = None
    command: list = field(default_factory=list)
    archive: Path | None = None    # where its small outputs are kept (committed), if anywhere
    kept_restart: Path | None = None    # where its restart file is kept, gzipped, if anywhere
    require_converged: bool = False    # refuse to start from a parent out of equilibrium

    @property
    def done(self):
        """Finished here: its folder holds the outputs and the restart file."""
        return (self.folder / "done.json").exists()

    @property
    def archived(self):
        return self.archive is not None and (self.archive / "done.json").exists()

    @property
    def complete(self):
        """Its results exist, here or in the archive (its restart file may not)."""
        return self.done or self.archived

    @property
    def results(self):
        """The folder to read its outputs from (None if it has not run); archived .gz files
        appear there unpacked."""
        return self.folder if self.done else (unpacked(self.archive) if self.archived else None)

    @property
    def label(self):
        return f"{self.stage}/{self.folder.name}"


def _slug(params):
    return "_".join(f"{k}{v}" for k, v in sorted(params.items())).replace("/", "-") or "default"


def load(path):
    """Parse a campaign file into (settings, list of Run in dependency order)."""
    path = Path(path)
    try:
        spec = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{path}: not a valid campaign file: {e}") from None
    except FileNotFoundError:
        raise ValueError(f"{path}: no such campaign file") from None
    settings = dict(spec.get("campaign", {}))
    if "stages" not in spec or not spec["stages"]:
        raise ValueError(f"{path}: no [stages.NAME] sections")
    settings.setdefault("name", path.stem)
    settings["file"] = path.resolve()
    settings["dir"] = (path.parent / settings.get("dir", f"runs/{settings['name']}")).resolve()
    if "archive" in settings:
        settings["archive"] = (path.parent / settings["archive"]).resolve()
    if "restarts" in settings:
        settings["restarts"] = (path.parent / settings["restarts"]).resolve()
    settings.setdefault("nprocs", 1)
    settings.setdefault("jobs", 1)
    runs, by_stage = [], {}
    for name, st in spec["stages"].items():
        _check_stage(path, name, st)
        if "deck" not in st:
            raise ValueError(f"{path}: stage '{name}' has no deck")
        if not (INPUTS / st["deck"]).exists():
            raise ValueError(f"{path}: stage '{name}': no deck inputs/{st['deck']}")
        declared = deck_variables(INPUTS / st["deck"])
        for key in list(st.get("vars", {})) + _grid_keys(st.get("grid", {})):
            if key not in declared:
                raise ValueError(f"{path}: stage '{name}': inputs/{st['deck']} has no variable '{key}' "
                                 f"(it takes: {', '.join(sorted(declared))})")
        grid = st.get("grid", {})
        keys = sorted(grid)
        combos = []
        for vals in itertools.product(*(grid[k] for k in keys)):
            combo = {}
            for k, v in zip(keys, vals):    # a table value sets several deck variables at once
                combo.update(v if isinstance(v, dict) else {k: v})
            combos.append(combo)
        parents = [None]
        if "after" in st:
            if st["after"] not in by_stage:
                raise ValueError(f"{path}: stage '{name}' comes after unknown or later stage '{st['after']}'")
            parents = by_stage[st["after"]]
            for key, wanted in st.get("from", {}).items():
                wanted = wanted if isinstance(wanted, list) else [wanted]
                parents = [r for r in parents if r.params.get(key) in wanted]
            if not parents:
                raise ValueError(f"{path}: stage '{name}': no run of stage '{st['after']}' matches "
                                 f"from = {st.get('from')}")
        inherit = st.get("inherit", [])
        if st.get("keep_restart") and not ("restarts" in settings and "archive" in settings):
            raise ValueError(f"{path}: stage '{name}': keep_restart needs restarts = \"DIR\" and "
                             "archive = \"DIR\" in [campaign]")
        for key in ("inherit", "from"):
            if key in st and "after" not in st:
                raise ValueError(f"{path}: stage '{name}': '{key}' needs 'after'")
        by_stage[name] = []
        for parent in parents:
            for combo in combos:
                params = {}
                for key in inherit:
                    if key not in parent.params:
                        raise ValueError(f"{path}: stage '{name}': cannot inherit '{key}': "
                                         f"run {parent.label} has no such parameter")
                    params[key] = parent.params[key]
                params.update({**st.get("vars", {}), **combo})
                # a stage without a grid names its runs after their parents (no "default__")
                if parent and not combo:
                    tag = parent.folder.name
                else:
                    tag = _slug(combo) + (f"__{parent.folder.name}" if parent else "")
                run = Run(name, st["deck"], params, settings["dir"] / name / tag, parent)
                if "archive" in settings:
                    run.archive = settings["archive"] / name / tag
                if st.get("keep_restart"):
                    run.kept_restart = settings["restarts"] / name / tag / "state.restart.gz"
                run.require_converged = st.get("require_converged", False)
                if parent:
                    run.restart_in = str(parent.folder / "state.restart")
                by_stage[name].append(run)
                runs.append(run)
    folders = {}
    for r in runs:
        if r.folder in folders:
            raise ValueError(f"{path}: runs {folders[r.folder].label} and {r.label} would share the folder "
                             f"{r.folder} (a value given twice in a grid?)")
        folders[r.folder] = r
    return settings, runs


# what each stage key must be: a TOML type, and its name for the error message
_STAGE_KEYS = {"deck": (str, "a string"), "after": (str, "a string"), "vars": (dict, "a table"),
               "grid": (dict, "a table of lists"), "from": (dict, "a table"),
               "inherit": (list, "a list of names"), "keep_restart": (bool, "true or false"),
               "require_converged": (bool, "true or false")}


def _check_stage(path, name, st):
    """One error line naming the key for a stage whose keys have the wrong TOML types."""
    if not isinstance(st, dict):
        raise ValueError(f"{path}: stages.{name} must be a table ([stages.{name}])")
    for key, value in st.items():
        if key not in _STAGE_KEYS:
            raise ValueError(f"{path}: stage '{name}': unknown key '{key}' (known: {', '.join(_STAGE_KEYS)})")
        kind, what = _STAGE_KEYS[key]
        if not isinstance(value, kind):
            raise ValueError(f"{path}: stage '{name}': '{key}' must be {what}, got {value!r}")
    for key, values in st.get("grid", {}).items():
        if not isinstance(values, list) or not values:
            raise ValueError(f"{path}: stage '{name}': grid.{key} must be a non-empty list, got {values!r}")
    if not all(isinstance(k, str) for k in st.get("inherit", [])):
        raise ValueError(f"{path}: stage '{name}': 'inherit' must be a list of names, got {st['inherit']!r}")


def _grid_keys(grid):
    """The deck variables a grid sets (a table value sets several)."""
    keys = []
    for k, values in grid.items():
        if isinstance(values, list) and values and all(isinstance(v, dict) for v in values):
            keys += [kk for v in values for kk in v]
        else:
            keys.append(k)
    return list(dict.fromkeys(keys))


def deck_variables(deck, _seen=None):
    """The variables a deck takes from the command line (-var NAME VALUE): those it and the
    files it includes from ${inputs} declare as index-style, plus 'inputs'."""
    import re

    deck = Path(deck)
    seen = _seen if _seen is not None else set()
    if deck in seen or not deck.exists():
        return set()
    seen.add(deck)
    names = {"inputs"}
    for line in deck.read_text().splitlines():
        m = re.match(r"\s*variable\s+(\S+)\s+index\b", line)
        if m:
            names.add(m.group(1))
        m = re.match(r"\s*include\s+\$\{inputs\}/(\S+)", line)
        if m:
            names |= deck_variables(deck.parent / m.group(1), seen)
    return names


def _versions():
    out = {"python": platform.python_version()}
    try:
        from importlib.metadata import version

        for pkg in ("lammps", "numpy", "scipy", "MDAnalysis", "matplotlib"):
            out[pkg] = version(pkg)
    except Exception:
        pass
    try:
        out["git_commit"] = subprocess.run(["git", "-C", str(REPO), "rev-parse", "HEAD"],
                                           capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(REPO), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        out["git_dirty"] = bool(dirty)
    except OSError:
        pass
    return out


def command_for(run, settings, lmp=None):
    from .session import lmp_command

    # GRANULAR_WET_INPUTS: a frozen copy of the decks, so that editing inputs/ cannot change a
    # long campaign under way (LAMMPS rereads a deck at every 'jump SELF')
    inputs = Path(os.environ.get("GRANULAR_WET_INPUTS") or INPUTS)
    variables = {"inputs": inputs, "out": "state", **({"in": run.restart_in} if run.restart_in else {}),
                 **run.params}
    return lmp_command(inputs / run.deck, variables, nprocs=int(settings["nprocs"]), log="log.lammps",
                       executable=lmp)


# A run folder in use holds LOCK: the runner's and the run's process (pid and start time, so a
# reused pid is not mistaken for them). A resume that finds the run's process alive under a dead
# runner stops it (an orphan of a killed runner); under a live runner it leaves the run alone.
LOCK = "running.lock"


def _started(pid):
    """The start time of process `pid` (clock ticks since boot), or None if it does not exist."""
    try:
        return int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[19])
    except (OSError, IndexError, ValueError):
        return None


def _alive(pid, start):
    return start is not None and _started(pid) == start


def _lock(run, proc):
    record = {"runner": os.getpid(), "runner_start": _started(os.getpid()),
              "run": proc.pid, "run_start": _started(proc.pid)}
    (run.folder / LOCK).write_text(json.dumps(record))


def _unlock(run):
    (run.folder / LOCK).unlink(missing_ok=True)


def _claim(run, out):
    """Whether `run` may start in its folder now: no lock, a stale one, or an orphan of a dead
    runner (stopped here); not while another live runner runs it."""
    lock = run.folder / LOCK
    try:
        record = json.loads(lock.read_text())
    except (OSError, ValueError):
        return True
    if not _alive(record.get("run"), record.get("run_start")):
        lock.unlink(missing_ok=True)
        return True
    if _alive(record.get("runner"), record.get("runner_start")):
        print(f"[busy] {run.label}: run by another campaign runner (pid {record['runner']}), "
              f"lmp pid {record['run']}; not started twice", file=out, flush=True)
        return False
    try:    # an orphan: its runner was killed; the run is redone from its start
        os.killpg(record["run"], signal.SIGTERM)
        for _ in range(50):
            if not _alive(record["run"], record["run_start"]):
                break
            time.sleep(0.1)
        else:
            os.killpg(record["run"], signal.SIGKILL)
    except ProcessLookupError:
        pass
    print(f"[orphan] {run.label}: stopped lmp pid {record['run']} left by a killed runner; "
          "starting it again", file=out, flush=True)
    lock.unlink(missing_ok=True)
    return True


def unconverged(run):
    """Why a finished run's state is out of equilibrium ('' if it is not, or nothing tells):
    its compression levels that ended CAP_HIT, or an assembly that did not reach its criterion."""
    from .protocols import read_levels, summary_line

    folder = run.results
    if folder is None:
        return ""
    levels = folder / "state.levels"
    if levels.exists():
        lv = read_levels(levels)
        hit = [f"{p:g}" for p, st in zip(lv["Pstar"], lv["status"]) if st != "ok"]
        return f"CAP_HIT at P* {', '.join(hit)}" if hit else ""
    stdout = folder / "stdout.txt"
    if run.deck == "assemble.in" and stdout.exists():
        try:
            status = summary_line(stdout, "ASSEMBLED").get("status", "unknown")
        except ValueError:
            status = "without an ASSEMBLED line"
        return "" if status == "reached" else f"assembly status {status}"
    return ""


def cost(run):
    """The relative cost of a run, for the ETA: strain / I for shear.in (its steps, at one P*)."""
    if run.deck == "shear.in" and "I" in run.params:
        return float(run.params.get("strain", 2.0)) / float(run.params["I"])
    return 1.0


def _fmt(seconds):
    return f"{seconds / 60:.1f} min" if seconds >= 60 else f"{seconds:.0f} s"


def execute(settings, runs, lmp=None, out=sys.stdout, max_runs=None):
    """Run every unfinished run, at most `jobs` at a time, dependencies first.

    Returns the number of runs that failed. max_runs (for tests) stops after starting that many.
    The log lines go to `out`; when `out` is a terminal, a progress bar (tqdm) below them shows
    the runs done and the ETA.
    """
    from tqdm import tqdm
    cores = os.cpu_count() or 1
    jobs = max(1, min(int(settings["jobs"]), cores // max(1, int(settings["nprocs"]))))
    for r in runs:    # finished before the campaign had an archive, or kept restart files
        if r.done and r.archive is not None and not r.archived:
            archive(r)
        if r.done and r.kept_restart is not None:    # missing, or older than a recomputed run
            keep_restart(r, out)
    # every run without results, and the runs whose restart files those need (taken from the
    # kept restart files, else recomputed); parents come before children in `runs`
    wanted = {r for r in runs if not r.complete}
    for r in reversed(runs):
        if r in wanted and r.after is not None and not r.after.done and not restore(r.after, out):
            wanted.add(r.after)
    todo = [r for r in runs if r in wanted]
    total, finished = len(runs), sum(r.complete and r not in wanted for r in runs)
    bar = tqdm(total=total, initial=finished, unit="run", desc=settings["name"], file=out,
               dynamic_ncols=True, disable=not (hasattr(out, "isatty") and out.isatty()))

    def say(line):
        if bar.disable:
            print(line, file=out, flush=True)
        else:
            bar.write(line, file=out)

    say(f"[campaign {settings['name']}] {total} runs, {finished} already done, "
        f"{jobs} at a time x {settings['nprocs']} rank(s)")
    running, durations, failed, started = {}, {}, 0, 0
    failed_here = set()    # runs that failed in this call: their children cannot start
    versions = _versions()

    from .protocols import read_model_line

    def finish(run, proc, t0):
        nonlocal finished, failed
        _unlock(run)
        wall = time.time() - t0
        record = {"stage": run.stage, "deck": run.deck, "params": run.params,
                  "restart_in": run.restart_in, "returncode": proc.returncode,
                  "wall_seconds": round(wall, 2), "command": run.command, "versions": versions,
                  "model": read_model_line(run.folder / "stdout.txt")}
        if proc.returncode == 0:
            (run.folder / "done.json").write_text(json.dumps(record, indent=1))
            (run.folder / "failed.json").unlink(missing_ok=True)
            if run.archive is not None:
                archive(run, out)
            if run.kept_restart is not None:
                keep_restart(run, out)
            durations.setdefault(run.deck, []).append(wall / cost(run))
            finished += 1
            state = "done"
        else:
            (run.folder / "failed.json").write_text(json.dumps(record, indent=1))
            failed += 1
            failed_here.add(run)
            state = f"FAILED (exit {proc.returncode}, see {run.folder / 'log.lammps'})"
        left = [r for r in todo if not r.done and r not in running]
        per_unit = {deck: sum(d) / len(d) for deck, d in durations.items()}
        eta = sum(per_unit.get(r.deck, wall / cost(run)) * cost(r) for r in left) / jobs
        bar.update(1 if proc.returncode == 0 else 0)
        bar.set_postfix_str(f"ETA {_fmt(eta)}", refresh=False)
        say(f"[{finished}/{total}] {run.label} {state} in {_fmt(wall)}; "
            f"{len(running)} running, ETA {_fmt(eta)}")

    # a SIGTERM (kill, a batch system's time limit) stops the runs like Ctrl-C does, instead of
    # leaving them running without a runner
    def terminate(signum, frame):
        raise KeyboardInterrupt
    previous = {}
    for sig in (signal.SIGTERM, signal.SIGHUP):    # SIGHUP: the terminal closed
        try:
            previous[sig] = signal.signal(sig, terminate)
        except ValueError:    # not the main thread
            pass
    try:
        while todo or running:
            for run, (proc, t0) in list(running.items()):
                if proc.poll() is not None:
                    del running[run]
                    finish(run, proc, t0)
            ready = [r for r in todo if r not in running and (r.after is None or r.after.done)
                     and r.after not in failed_here]
            # a parent that failed before this call is retried (it is in todo): only a failure
            # now blocks its children
            blocked = [r for r in todo if r.after is not None and r.after in failed_here]
            for r in blocked:
                todo.remove(r)
                failed += 1
                say(f"[skip] {r.label}: its input run {r.after.label} failed")
            while ready and len(running) < jobs and (max_runs is None or started < max_runs):
                run = ready.pop(0)
                todo.remove(run)
                why = unconverged(run.after) if run.after is not None else ""
                if why and run.require_converged:
                    failed += 1
                    failed_here.add(run)
                    say(f"[refuse] {run.label}: its input run {run.after.label} ended out of "
                        f"equilibrium ({why}); the stage has require_converged = true")
                    continue
                if why:
                    say(f"[warn] {run.label} starts from {run.after.label}, which ended out of "
                        f"equilibrium ({why})")
                run.folder.mkdir(parents=True, exist_ok=True)
                if not _claim(run, out):
                    failed += 1
                    failed_here.add(run)
                    continue
                (run.folder / "failed.json").unlink(missing_ok=True)    # a new try
                run.command = command_for(run, settings, lmp)
                log = open(run.folder / "stdout.txt", "w")
                proc = subprocess.Popen(run.command, cwd=run.folder, stdout=log, stderr=subprocess.STDOUT,
                                        env=dict(os.environ, OMP_NUM_THREADS="1"), start_new_session=True)
                _lock(run, proc)
                running[run] = (proc, time.time())
                started += 1
                say(f"[start] {run.label}")
            if max_runs is not None and started >= max_runs and not running:
                break
            if not ready and not running and todo:
                waiting = [r for r in todo if r.after is not None and not r.after.done]
                if not waiting:
                    break
            time.sleep(0.2)
    except KeyboardInterrupt:
        for run, (proc, _) in running.items():
            try:
                os.killpg(proc.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        for run, (proc, _) in running.items():
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
            _unlock(run)
        say(f"[campaign] interrupted: {len(running)} run(s) stopped; rerun to resume")
        raise
    finally:
        bar.close()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return failed


# outputs too large for the archive (restart files), or repeated in stdout.txt (the log)
NOT_ARCHIVED = ("*.restart", "log.lammps", "running.lock")
GZIP_ABOVE = 32 * 1024    # archived files larger than this (bytes) are kept as NAME.gz


def unpacked(folder):
    """A folder with every NAME.gz of `folder` as NAME (a cached temporary copy), or `folder`
    itself when it holds no .gz file: the readers then need no gzip support."""
    import gzip
    import tempfile

    folder = Path(folder)
    packed = list(folder.glob("*.gz"))
    if not packed:
        return folder
    import hashlib

    # the copy keeps the folder's own name: readers label a run by its folder's name
    key = hashlib.sha1(str(folder.resolve()).encode()).hexdigest()[:16]
    cache = Path(tempfile.gettempdir()) / "granular_wet_unpacked" / key / folder.name
    stamp = max(f.stat().st_mtime_ns for f in folder.iterdir())
    marker = cache / ".stamp"
    if not (marker.exists() and marker.read_text() == str(stamp)):
        if cache.exists():
            shutil.rmtree(cache)
        cache.mkdir(parents=True)
        for f in folder.iterdir():
            if f.suffix == ".gz":
                (cache / f.stem).write_bytes(gzip.decompress(f.read_bytes()))
            elif f.is_file():
                shutil.copy2(f, cache / f.name)
        marker.write_text(str(stamp))
    return cache


def archive(run, out=sys.stdout):
    """Copy a finished run's small outputs to its archive folder, replacing what was there.

    The copy goes to a temporary folder first, done.json last, and is then renamed into place,
    so an interruption never leaves an archive that looks finished but is not. A run recomputed
    for its restart file is compared with the archive it replaces: the same binary on the same
    rank count must give the same outputs, and a difference is reported."""
    tmp = run.archive.with_name(run.archive.name + ".partial")
    if tmp.exists():
        shutil.rmtree(tmp)
    tmp.mkdir(parents=True)
    files = [f for f in sorted(run.folder.iterdir())
             if f.is_file() and not any(f.match(pat) for pat in NOT_ARCHIVED)]
    for f in sorted(files, key=lambda f: f.name == "done.json"):
        if f.stat().st_size > GZIP_ABOVE and f.name != "done.json":
            (tmp / (f.name + ".gz")).write_bytes(_gzipped(f))
        else:
            shutil.copy2(f, tmp / f.name)
    if run.archive.exists():
        old = unpacked(run.archive)
        differ = [f.name for f in files if f.name.startswith("state.") and (old / f.name).exists()
                  and (old / f.name).read_bytes() != f.read_bytes()]
        if differ:
            print(f"[warning] {run.label}: recomputed outputs differ from the archived ones ({', '.join(differ)}); "
                  "runs archived from the old state may not match it", file=out, flush=True)
        shutil.rmtree(run.archive)
    tmp.rename(run.archive)


def _gzipped(path):
    """A file's bytes gzipped with mtime 0: the same content always gives the same bytes (no
    spurious git changes)."""
    import gzip

    return gzip.compress(Path(path).read_bytes(), mtime=0)


def keep_restart(run, out=sys.stdout):
    """Keep a finished run's restart file, gzipped, written to a temporary name first; a
    recomputed state that differs from the kept one replaces it, with a warning, like its outputs
    do in archive()."""
    data = _gzipped(run.folder / "state.restart")
    kept = run.kept_restart
    if kept.exists():
        if kept.read_bytes() == data:
            return
        print(f"[warning] {run.label}: recomputed restart file differs from the kept one", file=out, flush=True)
    kept.parent.mkdir(parents=True, exist_ok=True)
    tmp = kept.with_name(kept.name + ".partial")
    tmp.write_bytes(data)
    tmp.rename(kept)


def restore(run, out=sys.stdout):
    """Put an archived run with a kept restart file back into its folder, so that the runs that
    start from it need not recompute it. Returns whether it did."""
    if not (run.archived and run.kept_restart is not None and run.kept_restart.exists()):
        return False
    import gzip

    tmp = run.folder.with_name(run.folder.name + ".partial")
    if tmp.exists():
        shutil.rmtree(tmp)
    shutil.copytree(unpacked(run.archive), tmp)
    (tmp / ".stamp").unlink(missing_ok=True)
    (tmp / "state.restart").write_bytes(gzip.decompress(run.kept_restart.read_bytes()))
    if run.folder.exists():
        shutil.rmtree(run.folder)
    tmp.rename(run.folder)
    print(f"[restore] {run.label}: from its archive and kept restart file", file=out, flush=True)
    return True


def costs(settings, runs, out=sys.stdout):
    """What the finished runs cost, from their done.json: one line per run (wall time; for
    shear.in also minutes per unit strain, and that times I, which is about constant for one
    N: the steps per strain go as 1/I), then per stage the median. Returns the rows."""
    rows = []
    for r in runs:
        if not r.complete:
            continue
        folder = r.folder if r.done else r.archive
        record = json.loads((folder / "done.json").read_text())
        row = {"stage": r.stage, "run": r.label, "deck": r.deck, "minutes": record["wall_seconds"] / 60,
               "N": r.params.get("N", "")}
        if r.deck == "shear.in" and "I" in r.params:
            per_strain = row["minutes"] / float(r.params.get("strain", 2.0))
            row.update(I=float(r.params["I"]), per_strain=per_strain, per_strain_times_I=per_strain * float(r.params["I"]))
        rows.append(row)
    print(f"{'run':58s} {'min':>7s} {'min/strain':>10s} {'x I':>7s}", file=out)
    for row in rows:
        extra = (f" {row['per_strain']:10.2f} {row['per_strain_times_I']:7.3f}" if "per_strain" in row else "")
        print(f"{row['run']:58s} {row['minutes']:7.1f}{extra}", file=out)
    print("\nper stage (median over its finished runs):", file=out)
    for stage in dict.fromkeys(r["stage"] for r in rows):
        sel = [r for r in rows if r["stage"] == stage]
        med = statistics.median(r["minutes"] for r in sel)
        line = f"  {stage:24s} {len(sel):3d} runs, {med:7.1f} min"
        if all("per_strain" in r for r in sel):
            x = statistics.median(r["per_strain_times_I"] for r in sel)
            line += f", {x:.3f} min per unit strain x I"
        print(line, file=out)
    return rows


def status(settings, runs, out=sys.stdout):
    for r in runs:
        if r.done:
            state = "done"
        elif r.archived and r.kept_restart is not None and r.kept_restart.exists():
            state = "kept"    # results and restart file kept: restored when a run needs it
        elif r.archived:
            state = "archived"    # results kept, restart file not here (recomputed if needed)
        else:
            state = "FAILED" if (r.folder / "failed.json").exists() else "todo"
        print(f"{state:8s} {r.label}", file=out)
    return sum(r.complete for r in runs), len(runs)
