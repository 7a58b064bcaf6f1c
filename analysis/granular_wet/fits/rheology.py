"""Power laws y = y0 + A x^alpha: the mu*(I) and Phi(I) rheology, alone or with one shared alpha.

Conventions and the uncertainty convention: granular_wet.fits."""

from collections.abc import Mapping

import numpy as np
from scipy import optimize

from ._least_squares import _arr, _check_same, _sigma, _cov_from_jac, _errs


_ALPHA_GRID = np.geomspace(0.02, 4.0, 160)


def _powerlaw_profile(x, y, sigma, alphas):
    """chi2 of the best (y0, A) for each alpha (variable projection)."""
    out = np.empty(alphas.size)
    coef = np.empty((alphas.size, 2))
    for k, a in enumerate(alphas):
        X = np.column_stack([np.ones_like(x), x**a]) / sigma[:, None]
        b, *_ = np.linalg.lstsq(X, y / sigma, rcond=None)
        r = y / sigma - X @ b
        out[k] = r @ r
        coef[k] = b
    return out, coef


def _fit_powerlaw(x, y, yerr, absolute_sigma, alpha_bounds, p0):
    x = _arr(x, "x")
    y = _arr(y, "y")
    _check_same(x, y)
    if np.any(~np.isfinite(x)) or np.any(x <= 0):
        raise ValueError("I must be finite and positive")
    if x.size < 3:
        raise ValueError("need at least 3 points for a 3-parameter power law")
    sigma, _ = _sigma(yerr, x.size)
    lo, hi = alpha_bounds
    if p0 is None:
        grid = _ALPHA_GRID[(_ALPHA_GRID > lo) & (_ALPHA_GRID < hi)]
        prof, coef = _powerlaw_profile(x, y, sigma, grid)
        k = int(np.argmin(prof))
        p0 = [coef[k, 0], coef[k, 1], grid[k]]
    p0 = np.array(p0, dtype=float)
    p0[2] = min(max(p0[2], lo * 1.0001), hi * 0.9999)
    lx = np.log(x)

    def res(p):
        return (p[0] + p[1] * np.exp(p[2] * lx) - y) / sigma

    def jac(p):
        xa = np.exp(p[2] * lx)
        return np.column_stack([np.ones_like(x), xa, p[1] * xa * lx]) / sigma[:, None]

    sol = optimize.least_squares(res, p0, jac=jac, method="trf",
                                 bounds=([-np.inf, -np.inf, lo], [np.inf, np.inf, hi]),
                                 x_scale="jac", xtol=1e-12, ftol=1e-12, gtol=1e-12,
                                 max_nfev=2000)
    p = sol.x
    r = res(p)
    chi2 = float(r @ r)
    dof = x.size - 3
    cov, scale = _cov_from_jac(jac(p), chi2, dof, absolute_sigma)
    at_bound = bool(np.isclose(p[2], lo, rtol=1e-6) or np.isclose(p[2], hi, rtol=1e-6))
    model = p[0] + p[1] * x ** p[2]
    return p, cov, chi2, dof, scale, at_bound, model, bool(sol.success)


def fit_mu_of_I(I, mu, mu_err=None, *, absolute_sigma=False, alpha_bounds=(1e-3, 10.0),
                p0=None):
    """Fit the friction law ``mu*(I) = mu0 + C I^alpha`` (docs/model.md, section 5D), one P*.

    Nonlinear (weighted if ``mu_err`` given) least squares in (mu0, C, alpha); the start
    point comes from a profile over alpha (for each alpha on a grid, mu0 and C by linear least
    squares), then ``scipy.optimize.least_squares`` refines with alpha bounded by
    ``alpha_bounds``.  Uncertainties: module docstring (linearised covariance, residual scale
    unless ``absolute_sigma``).  C and alpha are strongly correlated; use ``cov`` for derived
    quantities.

    Parameters
    ----------
    I : array_like
        Inertial numbers (> 0).
    mu : array_like
        Friction coefficient mu* = sigma12 / sigma22 (steady-state means).
    mu_err : array_like or float, optional
        One-sigma errors of mu (e.g. ``steady_mean(...)["stderr"]``).
    absolute_sigma : bool
    alpha_bounds : (float, float)
    p0 : (mu0, C, alpha), optional
        Start point (skips the profile search).

    Returns
    -------
    dict
        ``mu0``, ``mu0_err``, ``C``, ``C_err``, ``alpha``, ``alpha_err``, ``cov`` (order
        ("mu0", "C", "alpha")), ``chi2``, ``dof``, ``scale``, ``n``, ``model``, ``residuals``,
        ``at_bound`` (alpha at a bound: its error is meaningless), ``success``.
    """
    p, cov, chi2, dof, scale, at_bound, model, ok = _fit_powerlaw(
        I, mu, mu_err, absolute_sigma, alpha_bounds, p0)
    err = _errs(cov)
    return {"mu0": float(p[0]), "mu0_err": float(err[0]), "C": float(p[1]),
            "C_err": float(err[1]), "alpha": float(p[2]), "alpha_err": float(err[2]),
            "cov": cov, "param_names": ("mu0", "C", "alpha"), "chi2": chi2, "dof": dof,
            "scale": scale, "n": int(model.size), "model": model,
            "residuals": _arr(mu, "mu") - model, "at_bound": at_bound, "success": ok}


def fit_phi_of_I(I, phi, phi_err=None, *, absolute_sigma=False, alpha_bounds=(1e-3, 10.0),
                 p0=None):
    """Fit the dilatancy law ``Phi(I) = phi0 - D I^alpha'`` (docs/model.md, section 5D), one P*.

    Same method and uncertainty convention as ``fit_mu_of_I``; D > 0 when the packing dilates
    with I.  ``p0`` is (phi0, D, alpha').

    Returns
    -------
    dict
        ``phi0``, ``phi0_err``, ``D``, ``D_err``, ``alpha`` (alpha'), ``alpha_err``, ``cov``
        (order ("phi0", "D", "alpha")), ``chi2``, ``dof``, ``scale``, ``n``, ``model``,
        ``residuals``, ``at_bound``, ``success``.
    """
    q0 = None if p0 is None else (p0[0], -p0[1], p0[2])
    p, cov, chi2, dof, scale, at_bound, model, ok = _fit_powerlaw(
        I, phi, phi_err, absolute_sigma, alpha_bounds, q0)
    T = np.diag([1.0, -1.0, 1.0])
    cov = T @ cov @ T
    err = _errs(cov)
    return {"phi0": float(p[0]), "phi0_err": float(err[0]), "D": float(-p[1]),
            "D_err": float(err[1]), "alpha": float(p[2]), "alpha_err": float(err[2]),
            "cov": cov, "param_names": ("phi0", "D", "alpha"), "chi2": chi2, "dof": dof,
            "scale": scale, "n": int(model.size), "model": model,
            "residuals": _arr(phi, "phi") - model, "at_bound": at_bound, "success": ok}


def fit_mu_of_I_shared_alpha(datasets, *, absolute_sigma=False, alpha_bounds=(1e-3, 10.0)):
    """Fit ``mu*(I) = mu0_k + C_k I^alpha`` jointly over K data sets with one common alpha.

    Parameters (1 + 2K): alpha, then (mu0_k, C_k) per data set, fitted by one (weighted)
    nonlinear least-squares problem over all points; start from a profile over alpha (linear
    fits per set, summed chi2).  One residual scale ``s^2 = chi2_total / (N_total - 1 - 2K)``
    for all sets (unless ``absolute_sigma``), which assumes comparable relative errors across
    sets; give ``mu_err`` per set if they differ.

    Parameters
    ----------
    datasets : mapping or sequence
        ``{label: (I, mu)}`` or ``{label: (I, mu, mu_err)}`` (label typically P*), or a
        sequence of such tuples (labels 0..K-1).  Either all sets have errors or none.
    absolute_sigma : bool
    alpha_bounds : (float, float)

    Returns
    -------
    dict
        ``labels`` (list), ``mu0``, ``mu0_err``, ``C``, ``C_err`` (arrays, one entry per set, in
        the order of ``labels``), ``alpha``, ``alpha_err``, ``cov`` (order ``param_names`` =
        ("alpha", "mu0_0", "C_0", "mu0_1", ...)), ``chi2``, ``dof``, ``scale``, ``n``,
        ``residuals`` (list of arrays per set), ``at_bound``, ``success``.
    """
    if isinstance(datasets, Mapping):
        labels = list(datasets.keys())
        items = [datasets[k] for k in labels]
    else:
        items = list(datasets)
        labels = list(range(len(items)))
    if not items:
        raise ValueError("no data sets")
    has_err = [len(it) > 2 and it[2] is not None for it in items]
    if any(has_err) and not all(has_err):
        raise ValueError("give mu_err for all data sets or for none")
    xs, ys, ss = [], [], []
    for it in items:
        x = _arr(it[0], "I")
        y = _arr(it[1], "mu")
        _check_same(x, y)
        if np.any(~np.isfinite(x)) or np.any(x <= 0):
            raise ValueError("I must be finite and positive")
        if x.size < 2:
            raise ValueError("each data set needs at least 2 points")
        s, _ = _sigma(it[2] if has_err[0] else None, x.size)
        xs.append(x)
        ys.append(y)
        ss.append(s)
    K = len(items)
    x_all = np.concatenate(xs)
    y_all = np.concatenate(ys)
    s_all = np.concatenate(ss)
    idx = np.concatenate([np.full(x.size, k) for k, x in enumerate(xs)])
    lo, hi = alpha_bounds
    grid = _ALPHA_GRID[(_ALPHA_GRID > lo) & (_ALPHA_GRID < hi)]
    tot = np.zeros(grid.size)
    coefs = []
    for x, y, s in zip(xs, ys, ss):
        prof, coef = _powerlaw_profile(x, y, s, grid)
        tot += prof
        coefs.append(coef)
    kbest = int(np.argmin(tot))
    p0 = np.empty(1 + 2 * K)
    p0[0] = grid[kbest]
    for k in range(K):
        p0[1 + 2 * k: 3 + 2 * k] = coefs[k][kbest]
    lx = np.log(x_all)

    def res(p):
        y0 = p[1 + 2 * idx]
        A = p[2 + 2 * idx]
        return (y0 + A * np.exp(p[0] * lx) - y_all) / s_all

    def jac(p):
        xa = np.exp(p[0] * lx)
        J = np.zeros((x_all.size, 1 + 2 * K))
        A = p[2 + 2 * idx]
        rows = np.arange(x_all.size)
        J[:, 0] = A * xa * lx
        J[rows, 1 + 2 * idx] = 1.0
        J[rows, 2 + 2 * idx] = xa
        return J / s_all[:, None]

    lb = np.full(1 + 2 * K, -np.inf)
    ub = np.full(1 + 2 * K, np.inf)
    lb[0], ub[0] = lo, hi
    sol = optimize.least_squares(res, p0, jac=jac, method="trf", bounds=(lb, ub),
                                 x_scale="jac", xtol=1e-12, ftol=1e-12, gtol=1e-12,
                                 max_nfev=5000)
    p = sol.x
    r = res(p)
    chi2 = float(r @ r)
    dof = x_all.size - (1 + 2 * K)
    cov, scale = _cov_from_jac(jac(p), chi2, dof, absolute_sigma)
    err = _errs(cov)
    names = ["alpha"]
    for k in range(K):
        names += [f"mu0_{k}", f"C_{k}"]
    residuals = [y - (p[1 + 2 * k] + p[2 + 2 * k] * x ** p[0])
                 for k, (x, y) in enumerate(zip(xs, ys))]
    return {"labels": labels, "mu0": p[1::2].copy(), "mu0_err": err[1::2].copy(),
            "C": p[2::2].copy(), "C_err": err[2::2].copy(), "alpha": float(p[0]),
            "alpha_err": float(err[0]), "cov": cov, "param_names": tuple(names), "chi2": chi2,
            "dof": dof, "scale": scale, "n": int(x_all.size), "residuals": residuals,
            "at_bound": bool(np.isclose(p[0], lo, rtol=1e-6) or np.isclose(p[0], hi, rtol=1e-6)),
            "success": bool(sol.success)}
