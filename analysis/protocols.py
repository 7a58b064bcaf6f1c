"""Readers and figures for the outputs of the protocol decks (inputs/*.in).

* ``read_levels(path)``: the ``.levels`` file of ``compress.in`` (one row per pressure level).
* ``read_series(path)``: the ``.series`` file of ``shear.in`` (``fix ave/time`` rows).
* ``read_assembly_series(path)``: the ``.series`` file of ``assemble.in``.
* ``plot_compression(levels, path)``, ``plot_shear(series, path)``: one figure each.
"""

from pathlib import Path

import numpy as np

LEVEL_COLUMNS = ["Pstar", "phase", "phi", "e", "z_c", "z_d", "bridged", "sNc", "sT", "sd",
                 "sNe", "scap", "steps", "status"]
SERIES_COLUMNS = ["step", "strain", "mu", "syy", "phi", "z_c", "z_d", "bridged", "sxyNc",
                  "sxyT", "sxyd", "sxyNe", "sxycap", "syyNc", "syyT", "syyd", "syyNe", "syycap",
                  "sxy"]


def read_levels(path):
    """Rows of a compress.in ``.levels`` file as a dict of numpy arrays (strings for phase/status)."""
    rows = [l.split() for l in Path(path).read_text().splitlines() if l.strip() and not l.startswith("#")]
    if not rows:
        raise ValueError(f"{path}: no pressure levels in file")
    for r in rows:
        if len(r) != len(LEVEL_COLUMNS):
            raise ValueError(f"{path}: expected {len(LEVEL_COLUMNS)} columns, got {len(r)}: {r}")
    out = {}
    for k, name in enumerate(LEVEL_COLUMNS):
        col = [r[k] for r in rows]
        out[name] = np.array(col) if name in ("phase", "status") else np.array(col, dtype=float)
    return out


def _read_numeric(path, columns):
    rows = [l.split() for l in Path(path).read_text().splitlines() if l.strip() and not l.startswith("#")]
    if not rows:
        raise ValueError(f"{path}: no data rows")
    data = np.array(rows, dtype=float)
    if data.shape[1] != len(columns):
        raise ValueError(f"{path}: expected {len(columns)} columns, got {data.shape[1]}")
    return {name: data[:, k] for k, name in enumerate(columns)}


def read_series(path):
    """A shear.in ``.series`` file as a dict of arrays (see SERIES_COLUMNS)."""
    return _read_numeric(path, SERIES_COLUMNS)


def read_assembly_series(path):
    """An assemble.in ``.series`` file: time phi z_c z_d clusters maxF maxT ke."""
    return _read_numeric(path, ["time", "phi", "z_c", "z_d", "clusters", "maxF", "maxT", "ke"])


def plot_compression(levels, path, title=None, dry=None):
    """Void ratio against log10 P*, all branches of the cycle (loading, unloading, sub-cycles,
    drying), with an optional dry comparison cycle (``dry`` = read_levels of a dry run).
    Writes PNG and SVG; returns the PNG path."""
    from .figures import _plt, _save

    fig, ax = _plt().subplots(figsize=(5, 4))
    for phase, style in [("load", "o-"), ("unload", "s--"), ("unload_sub", "v:"),
                         ("reload", "^:"), ("dry", "x-"), ("unload_dry", "x--")]:
        sel = levels["phase"] == phase
        if sel.any():
            ax.plot(np.log10(levels["Pstar"][sel]), levels["e"][sel], style, label=phase)
    if dry is not None:
        ax.plot(np.log10(dry["Pstar"]), dry["e"], "k.-", lw=0.8, label="dry")
    ax.set_xlabel(r"$\log_{10} P^*$  ($P^* = a^2 P / F_0$)")
    ax.set_ylabel(r"void ratio $e = 1/\Phi - 1$")
    ax.legend()
    if title:
        ax.set_title(title)
    return _save(fig, path)


def plot_shear(series, path, title=None):
    """Friction coefficient mu* and normal stress against shear strain (PNG and SVG)."""
    from .figures import _plt, _save

    fig, ax = _plt().subplots(figsize=(5, 4))
    ax.plot(series["strain"], series["mu"], label=r"$\mu^* = \sigma_{12}/\sigma_{22}$")
    ax.plot(series["strain"], series["syy"], label=r"$\sigma_{22}/P$")
    ax.set_xlabel(r"shear strain $\dot\gamma t$")
    ax.legend()
    if title:
        ax.set_title(title)
    return _save(fig, path)
