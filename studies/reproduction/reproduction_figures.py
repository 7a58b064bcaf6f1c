"""The reproduction study's figures (one function per figure) from its tables."""

import math

import numpy as np

from reproduction_common import SHEAR_STAGES, shear_points, _curves, _pstar_key, _pstar_label


def figure_compression(levels, path):
    from granular_wet.figures import _plt, _save

    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    capped_label = "level at the step cap (not in equilibrium)"
    reached_label = "the same level at the contact stress it reached"
    for (curve, seed), rows in _curves(levels):
        lp = np.log10([r["Pstar"] for r in rows])
        e = np.array([r["e"] for r in rows])
        capped = np.array([r["status"] != "ok" for r in rows])
        if curve in ("primary", "dry"):
            ax = axes[0]
            ax.plot(lp, e, "o-" if curve == "primary" else "s--", ms=3, label=f"{curve}, seed {seed}")
            if curve == "primary" and seed == 1:
                axes[1].plot(lp, e, "-", color="0.7", lw=1, label="primary, seed 1")
        else:
            ax = axes[1]
            ax.plot(lp, e, "o-", ms=3, label=curve)
        if capped.any():
            ax.plot(lp[capped], e[capped], "kx", ms=6, label=capped_label)
            capped_label = None
            # where a capped level really was: its contact stress, short of the target
            reached = np.array([r.get("stress", float("nan")) for r in rows])[capped]
            ok = np.isfinite(reached) & (reached > 0)
            if ok.any():
                lr = lp[capped][ok] + np.log10(reached[ok])
                ax.plot(lr, e[capped][ok], "k+", ms=5, label=reached_label)
                for a, b, y in zip(lp[capped][ok], lr, e[capped][ok]):
                    ax.plot([a, b], [y, y], "-", color="0.5", lw=0.6)
                reached_label = None
    for ax, title in zip(axes, ["primary cycles (wet, each seed) and the dry curve",
                                "unload/reload sub-cycles and drying (seed 1)"]):
        ax.set_xlabel(r"$\log_{10} P^*$")
        ax.set_ylabel("void ratio e")
        ax.set_title(title, fontsize=10)
        if ax.lines:
            ax.legend(fontsize=7)
    return _save(fig, path)


def figure_primary_coordination(levels, path):
    """The seed-1 primary and dry cycles of the campaign's levels (figures.figure_compression_coordination)."""
    from granular_wet.figures import figure_compression_coordination as draw

    curves = {}
    for (curve, seed), rows in _curves(levels):
        if curve in ("primary", "dry") and seed == 1:
            curves[curve] = {k: np.array([r[k] for r in rows])
                             for k in ("Pstar", "phase", "z_c", "z_d", "bridged_proportion", "status")}
    return draw(curves, path, phases=("load", "unload"))


def figure_shear(shear, path, fits=()):
    """mu*, Phi, z_c and z_d, beta against I per P*; the fitted mu*(I) = mu0* + C I^alpha as
    lines (where the fit found a power law); beta on a log axis (it spans two decades). Points
    whose steady-state test failed are crossed."""
    from granular_wet.figures import _log_x, _plt, _save, steady

    plt = _plt()
    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    keys = [("mu", r"$\mu^*$"), ("phi", r"$\Phi$"), ("z_c", r"$z_c$ (filled), $z_d$ (open)"), ("beta", r"$\beta$")]
    pstars = sorted({r["Pstar"] for r in shear}, reverse=True)
    colours = {p: f"C{k % 10}" for k, p in enumerate(pstars)}    # one colour per P* in every panel
    for ax, (key, label) in zip(axes.flat, keys):
        for p in pstars:
            if key == "beta" and not math.isfinite(p):
                continue    # no liquid: beta = 0 has no place on a log axis
            rows = sorted((r for r in shear if r["Pstar"] == p), key=lambda r: r["I"])
            I = [r["I"] for r in rows]
            ax.errorbar(I, [r[key] for r in rows], yerr=[r[key + "_err"] for r in rows],
                        fmt="o" if key == "mu" else "o-", ms=4, capsize=2, color=colours[p],
                        label=f"$P^*$ = {_pstar_label(p)}")
            colour = colours[p]
            off = [r for r in rows if not steady(r)]    # crossed: the steady-state test failed
            if off:
                ax.plot([r["I"] for r in off], [r[key] for r in off], "x", color="k", ms=7, zorder=4)
            if key == "z_c":
                ax.errorbar(I, [r["z_d"] for r in rows], yerr=[r["z_d_err"] for r in rows], fmt="o--",
                            mfc="none", color=colour, ms=4, capsize=2)
            if key == "mu":
                fit = next((f for f in fits if f["Pstar"] == p and math.isfinite(f.get("alpha", float("nan")))), None)
                if fit is not None:
                    x = np.geomspace(min(I), max(I), 60)
                    ax.plot(x, fit["mu0"] + fit["C"] * x ** fit["alpha"], "-", lw=1, color=colour)
                else:
                    ax.plot(I, [r[key] for r in rows], ":", lw=1, color=colour)
        _log_x(ax)
        ax.set_xlabel("inertial number $I$")
        ax.set_ylabel(label)
    axes[1, 1].set_yscale("log")
    if any(not steady(r) for r in shear):
        axes[0, 0].plot([], [], "x", color="k", label="×: still drifting (not steady)")
    axes[0, 0].legend(fontsize=7)
    axes[0, 0].set_title(r"lines: fits $\mu_0^* + C I^\alpha$ (dotted: no power law)", fontsize=9)
    return _save(fig, path)


def figure_stress_parts(shear, path):
    """The parts of sigma_22 and of the shear stress (both decompositions) at the
    smallest I of each wet P*."""
    from granular_wet.figures import _plt, _save

    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    wet = sorted({r["Pstar"] for r in shear if math.isfinite(r["Pstar"])})
    rows = [min((r for r in shear if r["Pstar"] == p), key=lambda r: r["I"]) for p in wet]
    x = np.log10(wet)
    parts = (("Nc", r"$\sigma^{N,c}$"), ("T", r"$\sigma^T$"), ("d", r"$\sigma^d$"),
             ("Ne", r"$\sigma^{Ne}$"), ("cap", r"$\sigma^{cap}$"))
    for ax, comp, ylabel in ((axes[0], "syy", r"$\sigma_{22}$ part / P"),
                             (axes[1], "sxy", r"$-\sigma_{12}$ part / P")):
        for key, label in parts:
            ax.errorbar(x, [r[comp + key] for r in rows], yerr=[r[comp + key + "_err"] for r in rows],
                        fmt="o-", ms=4, capsize=2, label=label)
        ax.axhline(0, color="gray", lw=0.5)
        ax.set_xlabel(r"$\log_{10} P^*$ (smallest I of each)")
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7)
    return _save(fig, path)


def _mean_profile(folders):
    """(y / L_y, (v_x - mean) / jump) of a shear run's velocity profile (its folder, or its
    pieces' folders), averaged over the last half."""
    from granular_wet.results import late_velocity_profiles

    y, late, jump = late_velocity_profiles(folders)
    vx = late.mean(axis=0)
    return y, (vx - vx.mean()) / jump


def figure_velocity_profiles(done, path, stages=SHEAR_STAGES):
    """Mean velocity profiles: the smallest I of each P* (left) and every I at the smallest P*
    (right), against the linear profile of homogeneous shear."""
    from granular_wet.figures import _plt, _save

    runs = {}
    for r, chain in shear_points(done, stages):
        folders = [f for _, f in chain]
        if all(any((f / n).exists() for n in ("state.profile", "state.profile.gz")) for f in folders):
            runs[(_pstar_key(r.params["Pstar"]), float(r.params["I"]))] = folders
    if not runs:
        return None
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    pstars = sorted({p for p, _ in runs}, reverse=True)
    lowest = min(pstars)
    for p in pstars:
        I = min(i for q, i in runs if q == p)
        y, v = _mean_profile(runs[(p, I)])
        axes[0].plot(y, v, "o-", ms=3, label=f"P* = {_pstar_label(p)}, I = {I:g}")
    for I in sorted((i for q, i in runs if q == lowest), reverse=True):
        y, v = _mean_profile(runs[(lowest, I)])
        axes[1].plot(y, v, "o-", ms=3, label=f"I = {I:g}")
    for ax, title in ((axes[0], "smallest I of each P*"), (axes[1], f"P* = {_pstar_label(lowest)}")):
        ax.plot([0, 1], [-0.5, 0.5], "k--", lw=0.8, label="homogeneous shear")
        ax.set_xlabel(r"$y / L_y$")
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=7)
    axes[0].set_ylabel(r"$(v_x - \langle v_x \rangle) / (\dot\gamma L_y)$")
    return _save(fig, path)
