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
One module per family (compression, rheology, cohesion, decay, shear_band), on the weighted
least squares of _least_squares; all are importable from here.

fit_compression_index(pstar, e, pmin, pmax, e_err=None)      lambda, e1
steep_branch(pstar, e, fraction=0.5)                         mask of the steep branch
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

from .compression import fit_compression_index, steep_branch  # noqa: F401
from .rheology import fit_mu_of_I, fit_phi_of_I, fit_mu_of_I_shared_alpha  # noqa: F401
from .cohesion import b_bracket, beta_from_stress, effective_pressure_prediction, fit_mohr_coulomb  # noqa: F401
from .decay import fit_exponential_decay  # noqa: F401
from .shear_band import (SHEAR_BAND_THRESHOLDS, is_shear_banded, periodic_boundary_shear_rate,  # noqa: F401
                         shear_band_index, uniform_shear_band_index)

__all__ = ["fit_compression_index", "steep_branch", "fit_mu_of_I", "fit_mu_of_I_shared_alpha", "fit_phi_of_I",
           "effective_pressure_prediction", "beta_from_stress", "b_bracket", "fit_mohr_coulomb",
           "fit_exponential_decay", "shear_band_index", "uniform_shear_band_index", "is_shear_banded",
           "periodic_boundary_shear_rate", "SHEAR_BAND_THRESHOLDS"]
