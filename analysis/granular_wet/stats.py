"""Statistics of correlated time series: error bars, autocorrelation, steady state.

All functions take 1-D arrays of samples taken at equal intervals (one sample per output step of
a ``fix ave/time`` series, say).  Times and correlation times are in units of the sampling
interval unless stated otherwise; ``t`` arrays are only used for the trend test and to report
the time at which the steady state starts.

Conventions
-----------
* Integrated autocorrelation time: ``tau = 1 + 2 sum_{k>=1} rho(k)`` (the "statistical
  inefficiency" g), so that ``var(mean) = tau var(x) / n`` and white noise has ``tau = 1``.
  This is twice Sokal's ``tau_int = 1/2 + sum rho(k)``; it is the convention of emcee.
* Effective number of independent samples: ``n_eff = n / tau``.
* Standard errors are standard deviations of the estimator (one sigma), never confidence
  intervals.

Functions
---------
block_average(x, nblocks=None)          -> (mean, stderr, info)
integrated_autocorrelation_time(x)      -> tau   (or (tau, info))
effective_samples(x, tau=None)          -> n_eff
detect_steady_state(t, x, ...)          -> (start, steady, info)
steady_mean(t, x, ...)                  -> dict(mean, stderr, start, steady, tau, ...)
"""

import math

import numpy as np
from scipy import stats as _sps

__all__ = ["block_average", "integrated_autocorrelation_time", "effective_samples",
           "detect_steady_state", "steady_mean"]


def _as_series(x, name="x", min_len=2):
    x = np.asarray(x, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {x.shape}")
    if x.size < min_len:
        raise ValueError(f"{name} needs at least {min_len} samples, got {x.size}")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"{name} contains non-finite values")
    return x


# --------------------------------------------------------------------------------------------
# Block averaging
# --------------------------------------------------------------------------------------------

def _blocking_levels(x):
    """Flyvbjerg-Petersen blocking transformations of x.

    Returns arrays (n_k, block_size_k, s2_k, g_k): number of blocks, block size, variance of the
    block means (1/n normalisation) and their lag-1 autocovariance (1/n normalisation), for
    k = 0, 1, ... (block size 2^k) down to 2 blocks.  When a level has an odd number of blocks,
    the first (oldest) block is dropped before pairing.
    """
    ns, sizes, s2s, gs = [], [], [], []
    y = x.copy()
    size = 1
    while y.size >= 2:
        n = y.size
        d = y - y.mean()
        ns.append(n)
        sizes.append(size)
        s2s.append(float(d @ d) / n)
        gs.append(float(d[:-1] @ d[1:]) / n)
        if n % 2:
            y = y[1:]
        y = 0.5 * (y[0::2] + y[1::2])
        size *= 2
    return np.array(ns), np.array(sizes), np.array(s2s), np.array(gs)


def block_average(x, nblocks=None, *, test_level=0.01, min_blocks=16, correct=True):
    """Mean of a correlated series and its standard error by block averaging.

    The series is cut into contiguous blocks of ``m`` samples; block means are nearly
    independent once ``m`` is much larger than the correlation time, and then

        stderr = sqrt( sum_b (Xb - Xbar)^2 / (nb (nb - 1)) ),

    with ``Xb`` the block means and ``nb`` the number of blocks.

    Automatic block size (``nblocks=None``): the Flyvbjerg-Petersen blocking transformation
    (pairwise averaging, block sizes 1, 2, 4, ...) with the plateau chosen by the automatic
    test of Jonsson [2]: at level ``k`` (``n_k`` block means, variance ``s_k^2``, lag-1
    autocovariance ``g_k``) the statistic

        M_j = sum_{k >= j} n_k (g_k / s_k^2)^2

    is chi-square with (number of levels >= j) degrees of freedom if the block means of all
    levels >= j are uncorrelated.  The chosen level is the first ``j`` with ``M_j`` below the
    ``1 - test_level`` quantile.  If no level passes, the largest error among the levels with
    at least 4 blocks is returned (a lower bound) with ``converged = False``.  The mean is the
    mean of all samples.

    Residual-correlation correction (``correct=True``, automatic mode only): at the accepted
    block size ``m`` the block means still carry a small lag-1 correlation ``r1(m)``, and for
    ``m >> tau`` the variance of a block mean is low by the factor ``1 - 2 S / (m g)``
    (``S = sum_k k rho(k)``, ``g`` = tau), while ``r1(m) = S / (m g)`` to the same order.  As
    ``r1`` scales as 1/m, it is estimated from the previous level, which has twice as many
    blocks (less noise): ``r1 = g_{k-1} / (2 s_{k-1}^2)`` (from level k itself if k = 0).
    The returned error is

        stderr = sqrt( s_k^2 / (n_k - 1) ) * sqrt(1 + 2 r1),   r1 clipped to [-0.25, 0.5].

    Without it the accepted-level error is 5-10 % low for AR(1) series with tau ~ 20 and
    n ~ 1e4-1e5 (15-20 % low for tau ~ 200); with it the mean bias is within about 2 % in
    those cases (300 AR(1) series each), and the scatter is almost unchanged.

    Fixed number of blocks (``nblocks`` given): the first ``n mod nblocks`` samples are dropped
    (the oldest, the least likely to be in steady state) and ``nblocks`` equal blocks are used;
    the mean is then the mean of the samples kept.  The error bar is honest only if the block
    length ``n // nblocks`` is much larger than ``integrated_autocorrelation_time(x)``.

    Parameters
    ----------
    x : array_like, shape (n,)
        Samples at equal intervals (any units; ``mean`` and ``stderr`` have the units of x).
    nblocks : int, optional
        Number of blocks.  Default: automatic selection as above.
    test_level : float
        Significance level of Jonsson's test (automatic mode only).
    min_blocks : int
        The result is flagged ``info["converged"] = False`` when the accepted level has fewer
        blocks than this (the stderr is then itself uncertain by more than
        ``1/sqrt(2 (min_blocks - 1))``, about 18 % for 16 blocks), or when no level passes the
        test (series too short compared with its correlation time).  A series much shorter
        than its correlation time can still pass the test by chance; cross-check with
        ``integrated_autocorrelation_time(x, full_output=True)[1]["reliable"]``.

    Returns
    -------
    mean : float
    stderr : float
        One-sigma standard error of ``mean``.
    info : dict
        ``method`` ("jonsson" or "fixed"), ``block_size``, ``nblocks``, ``n`` (samples in the
        accepted blocks), ``converged`` (bool), ``stderr_err`` (one-sigma uncertainty of
        ``stderr``, ``stderr / sqrt(2 (nblocks - 1))``, larger when corrected), ``g``
        (statistical inefficiency implied, ``n stderr^2 / var(x)``, comparable with
        ``integrated_autocorrelation_time``), and in
        automatic mode the whole blocking curve: ``levels_block_size``, ``levels_nblocks``,
        ``levels_stderr`` (uncorrected), ``levels_stderr_err``, ``levels_M``,
        ``levels_threshold``, and ``r1``, ``corrected``.

    References
    ----------
    [1] H. Flyvbjerg and H. G. Petersen, J. Chem. Phys. 91, 461 (1989).
    [2] M. Jonsson, Phys. Rev. E 98, 043304 (2018).
    """
    x = _as_series(x)
    n = x.size
    var_x = float(np.var(x, ddof=1))
    if nblocks is not None:
        nblocks = int(nblocks)
        if nblocks < 2 or nblocks > n:
            raise ValueError(f"nblocks must be in [2, {n}], got {nblocks}")
        m = n // nblocks
        used = x[n - m * nblocks:]
        means = used.reshape(nblocks, m).mean(axis=1)
        mean = float(used.mean())
        stderr = float(np.std(means, ddof=1) / math.sqrt(nblocks))
        info = dict(method="fixed", block_size=m, nblocks=nblocks, n=used.size,
                    converged=nblocks >= min_blocks,
                    stderr_err=stderr / math.sqrt(2.0 * (nblocks - 1)),
                    g=(used.size * stderr**2 / var_x) if var_x > 0 else float("nan"))
        return mean, stderr, info

    ns, sizes, s2, g = _blocking_levels(x)
    with np.errstate(divide="ignore", invalid="ignore"):
        terms = np.where(s2 > 0, ns * (g / s2) ** 2, 0.0)
        se_levels = np.sqrt(s2 / (ns - 1))
        se_err = se_levels / np.sqrt(2.0 * (ns - 1))
    M = np.cumsum(terms[::-1])[::-1]
    dof = np.arange(ns.size, 0, -1)
    q = _sps.chi2.ppf(1.0 - test_level, dof)
    ok = np.nonzero(M < q)[0]
    if ok.size:
        k = int(ok[0])
        passed = True
    else:  # never decorrelated: largest error among levels with >= 4 blocks (a lower bound)
        cand = np.nonzero(ns >= 4)[0]
        k = int(cand[np.argmax(se_levels[cand])]) if cand.size else int(ns.size - 1)
        passed = False
    mean = float(x.mean())
    stderr = float(se_levels[k])
    stderr_err = float(se_err[k])
    kr = k - 1 if k >= 1 else k
    r1 = float(g[kr] / s2[kr]) / (2.0 if kr < k else 1.0) if s2[kr] > 0 else 0.0
    if correct:
        stderr *= math.sqrt(1.0 + 2.0 * min(max(r1, -0.25), 0.5))
        stderr_err = stderr * math.sqrt(1.0 / (2.0 * (ns[k] - 1)) + 1.0 / (8.0 * ns[k]))
    info = dict(method="jonsson", block_size=int(sizes[k]), nblocks=int(ns[k]),
                n=int(ns[k] * sizes[k]), converged=bool(passed and ns[k] >= min_blocks),
                stderr_err=stderr_err, r1=r1, corrected=bool(correct),
                g=(n * stderr**2 / var_x) if var_x > 0 else float("nan"),
                levels_block_size=sizes, levels_nblocks=ns, levels_stderr=se_levels,
                levels_stderr_err=se_err, levels_M=M, levels_threshold=q)
    if var_x == 0.0:
        info["converged"] = True
    return mean, stderr, info


# --------------------------------------------------------------------------------------------
# Autocorrelation
# --------------------------------------------------------------------------------------------

def _autocorrelation(x):
    """Normalised autocorrelation rho(k), k = 0..n-1 (FFT, biased 1/n estimator)."""
    n = x.size
    d = x - x.mean()
    nfft = 1 << (2 * n - 1).bit_length()
    f = np.fft.rfft(d, nfft)
    acov = np.fft.irfft(f * np.conj(f), nfft)[:n] / n
    if acov[0] <= 0:
        return np.r_[1.0, np.zeros(n - 1)]
    return acov / acov[0]


def integrated_autocorrelation_time(x, c=5.0, full_output=False):
    """Integrated autocorrelation time with Sokal's automatic windowing.

        tau(W) = 1 + 2 sum_{k=1}^{W} rho(k),

    with ``rho`` the normalised sample autocorrelation (FFT, 1/n estimator) and the window
    ``W`` the smallest lag with ``W >= c tau(W)`` (Sokal, c = 5 by default).  Units: sampling
    intervals; multiply by the output interval for a time.  With this convention
    ``var(mean) = tau var(x) / n`` and ``tau = 1`` for white noise (Sokal's tau_int is tau/2).

    Parameters
    ----------
    x : array_like, shape (n,)
    c : float
        Window constant.  Larger c: less bias, more noise.
    full_output : bool
        Also return an info dict.

    Returns
    -------
    tau : float
        Can be slightly below 1 for white or anti-correlated noise; it is not clipped.
    info : dict, only if ``full_output``
        ``window`` (W), ``converged`` (False if no window satisfied the rule), ``reliable``
        (``n >= 50 tau`` and converged; the window rule can be satisfied by a series much
        shorter than its correlation time, whose tau is then underestimated), ``tau_err``
        (Sokal's large-n estimate ``tau sqrt(2 (2W + 1) / n)``), ``rho`` (the autocorrelation
        up to W).

    References
    ----------
    A. D. Sokal, "Monte Carlo methods in statistical mechanics: foundations and new
    algorithms" (1996), section 3; N. Madras and A. D. Sokal, J. Stat. Phys. 50, 109 (1988).
    """
    x = _as_series(x)
    n = x.size
    rho = _autocorrelation(x)
    taus = 2.0 * np.cumsum(rho) - 1.0  # taus[W] = 1 + 2 sum_{1..W} rho
    lags = np.arange(n)
    ok = np.nonzero(lags >= c * taus)[0]
    if ok.size:
        w = int(ok[0])
        converged = True
    else:
        w = n - 1
        converged = False
    tau = float(taus[w])
    if not full_output:
        return tau
    info = dict(window=w, converged=converged, reliable=bool(converged and n >= 50.0 * tau),
                tau_err=abs(tau) * math.sqrt(2.0 * (2 * w + 1) / n), rho=rho[: w + 1])
    return tau, info


def effective_samples(x, tau=None):
    """Effective number of independent samples ``n_eff = n / tau``.

    Parameters
    ----------
    x : array_like, shape (n,)
    tau : float, optional
        Integrated autocorrelation time in sampling intervals (convention of
        ``integrated_autocorrelation_time``); computed from x if not given.

    Returns
    -------
    n_eff : float
    """
    x = _as_series(x)
    if tau is None:
        tau = integrated_autocorrelation_time(x)
    return x.size / float(tau)


# --------------------------------------------------------------------------------------------
# Steady state
# --------------------------------------------------------------------------------------------

def _trend_test(t, x):
    """OLS slope of x(t) with a standard error corrected for autocorrelated residuals."""
    m = x.size
    tc = t - t.mean()
    stt = float(tc @ tc)
    b = float(tc @ (x - x.mean())) / stt
    r = x - x.mean() - b * tc
    s2 = float(r @ r) / (m - 2)
    tau_r = max(1.0, integrated_autocorrelation_time(r))
    se = math.sqrt(s2 / stt * tau_r)
    dof = max(m / tau_r - 2.0, 1.0)
    if se > 0:
        tstat = b / se
        p = float(2.0 * _sps.t.sf(abs(tstat), dof))
    else:
        tstat = math.inf if b != 0 else 0.0
        p = 0.0 if b != 0 else 1.0
    return dict(slope=b, slope_err=se, t_stat=tstat, p_value=p, tau_resid=tau_r, dof=dof,
                drift=b * float(t[-1] - t[0]), trend_reliable=bool(m >= 50.0 * tau_r))


def detect_steady_state(t, x, *, batch=5, max_fraction=0.5, alpha=0.01, trend_window=0.5,
                        drift_tol=None, limit_margin=0.05):
    """End of the initial transient (MSER-5) and a test that a steady state was reached.

    Transient (MSER-m, White 1997, m = ``batch``): the series is averaged in consecutive
    batches of ``m`` samples, ``Y_1..Y_B``.  For each truncation ``d`` (batches dropped from the
    start) the marginal standard error

        MSER(d) = sum_{j>d} (Y_j - Ybar_d)^2 / (B - d)^2

    is computed over ``0 <= d <= max_fraction B``; the truncation is the ``d`` minimising it,
    and the returned index is ``start = m d`` (first sample of the steady part).  MSER balances
    the bias of keeping transient samples against the loss of precision from dropping data;
    it assumes equally spaced samples.

    Steady flag: over the last ``trend_window`` fraction of the series (default the last half;
    or from ``start`` if that is later) x is regressed linearly on t.  The slope's standard
    error is the OLS one multiplied by ``sqrt(tau_r)``, tau_r the integrated autocorrelation
    time of the residuals, and the two-sided p value uses a Student t with ``n/tau_r - 2``
    degrees of freedom.  ``steady`` is False if

    * the slope is significant at level ``alpha`` (default 1 %) and, if ``drift_tol`` is
      given, the fitted change ``|slope| * (window duration)`` exceeds ``drift_tol`` (units of
      x; use it to tolerate statistically significant but irrelevant drifts in very long
      series); or
    * the MSER minimum lies at the end of the allowed range (within ``limit_margin`` of it):
      the transient may not be over.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times (time, strain, steps: any monotonic abscissa).
    x : array_like, shape (n,)
        Observable.
    batch : int
        MSER batch size (5: MSER-5).
    max_fraction : float
        Largest fraction of the series that may be discarded as transient.
    alpha : float
        Significance level of the trend test.
    trend_window : float
        Fraction of the series (the end of it) in which the trend is tested.
    drift_tol : float, optional
        Smallest drift over the test window that counts as "not steady".
    limit_margin : float
        Fraction of the MSER search range, at its end, treated as "at the limit".

    Returns
    -------
    start : int
        Index of the first sample of the steady part.
    steady : bool
    info : dict
        ``t_start``, ``method`` ("MSER-5"), ``batch``, ``mser`` (the MSER curve over d),
        ``at_limit``, ``window_start`` (first index of the trend window), ``slope``,
        ``slope_err``, ``p_value``, ``drift`` (slope times window duration), ``tau_resid``,
        ``alpha``, ``trend_significant``, ``trend_reliable`` (window holds >= 50 tau_r).

    Notes
    -----
    * MSER stops where the transient deviation falls to the noise of one batch mean, so the
      kept part still carries a small bias: for an exponential transient of time t0 (samples)
      the bias of the mean is about ``t0 / sqrt(batch n)`` standard errors (0.2-0.5 sigma in
      tests with t0 = n/50 to n/200).  For slowly relaxing observables increase ``batch``.
    * The trend test needs a window much longer than the correlation time: with fewer than
      ~50 tau_r in the window tau_r is underestimated and the false-alarm rate exceeds alpha
      (measured: about 1-4 % at alpha = 1 % for >= 100 tau_r, 17 % for 10 tau_r).
    """
    x = _as_series(x, "x", min_len=4 * batch)
    t = _as_series(t, "t", min_len=x.size)
    if t.size != x.size:
        raise ValueError(f"t and x differ in length ({t.size} vs {x.size})")
    n = x.size
    nb = n // batch
    Y = x[: nb * batch].reshape(nb, batch).mean(axis=1)
    dmax = max(0, min(int(max_fraction * nb), nb - 2))
    s1 = np.cumsum(Y[::-1])[::-1]
    s2 = np.cumsum((Y * Y)[::-1])[::-1]
    m = nb - np.arange(nb)
    ss = np.maximum(s2 - s1 * s1 / m, 0.0)
    mser = (ss / m**2)[: dmax + 1]
    d = int(np.argmin(mser))
    start = d * batch
    at_limit = bool(dmax > 0 and d >= dmax - max(1, int(limit_margin * dmax)))

    i0 = max(start, n - int(math.ceil(trend_window * n)))
    i0 = min(i0, n - 4)
    tr = _trend_test(t[i0:], x[i0:])
    significant = tr["p_value"] < alpha
    if significant and drift_tol is not None:
        significant = abs(tr["drift"]) > drift_tol
    steady = bool(not significant and not at_limit)
    info = dict(t_start=float(t[start]), method=f"MSER-{batch}", batch=batch, mser=mser,
                at_limit=at_limit, window_start=int(i0), alpha=alpha,
                trend_significant=bool(significant), **tr)
    return start, steady, info


def steady_mean(t, x, **kwargs):
    """Steady-state average of a time series with an honest error bar.

    Combines ``detect_steady_state`` (MSER-5 truncation + trend test), ``block_average`` and
    ``integrated_autocorrelation_time`` on ``x[start:]``.

    The error bar is the automatic block-averaging stderr.  If block averaging did not
    converge (too few decorrelated blocks), the larger of it and the autocorrelation estimate
    ``sqrt(var tau / n)`` is used and ``converged`` is False: treat the value with care.  A
    series with ``steady == False`` still gets a mean and stderr, but they describe a
    non-stationary signal.

    Parameters
    ----------
    t, x : array_like, shape (n,)
    **kwargs
        Passed to ``detect_steady_state``.

    Returns
    -------
    dict
        ``mean``, ``stderr`` (one sigma), ``start`` (index), ``t_start``, ``steady`` (bool),
        ``tau`` (integrated autocorrelation time of x[start:], sampling intervals),
        ``n`` (samples averaged), ``n_eff`` (= n / tau), ``stderr_tau``
        (= sqrt(var tau / n)), ``converged`` (block averaging converged), ``tau_reliable``
        (n >= 50 tau), ``block_info``, ``steady_info``.
    """
    start, steady, sinfo = detect_steady_state(t, x, **kwargs)
    xs = np.asarray(x, dtype=float)[start:]
    mean, stderr, binfo = block_average(xs)
    tau, tinfo = integrated_autocorrelation_time(xs, full_output=True)
    var = float(np.var(xs, ddof=1))
    stderr_tau = math.sqrt(max(tau, 0.0) * var / xs.size)
    if not binfo["converged"]:
        stderr = max(stderr, stderr_tau)
    n_eff = xs.size / tau if tau > 0 else float("nan")
    return dict(mean=mean, stderr=stderr, start=int(start), t_start=sinfo["t_start"],
                steady=steady, tau=tau, n=int(xs.size), n_eff=n_eff,
                stderr_tau=stderr_tau, converged=bool(binfo["converged"]),
                tau_reliable=bool(tinfo["reliable"]), block_info=binfo, steady_info=sinfo)
