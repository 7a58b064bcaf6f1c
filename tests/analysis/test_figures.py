"""Figure functions and the report produce files from a small results table."""

import numpy as np

from conftest import legend_of
from granular_wet import figures
from granular_wet.protocols import read_levels
from granular_wet.report import write_report
from granular_wet.results import read_results


def _rows():
    rows = []
    for pstar in ("inf", 1.0):
        for I in (0.1, 0.0316, 0.01):
            base = 0.3 if pstar == "inf" else 0.6
            rows.append({"Pstar": pstar, "I": I, "mu": base + 0.5 * I**0.5, "mu_err": 0.01,
                         "phi": 0.6 - 0.2 * I**0.5, "phi_err": 0.001, "z_c": 4.0, "z_c_err": 0.05,
                         "z_d": 0.0 if pstar == "inf" else 1.5, "z_d_err": 0.05,
                         "beta": 0.0 if pstar == "inf" else 0.9, "beta_err": 0.02,
                         "band_index": 0.21, "steady": True, "git_commit": "abc"})
    return rows


def test_every_figure_and_the_report(tmp_path):
    out = figures.make_all(_rows(), tmp_path)
    for name, png in out.items():
        assert png.exists() and png.stat().st_size > 1000, name
        assert png.with_suffix(".svg").exists()
    report = write_report(_rows(), tmp_path)
    text = report.read_text()
    assert "| inf | 0.1 |" in text and "![mu_of_I](mu_of_I.png)" in text


def test_results_table_round_trip(tmp_path):
    import csv

    path = tmp_path / "results.csv"
    rows = _rows()
    rows[1]["steady"] = False
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    back = read_results(path)
    assert back[0]["Pstar"] == float("inf") and back[3]["Pstar"] == 1.0
    # the flags come back as booleans ("False" as text would be true)
    assert back[0]["steady"] is True and back[1]["steady"] is False
    assert back[0]["git_commit"] == "abc"
    assert figures.figure_mu_of_I(back, tmp_path / "m").exists()


def test_other_figures(tmp_path):
    p = figures.figure_mu0_vs_inverse_pstar({1.0: (0.5, 0.02), 2.0: (0.42, 0.02), 10.0: (0.34, 0.01)},
                                            tmp_path / "mu0", mu0_inf=0.3, beta={1.0: 0.9, 2.0: 0.5},
                                            mohr_coulomb={"mu1": 0.32, "c_reduced": 0.18})
    assert p.exists()
    # strong cohesion (1/P* = 10) adds a zoomed panel; the capillary shear stress a second line
    p = figures.figure_mu0_vs_inverse_pstar({0.1: (1.6, 0.02), 1.0: (0.58, 0.01)}, tmp_path / "mu0z",
                                            mu0_inf=0.34, beta={0.1: 7.2, 1.0: 0.98},
                                            capillary_shear={0.1: 0.006, 1.0: -0.08})
    assert p.exists()
    t = np.linspace(0.02, 1.98, 50)
    ages = np.column_stack([t, 1000 * np.exp(-t / 0.3), 5000 * np.exp(-t / 0.1)])
    assert figures.figure_lifetimes(ages, tmp_path / "ages", tau={"bridges": 0.3}).exists()
    lv = tmp_path / "c.levels"
    lv.write_text("# Pstar phase phi e z_c z_d bridged_with_contacts sNc/P sT/P sd/P sNe/P scap/P steps "
                  "status bridged_proportion\n0.1 load 0.4 1.5 4 0.1 0.9 1 0 0 2 -1 100 ok 0.1\n"
                  "1 load 0.5 1.0 4.5 0.5 0.9 1 0 0 1.5 -0.5 100 ok 0.2\n"
                  "0.1 unload 0.52 0.92 4.4 1.0 0.9 1 0 -0.1 3 -2 100 ok 0.3\n")
    assert figures.figure_compression_coordination(read_levels(lv), tmp_path / "zc").exists()
    assert figures.figure_e0_vs_eiso({1.0: (0.7, 0.01), 10.0: (0.6, 0.01)}, read_levels(lv),
                                     tmp_path / "e0").exists()
    from granular_wet.figures import plot_compression

    plot_compression(read_levels(lv), tmp_path / "cc.png", dry=read_levels(lv))
    assert (tmp_path / "cc.svg").exists()


def test_report_fits_mu_of_I(tmp_path):
    text = write_report(_rows(), tmp_path).read_text()
    assert "Fits per P*" in text and "| inf |" in text.split("Fits per P*")[1]


def test_the_same_figure_gives_the_same_files(tmp_path):
    """Regenerating the report must not change committed figures whose content is the same (an
    SVG used to carry the date and random element ids)."""
    from granular_wet.figures import _plt, _save

    out = []
    for k in range(2):
        plt = _plt()
        fig, ax = plt.subplots()
        ax.plot([0, 1, 2], [1, 0, 2], "o-", label="a")
        ax.legend()
        png = _save(fig, tmp_path / f"f{k}")
        out.append((png.read_bytes(), png.with_suffix(".svg").read_bytes()))
    assert out[0][1] == out[1][1]
    assert out[0][0] == out[1][0]





def test_unconverged_points_are_marked_and_named_in_the_legend(tmp_path, monkeypatch):
    from granular_wet.figures import plot_compression

    rows = _rows()
    assert not any("drifting" in t for t in legend_of(monkeypatch, lambda: figures.figure_mu_of_I(rows, tmp_path / "a")))
    rows[1]["steady"] = False
    assert figures.UNSTEADY_LABEL in legend_of(monkeypatch, lambda: figures.figure_mu_of_I(rows, tmp_path / "b"))
    lv = tmp_path / "c.levels"
    lv.write_text("# Pstar phase phi e z_c z_d bridged_with_contacts sNc/P sT/P sd/P sNe/P scap/P steps "
                  "status\n0.1 load 0.4 1.5 4 0.1 0.9 1 0 0 2 -1 200000 CAP_HIT\n"
                  "1 load 0.5 1.0 4.5 0.5 0.9 1 0 0 1.5 -0.5 100 ok\n")
    texts = legend_of(monkeypatch, lambda: plot_compression(read_levels(lv), tmp_path / "d.png"))
    assert "open: CAP_HIT (not in equilibrium)" in texts
    texts = legend_of(monkeypatch, lambda: figures.figure_compression_coordination(read_levels(lv), tmp_path / "zc"))
    assert "open: step cap (not in equilibrium)" in texts
    # a failed fit (P* 0.1, error 3000) is left out, and the legend names it
    texts = legend_of(monkeypatch, lambda: figures.figure_e0_vs_eiso(
        {0.1: (0.9, 3000.0), 1.0: (0.7, 0.01), 10.0: (0.6, 0.01)}, read_levels(lv), tmp_path / "e0f"))
    assert "left out, fit failed: P* 0.1" in texts
