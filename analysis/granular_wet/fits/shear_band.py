"""Shear localisation: band indices of a velocity profile and the shear rate across the periodic boundary.

Conventions and the uncertainty convention: granular_wet.fits."""

import numpy as np

from ._least_squares import _arr, _check_same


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
