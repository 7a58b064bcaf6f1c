"""Tests of granular_wet.stats on synthetic series with known statistics (deterministic seeds).

AR(1) reference: x_t = phi x_{t-1} + eps_t, var(x) = s^2 / (1 - phi^2),
tau = (1 + phi) / (1 - phi), and the exact variance of the mean of n samples
var(xbar) = var(x)/n [ (1+phi)/(1-phi) - 2 phi (1 - phi^n) / (n (1-phi)^2) ].
"""

import math

import numpy as np
import pytest
from scipy.signal import lfilter

from granular_wet import stats as S


def ar1(n, phi, rng, sigma=1.0):
    """Stationary AR(1) series (first sample drawn from the stationary law)."""
    e = rng.normal(0.0, sigma, n)
    e[0] /= math.sqrt(1.0 - phi**2)
    return lfilter([1.0], [1.0, -phi], e)


def ar1_stderr(n, phi, sigma=1.0):
    v = sigma**2 / (1.0 - phi**2)
    g = (1 + phi) / (1 - phi) - 2 * phi * (1 - phi**n) / (n * (1 - phi) ** 2)
    return math.sqrt(v / n * g)


# ------------------------------------------------------------------ autocorrelation time

@pytest.mark.parametrize("phi", [0.0, 0.5, 0.9])
def test_tau_ar1(phi):
    rng = np.random.default_rng(11)
    x = ar1(2**15, phi, rng)
    tau, info = S.integrated_autocorrelation_time(x, full_output=True)
    exact = (1 + phi) / (1 - phi)
    assert info["converged"] and info["reliable"]
    assert tau == pytest.approx(exact, rel=0.15)
    assert abs(tau - exact) < 3 * info["tau_err"] + 0.05
    assert S.effective_samples(x) == pytest.approx(x.size / tau)
    assert S.effective_samples(x, tau=2.0) == pytest.approx(x.size / 2.0)


def test_tau_short_series_flagged():
    """1000 samples of a series with tau = 399: flagged unreliable (n < 50 tau)."""
    for seed in range(5):
        x = ar1(1000, 0.995, np.random.default_rng(12 + seed))
        _, info = S.integrated_autocorrelation_time(x, full_output=True)
        assert not info["reliable"]


# ------------------------------------------------------------------ block averaging

@pytest.mark.parametrize("phi", [0.0, 0.5, 0.9, 0.95])
def test_block_average_matches_ar1_stderr(phi):
    """Each of 5 series: error bar within 30 % of the analytic one; on average within 10 %."""
    n = 2**16
    exact = ar1_stderr(n, phi)
    ratios = []
    for seed in range(5):
        x = ar1(n, phi, np.random.default_rng(100 + seed))
        mean, se, info = S.block_average(x)
        assert mean == pytest.approx(x.mean())
        assert info["converged"]
        assert 0.7 < se / exact < 1.3
        ratios.append(se / exact)
        # the naive error bar is too small by sqrt(tau)
        naive = x.std(ddof=1) / math.sqrt(n)
        assert se / naive == pytest.approx(math.sqrt((1 + phi) / (1 - phi)), rel=0.3)
    assert np.mean(ratios) == pytest.approx(1.0, abs=0.1)


def test_block_average_coverage():
    """Over 100 AR(1) series (phi = 0.9, tau = 19, n = 2^14) the true mean 0 lies within
    1 stderr in 55-85 % and within 2 stderr in >= 85 % of them (ideal 68 / 95 %; the bounds
    are 2-3 binomial standard deviations away)."""
    n = 2**14
    z = []
    for seed in range(100):
        x = ar1(n, 0.9, np.random.default_rng(200 + seed))
        m, se, _ = S.block_average(x)
        z.append(abs(m) / se)
    z = np.array(z)
    assert 0.55 <= np.mean(z < 1) <= 0.85
    assert np.mean(z < 2) >= 0.85


def test_block_average_fixed_blocks():
    rng = np.random.default_rng(5)
    x = rng.normal(3.0, 2.0, 10007)
    m, se, info = S.block_average(x, nblocks=40)
    assert info["method"] == "fixed" and info["nblocks"] == 40
    assert info["n"] == 10000  # the first 7 samples are dropped
    assert m == pytest.approx(x[7:].mean())
    assert se == pytest.approx(2.0 / math.sqrt(10000), rel=0.35)
    with pytest.raises(ValueError):
        S.block_average(x, nblocks=1)


def test_block_average_few_blocks_not_converged():
    x = np.random.default_rng(6).normal(size=24)  # fewer than min_blocks = 32 at every level
    _, se, info = S.block_average(x, min_blocks=32)
    assert np.isfinite(se)
    assert not info["converged"]
    # strongly correlated and short: most such series are flagged
    flags = [S.block_average(ar1(1000, 0.995, np.random.default_rng(s)))[2]["converged"]
             for s in range(20)]
    assert sum(flags) <= 5


def test_inputs_validated():
    with pytest.raises(ValueError):
        S.block_average(np.ones((3, 3)))
    with pytest.raises(ValueError):
        S.integrated_autocorrelation_time([1.0, np.nan, 2.0])


# ------------------------------------------------------------------ steady state

def transient_series(seed, n=5000, dt=0.1, t0=5.0, amp=1.0, plateau=0.3, noise=0.05, phi=0.5):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * dt
    x = plateau + amp * np.exp(-t / t0) + noise * math.sqrt(1 - phi**2) * ar1(n, phi, rng)
    return t, x


@pytest.mark.parametrize("seed", range(5))
def test_steady_state_exponential_transient(seed):
    """Transient amp e^{-t/t0}, noise 0.05: it reaches the noise level at t0 ln(20) = 3 t0.

    The detected start must lie within [2 t0, 6 t0] and the series must be flagged steady.
    """
    t0 = 5.0
    t, x = transient_series(seed, t0=t0)
    start, steady, info = S.detect_steady_state(t, x)
    assert steady
    assert 2 * t0 <= t[start] <= 6 * t0
    assert info["t_start"] == t[start]
    assert not info["at_limit"]


def test_steady_mean_transient():
    t, x = transient_series(42)
    r = S.steady_mean(t, x)
    assert r["steady"]
    assert abs(r["mean"] - 0.3) < 3 * r["stderr"]
    for key in ("mean", "stderr", "start", "steady", "tau", "t_start", "n", "n_eff"):
        assert key in r
    assert r["n"] == x.size - r["start"]
    assert r["tau"] == pytest.approx(3.0, rel=0.3)  # AR(1) phi = 0.5
    assert r["stderr"] > x[r["start"]:].std() / math.sqrt(r["n"])


@pytest.mark.parametrize("seed", range(5))
def test_drifting_series_not_steady(seed):
    rng = np.random.default_rng(300 + seed)
    n = 5000
    t = np.arange(n) * 0.01
    x = 0.5 + 0.2 * t / t[-1] + 0.05 * math.sqrt(1 - 0.81) * ar1(n, 0.9, rng)
    start, steady, info = S.detect_steady_state(t, x)
    assert not steady
    assert info["trend_significant"]
    assert info["slope"] == pytest.approx(0.2 / t[-1], rel=0.5)
    r = S.steady_mean(t, x)
    assert not r["steady"]


def test_unfinished_transient_not_steady():
    """Relaxation time as long as the series: never steady."""
    rng = np.random.default_rng(7)
    n = 4000
    t = np.arange(n, dtype=float)
    x = np.exp(-t / n) + 0.01 * rng.normal(size=n)
    _, steady, _ = S.detect_steady_state(t, x)
    assert not steady


def test_stationary_series_mostly_steady():
    """Stationary AR(1) (tau = 19, 5000 samples): false alarms are rare (level 1 %)."""
    flags = []
    for seed in range(20):
        x = ar1(5000, 0.9, np.random.default_rng(400 + seed))
        _, steady, _ = S.detect_steady_state(np.arange(x.size), x)
        flags.append(steady)
    assert sum(flags) >= 18


def test_drift_tolerance():
    """A drift of 0.3 noise sigma over a long series is significant but can be tolerated."""
    rng = np.random.default_rng(8)
    n = 20000
    t = np.arange(n, dtype=float)
    x = 3e-3 * t / n + 1e-2 * rng.normal(size=n)
    _, steady, info = S.detect_steady_state(t, x)
    assert not steady and info["trend_significant"] and not info["at_limit"]
    _, steady, info = S.detect_steady_state(t, x, drift_tol=1e-2)
    assert steady
