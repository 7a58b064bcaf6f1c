"""Figures from a campaign results table (one function per figure, PNG and SVG)."""

from pathlib import Path

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _by_pstar(rows):
    groups = {}
    for r in rows:
        groups.setdefault(str(r.get("Pstar", "?")), []).append(r)
    order = sorted(groups, key=lambda p: float("inf") if p in ("inf", "?") else -float(p))
    return [(p, sorted(groups[p], key=lambda r: r["I"])) for p in order]


def _save(fig, path):
    path = Path(path)
    fig.tight_layout()
    fig.savefig(path.with_suffix(".png"), dpi=120)
    fig.savefig(path.with_suffix(".svg"))
    _plt().close(fig)
    return path.with_suffix(".png")


def figure_mu_of_I(rows, path):
    """Steady-state friction coefficient mu* = sigma12/sigma22 against the inertial number."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5, 4))
    for p, rs in _by_pstar(rows):
        I = np.array([r["I"] for r in rs])
        ax.errorbar(I, [r["mu"] for r in rs], yerr=[r["mu_err"] for r in rs], marker="o",
                    capsize=3, label=rf"$P^*={p}$" if p != "inf" else r"dry ($P^*=\infty$)")
    ax.set_xscale("log")
    ax.set_xlabel(r"inertial number $I = \dot\gamma\sqrt{m/(aP)}$")
    ax.set_ylabel(r"$\mu^* = \sigma_{12}/\sigma_{22}$")
    ax.legend()
    return _save(fig, path)


def figure_phi_of_I(rows, path):
    """Steady-state solid fraction against the inertial number."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5, 4))
    for p, rs in _by_pstar(rows):
        I = np.array([r["I"] for r in rs])
        ax.errorbar(I, [r["phi"] for r in rs], yerr=[r["phi_err"] for r in rs], marker="s",
                    capsize=3, label=rf"$P^*={p}$" if p != "inf" else r"dry ($P^*=\infty$)")
    ax.set_xscale("log")
    ax.set_xlabel(r"inertial number $I$")
    ax.set_ylabel(r"solid fraction $\Phi$")
    ax.legend()
    return _save(fig, path)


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
    ax.set_xscale("log")
    ax.set_xlabel(r"inertial number $I$")
    ax.set_ylabel("per grain")
    ax.legend(fontsize=8)
    return _save(fig, path)


ALL = {"mu_of_I": figure_mu_of_I, "phi_of_I": figure_phi_of_I, "coordination": figure_coordination}


def make_all(rows, out_dir):
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return {name: f(rows, out_dir / name) for name, f in ALL.items()}
