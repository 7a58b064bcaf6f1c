"""A Markdown report (table + figures) from a campaign results table."""

from pathlib import Path

from .figures import make_all
from .formatting import value_with_error

COLUMNS = [("Pstar", "P*"), ("I", "I"), ("mu", "μ*"), ("phi", "Φ"), ("z_c", "z_c"), ("z_d", "z_d"),
           ("beta", "β"), ("band_index", "band index")]


def _cell(row, key):
    v = row.get(key, "")
    if isinstance(v, float):
        err = row.get(key + "_err")
        return value_with_error(v, err if isinstance(err, float) else None)
    return str(v)


def fit_table(rows):
    """mu*(I) fits per P* for the P* with at least three inertial numbers."""
    from .fits import fit_mu_of_I

    import numpy as np

    out = {}
    groups = {}
    for r in rows:
        groups.setdefault(str(r.get("Pstar")), []).append(r)
    for p, rs in groups.items():
        if len({r["I"] for r in rs}) < 3:
            continue
        I = np.array([r["I"] for r in rs])
        out[p] = fit_mu_of_I(I, np.array([r["mu"] for r in rs]),
                             np.array([r["mu_err"] for r in rs]))
    return out


def write_report(rows, out_dir, title="GRANULAR-WET campaign report"):
    out_dir = Path(out_dir)
    figs = make_all(rows, out_dir)
    lines = [f"# {title}", "", f"{len(rows)} shear runs. Steady-state means with standard errors "
             "(transient cut, correlated-error bars; see granular_wet.stats).", ""]
    lines.append("| " + " | ".join(h for _, h in COLUMNS) + " | steady |")
    lines.append("|" + "---|" * (len(COLUMNS) + 1))
    for r in rows:
        steady = r.get("steady")
        lines.append("| " + " | ".join(_cell(r, k) for k, _ in COLUMNS) + f" | {steady} |")
    lines.append("")
    fits = fit_table(rows)
    if fits:
        lines += ["Fits per P* of mu* = mu0* + C I^alpha (three or more inertial numbers):", "",
                  "| P* | μ0* | C | α |", "|---|---|---|---|"]
        for p, f in fits.items():
            lines.append(f"| {p} | {value_with_error(f['mu0'], f['mu0_err'])} | "
                         f"{value_with_error(f['C'], f['C_err'])} | {value_with_error(f['alpha'], f['alpha_err'])} |")
        lines.append("")
    for name, png in figs.items():
        lines += [f"![{name}]({png.name})", ""]
    commits = sorted({str(r.get("git_commit", "")) for r in rows})
    lines.append(f"Code: git commit(s) {', '.join(commits)}.")
    path = out_dir / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path
