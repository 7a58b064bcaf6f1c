"""Fits and derived quantities for the analysis of docs/model.md, section 5D.

Every fit returns a dict with the best-fit values under their names and one-sigma standard
uncertainties under ``<name>_err``, plus ``cov`` (covariance matrix, parameter order in
``param_names``), ``chi2``, ``dof``, ``scale`` and residuals.

Uncertainty convention
----------------------
The covariance is that of (weighted) least squares, ``cov = s^2 (J^T W J)^-1`` with ``J`` the
Jacobian of the model at the optimum, ``W = diag(1/sigma_i^2)`` (unit weights when no errors
are given) and the residual scale

    s^2 = chi2 / dof,   chi2 = sum_i W_i r_i^2,   dof = (points used) - (parameters),

i.e. scipy's ``curve_fit(absolute_sigma=False)``.  Without data errors this estimates the noise
from the scatter about the fit; with errors, only their relative sizes matter.  Pass
``absolute_sigma=True`` to use the given errors as absolute (``s^2 = 1``).  With ``dof = 0``
and no absolute errors the uncertainties are NaN.  For nonlinear fits the errors come from the
linearisation at the optimum: reliable when they are small compared with the values.  With
few points (dof < ~10) a residual-scaled 1-sigma interval covers the truth less often than
68 % (Student t: 64 % for dof = 6).

Conventions
-----------
* Stresses are compression-positive (as the LAMMPS pressure): sigma22 = P > 0.
  Attractive capillary forces give a negative capillary part ``sigma22^cap < 0``, hence
  ``beta = -sigma22^cap / sigma22 > 0``.
* P* is the reduced pressure a^2 P / F0; ``np.inf`` stands for the dry material.
* The compression index uses the natural log, as soil mechanics' lambda: e = e1 - lambda ln P*.

Functions
---------
fit_compression_index(pstar, e, pmin, pmax, e_err=None)      lambda, e1
fit_mu_of_I(I, mu, mu_err=None)                              mu0, C, alpha
fit_mu_of_I_shared_alpha(datasets)                           mu0[k], C[k], alpha
fit_phi_of_I(I, phi, phi_err=None)                           phi0, D, alpha
effective_pressure_prediction(mu0_inf, beta, ...)            -> (value, err)
beta_from_stress(s22_cap, s22, ...)                          -> (value, err)
b_bracket(z_c, z, phi)                                       -> (low, high)
fit_mohr_coulomb(pstar, mu0, pmin=1, mu0_err=None)           mu1, c_reduced
fit_exponential_decay(ages, counts=None, ...)                tau (binned Poisson or ML)
shear_band_index(y, vx, ...), is_shear_banded(y, vx, ...)
"""

import math
from collections.abc import Mapping

import numpy as np
from scipy import optimize

__all__ = ["fit_compression_index", "fit_mu_of_I", "fit_mu_of_I_shared_alpha", "fit_phi_of_I",
           "effective_pressure_prediction", "beta_from_stress", "b_bracket", "fit_mohr_coulomb",
           "fit_exponential_decay", "shear_band_index", "uniform_shear_band_index", "is_shear_banded",
           "periodic_boundary_shear_rate", "SHEAR_BAND_THRESHOLDS"]


# --------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------

def _arr(x, name):
    a = np.asarray(x, dtype=float)
    if a.ndim != 1:
        a = a.ravel()
    return a


def _check_same(*arrs):
    n = arrs[0].size
    for a in arrs[1:]:
        if a is not None and a.size != n:
            raise ValueError("input arrays must have the same length")


def _sigma(err, n):
    if err is None:
        return np.ones(n), False
    s = np.broadcast_to(np.asarray(err, dtype=float), (n,)).copy()
    if np.any(~np.isfinite(s)) or np.any(s <= 0):
        raise ValueError("errors must be finite and positive")
    return s, True


def _cov_from_jac(J, chi2, dof, absolute_sigma):
    """cov = s^2 (J^T J)^-1 for a Jacobian of weighted residuals."""
    JTJ = J.T @ J
    try:
        cov = np.linalg.inv(JTJ)
    except np.linalg.LinAlgError:
        cov = np.linalg.pinv(JTJ)
    if absolute_sigma:
        scale = 1.0
    elif dof > 0:
        scale = chi2 / dof
    else:
        scale = float("nan")
    return cov * scale, scale


def _linear_wls(X, y, sigma, absolute_sigma):
    """Weighted linear least squares y ~ X b. Returns b, cov, chi2, dof, scale."""
    Xw = X / sigma[:, None]
    yw = y / sigma
    b, *_ = np.linalg.lstsq(Xw, yw, rcond=None)
    r = yw - Xw @ b
    chi2 = float(r @ r)
    dof = X.shape[0] - X.shape[1]
    cov, scale = _cov_from_jac(Xw, chi2, dof, absolute_sigma)
    return b, cov, chi2, dof, scale


def _errs(cov):
    with np.errstate(invalid="ignore"):
        return np.sqrt(np.diag(cov))


# --------------------------------------------------------------------------------------------
# compression
# --------------------------------------------------------------------------------------------

def fit_compression_index(pstar, e, pmin=None, pmax=None, e_err=None, *, absolute_sigma=False):
    """Compression index: slope of the void ratio against ln P* on a chosen range.

    Fits, by (weighted) linear least squares over ``pmin <= P* <= pmax``,

        e = e1 - lambda ln(P*),

    so ``lambda = -de/d ln(P*)`` (soil mechanics' lambda, positive for a material that compacts
    under load; it is the -de/dlog10 P* slope divided by ln 10) and
    ``e1`` is the void ratio extrapolated to P* = 1.  Choose the range on the linear part of
    the (loading) curve; the fit does not look for it.

    Parameters
    ----------
    pstar : array_like
        Reduced pressures P* (> 0, finite).
    e : array_like
        Void ratios e = 1/Phi - 1.
    pmin, pmax : float or None
        Inclusive P* range; None for no bound.
    e_err : array_like or float, optional
        One-sigma errors of e (weights 1/e_err^2).
    absolute_sigma : bool
        See module docstring (default: residual scale).

    Returns
    -------
    dict
        ``lambda``, ``lambda_err``, ``e1``, ``e1_err``, ``cov`` (order ``param_names`` =
        ("e1", "lambda")), ``chi2``, ``dof``, ``scale``, ``n`` (points used), ``mask``
        (points used), ``model`` and ``residuals`` (e - model, for all points).
    """
    p = _arr(pstar, "pstar")
    e = _arr(e, "e")
    _check_same(p, e)
    if np.any(~np.isfinite(p)) or np.any(p <= 0):
        raise ValueError("pstar must be finite and positive")
    sig_all, _ = _sigma(e_err, p.size)
    mask = np.ones(p.size, bool)
    if pmin is not None:
        mask &= p >= pmin
    if pmax is not None:
        mask &= p <= pmax
    if mask.sum() < 2:
        raise ValueError(f"need at least 2 points in [{pmin}, {pmax}], got {mask.sum()}")
    lp = np.log(p)
    X = np.column_stack([np.ones(mask.sum()), lp[mask]])
    b, cov, chi2, dof, scale = _linear_wls(X, e[mask], sig_all[mask], absolute_sigma)
    T = np.diag([1.0, -1.0])  # (e1, slope) -> (e1, lambda)
    cov = T @ cov @ T
    err = _errs(cov)
    model = b[0] + b[1] * lp
    return {"lambda": float(-b[1]), "lambda_err": float(err[1]), "e1": float(b[0]),
            "e1_err": float(err[0]), "cov": cov, "param_names": ("e1", "lambda"),
            "chi2": chi2, "dof": dof, "scale": scale, "n": int(mask.sum()), "mask": mask,
            "model": model, "residuals": e - model}


def steep_branch(pstar, e, fraction=0.5):
    """The linear part of the steep branch of a loading curve (regime II, between the flat
    loose branch and the slow dense one): the run of consecutive levels around the steepest
    segment along which every segment's slope -de/d ln P* is at least `fraction` of the
    steepest one's. Levels in loading order; returns a bool mask (all False with fewer than 3
    levels, or when the curve never decreases)."""
    p = _arr(pstar, "pstar")
    e = _arr(e, "e")
    _check_same(p, e)
    mask = np.zeros(p.size, bool)
    if p.size < 3:
        return mask
    slope = -np.diff(e) / np.diff(np.log(p))
    k = int(np.argmax(slope))
    if not slope[k] > 0:
        return mask
    lo = hi = k
    while lo > 0 and slope[lo - 1] >= fraction * slope[k]:
        lo -= 1
    while hi < slope.size - 1 and slope[hi + 1] >= fraction * slope[k]:
        hi += 1
    mask[lo:hi + 2] = True
    return mask


# --------------------------------------------------------------------------------------------
# power laws y = y0 + A x^alpha
# --------------------------------------------------------------------------------------------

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


# --------------------------------------------------------------------------------------------
# capillary cohesion: beta, effective pressure, bracket, Mohr-Coulomb
# --------------------------------------------------------------------------------------------

def effective_pressure_prediction(mu0_inf, beta, mu0_inf_err=0.0, beta_err=0.0):
    """Effective-pressure prediction of the wet friction coefficient.

    If capillary forces only add an isotropic pressure ``beta P`` to the confining pressure P,
    the shear stress is ``mu0_inf (1 + beta) P`` and

        mu0* = (1 + beta) mu0_inf,

    with mu0_inf the dry (P* = inf) quasi-static friction.  Errors (independent) are
    propagated linearly: ``err^2 = ((1 + beta) mu0_inf_err)^2 + (mu0_inf beta_err)^2``.

    Parameters
    ----------
    mu0_inf, beta : float or array_like
    mu0_inf_err, beta_err : float or array_like
        One-sigma errors (0 if unknown).

    Returns
    -------
    (value, err) : tuple of float or ndarray
    """
    m = np.asarray(mu0_inf, dtype=float)
    b = np.asarray(beta, dtype=float)
    val = (1.0 + b) * m
    err = np.hypot((1.0 + b) * np.asarray(mu0_inf_err, float), m * np.asarray(beta_err, float))
    if val.ndim == 0:
        return float(val), float(err)
    return val, err


def beta_from_stress(s22_cap, s22, s22_cap_err=0.0, s22_err=0.0):
    """Capillary stress ratio ``beta = -sigma22^cap / sigma22``.

    Sign convention: stresses are compression-positive (as the LAMMPS pressure),
    so the confining ``sigma22 = P > 0`` and the capillary contribution of attractive bridges
    (in contacts and between distant grains, the ``sigma^cap`` of the decomposition
    ``sigma = sigma^Ne + sigma^T + sigma^cap``) is negative; beta > 0 then measures the
    extra confinement due to the liquid.  Errors are propagated assuming independence:
    ``err^2 = (s22_cap_err / s22)^2 + (beta s22_err / s22)^2``.  sigma^cap and sigma22 are
    correlated in a simulation; for a strict error bar compute beta per output sample and
    average it with ``stats.steady_mean``.

    Returns
    -------
    (value, err) : tuple of float or ndarray
    """
    c = np.asarray(s22_cap, dtype=float)
    s = np.asarray(s22, dtype=float)
    val = -c / s
    err = np.hypot(np.asarray(s22_cap_err, float) / s, val * np.asarray(s22_err, float) / s)
    if val.ndim == 0:
        return float(val), float(err)
    return val, err


def b_bracket(z_c, z, phi):
    """Bracket ``z_c Phi / pi <= b <= z Phi / pi`` for the capillary ratio ``beta ~ b / P*``.

    With every bridge pulling with roughly F0, the capillary pressure is about
    ``b F0 / a^2`` with b between the value counting only bridges in contacts (coordination
    z_c) and the one counting all bridges (z = z_c + z_d), hence beta ~ b / P*.

    Parameters
    ----------
    z_c, z : float or array_like
        Contact and total (contacts + distant bridges) coordination numbers.
    phi : float or array_like
        Solid fraction.

    Returns
    -------
    (low, high) : tuple of float or ndarray
        ``z_c phi / pi`` and ``z phi / pi``.
    """
    zc = np.asarray(z_c, dtype=float)
    zz = np.asarray(z, dtype=float)
    ph = np.asarray(phi, dtype=float)
    lo = zc * ph / np.pi
    hi = zz * ph / np.pi
    if lo.ndim == 0 and hi.ndim == 0:
        return float(lo), float(hi)
    return lo, hi


def fit_mohr_coulomb(pstar, mu0, pmin=1.0, mu0_err=None, *, absolute_sigma=False):
    """Mohr-Coulomb fit ``mu0* = mu1* + c_reduced / P*`` over P* >= pmin.

    With a cohesion c, ``tau = mu1 P + c`` so ``mu0* = mu1* + (a^2 c / F0) / P*``:
    ``c_reduced = a^2 c / F0`` is the cohesion in units of F0 / a^2.  Linear (weighted) least
    squares in x = 1/P*; the dry point P* = inf (``np.inf``) is allowed and has x = 0.
    Residuals, the model and its one-sigma band are returned for every point, including
    P* < pmin, so the departure of the low-P* points from the line can be shown.

    Parameters
    ----------
    pstar : array_like
        Reduced pressures (> 0; ``np.inf`` for dry).
    mu0 : array_like
        Quasi-static friction coefficients mu0*(P*) (e.g. from ``fit_mu_of_I``).
    pmin : float
        Smallest P* used in the fit (inclusive).
    mu0_err : array_like or float, optional
        One-sigma errors of mu0 (weights).
    absolute_sigma : bool

    Returns
    -------
    dict
        ``mu1``, ``mu1_err``, ``c_reduced``, ``c_reduced_err``, ``cov`` (order ("mu1",
        "c_reduced")), ``chi2``, ``dof``, ``scale``, ``n``, ``mask`` (points used), ``model``,
        ``model_err`` (one-sigma band of the line at each point), ``residuals`` (mu0 - model,
        all points), ``normalized_residuals`` (residuals / mu0_err, or None).
    """
    p = _arr(pstar, "pstar")
    m = _arr(mu0, "mu0")
    _check_same(p, m)
    if np.any(np.isnan(p)) or np.any(p <= 0):
        raise ValueError("pstar must be positive (np.inf allowed)")
    sig, has_err = _sigma(mu0_err, p.size)
    mask = p >= pmin
    if mask.sum() < 2:
        raise ValueError(f"need at least 2 points with P* >= {pmin}")
    x = 1.0 / p
    X = np.column_stack([np.ones(p.size), x])
    b, cov, chi2, dof, scale = _linear_wls(X[mask], m[mask], sig[mask], absolute_sigma)
    err = _errs(cov)
    model = X @ b
    with np.errstate(invalid="ignore"):
        model_err = np.sqrt(np.einsum("ij,jk,ik->i", X, cov, X))
    res = m - model
    return {"mu1": float(b[0]), "mu1_err": float(err[0]), "c_reduced": float(b[1]),
            "c_reduced_err": float(err[1]), "cov": cov, "param_names": ("mu1", "c_reduced"),
            "chi2": chi2, "dof": dof, "scale": scale, "n": int(mask.sum()), "mask": mask,
            "model": model, "model_err": model_err, "residuals": res,
            "normalized_residuals": res / sig if has_err else None}


# --------------------------------------------------------------------------------------------
# exponential decay of age / lifetime distributions
# --------------------------------------------------------------------------------------------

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


# --------------------------------------------------------------------------------------------
# shear localisation
# --------------------------------------------------------------------------------------------

SHEAR_BAND_THRESHOLDS = {"window": 0.5, "r2": 0.05}


def _window_index(y, v, fraction, period, jump):
    order = np.argsort(y)
    y = y[order]
    v = v[order]
    if period is not None:
        if jump is None:
            raise ValueError("period needs jump (velocity difference across the cell)")
        if y[-1] - y[0] >= period:
            raise ValueError("y values span more than one period")
        H = float(period)
        ye = np.concatenate([y, y + H, y[:1] + 2 * H])
        ve = np.concatenate([v, v + jump, v[:1] + 2 * jump])
        dV = float(jump)
        s_lo, s_hi = y[0], y[0] + H
    else:
        H = float(y[-1] - y[0])
        ye, ve = y, v
        dV = float(v[-1] - v[0])
        s_lo, s_hi = y[0], y[-1]
    if H <= 0:
        raise ValueError("profile has zero height")
    if dV == 0:
        raise ValueError("no velocity difference across the profile")
    w = fraction * H
    cand = np.concatenate([ye, ye - w])
    cand = cand[(cand >= s_lo) & (cand <= s_hi - (0.0 if period is not None else w))]
    cand = np.unique(np.r_[cand, s_lo])
    carried = (np.interp(cand + w, ye, ve) - np.interp(cand, ye, ve)) * np.sign(dV)
    k = int(np.argmax(carried))
    # band centre: where v crosses the mid value between the slab's edges (first crossing)
    s0 = cand[k]
    ys = np.unique(np.r_[s0, ye[(ye > s0) & (ye < s0 + w)], s0 + w])
    vs = (np.interp(ys, ye, ve) - np.interp(s0, ye, ve)) * np.sign(dV)
    half = 0.5 * vs[-1]
    j = int(np.nonzero(vs >= half)[0][0]) if np.any(vs >= half) else ys.size - 1
    if j == 0 or vs[j] == vs[j - 1]:
        centre = ys[j]
    else:
        centre = ys[j - 1] + (half - vs[j - 1]) * (ys[j] - ys[j - 1]) / (vs[j] - vs[j - 1])
    if period is not None:
        centre = y[0] + (centre - y[0]) % H
    return float(carried[k] / abs(dV)), dict(band_center=float(centre), band_width=float(w),
                                             velocity_jump=dV, height=H)


def shear_band_index(y, vx, *, method="window", fraction=0.2, period=None, jump=None,
                     return_info=False):
    """Localisation index of a shear-velocity profile vx(y) (docs/model.md, section 5C).

    ``method="window"`` (default): the largest fraction of the total velocity jump carried by
    any contiguous slab of thickness ``fraction * H`` (default 20 % of the height H),

        index = max_s [v(s + fraction H) - v(s)] / (v_top - v_bottom),

    with v interpolated linearly between the bin centres.  Uniform shear gives ``fraction``
    (0.2); a band thinner than the slab gives ~1.  Because the velocity difference across a
    slab telescopes, bin noise enters only through two bins, not through the sum of all
    increments.  Can exceed 1 for a non-monotonic profile.

    For a Lees-Edwards cell pass ``period`` (L2) and ``jump`` (imposed velocity difference
    across the cell, gamma_dot L2): the profile is then treated as periodic, v(y + L2) =
    v(y) + jump, so that a band straddling the periodic boundary is found.  Without them the
    profile is open and H = y_max - y_min, jump = v(y_max) - v(y_min).

    ``method="r2"``: ``1 - R^2`` of a linear fit of vx on y (0 for uniform shear; 0.25 for a
    step in the middle).  Open profiles only, sensitive to the band position and to noise.

    Use bins of a few grain diameters so that grain-scale fluctuations do not count as
    localisation; with noisy profiles the window index of uniform shear rises above
    ``fraction`` by about ``2 sigma_v / jump``.

    Parameters
    ----------
    y : array_like
        Bin centres along the gradient direction x2 (any order).
    vx : array_like
        Mean velocity along x1 in each bin.
    method : {"window", "r2"}
    fraction : float
        Slab thickness as a fraction of the height ("window").
    period, jump : float, optional
        Periodic (Lees-Edwards) profile, see above ("window" only).
    return_info : bool
        Also return a dict with ``band_center`` (where v crosses the mid value between the
        edges of the best slab), ``band_width`` (the slab thickness, fraction H),
        ``velocity_jump``, ``height`` ("window"); ``r2`` ("r2").

    Returns
    -------
    index : float
        (index, info) if ``return_info``.
    """
    y = _arr(y, "y")
    v = _arr(vx, "vx")
    _check_same(y, v)
    if y.size < 3:
        raise ValueError("need at least 3 bins")
    if method == "window":
        if not 0 < fraction < 1:
            raise ValueError("fraction must be in (0, 1)")
        idx, info = _window_index(y, v, fraction, period, jump)
    elif method == "r2":
        if period is not None:
            raise ValueError("method 'r2' is for open profiles; use method='window'")
        yc = y - y.mean()
        vc = v - v.mean()
        svv = float(vc @ vc)
        if svv == 0:
            raise ValueError("flat profile")
        r2 = float((yc @ vc) ** 2 / ((yc @ yc) * svv))
        idx, info = 1.0 - r2, dict(r2=r2)
    else:
        raise ValueError(f"unknown method {method!r}")
    return (idx, info) if return_info else idx


def uniform_shear_band_index(y, v_err, jump, *, fraction=0.2, draws=200, seed=0):
    """The window band index that uniform shear would show with the given bin noise: the
    reference a measured index must exceed before it means localisation.

    Draws ``draws`` periodic linear profiles v = jump (y - 1/2) on the bins ``y`` (fractions
    of the period 1) with Gaussian noise of standard deviation ``v_err`` per bin (scalar or
    one per bin), and returns the mean and standard deviation of their index.  Noise raises
    the index above ``fraction`` by about 2 v_err / jump.  Deterministic for a given ``seed``.
    """
    y = _arr(y, "y")
    err = np.broadcast_to(np.asarray(v_err, float), y.shape)
    if np.any(~np.isfinite(err)) or np.any(err < 0):
        raise ValueError("v_err must be finite and non-negative")
    rng = np.random.default_rng(seed)
    line = jump * (y - 0.5)
    idx = np.array([_window_index(y, line + err * rng.standard_normal(y.size), fraction, 1.0, jump)[0]
                    for _ in range(int(draws))])
    return float(idx.mean()), float(idx.std(ddof=1)) if idx.size > 1 else 0.0


def periodic_boundary_shear_rate(y, vx, jump, *, period=1.0):
    """Shear rate across the periodic boundary of a Lees-Edwards profile, over the mean rate.

    Between the outermost bins, which face each other across y = 0 = ``period`` (the top bin's
    image lies at y - period and moves at v - ``jump``), the rate is
    (v_first + jump - v_last) / (y_first + period - y_last); divided by jump / period it is 1 for
    uniform shear, above 1 where the cell shears faster across its boundary than inside.
    """
    y = _arr(y, "y")
    v = _arr(vx, "vx")
    _check_same(y, v)
    if jump == 0:
        raise ValueError("no velocity difference across the cell (jump 0)")
    order = np.argsort(y)
    y, v = y[order], v[order]
    if y[-1] - y[0] >= period:
        raise ValueError("y values span more than one period")
    rate = (v[0] + jump - v[-1]) / (y[0] + period - y[-1])
    return float(rate / (jump / period))


def is_shear_banded(y, vx, *, threshold=None, method="window", **kwargs):
    """True if ``shear_band_index(y, vx, method=method, **kwargs) > threshold``.

    Default thresholds (``SHEAR_BAND_THRESHOLDS``): 0.5 for "window" with fraction 0.2 (a
    fifth of the height carries more than half of the velocity jump, 2.5 times its share
    under uniform shear), 0.05 for "r2".  Change ``threshold`` together with ``fraction``.
    """
    if threshold is None:
        threshold = SHEAR_BAND_THRESHOLDS[method]
    return bool(shear_band_index(y, vx, method=method, **kwargs) > threshold)
