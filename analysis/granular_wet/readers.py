"""Readers for the LAMMPS text outputs of the GRANULAR-WET decks.

* ``read_thermo_log(path)``  -> ``list[ThermoRun]``: the thermo tables of a log file, one per run.
* ``read_ave_time(path)``    -> ``dict`` column -> array (scalar mode) or ``AveTimeBlocks``
  (vector mode): a ``fix ave/time ... file`` output.
* ``read_ave_chunk(path)``   -> ``AveChunkBlocks``: a ``fix ave/chunk ... file`` output.
* ``read_dump_local(path)``  -> ``list[(timestep, LocalEntries)]``: a ``dump local`` text file.
* ``read_dump_atoms(path)``  -> ``list[dict]``: a ``dump custom`` atom file (the files MDAnalysis reads alike).
* ``run_footers(text)``      -> ``list[RunFooter]``: the "Loop time" line and the timing
  breakdown of every run in a LAMMPS screen output or log (the benchmarks' timings).

The protocol files of ``inputs/*.in`` (``.levels``, ``.series``, ``.ages``) are read by
:mod:`granular_wet.protocols`. The wheel's ``lammps.formats.LogFile`` is not used for logs: it
drops a thermo row holding ``nan`` and a run without its ``Loop time`` line without a word
(tests/analysis/test_readers.py, ``test_why_not_lammps_formats_logfile``).

All readers are strict: a malformed file raises ``ValueError("<path>:<line>: <what>: <text>")``
(1-based line numbers); nothing is skipped silently. LAMMPS ends every line it writes with a
newline and flushes whole lines (fixes and dumps flush after each output), so a file whose last
line has no newline was cut short: the fix/dump readers refuse it. The log reader returns the
rows it has, marks the run ``complete=False`` and keeps the cut line in ``partial_line`` (LAMMPS
does not flush the log after each thermo line, so the log of a killed job usually ends
mid-line). Numbers must look like the ones printf writes (``1``, ``-2.5e-07``, ``nan``, ``-inf``);
Python/numpy forms such as ``1_000`` are rejected.

What cannot be detected: a whole data line deleted from a table without counts (the rows of a
scalar-mode ``fix ave/time`` file, a row in the middle of a thermo run), and a file cut
exactly between two records (after a whole row, block or snapshot). Everything else that breaks
the structure (a count, an index, a header, a truncated or garbled number) raises.
"""

import functools
import re
from pathlib import Path
from typing import NamedTuple

import numpy as np

__all__ = [
    "AveChunkBlocks",
    "AveTimeBlocks",
    "LocalEntries",
    "RunFooter",
    "ThermoRun",
    "read_ave_chunk",
    "read_ave_time",
    "read_dump_atoms",
    "read_dump_local",
    "read_thermo_log",
    "run_footers",
]

# a number as printf writes it (%d, %g, %e, %f, nan, inf with a sign)
_NUM = r"[-+]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[nN][aA][nN]|[iI][nN][fF])"
_WORD = r"\S+"
_NUM_RE = re.compile(_NUM)
_INT_RE = re.compile(r"[-+]?\d+")


@functools.lru_cache(maxsize=256)
def _row_re(patterns):
    """Regex matching a whole line made of one token per pattern, blank-separated."""
    return re.compile(r"[ \t]*" + r"[ \t]+".join(f"(?:{p})" for p in patterns) + r"[ \t\r]*")


@functools.lru_cache(maxsize=64)
def _block_re(row_pattern):
    """Regex matching lines joined by newlines, each a whole match of row_pattern: one C-level
    match checks a block of rows. Each row is an atomic group: a number such as 123 matches
    the row pattern in several ways (\\d+ then \\d*), and without the group a failing block
    would try every combination of them across its rows."""
    return re.compile(f"(?:(?>{row_pattern})\n)*+(?>{row_pattern})")


def _num_row_re(ncol):
    return _row_re((_NUM,) * ncol)


def _show(line):
    return repr(line if len(line) <= 120 else line[:117] + "...")


def _err(path, lineno, msg, line=None):
    text = f"{path}:{lineno}: {msg}"
    if line is not None:
        text += f": {_show(line)}"
    return ValueError(text)


def _read_lines(path):
    """The lines of a text file (without newlines) and whether the last one was terminated."""
    path = Path(path)
    data = path.read_bytes()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        lineno = data.count(b"\n", 0, e.start) + 1
        raise ValueError(f"{path}:{lineno}: not UTF-8 text (byte offset {e.start})") from None
    lines = text.split("\n")
    terminated = lines[-1] == ""
    if terminated:
        lines.pop()
    return lines, terminated


def _require_whole(path, lines, terminated):
    if not lines:
        raise ValueError(f"{path}: empty file")
    if not terminated:
        raise _err(path, len(lines), "file ends inside a line (truncated?)", lines[-1])


def _parse_rows(path, lines, idx, ncol, what):
    """Float array (len(idx), ncol) from the lines at the indices idx; each must be ncol numbers."""
    rx = _num_row_re(ncol)
    for k in idx:
        if not rx.fullmatch(lines[k]):
            ntok = len(lines[k].split())
            why = f"expected {ncol} numbers ({what})"
            if ntok != ncol:
                why += f", found {ntok} fields"
            raise _err(path, k + 1, why, lines[k])
    if len(idx) == 0:
        return np.empty((0, ncol))
    text = " ".join(lines[k] for k in idx)
    return np.array(text.split(), dtype=float).reshape(len(idx), ncol)


def _as_int(path, lines, idx, values, what):
    """values (floats parsed from the lines idx) as int64; every one must be a whole number."""
    bad = ~(np.isfinite(values) & (values == np.rint(values)))
    if bad.any():
        k = idx[int(np.argmax(bad))]
        raise _err(path, k + 1, f"{what} is not an integer", lines[k])
    return values.astype(np.int64)


def _int_token(path, lines, k, what, minimum=None):
    if k >= len(lines):
        raise _err(path, k + 1, f"file ends where {what} was expected")
    tok = lines[k].strip()
    if not _INT_RE.fullmatch(tok):
        raise _err(path, k + 1, f"expected {what} (an integer)", lines[k])
    value = int(tok)
    if minimum is not None and value < minimum:
        raise _err(path, k + 1, f"{what} must be >= {minimum}", lines[k])
    return value


def _names(path, lineno, line, tokens, what):
    if not tokens:
        raise _err(path, lineno, f"no column names in the {what}", line)
    if len(set(tokens)) != len(tokens):
        dup = sorted({t for t in tokens if tokens.count(t) > 1})
        raise _err(path, lineno, f"duplicate column name(s) {dup} in the {what}", line)
    return list(tokens)


# ------------------------------------------------------------------------------------------
# log files


class ThermoRun(dict):
    """The thermo table of one run: column name (as in the header, e.g. ``Step``, ``v_phi``,
    ``c_co[1]``) -> 1-D array (int64 for Step/Elapsed/Elaplong/Atoms/Nbuild/Ndanger, float64
    otherwise), with attributes:

    ``complete``      True when the run reached its "Loop time of" line.
    ``line``          1-based line number of the header.
    ``loop_time``, ``nprocs``, ``nsteps``, ``natoms``: from the "Loop time" line (None if
                      incomplete).
    ``messages``      WARNING / fix halt lines printed inside the table.
    ``error``         the ERROR line that ended an incomplete run, or None.
    ``partial_line``  the unterminated last line of the file when it cut this run, or None.
    """

    def __init__(self, columns, line):
        super().__init__(columns)
        self.complete = False
        self.line = line
        self.loop_time = self.nprocs = self.nsteps = self.natoms = None
        self.messages = []
        self.error = None
        self.partial_line = None

    def __repr__(self):
        n = len(next(iter(self.values()))) if self else 0
        return (f"ThermoRun(line={self.line}, rows={n}, complete={self.complete}, "
                f"columns={list(self)})")


_MEMORY = "Per MPI rank memory allocation"
_LOOP = "Loop time of"
_LOOP_RE = re.compile(
    r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms[ \t\r]*")
_THERMO_INT = {"Step", "Elapsed", "Elaplong", "Atoms", "Nbuild", "Ndanger"}
_THERMO_MESSAGES = ("WARNING", "Fix halt condition")


class RunFooter(NamedTuple):
    """What LAMMPS prints after one run: ``loop_time`` (s), ``nprocs``, ``nsteps``, ``natoms``
    (the "Loop time" line) and ``sections``, the seconds of each row of the MPI task timing
    breakdown (``Pair``, ``Neigh``, ``Comm``, ``Modify``, ``Other``...: the average over the
    ranks; empty if not printed)."""
    loop_time: float
    nprocs: int
    nsteps: int
    natoms: int
    sections: dict


_SECTION_RE = re.compile(r"^(\w+)\s*\|\s*\S*\s*\|\s*(\S+)\s*\|")    # name | min | avg |


def run_footers(text):
    """The footer of every run in ``text`` (a LAMMPS screen output or log), in order. A run cut
    before its "Loop time" line has none. Raises ``ValueError`` on a garbled footer."""
    footers = []
    lines = text.splitlines()
    for k, line in enumerate(lines):
        if not line.startswith(_LOOP):
            continue
        m = _LOOP_RE.fullmatch(line)
        if not m or not _NUM_RE.fullmatch(m.group(1)):
            raise ValueError(f"<text>:{k + 1}: garbled 'Loop time' line: {_show(line)}")
        sections = {}
        for after in lines[k + 1:]:
            if after.startswith(_LOOP) or after.startswith(_MEMORY):
                break
            s = _SECTION_RE.match(after)
            if s and s.group(1) != "Section" and _NUM_RE.fullmatch(s.group(2)):
                sections[s.group(1)] = float(s.group(2))
            elif sections and not after.strip():
                break
        footers.append(RunFooter(float(m.group(1)), int(m.group(2)), int(m.group(3)),
                                 int(m.group(4)), sections))
    return footers


def _is_header(tokens):
    return bool(tokens) and not any(_NUM_RE.fullmatch(t) for t in tokens)


def _thermo_header(path, k, line):
    tokens = line.split()
    stripped = line.strip()
    if stripped == "---" or stripped.startswith("keywords:"):
        raise _err(path, k + 1, "thermo_modify line yaml output is not supported (use line one)",
                   line)
    if "=" in tokens or stripped.startswith("-----"):
        raise _err(path, k + 1, "thermo_modify line multi output is not supported (use line one)",
                   line)
    if not _is_header(tokens):
        raise _err(path, k + 1, f"expected the thermo header line after '{_MEMORY}'", line)
    return _names(path, k + 1, line, tokens, "thermo header")


class _OpenRun:
    def __init__(self, k, names, messages):
        self.k = k
        self.names = names
        self.rx = _num_row_re(len(names))
        self.rows = []
        self.messages = messages


def _close_run(path, lines, run, loop_k=None, error=None, partial=None):
    data = _parse_rows(path, lines, run.rows, len(run.names), "thermo row")
    cols = {}
    for j, name in enumerate(run.names):
        col = data[:, j]
        if name in _THERMO_INT:
            col = _as_int(path, lines, run.rows, col, name)
        cols[name] = col
    out = ThermoRun(cols, run.k + 1)
    out.messages = run.messages
    out.error = error
    out.partial_line = partial
    if "Step" in cols and len(run.rows) > 1:
        dec = np.flatnonzero(np.diff(cols["Step"]) <= 0)
        if dec.size:
            k = run.rows[dec[0] + 1]
            raise _err(path, k + 1, "thermo Step does not increase", lines[k])
    if loop_k is not None:
        m = _LOOP_RE.fullmatch(lines[loop_k])
        if not m:
            raise _err(path, loop_k + 1, "malformed 'Loop time' line", lines[loop_k])
        try:
            out.loop_time = float(m.group(1))
        except ValueError:
            raise _err(path, loop_k + 1, "malformed 'Loop time' line", lines[loop_k]) from None
        out.nprocs, out.nsteps, out.natoms = (int(m.group(g)) for g in (2, 3, 4))
        out.complete = True
        if "Step" in cols and len(run.rows):
            span = int(cols["Step"][-1] - cols["Step"][0])
            if span != out.nsteps:
                raise _err(path, loop_k + 1,
                           f"thermo rows of the run at line {out.line} span {span} steps "
                           f"(Step {cols['Step'][0]} to {cols['Step'][-1]}) but the run made "
                           f"{out.nsteps} (a first or last row is missing?)", lines[loop_k])
    return out


def read_thermo_log(path):
    """Thermo output of a LAMMPS log file: a list with one :class:`ThermoRun` per run.

    A run's table starts at its header line: the line after "Per MPI rank memory allocation",
    or (runs with ``pre no`` print no memory line) a line whose first word is ``Step`` followed
    by a numeric row of as many fields. It holds rows of numbers, as many as header words, and
    ends at "Loop time of ..." (``complete=True``; the Step column must then span exactly the
    number of steps that line reports), at an ERROR line or at the end of the file (both
    ``complete=False``). WARNING and "Fix halt condition" lines inside a table go to
    ``run.messages``; any other line there raises (``fix print ... screen yes`` output inside
    a run is not supported). Only the default one-line thermo style is read: ``thermo_modify
    line multi`` or ``line yaml`` raises. Text outside the tables is ignored, but a "Loop
    time" line outside a table raises (so does a run with ``pre no`` whose thermo_style has no
    ``step``: nothing marks its header). A log without any thermo table raises.
    """
    lines, terminated = _read_lines(path)
    n = len(lines)
    cut = n - 1 if (n and not terminated) else -1
    runs = []
    run = None
    expect_header = None           # index of the memory line whose header is awaited
    pending = []                   # WARNING lines between the memory line and the header
    for k, line in enumerate(lines):
        if k == cut:               # the unterminated last line is never parsed
            if run is not None:
                runs.append(_close_run(path, lines, run, partial=line))
                run = None
            break
        if run is None:
            if line.startswith(_MEMORY):
                if expect_header is not None:
                    raise _err(path, k + 1, f"no thermo header after the '{_MEMORY}' line "
                               f"{expect_header + 1}", line)
                expect_header, pending = k, []
                continue
            if expect_header is not None:
                if line.startswith("WARNING"):
                    pending.append(line)
                    continue
                run = _OpenRun(k, _thermo_header(path, k, line), pending)
                expect_header = None
                continue
            if line.startswith(_LOOP):
                raise _err(path, k + 1, "'Loop time' line without a thermo table before it", line)
            tokens = line.split()
            if tokens and tokens[0] == "Step" and _is_header(tokens):
                j = k + 1
                while j < n and j != cut and lines[j].startswith("WARNING"):
                    j += 1
                if j < n and j != cut and _num_row_re(len(tokens)).fullmatch(lines[j]):
                    run = _OpenRun(k, _names(path, k + 1, line, tokens, "thermo header"), [])
            continue
        if run.rx.fullmatch(line):
            run.rows.append(k)
        elif line.startswith(_LOOP):
            runs.append(_close_run(path, lines, run, loop_k=k))
            run = None
        elif line.startswith("ERROR"):
            runs.append(_close_run(path, lines, run, error=line.strip()))
            run = None
        elif line.startswith(_THERMO_MESSAGES):
            run.messages.append(line)
        else:
            raise _err(path, k + 1, f"unexpected line inside the thermo table that starts at "
                       f"line {run.k + 1} (expected {len(run.names)} numbers, 'Loop time of', "
                       f"WARNING or ERROR)", line)
    if run is not None:
        runs.append(_close_run(path, lines, run))
    if not runs:
        raise ValueError(f"{path}: no thermo output (no thermo header line) in this log")
    return runs


# ------------------------------------------------------------------------------------------
# fix ave/time and fix ave/chunk


class AveTimeBlocks(NamedTuple):
    """Vector-mode ``fix ave/time`` output.

    ``steps``    int64 (nblocks,) timesteps of the blocks.
    ``data``     float64 (nblocks, nrows, ncols) the rows of each block, index column included.
    ``columns``  the ncols names of the third header line, e.g. ``["Row", "c_st[1]", ...]``.
    """

    steps: np.ndarray
    data: np.ndarray
    columns: list


class AveChunkBlocks(NamedTuple):
    """``fix ave/chunk`` output.

    ``steps``        int64 (nblocks,) timesteps.
    ``data``         float64 (nblocks, nchunks, ncols) chunk rows, index column included.
    ``columns``      the names of the third header line, e.g. ``["Chunk", "Coord1", "Ncount",
                     "vx"]``.
    ``total_count``  float64 (nblocks,) the Total-count of each block header.
    """

    steps: np.ndarray
    data: np.ndarray
    columns: list
    total_count: np.ndarray


def _header_comments(path, lines):
    nhead = 0
    while nhead < len(lines) and lines[nhead].startswith("#"):
        nhead += 1
    for k in range(nhead, len(lines)):
        if lines[k].startswith("#"):
            raise _err(path, k + 1, "comment line after the data started (a file appended to, "
                       "or a garbled row?)", lines[k])
    return nhead


def _read_blocks(path, lines, start, ncol, kind):
    """Blocks 'step n [count]' + n rows 'index v...' from line index start on."""
    n = len(lines)
    head_re = _row_re((r"[-+]?\d+", r"\d+") + ((_NUM,) if kind == "chunk" else ()))
    what = "'timestep number-of-chunks total-count'" if kind == "chunk" else \
        "'timestep number-of-rows'"
    steps, counts, blocks = [], [], []
    nrows = None
    k = start
    while k < n:
        if not head_re.fullmatch(lines[k]):
            raise _err(path, k + 1, f"expected a block header {what}", lines[k])
        tokens = lines[k].split()
        step, nr = int(tokens[0]), int(tokens[1])
        if nrows is None:
            nrows = nr
        elif nr != nrows:
            raise _err(path, k + 1, f"the number of rows changes from {nrows} to {nr} (not "
                       f"supported)", lines[k])
        if k + 1 + nr > n:
            raise _err(path, n, f"file ends inside the block of step {step} (line {k + 1}): "
                       f"expected {nr} rows, found {n - k - 1}")
        idx = range(k + 1, k + 1 + nr)
        rows = _parse_rows(path, lines, idx, ncol, "row index and values")
        bad = np.flatnonzero(rows[:, 0] != np.arange(1, nr + 1))
        if bad.size:
            j = k + 1 + bad[0]
            raise _err(path, j + 1, f"expected row index {bad[0] + 1} of the block of step "
                       f"{step}", lines[j])
        steps.append(step)
        if kind == "chunk":
            counts.append(float(tokens[2]))
        blocks.append(rows)
        k += 1 + nr
    data = np.stack(blocks) if blocks else np.empty((0, 0, ncol))
    return np.array(steps, dtype=np.int64), data, np.array(counts, dtype=float)


def read_ave_time(path):
    """Output of ``fix ave/time ... file``.

    Scalar mode (two header comment lines, the second naming the columns: default
    ``# TimeStep v_a c_b[1]`` or a custom ``title2`` such as ``# step strain mu* ...``):
    returns a dict column name -> 1-D array, the first column int64, the others float64.

    Vector mode (three header comment lines, the third naming the row columns, e.g. ``# Row
    c_st[1] c_st[2]``; blocks "step nrows" followed by nrows rows "index v1 v2 ..."): returns
    :class:`AveTimeBlocks` ``(steps, data, columns)``, data[block, row, col] with the index
    column included. The number of rows must be the same in every block.

    The mode is told by the number of leading '#' lines (2 or 3): custom titles must start
    with '#'. A file with headers but no data yet gives empty arrays.
    """
    lines, terminated = _read_lines(path)
    _require_whole(path, lines, terminated)
    nhead = _header_comments(path, lines)
    if nhead == 2:
        names = _names(path, 2, lines[1], lines[1][1:].split(), "second header line")
        idx = range(2, len(lines))
        data = _parse_rows(path, lines, idx, len(names), "fix ave/time row")
        out = {name: data[:, j] for j, name in enumerate(names)}
        out[names[0]] = _as_int(path, lines, idx, data[:, 0], "timestep")
        return out
    if nhead == 3:
        names = _names(path, 3, lines[2], lines[2][1:].split(), "third header line")
        steps, data, _ = _read_blocks(path, lines, 3, len(names), "vector")
        return AveTimeBlocks(steps, data, names)
    raise ValueError(f"{path}: expected 2 header comment lines (fix ave/time scalar mode) or 3 "
                     f"(vector mode), found {nhead}")


def read_ave_chunk(path):
    """Output of ``fix ave/chunk ... file``: :class:`AveChunkBlocks` ``(steps, data, columns,
    total_count)``.

    Three header comment lines (the third names the columns, e.g. ``# Chunk Coord1 Ncount vx``),
    then blocks "timestep number-of-chunks total-count", each followed by one row "chunk
    coord... ncount values..." per chunk; data[block, chunk, col] includes the chunk index
    column. The number of chunks must be the same in every block.
    """
    lines, terminated = _read_lines(path)
    _require_whole(path, lines, terminated)
    nhead = _header_comments(path, lines)
    if nhead != 3:
        raise ValueError(f"{path}: expected 3 header comment lines (fix ave/chunk), found "
                         f"{nhead}")
    names = _names(path, 3, lines[2], lines[2][1:].split(), "third header line")
    steps, data, counts = _read_blocks(path, lines, 3, len(names), "chunk")
    return AveChunkBlocks(steps, data, names, counts)


# ------------------------------------------------------------------------------------------
# dump files


class _Snapshot(NamedTuple):
    step: int
    time: float
    units: str
    box: dict
    columns: list
    first: int        # index of the first row line
    count: int
    line: int         # 1-based line number of ITEM: TIMESTEP


def _expect(path, lines, k, item):
    if k >= len(lines):
        raise _err(path, k + 1, f"file ends where '{item}' was expected")
    if lines[k].rstrip() != item:
        raise _err(path, k + 1, f"expected '{item}'", lines[k])


def _parse_box(path, lines, k):
    """The BOX BOUNDS item at line index k: dict lo, hi, tilt (xy xz yz), boundary, triclinic."""
    if k >= len(lines):
        raise _err(path, k + 1, "file ends where 'ITEM: BOX BOUNDS' was expected")
    head = lines[k].split()
    if head[:3] != ["ITEM:", "BOX", "BOUNDS"]:
        raise _err(path, k + 1, "expected 'ITEM: BOX BOUNDS ...'", lines[k])
    flags = head[3:]
    if flags[:2] == ["abc", "origin"]:
        raise _err(path, k + 1, "general triclinic boxes (dump_modify triclinic/general yes) "
                   "are not supported", lines[k])
    triclinic = len(flags) == 6 and flags[:3] == ["xy", "xz", "yz"]
    if triclinic:
        flags = flags[3:]
    if len(flags) != 3 or not all(re.fullmatch(r"[pfsm]{2}", f) for f in flags):
        raise _err(path, k + 1, "malformed BOX BOUNDS line", lines[k])
    if k + 3 >= len(lines):
        raise _err(path, len(lines), "file ends inside the box bounds")
    b = _parse_rows(path, lines, range(k + 1, k + 4), 3 if triclinic else 2, "box bounds")
    if triclinic:
        xy, xz, yz = b[:, 2]
        lo = np.array([b[0, 0] - min(0.0, xy, xz, xy + xz), b[1, 0] - min(0.0, yz), b[2, 0]])
        hi = np.array([b[0, 1] - max(0.0, xy, xz, xy + xz), b[1, 1] - max(0.0, yz), b[2, 1]])
        tilt = np.array([xy, xz, yz])
    else:
        lo, hi, tilt = b[:, 0].copy(), b[:, 1].copy(), np.zeros(3)
    if not np.all(hi > lo):
        raise _err(path, k + 2, f"box bounds with hi <= lo (lo {lo}, hi {hi})", lines[k + 1])
    return {"lo": lo, "hi": hi, "tilt": tilt, "boundary": tuple(flags), "triclinic": triclinic}


def _scan_dump(path, lines, terminated, kind):
    """Check the item structure of a dump text file; kind is 'ENTRIES' or 'ATOMS'."""
    _require_whole(path, lines, terminated)
    n = len(lines)
    snaps = []
    k = 0
    while k < n:
        time, units = None, None
        if lines[k].rstrip() == "ITEM: UNITS":
            if k + 1 >= n:
                raise _err(path, k + 1, "file ends after 'ITEM: UNITS'")
            units = lines[k + 1].strip()
            k += 2
        if k < n and lines[k].rstrip() == "ITEM: TIME":
            if k + 1 >= n or not _NUM_RE.fullmatch(lines[k + 1].strip()):
                raise _err(path, k + 2, "expected the time after 'ITEM: TIME'",
                           lines[k + 1] if k + 1 < n else "")
            time = float(lines[k + 1])
            k += 2
        _expect(path, lines, k, "ITEM: TIMESTEP")
        start = k + 1
        step = _int_token(path, lines, k + 1, "the timestep")
        _expect(path, lines, k + 2, f"ITEM: NUMBER OF {kind}")
        count = _int_token(path, lines, k + 3, f"the number of {kind.lower()}", minimum=0)
        box = _parse_box(path, lines, k + 4)
        k += 8
        if k >= n:
            raise _err(path, k + 1, f"file ends where 'ITEM: {kind} ...' was expected")
        head = lines[k].split()
        if head[:2] != ["ITEM:", kind]:
            raise _err(path, k + 1, f"expected 'ITEM: {kind} <columns>'", lines[k])
        columns = _names(path, k + 1, lines[k], head[2:], f"ITEM: {kind} line")
        if snaps and columns != snaps[0].columns:
            raise _err(path, k + 1, f"the columns change from {snaps[0].columns} (not "
                       f"supported)", lines[k])
        k += 1
        if k + count > n:
            raise _err(path, n, f"file ends inside the snapshot of step {step} (line {start}): "
                       f"expected {count} rows, found {n - k}")
        snaps.append(_Snapshot(step, time, units, box, columns, k, count, start))
        k += count
    return snaps


class LocalEntries(dict):
    """One ``dump local`` snapshot: column name (as in ``ITEM: ENTRIES``) -> float64 array of
    the entries (empty arrays for a snapshot without entries), with attributes ``box`` (dict
    ``lo``, ``hi``, ``tilt`` = (xy, xz, yz), ``boundary``, ``triclinic``) and ``time`` (the
    ``ITEM: TIME`` value, or None)."""

    def __init__(self, columns, box, time):
        super().__init__(columns)
        self.box = box
        self.time = time


# dump local columns read as atom IDs (int64) unless told otherwise: the names that
# 'dump_modify colname' gives the two IDs of compute granular/wet/pairs in docs/computes.md, and
# the usual names of LAMMPS's own local computes
ID_COLUMNS = ("id", "id_i", "id_j", "id1", "id2", "batom1", "batom2", "patom1", "patom2")


def read_dump_local(path, ids=ID_COLUMNS):
    """All snapshots of a ``dump local`` text file: a list of ``(timestep, LocalEntries)``.

    Each snapshot is ``ITEM: TIMESTEP`` / ``ITEM: NUMBER OF ENTRIES`` / ``ITEM: BOX BOUNDS``
    (orthogonal or ``xy xz yz``) / ``ITEM: ENTRIES <columns>`` and exactly that many rows of
    numbers (``ITEM: UNITS`` / ``ITEM: TIME`` of dump_modify units/time yes are accepted). The
    columns must be the same in every snapshot. The columns named in ``ids`` (atom IDs; e.g.
    ``ids=("c_pp[1]", "c_pp[2]")`` for unnamed columns) are int64 and must hold integers; the
    others are float64.
    """
    lines, terminated = _read_lines(path)
    out = []
    for s in _scan_dump(path, lines, terminated, "ENTRIES"):
        idx = range(s.first, s.first + s.count)
        data = _parse_rows(path, lines, idx, len(s.columns), "dump local entry")
        cols = {}
        for j, name in enumerate(s.columns):
            col = data[:, j].copy()
            if name in ids:
                if not np.all(col == np.round(col)):
                    raise ValueError(f"{path}: snapshot at step {s.step}: column {name} holds atom IDs "
                                     "but has a value that is not an integer")
                col = col.astype(np.int64)
            cols[name] = col
        out.append((s.step, LocalEntries(cols, s.box, s.time)))
    return out


_POSITION_SETS = (("x", "y", "z"), ("xu", "yu", "zu"))
_STRING_COLUMNS = ("type", "element")


def _cell_dimensions(lo, hi, tilt):
    """[a, b, c, alpha, beta, gamma] (degrees) of the LAMMPS cell, in float64."""
    lx, ly, lz = hi - lo
    xy, xz, yz = tilt
    A, B, C = np.array([lx, 0, 0]), np.array([xy, ly, 0]), np.array([xz, yz, lz])
    a, b, c = (np.linalg.norm(v) for v in (A, B, C))

    def angle(u, v, nu, nv):
        return np.degrees(np.arccos(np.clip(u @ v / (nu * nv), -1.0, 1.0)))

    return np.array([a, b, c, angle(B, C, b, c), angle(A, C, a, c), angle(A, B, a, b)])


def _frame_tokens(path, lines, s, cols, row_rx, block_rx):
    """The tokens of a frame's rows, after one regex over the whole block has checked every row
    (the per-row search runs only to name the line of an error)."""
    rows = lines[s.first:s.first + s.count]
    text = "\n".join(rows)
    if not block_rx.fullmatch(text):
        for k, line in enumerate(rows, start=s.first):
            if not row_rx.fullmatch(line):
                raise _err(path, k + 1, f"expected {len(cols)} values ({' '.join(cols)})", line)
    return text.split()


def read_dump_atoms(path):
    """Frames of a ``dump custom`` atom file: a list with one dict per frame,

    ``step``        int, the timestep;
    ``ids``         int64 (N,) atom ids, ascending (every array below is in this order);
    ``positions``   float64 (N, 3) from the ``x y z`` columns (else ``xu yu zu``);
    ``velocities``  float64 (N, 3) from ``vx vy vz``, only when the dump has them;
    ``forces``      float64 (N, 3) from ``fx fy fz``, only when the dump has them;
    ``columns``     dict name -> float64 (N,) of every other numeric column (mass, radius,
                    tqx, a numeric type, ...);
    ``lo``, ``hi``  float64 (3,) box corners, ``tilt`` float64 (3,) = (xy, xz, yz) (0 when
                    orthogonal), ``boundary`` e.g. ('pp', 'pp', 'pp'): exact, from the header;
    ``dimensions``  float64 (6,) [a, b, c, alpha, beta, gamma] (degrees), the MDAnalysis cell
                    convention, computed in double precision from the header.

    Every value is the file's, in float64 (positions in LAMMPS coordinates at the precision
    written, ``format float %.17g``). The file is checked whole before anything is returned:
    each row must hold one number per column (``type`` and ``element`` may be labels), ids
    must be integers, unique in a frame and the same in every frame, and a truncated last
    frame or a garbled value is an error (ValueError naming the line).

    The accepted files are those that MDAnalysis 2.11 reads the same way (``Universe(path,
    format="LAMMPSDUMP")``, docs/visualisation.md): ``dump_modify time/units yes`` (MDAnalysis
    assumes 9 header lines per frame), scaled coordinates (it shifts them by -lo), a changing
    number of atoms and missing ``id`` columns are refused. The values do not come through
    MDAnalysis: its positions are float32 and shifted by lo, and it silently drops a
    truncated frame (tests/analysis/test_readers.py shows each); the check above has the
    tokens of every row already, so they are converted once, here.
    """
    lines, terminated = _read_lines(path)
    snaps = _scan_dump(path, lines, terminated, "ATOMS")
    first = snaps[0]
    for s in snaps:
        if s.time is not None or s.units is not None:
            raise _err(path, s.line - 2, "dump_modify time/units yes: MDAnalysis expects 9 "
                       "header lines per frame and cannot read this file")
        if s.count != first.count:
            raise _err(path, s.line + 3, f"the number of atoms changes from {first.count} to "
                       f"{s.count} (MDAnalysis needs a fixed number of atoms)")
    cols = first.columns
    if first.count == 0:
        raise _err(path, first.line + 3, "no atoms in the first frame")
    if "id" not in cols:
        raise _err(path, first.first, "dump has no 'id' column (MDAnalysis needs atom ids)")
    pos = next((p for p in _POSITION_SETS if all(c in cols for c in p)), None)
    if pos is None:
        raise _err(path, first.first, "dump needs unscaled positions 'x y z' (or 'xu yu zu'): "
                   "MDAnalysis 2.11 shifts scaled coordinates by -lo")
    row_rx = _row_re(tuple(_WORD if c in _STRING_COLUMNS else _NUM for c in cols))
    block_rx = _block_re(row_rx.pattern)
    ints_rx = _block_re(_INT_RE.pattern)
    ncol = len(cols)
    jid = cols.index("id")
    jtype = cols.index("type") if "type" in cols else None
    numeric_type = None            # types are all numbers or all labels (dump_modify types)
    ref_ids = None
    frames = []
    for s in snaps:
        tokens = _frame_tokens(path, lines, s, cols, row_rx, block_rx)
        id_tokens = tokens[jid::ncol]
        if not ints_rx.fullmatch("\n".join(id_tokens)):
            k = next(q for q, t in enumerate(id_tokens) if not _INT_RE.fullmatch(t))
            raise _err(path, s.first + k + 1, "atom id is not an integer", lines[s.first + k])
        ids = np.array(id_tokens, dtype=np.int64)
        if jtype is not None:
            type_tokens = tokens[jtype::ncol]
            all_num = bool(ints_rx.fullmatch("\n".join(type_tokens)))
            if not all_num:
                k = next((q for q, t in enumerate(type_tokens) if _INT_RE.fullmatch(t)), None)
                if k is not None:
                    raise _err(path, s.first + k + 1, "atom type is a number in some rows and a "
                               "label in others", lines[s.first + k])
            if numeric_type is None:
                numeric_type = all_num
            elif all_num != numeric_type:
                raise _err(path, s.first + 1, "atom type is a number in some rows and a label in "
                           "others", lines[s.first])
        order = np.argsort(ids, kind="stable")
        ids = ids[order]
        dup = np.flatnonzero(np.diff(ids) == 0)
        if dup.size:
            raise _err(path, s.line, f"atom id {ids[dup[0]]} appears twice in the frame of step "
                       f"{s.step}")
        if ref_ids is None:
            ref_ids = ids
        elif not np.array_equal(ids, ref_ids):
            raise _err(path, s.line, f"the frame of step {s.step} holds other atoms than the "
                       f"first frame (MDAnalysis needs the same atoms in every frame)")
        values = {c: np.array(tokens[j::ncol], dtype=np.float64)[order] for j, c in enumerate(cols)
                  if c not in ("id", "element") and (c != "type" or numeric_type)}
        frame = {"step": s.step, "ids": ids, "positions": np.column_stack([values.pop(c) for c in pos])}
        for key, names in (("velocities", ("vx", "vy", "vz")), ("forces", ("fx", "fy", "fz"))):
            if all(c in values for c in names):
                frame[key] = np.column_stack([values.pop(c) for c in names])
        frame["columns"] = values
        box = s.box
        frame.update(lo=box["lo"], hi=box["hi"], tilt=box["tilt"], boundary=box["boundary"],
                     dimensions=_cell_dimensions(box["lo"], box["hi"], box["tilt"]))
        frames.append(frame)
    return frames
