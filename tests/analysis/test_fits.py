"""Tests of granular_wet.fits on synthetic data with known parameters (deterministic seeds).

Coverage criterion used throughout (``check_coverage``): over N_TRIALS = 100 independent noisy
data sets (seeds 1000..1099), the true value lies within the reported 1-sigma error of the fit
in at least 55 % and at most 85 % of the trials (errors neither too small nor grossly
inflated), and within 2 sigma in at least 85 %.

Reference: with residual-scaled errors the ideal coverage is Student-t, 66-67 % (1 sigma) and
93-94 % (2 sigma) for the 13-17 degrees of freedom used here (68.3 / 95.4 % for ML errors).
Measured over 1500 trials, every fit below gives 65-69 % and 91-96 %.  The bounds sit 2-3
binomial standard deviations (0.047 and 0.026 for 100 trials) from those values, so a correct
method passes for almost any seed, while error bars off by ~25 % fail.
"""

import math

import numpy as np
import pytest

from granular_wet import fits as F

N_TRIALS = 100


def check_coverage(make_fit, truths, trials=N_TRIALS, seed0=1000):
    """make_fit(rng) -> result dict; truths: {name: true value}."""
    z = {k: [] for k in truths}
    for s in range(trials):
        r = make_fit(np.random.default_rng(seed0 + s))
        for k, v in truths.items():
            assert np.isfinite(r[k + "_err"]) and r[k + "_err"] > 0
            z[k].append(abs(r[k] - v) / r[k + "_err"])
    for k, zz in z.items():
        zz = np.array(zz)
        in1, in2 = np.mean(zz < 1), np.mean(zz < 2)
        assert 0.55 <= in1 <= 0.85, f"{k}: {in1:.2f} within 1 sigma"
        assert in2 >= 0.85, f"{k}: {in2:.2f} within 2 sigma"


# ------------------------------------------------------------------ compression index

def test_compression_index_recovers_lambda():
    P_lin = np.logspace(0, 3, 13)

    def fit(rng):
        e = 0.9 - 0.12 * np.log(P_lin) + rng.normal(0, 0.005, P_lin.size)
        # points outside the chosen range follow another law and must be ignored
        P = np.r_[1e-3, 1e-2, 0.1, P_lin, 1e4]
        e = np.r_[1.6, 1.5, 1.2, e, 0.1]
        return F.fit_compression_index(P, e, 1.0, 1e3)

    r = fit(np.random.default_rng(0))
    assert r["n"] == 13 and r["mask"].sum() == 13 and r["residuals"].size == 17
    assert r["lambda"] > 0
    assert r["lambda"] == pytest.approx(0.12, abs=4 * r["lambda_err"])
    assert r["cov"].shape == (2, 2)
    check_coverage(fit, {"lambda": 0.12, "e1": 0.9})


def test_steep_branch_finds_the_linear_part_of_regime_ii():
    # flat loose branch, a steep linear branch from P* 0.1 to 10, a slow dense branch
    P = 10.0 ** (np.arange(-12, 17) / 4)
    lp = np.log(P)
    e = np.where(P < 0.1, 2.0 - 0.01 * (lp - np.log(0.1)),
                 np.where(P <= 10, 2.0 - 0.2 * (lp - np.log(0.1)),
                          2.0 - 0.2 * np.log(100) - 0.02 * (lp - np.log(10))))
    m = F.steep_branch(P, e)
    assert P[m].min() == pytest.approx(0.1) and P[m].max() == pytest.approx(10)
    assert F.fit_compression_index(P[m], e[m])["lambda"] == pytest.approx(0.2)
    assert not F.steep_branch(P[:2], e[:2]).any()
    assert not F.steep_branch(P, -e).any()    # a curve that only swells has no steep branch


def test_compression_index_weighted_and_edge_cases():
    P = np.logspace(0, 2, 5)
    e = 0.8 - 0.1 * np.log(P)    # natural log: soil mechanics' lambda
    r = F.fit_compression_index(P, e, None, None, e_err=0.01, absolute_sigma=True)
    assert r["lambda"] == pytest.approx(0.1)
    lp = np.log(P)
    assert r["lambda_err"] == pytest.approx(0.01 / math.sqrt(np.sum((lp - lp.mean()) ** 2)))
    # a log10 slope is ln 10 times larger: the fit must not be one
    r10 = F.fit_compression_index(P, 0.8 - 0.1 * np.log10(P))
    assert r10["lambda"] == pytest.approx(0.1 / math.log(10))
    with pytest.raises(ValueError):
        F.fit_compression_index(P, e, 1e3, 1e4)
    # two points, residual scale undefined -> NaN error
    r = F.fit_compression_index(P[:2], e[:2], None, None)
    assert math.isnan(r["lambda_err"])


# ------------------------------------------------------------------ mu(I), Phi(I)

I20 = np.logspace(-4, np.log10(0.562), 20)
I9 = np.logspace(-4, np.log10(0.562), 9)  # the published grid: factors sqrt(10)


def test_mu_of_I_unweighted_coverage():
    def fit(rng):
        mu = 0.3 + 0.8 * I20**0.6 + rng.normal(0, 0.005, I20.size)
        return F.fit_mu_of_I(I20, mu)

    check_coverage(fit, {"mu0": 0.3, "C": 0.8, "alpha": 0.6})


def test_mu_of_I_weighted_coverage():
    err = 0.002 + 0.01 * I20**0.5  # heteroscedastic errors, as from steady_mean

    def fit(rng):
        mu = 0.3 + 0.8 * I20**0.6 + err * rng.normal(size=I20.size)
        return F.fit_mu_of_I(I20, mu, err)

    check_coverage(fit, {"mu0": 0.3, "C": 0.8, "alpha": 0.6})


def test_mu_of_I_spec_grid():
    rng = np.random.default_rng(3)
    err = np.full(I9.size, 0.003)
    mu = 0.38 + 0.6 * I9**0.45 + err * rng.normal(size=I9.size)
    r = F.fit_mu_of_I(I9, mu, err)
    assert r["success"] and not r["at_bound"]
    assert r["dof"] == 6 and r["param_names"] == ("mu0", "C", "alpha")
    for k, v in (("mu0", 0.38), ("C", 0.6), ("alpha", 0.45)):
        assert abs(r[k] - v) < 3 * r[k + "_err"]
    assert np.allclose(r["residuals"], mu - r["model"])


def test_phi_of_I_coverage():
    def fit(rng):
        phi = 0.62 - 0.4 * I20**0.8 + rng.normal(0, 0.002, I20.size)
        return F.fit_phi_of_I(I20, phi)

    r = fit(np.random.default_rng(0))
    assert r["D"] > 0 and r["param_names"] == ("phi0", "D", "alpha")
    check_coverage(fit, {"phi0": 0.62, "D": 0.4, "alpha": 0.8})


SHARED = [(np.inf, 0.30, 0.9), (10.0, 0.33, 0.8), (2.0, 0.45, 0.7), (1.0, 0.55, 0.6),
          (0.436, 0.80, 0.5)]


def test_mu_of_I_shared_alpha_coverage():
    def fit(rng):
        d = {P: (I9, m0 + C * I9**0.5 + rng.normal(0, 0.005, I9.size)) for P, m0, C in SHARED}
        r = F.fit_mu_of_I_shared_alpha(d)
        r["mu0_2"], r["mu0_2_err"] = r["mu0"][2], r["mu0_err"][2]
        r["C_4"], r["C_4_err"] = r["C"][4], r["C_err"][4]
        return r

    r = fit(np.random.default_rng(1))
    assert r["labels"] == [P for P, _, _ in SHARED]
    assert r["mu0"].shape == (5,) and r["C_err"].shape == (5,)
    assert r["dof"] == 5 * 9 - 11 and r["cov"].shape == (11, 11)
    assert np.allclose(r["mu0"], [m for _, m, _ in SHARED], atol=0.03)
    check_coverage(fit, {"alpha": 0.5, "mu0_2": 0.45, "C_4": 0.5})


def test_mu_of_I_shared_alpha_inputs():
    rng = np.random.default_rng(2)
    sets = [(I9, 0.3 + 0.5 * I9**0.7 + rng.normal(0, 1e-3, 9), np.full(9, 1e-3)),
            (I9, 0.5 + 0.4 * I9**0.7 + rng.normal(0, 1e-3, 9), np.full(9, 1e-3))]
    r = F.fit_mu_of_I_shared_alpha(sets)
    assert r["labels"] == [0, 1]
    assert abs(r["alpha"] - 0.7) < 3 * r["alpha_err"]
    with pytest.raises(ValueError):
        F.fit_mu_of_I_shared_alpha([sets[0], sets[1][:2]])


# ------------------------------------------------------------------ beta, bracket, MC

def test_effective_pressure_and_beta():
    v, err = F.effective_pressure_prediction(0.3, 0.5)
    assert v == pytest.approx(0.45) and err == 0.0
    v, err = F.effective_pressure_prediction(0.3, 0.5, 0.01, 0.1)
    assert err == pytest.approx(math.hypot(1.5 * 0.01, 0.3 * 0.1))
    # compression positive: the capillary part of sigma22 is negative, beta positive
    b, err = F.beta_from_stress(-0.2, 1.0)
    assert b == pytest.approx(0.2) and err == 0.0
    b, err = F.beta_from_stress(np.array([-0.2, -1.0]), np.array([1.0, 2.0]), 0.01, 0.02)
    assert np.allclose(b, [0.2, 0.5])
    assert err[1] == pytest.approx(math.hypot(0.01 / 2.0, 0.5 * 0.02 / 2.0))


def test_b_bracket():
    lo, hi = F.b_bracket(4.0, 6.0, 0.55)
    assert lo == pytest.approx(4 * 0.55 / math.pi) and hi == pytest.approx(6 * 0.55 / math.pi)
    lo, hi = F.b_bracket([4.0, 3.0], [6.0, 7.0], [0.55, 0.5])
    assert np.all(lo <= hi) and lo.shape == (2,)


PSTAR_MC = np.r_[np.inf, np.geomspace(1.0, 100.0, 14)]


def test_mohr_coulomb_coverage_and_residuals():
    def fit(rng):
        mu0 = 0.3 + 0.15 / PSTAR_MC + rng.normal(0, 0.005, PSTAR_MC.size)
        # P* < 1 points do not follow the line and must not enter the fit
        return F.fit_mohr_coulomb(np.r_[PSTAR_MC, 0.436, 0.1], np.r_[mu0, 1.0, 2.0], pmin=1)

    r = fit(np.random.default_rng(0))
    assert r["n"] == 15 and r["mask"].sum() == 15 and r["residuals"].size == 17
    assert r["model"][0] == pytest.approx(r["mu1"])  # P* = inf
    assert r["residuals"][-1] == pytest.approx(2.0 - r["mu1"] - r["c_reduced"] / 0.1)
    assert r["residuals"][-2] > 10 * r["model_err"][-2]  # P* = 0.436 is off the line
    assert r["normalized_residuals"] is None
    check_coverage(fit, {"mu1": 0.3, "c_reduced": 0.15})


def test_mohr_coulomb_weighted_spec_grid():
    P = np.array([np.inf, 10, 5, 2, 1, 0.436, 0.1])
    err = np.full(P.size, 0.004)
    mu0 = 0.3 + 0.2 / P + np.random.default_rng(4).normal(0, 0.004, P.size)
    r = F.fit_mohr_coulomb(P, mu0, pmin=1, mu0_err=err, absolute_sigma=True)
    assert r["n"] == 5 and r["dof"] == 3
    assert abs(r["c_reduced"] - 0.2) < 3 * r["c_reduced_err"]
    assert np.allclose(r["normalized_residuals"], r["residuals"] / 0.004)


# ------------------------------------------------------------------ exponential decay

def test_decay_histogram_edges_coverage():
    edges = np.linspace(0, 15, 31)

    def fit(rng):
        c, _ = np.histogram(rng.exponential(3.0, 2000), bins=edges)
        return F.fit_exponential_decay(edges, c)

    r = fit(np.random.default_rng(0))
    assert r["success"] and r["method"] == "binned-poisson-edges"
    assert r["amplitude"] == pytest.approx(2000 / 3.0, rel=0.1)  # counts per unit age at 0
    check_coverage(fit, {"tau": 3.0})


def test_decay_histogram_centres_and_log_bins():
    edges = np.linspace(0, 15, 31)

    def fit_c(rng):
        c, _ = np.histogram(rng.exponential(3.0, 2000), bins=edges)
        return F.fit_exponential_decay(0.5 * (edges[1:] + edges[:-1]), c)

    check_coverage(fit_c, {"tau": 3.0})
    # unequal (logarithmic) bins and a short-age part excluded by tmin
    ledges = np.r_[0.0, np.geomspace(0.2, 20.0, 20)]

    def fit_l(rng):
        a = np.r_[rng.exponential(3.0, 2000), rng.exponential(0.1, 2000)]
        c, _ = np.histogram(a, bins=ledges)
        return F.fit_exponential_decay(ledges, c, tmin=1.5)

    check_coverage(fit_l, {"tau": 3.0})


def test_decay_histogram_of_lifetimes_seen_in_a_window():
    # pairs born at a steady rate during a shear of strain S, lifetimes exponential (tau 1.5):
    # only those that end before S are seen, so a lifetime t is seen with a chance ~ (S - t)
    S, tau = 4.0, 1.5
    edges = np.linspace(0, 2.0, 51)
    centres = 0.5 * (edges[1:] + edges[:-1])

    def seen(rng):
        birth = rng.uniform(0, S, 40000)
        life = rng.exponential(tau, birth.size)
        c, _ = np.histogram(life[birth + life < S], bins=edges)
        return c

    def fit(rng):
        return F.fit_exponential_decay(centres, seen(rng), exposure=S - centres)

    check_coverage(fit, {"tau": tau})
    # without the exposure the fit mistakes the window for a faster decay
    naive = F.fit_exponential_decay(centres, seen(np.random.default_rng(3)))
    assert naive["tau"] < 0.8 * tau and abs(naive["tau"] - tau) > 5 * naive["tau_err"]
    with pytest.raises(ValueError, match="exposure"):
        F.fit_exponential_decay(centres, seen(np.random.default_rng(3)), exposure=S - centres[:-1])
    with pytest.raises(ValueError, match="exposure"):
        F.fit_exponential_decay(centres, exposure=S - centres)


def test_decay_samples_ml():
    check_coverage(lambda rng: F.fit_exponential_decay(rng.exponential(3.0, 300)), {"tau": 3.0})
    r = F.fit_exponential_decay(np.array([1.0, 2.0, 3.0, 6.0]), tmin=1.0)
    assert r["tau"] == pytest.approx(2.0) and r["tau_err"] == pytest.approx(1.0)
    assert r["method"] == "ml-samples"


def test_decay_samples_truncated_and_censored():
    def trunc(rng):
        a = rng.exponential(3.0, 600)
        return F.fit_exponential_decay(a[a < 5.0], tmax=5.0)

    check_coverage(trunc, {"tau": 3.0})
    # the naive mean of truncated lifetimes is strongly biased
    a = np.random.default_rng(9).exponential(3.0, 5000)
    a = a[a < 5.0]
    assert a.mean() < 2.2
    assert F.fit_exponential_decay(a, tmax=5.0)["tau"] == pytest.approx(3.0, rel=0.1)

    def cens(rng):
        a = rng.exponential(3.0, 500)
        return F.fit_exponential_decay(np.minimum(a, 4.0), censored=a > 4.0)

    check_coverage(cens, {"tau": 3.0})


def test_decay_input_errors():
    with pytest.raises(ValueError):
        F.fit_exponential_decay(np.arange(5.0), np.ones(3))
    with pytest.raises(ValueError):
        F.fit_exponential_decay(np.arange(4.0), np.ones(3), tmax=3.0)


# ------------------------------------------------------------------ shear band

L2 = 40.0
Y = (np.arange(20) + 0.5) * L2 / 20  # 20 bins of 2 diameters
JUMP = 1.0


def banded_profile(yc, width):
    """Periodic tanh band at yc: v(y + L2) = v(y) + JUMP."""
    u = Y - yc + L2 / 2
    return 0.5 * JUMP * np.tanh((u % L2 - L2 / 2) / width) + JUMP * np.floor(u / L2)


def test_shear_band_separates_linear_and_localized():
    rng = np.random.default_rng(0)
    for _ in range(20):
        noise = rng.normal(0, 0.02 * JUMP, Y.size)
        lin = JUMP * Y / L2 - 0.5 + noise
        band = banded_profile(20.0, 1.5) + noise
        i_lin = F.shear_band_index(Y, lin, period=L2, jump=JUMP)
        i_band = F.shear_band_index(Y, band, period=L2, jump=JUMP)
        assert 0.15 < i_lin < 0.4
        assert i_band > 0.8
        assert not F.is_shear_banded(Y, lin, period=L2, jump=JUMP)
        assert F.is_shear_banded(Y, band, period=L2, jump=JUMP)
        # open profile and the 1 - R^2 index also separate a central band
        assert not F.is_shear_banded(Y, lin) and F.is_shear_banded(Y, band)
        assert not F.is_shear_banded(Y, lin, method="r2")
        assert F.is_shear_banded(Y, band, method="r2")
    assert F.shear_band_index(Y, JUMP * Y / L2) == pytest.approx(0.2)


def test_shear_band_across_periodic_boundary():
    v = banded_profile(0.5, 1.0)  # band straddles y = 0 = L2
    idx, info = F.shear_band_index(Y, v, period=L2, jump=JUMP, return_info=True)
    assert idx > 0.9
    d = (info["band_center"] - 0.5 + L2 / 2) % L2 - L2 / 2
    assert abs(d) < 1.0
    assert info["band_width"] == pytest.approx(0.2 * L2)
    # order of the bins does not matter
    perm = np.random.default_rng(1).permutation(Y.size)
    assert F.shear_band_index(Y[perm], v[perm], period=L2, jump=JUMP) == pytest.approx(idx)
    with pytest.raises(ValueError):
        F.shear_band_index(Y, v, period=L2)


def test_shear_band_threshold_argument():
    v = banded_profile(20.0, 4.0)
    idx = F.shear_band_index(Y, v, period=L2, jump=JUMP)
    assert F.is_shear_banded(Y, v, threshold=idx - 0.01, period=L2, jump=JUMP)
    assert not F.is_shear_banded(Y, v, threshold=idx + 0.01, period=L2, jump=JUMP)


def test_uniform_shear_band_index_is_the_window_share_plus_the_noise():
    y = (np.arange(10) + 0.5) / 10
    mean, sd = F.uniform_shear_band_index(y, 0.0, 0.4)
    assert mean == pytest.approx(0.2) and sd == pytest.approx(0.0, abs=1e-12)
    # noise of 1 % of the jump per bin raises it by about 2 sigma / jump (0.02), never lowers it
    mean, sd = F.uniform_shear_band_index(y, 0.004, 0.4, draws=400)
    assert 0.2 + 0.01 < mean < 0.2 + 0.03 and 0 < sd < 0.02
    # a real band (half the jump in one bin) stands far above that reference
    v = 0.4 * (y - 0.5) * 0.5 + np.where(y > 0.5, 0.1, -0.1)
    assert F.shear_band_index(y, v, period=1.0, jump=0.4) > mean + 10 * sd
    with pytest.raises(ValueError, match="v_err"):
        F.uniform_shear_band_index(y, -1.0, 0.4)


def test_periodic_boundary_shear_rate_finds_where_the_jump_goes():
    y = (np.arange(10) + 0.5) / 10
    jump = 0.4
    assert F.periodic_boundary_shear_rate(y, jump * (y - 0.5) + 3.0, jump) == pytest.approx(1.0)
    # the interior carries 90 % of the jump: the rest crosses the boundary, between bins 0.1 apart
    interior = 0.9 * jump * (y - 0.5)
    rate = F.periodic_boundary_shear_rate(y, interior, jump)
    assert rate == pytest.approx((0.9 * jump * 0.1 + 0.1 * jump) / 0.1 / jump)    # 1.9
    # a band in the middle leaves the boundary slower than the mean
    middle = np.where(y > 0.5, 0.5, -0.5) * 0.5 * jump + 0.5 * jump * (y - 0.5)
    assert F.periodic_boundary_shear_rate(y, middle, jump) == pytest.approx(0.5)
    perm = np.random.default_rng(2).permutation(y.size)
    assert F.periodic_boundary_shear_rate(y[perm], interior[perm], jump) == pytest.approx(rate)
    with pytest.raises(ValueError, match="jump 0"):
        F.periodic_boundary_shear_rate(y, interior, 0.0)
