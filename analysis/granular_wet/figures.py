"""Figures, one function each (PNG and SVG), in one shared style: from a campaign results table
(``make_all``), from a compression's levels (``plot_compression``) and from a shear run's series
(``plot_shear``)."""

import itertools
from pathlib import Path

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _log_x(ax):
    """A log x axis labelled at its major ticks only: over a range of about a decade matplotlib
    also labels the minor ticks, and their labels run into each other."""
    from matplotlib.ticker import NullFormatter

    ax.set_xscale("log")
    ax.xaxis.set_minor_formatter(NullFormatter())


def _by_pstar(rows):
    groups = {}
    for r in rows:
        groups.setdefault(str(r.get("Pstar", "?")), []).append(r)
    order = sorted(groups, key=lambda p: float("inf") if p in ("inf", "?") else -float(p))
    return [(p, sorted(groups[p], key=lambda r: r["I"])) for p in order]


def steady(row):
    """Whether a shear point's steady-state test passed (True when the row does not say)."""
    return bool(row.get("steady", True))


UNSTEADY_LABEL = "open: still drifting (not steady)"


def _save(fig, path):
    path = Path(path)
    fig.tight_layout()
    fig.savefig(path.with_suffix(".png"), dpi=120)
    # no date and fixed element ids: the same figure gives the same SVG bytes, so a regenerated
    # report only changes the committed figures whose content changed
    with _plt().rc_context({"svg.hashsalt": "granular-wet"}):
        fig.savefig(path.with_suffix(".svg"), metadata={"Date": None})
    _plt().close(fig)
    return path.with_suffix(".png")


def _against_I(rows, path, key, ylabel, marker, xlabel=r"inertial number $I$"):
    """One steady-state quantity with its error bar against I, one line per P*."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5, 4))
    any_unsteady = False
    for p, rs in _by_pstar(rows):
        I = np.array([r["I"] for r in rs])
        line = ax.errorbar(I, [r[key] for r in rs], yerr=[r[key + "_err"] for r in rs], marker=marker,
                           capsize=3, label=rf"$P^*={p}$" if p != "inf" else r"dry ($P^*=\infty$)")
        off = [r for r in rs if not steady(r)]
        if off:    # the same points again, hollow
            any_unsteady = True
            ax.plot([r["I"] for r in off], [r[key] for r in off], marker, ls="none", mfc="white",
                    color=line[0].get_color(), zorder=3)
    if any_unsteady:
        ax.plot([], [], marker, ls="none", mfc="white", color="k", label=UNSTEADY_LABEL)
    _log_x(ax)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend()
    return _save(fig, path)


def figure_mu_of_I(rows, path):
    """Steady-state friction coefficient mu* = sigma12/sigma22 against the inertial number."""
    return _against_I(rows, path, "mu", r"$\mu^* = \sigma_{12}/\sigma_{22}$", "o",
                      r"inertial number $I = \dot\gamma\sqrt{m/(aP)}$")


def figure_phi_of_I(rows, path):
    """Steady-state solid fraction against the inertial number."""
    return _against_I(rows, path, "phi", r"solid fraction $\Phi$", "s")


def figure_coordination(rows, path):
    """Contacts z_c and distant bridges z_d per grain against I."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5, 4))
    for p, rs in _by_pstar(rows):
        I = np.array([r["I"] for r in rs])
        line = ax.errorbar(I, [r["z_c"] for r in rs], yerr=[r["z_c_err"] for r in rs], marker="o",
                           capsize=3, label=rf"$z_c$, $P^*={p}$")
        if p != "inf":
            ax.errorbar(I, [r["z_d"] for r in rs], yerr=[r["z_d_err"] for r in rs], marker="^",
                        ls="--", capsize=3, color=line[0].get_color(), label=rf"$z_d$, $P^*={p}$")
    _log_x(ax)
    ax.set_xlabel(r"inertial number $I$")
    ax.set_ylabel("per grain")
    ax.legend(fontsize=8)
    return _save(fig, path)


def figure_capillary_share(rows, path):
    """beta = -sigma22^cap / sigma22, the capillary share of the normal stress, against I."""
    wet = [r for r in rows if str(r.get("Pstar")) != "inf"]
    return _against_I(wet, path, "beta", r"$\beta = -\sigma_{22}^{cap}/\sigma_{22}$", "o")


def figure_mu0_vs_inverse_pstar(mu0, path, mu0_inf=None, beta=None, mohr_coulomb=None,
                                capillary_shear=None):
    """Quasistatic friction mu0* against 1/P*, with the effective-pressure prediction
    (1 + beta) mu0^inf and the Mohr-Coulomb line mu1* + (a^2 c/F0)/P* when given.

    mu0: dict P* -> (mu0, err); beta: dict P* -> beta; mohr_coulomb: dict with mu1, c_reduced;
    capillary_shear: dict P* -> sigma12^cap / sigma22, added to the prediction as a second line
    (the shear part of the capillary stress that an isotropic effective pressure leaves out).
    """
    plt = _plt()
    p = np.array(sorted(k for k in mu0 if np.isfinite(k)))
    xmax = 1 / p.min() if len(p) else 1.0
    # the weakest cohesion is crowded near 1/P* = 0 on a full axis: a second panel zooms there
    zoom = 2.5 if xmax > 5 else None
    fig, axes = plt.subplots(1, 2 if zoom else 1, figsize=(9 if zoom else 5, 4), squeeze=False)
    for n, ax in enumerate(axes[0]):
        ax.errorbar(1 / p, [mu0[k][0] for k in p], yerr=[mu0[k][1] for k in p], fmt="o", capsize=3,
                    label=r"$\mu_0^*$ (fits of $\mu^*(I)$)")
        if mu0_inf is not None:
            ax.axhline(mu0_inf, color="gray", lw=0.8, label=r"dry $\mu_0^\infty$")
            if beta:
                q = np.array(sorted(k for k in beta if np.isfinite(k)))
                ax.plot(1 / q, [(1 + beta[k]) * mu0_inf for k in q], "s--",
                        label=r"$(1+\beta)\mu_0^\infty$")
                if capillary_shear:
                    q = np.array(sorted(k for k in q if k in capillary_shear))
                    ax.plot(1 / q, [(1 + beta[k]) * mu0_inf + capillary_shear[k] for k in q], "^-.",
                            label=r"$(1+\beta)\mu_0^\infty + \sigma_{12}^{cap}/\sigma_{22}$")
        if mohr_coulomb:
            x = np.linspace(0, xmax, 50)
            ax.plot(x, mohr_coulomb["mu1"] + mohr_coulomb["c_reduced"] * x, ":",
                    label="Mohr-Coulomb fit")
        ax.set_xlabel(r"$1/P^*$")
        ax.set_ylabel(r"$\mu_0^*$")
        if n == 1:
            ax.set_xlim(-0.05 * zoom, zoom)
            inside = [mu0[k][0] for k in p if 1 / k <= zoom] + ([mu0_inf] if mu0_inf is not None else [])
            top = [(1 + beta[k]) * mu0_inf for k in beta if np.isfinite(k) and 1 / k <= zoom] \
                if (beta and mu0_inf is not None) else []
            lo, hi = min(inside), max(inside + top)
            ax.set_ylim(lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
            ax.set_title(f"$1/P^* \\leq {zoom:g}$", fontsize=9)
        else:
            ax.legend(fontsize=8)
    fig.tight_layout()
    return _save(fig, path)


def figure_lifetimes(ages, path, tau=None, title=None):
    """Histograms of the lifetimes (in strain) of broken bridges and ended contacts.

    ages: array with columns bin centre, bridges, contacts (the shear deck's .ages file) and
    optionally the existing bridges' and contacts' ages (open symbols);
    tau: optional dict kind -> decay time for the exponential lines."""
    plt = _plt()
    ages = np.asarray(ages, float)
    fig, ax = plt.subplots(figsize=(5, 4))
    width = ages[1, 0] - ages[0, 0] if len(ages) > 1 else 1.0
    columns = [(1, "bridges", "o", "C0"), (2, "contacts", "o", "C1")]
    if ages.shape[1] >= 5:
        columns += [(3, "bridge ages (existing)", "s", "C0"), (4, "contact ages (existing)", "s", "C1")]
    for col, kind, marker, colour in columns:
        n = ages[:, col]
        if n.sum() == 0:
            continue
        dens = n / (n.sum() * width)
        ax.semilogy(ages[:, 0], np.where(dens > 0, dens, np.nan), marker, color=colour, label=kind,
                    mfc="none" if col >= 3 else colour)
        if tau and kind in tau and np.isfinite(tau[kind]):
            ax.semilogy(ages[:, 0], np.exp(-ages[:, 0] / tau[kind]) / tau[kind], "-",
                        label=rf"$\tau_{{{kind}}}$ = {tau[kind]:.3g}")
    ax.set_xlabel("lifetime or age (strain units)")
    ax.set_ylabel("probability density")
    ax.legend()
    if title:
        ax.set_title(title)
    return _save(fig, path)


def figure_compression_coordination(curves, path, phases=("load", "unload", "unload_dry")):
    """z_c and z_d (per grain, left axis) and the bridged proportion (a fraction, right axis)
    along isotropic compression cycles.

    curves: a read_levels() table, or a dict label -> such table (columns Pstar, phase, z_c,
    and where present z_d, bridged_proportion and status). One line per curve, quantity and
    phase; a curve without liquid (z_d all zero) draws z_c only. Levels whose status is not
    ``ok`` are open markers: they ended at the step cap, out of equilibrium."""
    if "Pstar" in curves:
        curves = {"": curves}
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4))
    right = None
    # one colour cycle over both axes
    colours = itertools.cycle(plt.rcParams["axes.prop_cycle"].by_key()["color"])
    styles = {"load": "-", "unload": "--", "unload_dry": ":"}
    any_capped = False
    for label, lv in curves.items():
        wet = "z_d" in lv and np.any(np.asarray(lv["z_d"]) > 0)
        quantities = [("z_c", "o", "$z_c$", ax)]
        if wet:
            quantities += [("z_d", "^", "$z_d$", ax)]
            if "bridged_proportion" in lv and np.isfinite(np.asarray(lv["bridged_proportion"], float)).any():
                right = right or ax.twinx()
                quantities += [("bridged_proportion", "s", "bridged proportion", right)]
        for phase in phases:
            sel = np.asarray(lv["phase"]) == phase
            if not sel.any():
                continue
            lp = np.log10(np.asarray(lv["Pstar"], float)[sel])
            ok = (np.asarray(lv["status"])[sel] == "ok") if "status" in lv else np.ones(sel.sum(), bool)
            any_capped |= not ok.all()
            tag = f"{label} {phase}".strip()
            for column, marker, name, axis in quantities:
                y = np.asarray(lv[column], float)[sel]
                line, = axis.plot(lp, y, styles.get(phase, "-"), lw=1, color=next(colours), label=f"{name} {tag}")
                axis.plot(lp[ok], y[ok], marker, color=line.get_color(), ms=3.5)
                axis.plot(lp[~ok], y[~ok], marker, color=line.get_color(), ms=3.5, mfc="none")
    if any_capped:
        ax.plot([], [], "ko", mfc="none", ms=3.5, label="open: step cap (not in equilibrium)")
    ax.set_xlabel(r"$\log_{10} P^*$")
    ax.set_ylabel("contacts and distant bridges per grain")
    handles, labels = ax.get_legend_handles_labels()
    if right is not None:
        right.set_ylabel("bridged proportion (fraction of distant pairs)")
        h2, l2 = right.get_legend_handles_labels()
        handles, labels = handles + h2, labels + l2
    if handles:
        ax.legend(handles, labels, fontsize=6)
    return _save(fig, path)


def figure_e0_vs_eiso(e0, levels, path):
    """Critical-state void ratio e0(P*) (from the shear fits, e0 = 1/Phi0 - 1) against the
    isotropic loading curve e_iso(P*) of a compression cycle.

    e0: dict P* -> (e0, err), P* = inf (dry) drawn as a horizontal line; a failed fit (error not
    finite or above half the value) is left out and named in the legend. levels: read_levels()
    of a compression run (with a ``status`` column, the levels that did not reach equilibrium
    are marked)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5, 4))
    load = levels["phase"] == "load"
    ax.plot(np.log10(levels["Pstar"][load]), levels["e"][load], "o-", label=r"$e_{iso}$ (loading)")
    if "status" in levels:
        capped = load & (levels["status"] != "ok")
        if capped.any():
            ax.plot(np.log10(levels["Pstar"][capped]), levels["e"][capped], "kx", ms=7,
                    label="level at the step cap (not in equilibrium)")
    # a fit that failed (no finite error, or one larger than half the value) is left out and
    # named: its error bar would flatten the others
    p = np.array(sorted(k for k in e0 if np.isfinite(k)))
    failed = np.array([not (np.isfinite(e0[k][1]) and e0[k][1] <= 0.5 * abs(e0[k][0])) for k in p], bool)
    good = p[~failed]
    ax.errorbar(np.log10(good), [e0[k][0] for k in good], yerr=[e0[k][1] for k in good], fmt="s",
                capsize=3, label=r"$e_0$ (critical state, shear)")
    if failed.any():
        ax.plot([], [], " ", label="left out, fit failed: P* " + ", ".join(f"{k:g}" for k in p[failed]))
    dry = [v for k, v in e0.items() if not np.isfinite(k)]
    if dry:
        ax.axhline(dry[0][0], color="gray", ls="--", lw=1, label=r"$e_0$ dry ($P^* = \infty$)")
    ax.set_xlabel(r"$\log_{10} P^*$")
    ax.set_ylabel("void ratio")
    ax.legend(fontsize=7, loc="upper right")
    return _save(fig, path)


ALL = {"mu_of_I": figure_mu_of_I, "phi_of_I": figure_phi_of_I, "coordination": figure_coordination,
       "capillary_share": figure_capillary_share}


def make_all(rows, out_dir):
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return {name: f(rows, out_dir / name) for name, f in ALL.items()}


def plot_compression(levels, path, title=None, dry=None):
    """Void ratio against log10 P*, all branches of the cycle (loading, unloading, sub-cycles,
    drying), with an optional dry comparison cycle (``dry`` = read_levels of a dry run). Levels
    that ended CAP_HIT are drawn hollow, and the legend says so.
    Writes PNG and SVG; returns the PNG path."""
    fig, ax = _plt().subplots(figsize=(5, 4))
    for phase, style in [("load", "o-"), ("unload", "s--"), ("unload_sub", "v:"),
                         ("reload", "^:"), ("dry", "x-"), ("unload_dry", "x--")]:
        sel = levels["phase"] == phase
        if sel.any():
            line, = ax.plot(np.log10(levels["Pstar"][sel]), levels["e"][sel], style, label=phase)
            off = sel & (levels["status"] != "ok")    # the same levels again, hollow
            if off.any() and style[0] != "x":
                ax.plot(np.log10(levels["Pstar"][off]), levels["e"][off], style[0], mfc="white",
                        color=line.get_color(), zorder=3)
    if np.any(levels["status"] != "ok"):
        ax.plot([], [], "o", mfc="white", color="k", label="open: CAP_HIT (not in equilibrium)")
    if dry is not None:
        ax.plot(np.log10(dry["Pstar"]), dry["e"], "k.-", lw=0.8, label="dry")
    ax.set_xlabel(r"$\log_{10} P^*$  ($P^* = a^2 P / F_0$)")
    ax.set_ylabel(r"void ratio $e = 1/\Phi - 1$")
    ax.legend()
    if title:
        ax.set_title(title)
    return _save(fig, path)


def plot_shear(series, path, title=None):
    """Friction coefficient mu* = <sigma12>/<sigma22> of each output interval, and the normal
    stress, against shear strain (PNG and SVG)."""
    fig, ax = _plt().subplots(figsize=(5, 4))
    ax.plot(series["strain"], series["mu"], label=r"$\mu^* = \langle\sigma_{12}\rangle/\langle\sigma_{22}\rangle$")
    ax.plot(series["strain"], series["syy"], label=r"$\sigma_{22}/P$")
    ax.set_xlabel(r"shear strain $\dot\gamma t$")
    ax.set_ylabel(r"$\mu^*$, $\sigma_{22}/P$")
    ax.legend()
    if title:
        ax.set_title(title)
    return _save(fig, path)
