"""Capillary cohesion: beta, the effective-pressure prediction, the b bracket, Mohr-Coulomb.

Conventions and the uncertainty convention: granular_wet.fits."""

import numpy as np

from ._least_squares import _arr, _check_same, _sigma, _linear_wls, _errs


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
