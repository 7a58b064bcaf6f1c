"""Readers of the outputs of the protocol decks (inputs/*.in); their figures are in
granular_wet.figures.

* ``read_levels(path)``: the ``.levels`` file of ``compress.in`` (one row per pressure level).
* ``read_series(path)``: the ``.series`` file of ``shear.in`` (``fix ave/time`` rows).
* ``read_assembly_series(path)``: the ``.series`` file of ``assemble.in``.
* ``read_ages(path)``: the ``.ages`` file of ``shear.in`` (lifetime and age histograms).
* ``summary_line(text, tag)``: the ``ASSEMBLED ...``/``SHEARED ...`` line a deck prints at its end.
"""

from pathlib import Path

import numpy as np

# the parts of the stress, in the order of compute granular/wet/stress's rows and of the decks'
# columns (inputs/stress_parts.include names them the same way): normal forces of contacts,
# tangential, distant bridges, normal elastic + viscous, every capillary force
STRESS_PARTS = ("Nc", "T", "d", "Ne", "cap")
LEVEL_COLUMNS = ["Pstar", "phase", "phi", "e", "z_c", "z_d", "bridged_with_contacts",
                 *(f"s{x}" for x in STRESS_PARTS), "steps", "status", "bridged_proportion",
                 "force_residual", "torque_residual", "stress_residual"]
SERIES_COLUMNS = ["step", "strain", "mu", "syy", "phi", "z_c", "z_d", "bridged_with_contacts",
                  *(f"sxy{x}" for x in STRESS_PARTS), *(f"syy{x}" for x in STRESS_PARTS), "sxy",
                  "bridged_proportion"]
ASSEMBLY_COLUMNS = ["time", "phi", "z_c", "z_d", "clusters", "maxF", "maxT", "ke"]
AGES_COLUMNS = ["age", "bridges_broken", "contacts_ended", "bridges_existing", "contacts_existing"]
_TEXT_COLUMNS = ("phase", "status")
# the names the decks' header lines use (now or in older files) for our column names
_ALIASES = {"mu*": "mu", "syy/P": "syy", "sxy/P": "sxy", "bridged": "bridged_with_contacts",
            "bridged_fraction": "bridged_with_contacts", **{f"s{x}/P": f"s{x}" for x in STRESS_PARTS},
            "maxF/F0": "maxF", "maxT/(aF0)": "maxT",
            "maxF/F1": "force_residual", "maxT/(aF1)": "torque_residual", "maxdev/P": "stress_residual",
            "lifetime_or_age_bin_centre(strain)": "age", "lifetime_bin_centre(strain)": "age"}
# columns that files of older decks lack: NaN there
_ADDED_LATER = ("bridged_proportion", "force_residual", "torque_residual", "stress_residual",
                "bridges_existing", "contacts_existing")


def summary_line(text, tag):
    """The last ``TAG key value key value ...`` line of a deck's screen output (``ASSEMBLED``,
    ``SHEARED``) as a dict of strings. ``text`` is the output itself or the path of a file holding
    it (a stdout.txt). Raises ValueError when there is no such line (the run did not finish)."""
    if isinstance(text, Path):
        where, text = f"{text}: ", text.read_text()
    else:
        where = ""
    lines = [l.split() for l in text.splitlines() if l.split()[:1] == [tag]]
    if not lines:
        raise ValueError(f"{where}no {tag} line (the deck did not reach its end?)")
    fields = lines[-1][1:]
    return dict(zip(fields[0::2], fields[1::2]))


def _model(fields):
    """The fields ``key value ...`` (or ``dry key value ...``) of a deck's model line as a dict,
    with ``law`` "none" for a dry run."""
    if fields and fields[0] == "dry":
        fields = ["law", "none"] + fields[1:]
    return dict(zip(fields[0::2], fields[1::2]))


def read_model(path):
    """The ``# model key value ...`` header line a deck wrote at the top of an output (the law,
    hysteresis, V, mu, zeta, kappa, P*, dtfrac, units) as a dict; {} for files of older decks."""
    for line in Path(path).read_text().splitlines():
        if line.startswith("# model "):
            return _model(line.split()[2:])
        if line.strip() and not line.startswith("#"):
            break
    return {}


def read_model_line(path):
    """The same model from the last ``MODEL key value ...`` line of a deck's screen output or log
    (the params include prints one); {} when the file has none or cannot be read."""
    try:
        lines = [l.split()[1:] for l in Path(path).read_text().splitlines() if l.startswith("MODEL ")]
    except OSError:
        return {}
    return _model(lines[-1]) if lines else {}


def _read_table(path, columns, first):
    """A deck output whose column names are on its last comment line starting with the column
    `first` (e.g. '# Pstar phase ...', names as in `columns` or their _ALIASES), mapped to
    `columns`: a dict of arrays (strings for the text columns). Errors name the file and the line."""
    try:
        lines = Path(path).read_text().splitlines()
    except UnicodeDecodeError:
        raise ValueError(f"{path}: not a text file") from None
    names, rows = None, []
    # the header's first name as the decks write it today (for the messages)
    shown = ([a for a, c in _ALIASES.items() if c == first] or [first])[0]
    for k, line in enumerate(lines, start=1):
        tokens = line.split()
        if not tokens:
            continue
        if tokens[0] == "#":
            if len(tokens) > 1 and _ALIASES.get(tokens[1], tokens[1]) == first:
                names = [_ALIASES.get(t, t) for t in tokens[1:]]
            continue
        if tokens[0].startswith("#"):
            continue
        if names is None:
            raise ValueError(f"{path}, line {k}: data before the header line '# {shown} ...'")
        if len(tokens) != len(names):
            raise ValueError(f"{path}, line {k}: expected {len(names)} columns, got {len(tokens)} "
                             f"(truncated or damaged file?): {line[:80]!r}")
        rows.append((k, tokens))
    if names is None:
        raise ValueError(f"{path}: no header line '# {shown} ...'")
    if not rows:
        raise ValueError(f"{path}: no data rows")
    missing = [c for c in columns if c not in names and c not in _ADDED_LATER]
    if missing:
        raise ValueError(f"{path}: its header has no column {', '.join(missing)}")
    out = {}
    for c in columns:
        if c not in names:
            out[c] = np.full(len(rows), np.nan)
            continue
        j = names.index(c)
        if c in _TEXT_COLUMNS:
            out[c] = np.array([t[j] for _, t in rows])
            continue
        values = np.empty(len(rows))
        for n, (k, t) in enumerate(rows):
            try:
                values[n] = float(t[j])
            except ValueError:
                raise ValueError(f"{path}, line {k}: column {c} is not a number: {t[j]!r}") from None
        out[c] = values
    return out


def read_levels(path):
    """Rows of a compress.in ``.levels`` file as a dict of numpy arrays (strings for phase and
    status), keys LEVEL_COLUMNS. The last three are the residuals of the deck's equilibrium test
    at the level's last step (max grain force / F1, max torque / (a F1), max relative deviation
    of a diagonal stress from P). Columns older decks did not write are NaN."""
    return _read_table(path, LEVEL_COLUMNS, "Pstar")


def read_series(path):
    """A shear.in ``.series`` file as a dict of arrays (keys SERIES_COLUMNS), one row per output
    interval with the means over it. ``mu`` is ``sxy / syy``, the ratio of the row's mean
    stresses, whatever the file's ``mu*`` column holds (older decks wrote the mean of the
    instantaneous ratio there, which the noise of sigma_yy biases). ``bridged_proportion`` is
    NaN in files of older decks."""
    out = _read_table(path, SERIES_COLUMNS, "step")
    out["mu"] = out["sxy"] / out["syy"]
    return out


def read_assembly_series(path):
    """An assemble.in ``.series`` file: time phi z_c z_d clusters maxF maxT ke (older decks
    printed each row again at the start of the next chunk: those repeats are dropped)."""
    out = _read_table(path, ASSEMBLY_COLUMNS, "time")
    keep = np.ones(len(out["time"]), bool)
    keep[1:] = np.diff(out["time"]) != 0
    return {k: v[keep] for k, v in out.items()}


def read_ages(path):
    """A shear.in ``.ages`` file: (table, born_before). table: one row per bin, the columns of
    AGES_COLUMNS that the file has, in that order: bin centre (strain), bridges broken and
    contacts ended with that lifetime, and (decks with compute granular/wet/ages) the mean
    numbers of existing bridges and contacts of that age per snapshot. born_before: the comment
    line's counts of the pairs born before the shear (dict), or None for files of older decks,
    whose histograms also hold those pairs."""
    t = _read_table(path, AGES_COLUMNS, "age")
    before = None
    for line in Path(path).read_text().splitlines():
        if line.startswith("# born before the shear (not in the histograms): "):
            words = line.split(": ", 1)[1].split()
            before = {k: float(v) for k, v in zip(words[::2], words[1::2])}
    present = [c for c in AGES_COLUMNS if not (c in _ADDED_LATER and np.isnan(t[c]).all())]
    return np.column_stack([t[c] for c in present]), before
