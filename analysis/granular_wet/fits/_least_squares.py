"""Weighted least squares shared by the fits: arrays, weights, covariance and errors.

Conventions and the uncertainty convention: granular_wet.fits."""

import numpy as np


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
