"""The compression index lambda of a loading curve e(ln P*), and its steep branch.

Conventions and the uncertainty convention: granular_wet.fits."""

import numpy as np

from ._least_squares import _arr, _check_same, _sigma, _linear_wls, _errs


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
