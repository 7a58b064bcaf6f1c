"""Exponential decay of age and lifetime distributions (binned Poisson or maximum likelihood).

Conventions and the uncertainty convention: granular_wet.fits."""

import math

import numpy as np
from scipy import optimize

from ._least_squares import _arr, _cov_from_jac, _errs


def _decay_binned(ages, counts, tmin, absolute_sigma, exposure=None):
    c = _arr(counts, "counts")
    a = _arr(ages, "ages")
    if np.any(c < 0) or np.any(~np.isfinite(c)):
        raise ValueError("counts must be finite and >= 0")
    x = np.ones(c.size) if exposure is None else _arr(exposure, "exposure")
    if x.size != c.size:
        raise ValueError("exposure must have one value per bin (the length of counts)")
    if np.any(~(x > 0)) or np.any(~np.isfinite(x)):
        raise ValueError("exposure must be finite and > 0")
    if a.size == c.size + 1:
        lo_e, hi_e = a[:-1], a[1:]
        if np.any(hi_e <= lo_e):
            raise ValueError("bin edges must increase")
        keep = lo_e >= (tmin if tmin is not None else -np.inf)
        lo_e, hi_e, c, x = lo_e[keep], hi_e[keep], c[keep], x[keep]
        centres = 0.5 * (lo_e + hi_e)
        model_kind = "edges"
    elif a.size == c.size:
        keep = a >= (tmin if tmin is not None else -np.inf)
        centres, c, x = a[keep], c[keep], x[keep]
        model_kind = "centres"
    else:
        raise ValueError("ages must be bin centres (len(counts)) or edges (len(counts) + 1)")
    if c.size < 3:
        raise ValueError("need at least 3 bins")
    if c.sum() <= 0:
        raise ValueError("no counts")
    t0 = centres[0] if model_kind == "centres" else lo_e[0]

    def mu_and_jac(A, tau):
        if model_kind == "centres":
            E = np.exp(-(centres - t0) / tau)
            mu = A * E
            J = np.column_stack([E, A * E * (centres - t0) / tau**2])
        else:
            El = np.exp(-(lo_e - t0) / tau)
            Eh = np.exp(-(hi_e - t0) / tau)
            mu = A * tau * (El - Eh)
            J = np.column_stack([tau * (El - Eh),
                                 A * ((El - Eh) + ((lo_e - t0) * El - (hi_e - t0) * Eh) / tau)])
        return mu * x, J * x[:, None]

    # start: weighted log-linear fit on non-empty bins
    pos = c > 0
    if pos.sum() >= 2:
        w = c[pos]
        sl, ic = np.polyfit(centres[pos] - t0, np.log(c[pos] / x[pos]), 1, w=np.sqrt(w))
    else:
        sl, ic = -1.0, 0.0
    tau0 = -1.0 / sl if sl < 0 else max(np.average(centres - t0, weights=c), 1e-12)
    width = (hi_e - lo_e).mean() if model_kind == "edges" else 1.0
    A0 = math.exp(ic) / (width if model_kind == "edges" else 1.0)

    def nll(q):
        if np.max(np.abs(q)) > 700.0:
            return math.inf
        A, tau = math.exp(q[0]), math.exp(q[1])
        if not (np.isfinite(A) and np.isfinite(tau)) or tau <= 0:
            return math.inf
        with np.errstate(over="ignore", invalid="ignore"):
            mu, _ = mu_and_jac(A, tau)
        if not np.all(np.isfinite(mu)):
            return math.inf
        mu = np.maximum(mu, 1e-300)
        return float(np.sum(mu - c * np.log(mu)))

    # Fisher scoring in q = (ln A, ln tau) with step halving
    q = np.array([math.log(max(A0, 1e-300)), math.log(tau0)])
    f = nll(q)
    converged = False
    for _ in range(200):
        A, tau = math.exp(q[0]), math.exp(q[1])
        mu, J = mu_and_jac(A, tau)
        mu = np.maximum(mu, 1e-300)
        Jq = J * np.array([A, tau])
        grad = Jq.T @ (1.0 - c / mu)
        Fi = (Jq / mu[:, None]).T @ Jq
        try:
            step = -np.linalg.solve(Fi, grad)
        except np.linalg.LinAlgError:
            break
        lam = 1.0
        while lam > 1e-8:
            qn = q + lam * step
            fn = nll(qn)
            if fn <= f:
                break
            lam *= 0.5
        else:
            converged = bool(np.max(np.abs(step)) < 1e-8)
            break
        q, f_old, f = qn, f, fn
        if np.max(np.abs(lam * step)) < 1e-11 or abs(f_old - f) < 1e-14 * max(1.0, abs(f)):
            converged = True
            break
    A, tau = math.exp(q[0]), math.exp(q[1])
    mu, J = mu_and_jac(A, tau)
    # Poisson Fisher information J^T diag(1/mu) J = J_w^T J_w with J_w = J / sqrt(mu)
    Jw = J / np.sqrt(mu)[:, None]
    chi2 = float(np.sum((c - mu) ** 2 / mu))  # Pearson
    dof = c.size - 2
    cov, scale = _cov_from_jac(Jw, chi2, dof, absolute_sigma)
    err = _errs(cov)
    return {"tau": tau, "tau_err": float(err[1]), "amplitude": A, "amplitude_err": float(err[0]),
            "t0": float(t0), "cov": cov[::-1, ::-1].copy(), "param_names": ("tau", "amplitude"),
            "chi2": chi2, "dof": dof, "scale": scale, "n": int(c.size),
            "method": f"binned-poisson-{model_kind}", "model": mu, "residuals": c - mu,
            "success": converged}


def _decay_samples(ages, tmin, tmax, censored):
    a = _arr(ages, "ages")
    if np.any(~np.isfinite(a)):
        raise ValueError("ages must be finite")
    cens = np.zeros(a.size, bool) if censored is None else np.asarray(censored, bool).ravel()
    if cens.size != a.size:
        raise ValueError("censored must have the length of ages")
    t0 = 0.0 if tmin is None else float(tmin)
    keep = a >= t0
    if tmax is not None:
        if censored is not None and np.any(cens):
            raise NotImplementedError("censoring together with tmax truncation")
        keep &= a <= tmax
    u = a[keep] - t0
    cens = cens[keep]
    n_ev = int((~cens).sum())
    if n_ev < 1:
        raise ValueError("no uncensored samples in range")
    S = float(u.sum())
    if tmax is None:
        tau = S / n_ev
        tau_err = tau / math.sqrt(n_ev)
        loglik = -n_ev * math.log(tau) - S / tau
        method = "ml-samples" + ("-censored" if cens.any() else "")
    else:
        U = float(tmax) - t0
        ubar = S / n_ev

        def loglik_f(tau):
            return -n_ev * math.log(tau) - S / tau - n_ev * math.log(-math.expm1(-U / tau))

        def score(tau):  # zero at the MLE: ubar = tau - U/(e^{U/tau}-1), the truncated mean
            z = U / tau
            return ubar - (tau - (U / math.expm1(z) if z < 700.0 else 0.0))

        if ubar >= 0.5 * U:
            tau, tau_err = math.inf, math.inf
            loglik = float("nan")
        else:
            lo_t, hi_t = ubar * 0.5, ubar
            while score(hi_t) > 0:
                hi_t *= 2.0
                if hi_t > 1e12 * U:
                    break
            tau = optimize.brentq(score, max(lo_t, 1e-12 * U), hi_t, xtol=1e-14 * hi_t)
            h = 1e-4 * tau
            d2 = (loglik_f(tau + h) - 2 * loglik_f(tau) + loglik_f(tau - h)) / h**2
            tau_err = math.sqrt(-1.0 / d2) if d2 < 0 else math.inf
            loglik = loglik_f(tau)
        method = "ml-samples-truncated"
    return {"tau": float(tau), "tau_err": float(tau_err), "rate": 1.0 / tau,
            "n": n_ev, "n_censored": int(cens.sum()), "tmin": t0,
            "tmax": None if tmax is None else float(tmax), "log_likelihood": float(loglik),
            "method": method}


def fit_exponential_decay(ages, counts=None, *, tmin=None, tmax=None, censored=None,
                          absolute_sigma=False, exposure=None):
    """Decay time tau of an exponential age or lifetime distribution ``p(t) ~ exp(-t/tau)``.

    Histogram (``counts`` given): Poisson maximum likelihood on the bins, i.e. minimise
    ``sum_k (mu_k - n_k ln mu_k)`` with

    * ``ages`` = bin edges (length len(counts)+1): ``mu_k = A tau (e^{-(l_k-t0)/tau} -
      e^{-(h_k-t0)/tau})`` (exact bin integral, any bin widths; A = counts per unit age at
      t0);
    * ``ages`` = bin centres (length len(counts)): ``mu_k = A e^{-(t_k-t0)/tau}`` (exact for
      equal-width bins; A = counts per bin at t0),

    with t0 the first bin kept, each times ``exposure[k]`` if given (default 1; A is then per
    unit of exposure): the relative
    chance that an object of that age is seen at all.  Lifetimes observed over a window of
    length S, of objects born at a steady rate inside it, have exposure ``S - t`` (an object
    can only end inside the window if it was born at least t before its end).  Bins whose lower
    edge (or centre) is below ``tmin`` are dropped (use it to skip a non-exponential short-age
    part).  Counts must be raw counts (not densities).  The
    covariance is the inverse Poisson Fisher information ``(sum_k J_k J_k^T / mu_k)^-1``
    (Poisson weights 1/mu_k) times the residual scale ``chi2_Pearson / dof`` (module
    docstring), which absorbs over-dispersion; ``absolute_sigma=True`` keeps pure Poisson
    errors.  If the histogram accumulates the same bridges over many snapshots the counts are
    correlated across bins and neither error is honest: histogram lifetimes of broken bridges
    (each counted once) or snapshots spaced by more than tau.

    Samples (``counts`` None): maximum likelihood on the raw ages/lifetimes ``t_i >= tmin``:

    * plain: ``tau = mean(t_i - tmin)``, ``tau_err = tau / sqrt(n)``;
    * ``censored`` (bool mask, True for objects still alive at the end of the observation,
      whose value is the age reached): ``tau = sum(t_i - tmin) / n_uncensored``,
      ``tau_err = tau / sqrt(n_uncensored)``;
    * ``tmax`` (only lifetimes ``<= tmax`` can be observed, e.g. a finite window): truncated
      exponential likelihood, ``mean(u) = tau - U / (e^{U/tau} - 1)`` with u = t - tmin,
      U = tmax - tmin, solved numerically; error from the observed information.  If
      mean(u) >= U/2 the data show no decay and tau = inf.

    Sample errors are inverse Fisher information (no residual scale), valid for independent
    samples.  For exponential distributions of stationary populations the age distribution of
    the existing objects has the same tau as their lifetimes (memoryless law).

    Returns
    -------
    dict
        ``tau``, ``tau_err``, ``method``, ``n`` and, binned: ``amplitude``,
        ``amplitude_err``, ``t0``, ``cov`` (order ("tau", "amplitude")), ``chi2`` (Pearson),
        ``dof``, ``scale``, ``model``, ``residuals``, ``success``; samples: ``rate``,
        ``n_censored``, ``tmin``, ``tmax``, ``log_likelihood``.
    """
    if counts is None:
        if exposure is not None:
            raise ValueError("exposure applies to a histogram (counts), not to raw samples")
        return _decay_samples(ages, tmin, tmax, censored)
    if tmax is not None or censored is not None:
        raise ValueError("tmax / censored apply to raw samples, not to a histogram")
    return _decay_binned(ages, counts, tmin, absolute_sigma, exposure)
