"""A Markdown report (table + figures) from a campaign results table."""

from pathlib import Path

from .figures import make_all

COLUMNS = [("Pstar", "P*"), ("I", "I"), ("mu", "μ*"), ("phi", "Φ"), ("z_c", "z_c"), ("z_d", "z_d"),
           ("beta", "β"), ("band_index", "band index")]


def _cell(row, key):
    v = row.get(key, "")
    err = row.get(key + "_err")
    if isinstance(v, float) and isinstance(err, float):
        return f"{v:.4g} ± {err:.2g}"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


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
    for name, png in figs.items():
        lines += [f"![{name}]({png.name})", ""]
    commits = sorted({str(r.get("git_commit", "")) for r in rows})
    lines.append(f"Code: git commit(s) {', '.join(commits)}.")
    path = out_dir / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path
