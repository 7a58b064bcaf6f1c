"""Linear rigidity of a frictional sphere contact network in a periodic cell.

Model
-----
Each grain i has a velocity v_i and a spin w_i; the cell deforms with a homogeneous symmetric
strain rate E, and v_i is the grain's velocity relative to the affine field E.x (the rotation
of the cell is not a degree of freedom). A contact c between grains i and j has the branch
vector r = x_j - x_i + (the image shift of the nearest image), normal n = r/|r| from i to j,
and a contact point that splits |r| in the ratio of the radii: it lies at x_i + l_i n and at
x_j - l_j n with lever arms l_i = R_i |r|/(R_i + R_j), l_j = |r| - l_i (= R_i, R_j for touching
grains; this is the rule of pair granular/wet, so a rigid rotation of an overlapping or gapped
pair is exactly floppy too). The relative velocity of the two grains' material at that point is

    dv_c = v_j - v_i + E.r - w_i x (l_i n) - w_j x (l_j n).

Every contact gives the normal row n.dv_c (a unit normal spring); a sticking contact also gives
the tangential rows t1.dv_c and t2.dv_c (unit tangential springs; t1, t2, n orthonormal, their
choice does not matter); a sliding contact has the normal row only. With all springs of unit
stiffness the elastic energy of a motion u is |A u|^2 / 2, A being the rigidity matrix.
Floppy modes are the null space of A. The 3 uniform translations are always in it and are not
counted; a grain without contacts (a rattler) adds 6 floppy modes.

Conventions (used everywhere in this module)
--------------------------------------------
* Lengths and times in any consistent units; ``box`` is the LAMMPS cell: ``lo``, ``hi`` (3,)
  and ``tilt`` = (xy, xz, yz), cell vectors a = (lx, 0, 0), b = (xy, ly, 0), c = (xz, yz, lz),
  periodic in x, y and z. ``box`` may be a tuple (lo, hi, tilt) or a dict with those keys (as
  returned by :mod:`granular_wet.readers`).
* Columns of A (6N + 6): grain i owns 6i..6i+2 = v_i and 6i+3..6i+5 = w_i (right-handed spin);
  columns 6N..6N+5 are E_xx, E_yy, E_zz, E_yz, E_xz, E_xy, the tensor components of E (not
  engineering shear rates: E.r has x component E_xx r_x + E_xy r_y + E_xz r_z).
* Rows of A (velocity units): first the M normal rows in the order of ``pairs``, then t1 and t2
  rows of the sticking contacts in the same order (all t1 rows, then all t2 rows).

Counting the floppy modes
-------------------------
The rank is computed on a dimensionless copy of A: spin columns multiplied by 1/l (mean lever
arm), strain columns by 1/r (mean branch length), so every entry is O(1) per spring and
squared singular values are in units of a unit spring. A direction is floppy when its squared
singular value is below ``TAU = 1e-12`` (|A u| < 1e-6 |u|): floppy means zero to the precision
of the computation. Exact zero modes come out at its rounding level, ~1e-16 for a dense packing
and up to ~1e-14 for the ill-conditioned random networks of the tests, so TAU sits 2 decades
above the worst case. Rigid modes are usually far above (a phonon of the cell length ~
(2 pi / 16)^2 ~ 0.1 at N = 4000), but nearly degenerate geometries give soft modes of any
stiffness (a sheared 108-grain packing of pair granular/wet has two at 4e-11 and 4e-10; random
networks of thousands of grains a near continuum from 1e-11 up): they are rigid, only weakly.
``Rigidity.rank_gap`` reports the margin actually found, the ratio of the smallest singular
value counted rigid to the largest counted floppy (a warning below 10: then rounding or the
choice of TAU can move a few modes).

1. Columns without any entry (rattlers, spins of grains whose contacts all slide) are floppy.
2. A sparse Cholesky-type factorisation (SuperLU, symmetric mode, no pivoting) of the normal
   matrix A_g^T A_g + delta I of the grain columns: its pivots are the squared distances of each
   column from the span of the columns eliminated before it (plus O(delta)), so columns with a
   pivot above ``TAU_BASIS = 1e-6`` form a basis candidate S, the others go to a set D.
   delta = 1e-12 only makes the factorisation of a singular matrix possible without pivoting
   (4 decades above the rounding of an O(1)-entry matrix; step 4 does not use it). Pivots alone
   do not reveal the rank (a dependent column's pivot grows like delta |coefficients|^2).
3. A_S^T A_S is factorised and its smallest eigenvalues found by Lanczos on the inverse; while
   one is below ``TAU_BASIS`` the column carrying most of that eigenvector moves to D. So A_S
   has full rank and a condition number that keeps step 4 accurate.
4. The columns of D and the 6 strain columns are projected out of range(A_S) (least squares,
   refined once) and the rank of the residuals is read from the eigenvalues of their small
   dense Gram matrix, grain columns first, then the strain columns (Schur complement):
   rank(A) = |S| + rank(grain residuals) + rank(strain residuals). An eigenvalue g of the grain
   block is |A u|^2 for u = (least-squares S part, eigenvector), |u|^2 >= 1: near TAU the
   Rayleigh quotient |A u|^2/|u|^2 is compared with TAU instead. The strain block is an energy
   per unit strain (scale ~ M): its threshold is max(TAU, 1e-13 x its diagonal).

The strain part gives the rest: the floppy strain rates (E for which grain motions make A u = 0)
are the null space of that Schur complement; ``volume_floppy`` says whether it contains a volume
change (its Frobenius projection on the identity exceeds 1e-6 of |E|), i.e. whether the bulk
modulus under an isotropic stress (cell shape free) vanishes. ``bulk_ratio`` = K/K_aff at a
fixed isotropic strain rate E = eps I (cell shape fixed): the energy minimised over the grain
motions divided by the affine energy (all v = 0, w = 0); it is the squared distance of A_E I
from the range of the grain columns, read from the same Schur complement.
"""

import argparse
import itertools
import re
import warnings
from contextlib import nullcontext
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator, eigsh, splu

__all__ = ["Rigidity", "analyse", "from_dumps", "main", "rigidity_matrix", "sticking_from_forces"]

TAU = 1e-12          # floppy threshold on squared singular values of the dimensionless A
TAU_BASIS = 1e-6     # minimum pivot / eigenvalue of the basis columns S
DELTA = 1e-12        # regularisation of the normal matrices (see the module docstring)
COS_VOLUME = 1e-6    # |projection of I/sqrt(3) on the floppy strain rates| for volume_floppy
_CHUNK = 128         # columns of D projected at a time (memory: rows x _CHUNK doubles)
_DENSE = 600         # below this many basis columns, eigenvalues by a dense solver
_NEAR = 1e-4         # G eigenvalues below this are checked against TAU by a Rayleigh quotient

# (a, b) of the strain columns E_xx, E_yy, E_zz, E_yz, E_xz, E_xy
_VOIGT_A = np.array([0, 1, 2, 1, 0, 0])
_VOIGT_B = np.array([0, 1, 2, 2, 2, 1])
# the pair compute's columns (compute granular/wet/pairs), 1-based
_PAIR_COLUMNS = {"id_i": 1, "id_j": 2, "normal_elastic": 4, "tangential": 6, "contact": 8}


# ------------------------------------------------------------------------------------------
# geometry


def _cell(box):
    """The cell matrix H (columns a, b, c) of a LAMMPS box (lo, hi, tilt) or dict."""
    if isinstance(box, dict):
        lo, hi, tilt = box["lo"], box["hi"], box.get("tilt", np.zeros(3))
    else:
        lo, hi, *rest = box
        tilt = rest[0] if rest else np.zeros(3)
    lx, ly, lz = np.asarray(hi, float) - np.asarray(lo, float)
    xy, xz, yz = np.asarray(tilt, float)
    if not min(lx, ly, lz) > 0:
        raise ValueError(f"box with hi <= lo: lengths {lx, ly, lz}")
    return np.array([[lx, xy, xz], [0.0, ly, yz], [0.0, 0.0, lz]])


def branch_vectors(positions, box, pairs):
    """r = x_j - x_i + image shift of the nearest image, (M, 3)."""
    x = np.asarray(positions, float)
    H = _cell(box)
    d = x[pairs[:, 1]] - x[pairs[:, 0]]
    s = la.solve_triangular(H, d.T).T
    r = (s - np.round(s)) @ H.T
    # rounding the fractional coordinates misses the nearest image in strongly tilted cells
    shifts = np.array(list(itertools.product((-1, 0, 1), repeat=3)), float) @ H.T
    cand = r[:, None, :] + shifts[None]
    d2 = np.einsum("mkx,mkx->mk", cand, cand)
    order = np.argsort(d2, axis=1)
    best, second = np.take_along_axis(d2, order[:, :2], axis=1).T
    tie = second - best <= 1e-9 * second
    if tie.any():
        c = int(np.flatnonzero(tie)[0])
        raise ValueError(f"pair {pairs[c].tolist()} has two nearest images at distance "
                         f"{np.sqrt(best[c]):.6g}: the box is too small for minimum images")
    return cand[np.arange(len(r)), order[:, 0]]


def _tangents(n):
    """Two unit vectors t1, t2 with (t1, t2, n) orthonormal, (M, 3) each."""
    a = np.eye(3)[np.argmin(np.abs(n), axis=1)]   # the axis least aligned with n
    t1 = np.cross(n, a)
    t1 /= np.linalg.norm(t1, axis=1)[:, None]
    return t1, np.cross(n, t1)


def _check(positions, radii, pairs, sticking):
    x = np.asarray(positions, float)
    if x.ndim != 2 or x.shape[1] != 3:
        raise ValueError(f"positions must be (N, 3), got {x.shape}")
    R = np.asarray(radii, float)
    if R.shape != (len(x),) or not np.all(R > 0):
        raise ValueError("radii must be (N,) and positive")
    p = np.asarray(pairs).reshape(-1, 2)
    if p.size and not np.issubdtype(p.dtype, np.integer):
        raise ValueError("pairs must be integers")
    p = p.astype(np.int64)
    if p.size and (p.min() < 0 or p.max() >= len(x)):
        raise ValueError("pairs index outside 0..N-1")
    if np.any(p[:, 0] == p[:, 1]):
        raise ValueError("a grain cannot touch itself (or its own image)")
    key = np.sort(p, axis=1)
    if len(np.unique(key, axis=0)) != len(p):
        raise ValueError("a pair appears twice in pairs")
    if sticking is None:
        st = np.ones(len(p), bool)
    else:
        st = np.asarray(sticking, bool)
        if st.shape != (len(p),):
            raise ValueError(f"sticking must be ({len(p)},), got {st.shape}")
    return x, R, p, st


def rigidity_matrix(positions, radii, box, pairs, sticking=None):
    """The rigidity matrix A, csr (rows, 6N + 6); see the module docstring for the layout.
    Raises ValueError for a pair with two nearest images (a cell narrower than 2 |r|)."""
    x, R, p, st = _check(positions, radii, pairs, sticking)
    N, M = len(x), len(p)
    r = branch_vectors(x, box, p) if M else np.zeros((0, 3))
    dist = np.linalg.norm(r, axis=1)
    if np.any(dist == 0):
        raise ValueError("two grains of a pair sit at the same place")
    n = r / dist[:, None]
    lever_i = R[p[:, 0]] * dist / (R[p[:, 0]] + R[p[:, 1]])
    t1, t2 = _tangents(n)
    ks = np.flatnonzero(st)
    c = np.concatenate([np.arange(M), ks, ks])          # contact of each row
    d = np.concatenate([n, t1[ks], t2[ks]])             # direction of each row
    nrow = len(c)
    gi, gj = p[c, 0], p[c, 1]
    rows, cols, vals = [], [], []

    def put(row, col, val):              # row (k,), col and val (k, width)
        rows.append(np.repeat(row, col.shape[1]))
        cols.append(col.ravel())
        vals.append(val.ravel())

    every, tan = np.arange(nrow), np.arange(M, nrow)
    put(every, 6 * gi[:, None] + np.arange(3), -d)
    put(every, 6 * gj[:, None] + np.arange(3), d)
    # spins enter the tangential rows only: t.(-(w x l n)) = -l w.(n x t)
    nxt = np.cross(n[c[tan]], d[tan])
    put(tan, 6 * gi[tan, None] + np.arange(3, 6), -lever_i[c[tan], None] * nxt)
    put(tan, 6 * gj[tan, None] + np.arange(3, 6), -(dist - lever_i)[c[tan], None] * nxt)
    # strain: d.(E r) = sum_ab d_a E_ab r_b, E symmetric
    rc = r[c]
    strain = d[:, _VOIGT_A] * rc[:, _VOIGT_B]
    off = _VOIGT_A != _VOIGT_B
    strain[:, off] += d[:, _VOIGT_B[off]] * rc[:, _VOIGT_A[off]]
    put(every, np.broadcast_to(6 * N + np.arange(6), (nrow, 6)), strain)
    A = sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(nrow, 6 * N + 6))
    return A.tocsr()


# ------------------------------------------------------------------------------------------
# null space


def _factor(K):
    """SuperLU of a symmetric positive definite K without pivoting (a Cholesky in disguise)."""
    lu = splu(sp.csc_matrix(K), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
              options=dict(SymmetricMode=True))
    if not np.array_equal(lu.perm_r, lu.perm_c):
        raise RuntimeError("SuperLU pivoted off the diagonal of a symmetric positive matrix")
    return lu


def _smallest_eigs(K, lu, k):
    """The k smallest eigenvalues (ascending) and eigenvectors of the s.p.d. K."""
    n = K.shape[0]
    if n <= _DENSE:
        w, V = la.eigh(K.toarray())
        return w[:k], V[:, :k]
    op = LinearOperator(K.shape, matvec=lu.solve, dtype=float)
    mu, V = eigsh(op, k=min(k, n - 1), which="LA", tol=1e-8,
                  v0=np.random.default_rng(0).standard_normal(n))
    w = 1.0 / mu
    order = np.argsort(w)
    return w[order], V[:, order]


def _basis(Ag):
    """Columns of Ag forming a well-conditioned basis of (almost) its range, and the factor
    of their normal matrix; returns (S, D, lu, lambda_min) with S, D index arrays."""
    ng = Ag.shape[1]
    eye = sp.identity(ng, format="csc")
    lu = _factor(Ag.T @ Ag + DELTA * eye)
    pivots = lu.U.diagonal()[lu.perm_c]       # the pivot of column k sits at perm_c[k]
    inS = pivots > TAU_BASIS
    for _ in range(100):
        S = np.flatnonzero(inS)
        if S.size == 0:
            return S, np.flatnonzero(~inS), None, np.inf
        AS = Ag[:, S]
        K = (AS.T @ AS + DELTA * sp.identity(S.size, format="csc")).tocsc()
        lu = _factor(K)
        w, V = _smallest_eigs(K, lu, 16)
        low = np.flatnonzero(w < TAU_BASIS)
        if low.size == 0:
            # refactor without delta: the least squares of step 4 must not be biased by it
            return S, np.flatnonzero(~inS), _factor(AS.T @ AS), w[0]
        # the column carrying most of a nearly-null combination is nearly dependent on the rest
        for m in low:
            inS[S[np.argmax(np.abs(V[:, m]))]] = False
    raise RuntimeError("could not find a well-conditioned basis of the rigidity matrix")


def _residual_gram(AS, lu, AD):
    """Gram matrix of the residuals of the columns of AD after projection on range(AS)."""
    nd = AD.shape[1]
    G = np.zeros((nd, nd))
    if nd == 0:
        return G
    ADT = AD.T.tocsr()
    for lo in range(0, nd, _CHUNK):
        blk = AD[:, lo:lo + _CHUNK].toarray()
        if lu is None:
            res = blk
        else:
            X = lu.solve(np.asarray(AS.T @ blk))
            res = blk - AS @ X
            X += lu.solve(np.asarray(AS.T @ res))     # one refinement of the least squares
            res = blk - AS @ X
        # res is orthogonal to range(AS), so res^T AD = res^T (residuals of AD)
        G[lo:lo + blk.shape[1]] = (ADT @ res).T
    return 0.5 * (G + G.T)


def _null_space(A, n_grains, lever, length):
    """Null space summary of A: (n_null, floppy strain rates (6, k), bulk_ratio, gap)."""
    A = sp.csc_matrix(A)
    ng = 6 * n_grains
    scale = np.ones(ng + 6)
    scale[np.add.outer(6 * np.arange(n_grains), np.arange(3, 6)).ravel()] = 1.0 / lever
    scale[ng:] = 1.0 / length
    A = A @ sp.diags(scale)
    used = np.flatnonzero(np.diff(A.indptr[:ng + 1]) > 0)
    n_empty = ng - used.size
    Ag = A[:, used]
    AE = A[:, ng:]
    S, D, lu, lam_basis = _basis(Ag) if used.size else (np.zeros(0, int), np.zeros(0, int),
                                                         None, np.inf)
    AS = Ag[:, S]
    G = _residual_gram(AS, lu, sp.hstack([Ag[:, D], AE]).tocsc())
    nd = D.size
    wg, Ug = la.eigh(G[:nd, :nd]) if nd else (np.zeros(0), np.zeros((0, 0)))
    # An eigenvalue g of G is |A u|^2 for u = (-X y, y) (X y: the least-squares S part), and
    # |u|^2 = 1 + |X y|^2: near the threshold, judge the Rayleigh quotient instead.
    rho = wg.copy()
    near = np.flatnonzero((wg > TAU) & (wg < _NEAR))
    if near.size and lu is not None:
        b = Ag[:, D] @ Ug[:, near]
        z = lu.solve(np.asarray(AS.T @ b))
        z += lu.solve(np.asarray(AS.T @ (b - AS @ z)))
        rho[near] = wg[near] / (1.0 + np.sum(z * z, axis=0))
    keep = rho > TAU
    Y = (Ug[:, keep].T @ G[:nd, nd:]) / np.sqrt(wg[keep])[:, None]
    GE = G[nd:, nd:] - Y.T @ Y               # strain block, grain columns projected out
    wE, UE = la.eigh(GE)
    # the strain columns sum over all contacts: allow for the rounding of their large norms
    floppyE = wE <= max(TAU, 1e-13 * np.abs(np.diag(G)[nd:]).max(initial=0.0))
    n_null = n_empty + (nd - keep.sum()) + floppyE.sum()
    # bulk: the isotropic strain rate, in the dimensionless strain columns
    iso = np.array([1.0, 1.0, 1.0, 0.0, 0.0, 0.0]) * length
    affine = float(np.sum((AE @ iso) ** 2))
    bulk = max(float(iso @ GE @ iso), 0.0) / affine if affine > 0 else np.nan
    # margin of the decisions, grain and strain columns apart (their scales differ)
    gap = min(_gap(np.r_[lam_basis, rho[keep]], rho[~keep]), _gap(wE[~floppyE], wE[floppyE]))
    return int(n_null), UE[:, floppyE], bulk, gap


def _gap(rigid, floppy):
    """sqrt(smallest rigid / largest floppy eigenvalue): a ratio of singular values."""
    worst = floppy.max(initial=0.0)
    return float(np.sqrt(rigid.min(initial=np.inf) / worst)) if worst > 0 else np.inf


def _volume_floppy(E):
    """Whether the span of the strain rates E (6, k) contains a volume change."""
    if E.shape[1] == 0:
        return False
    F = E * np.array([1, 1, 1, np.sqrt(2), np.sqrt(2), np.sqrt(2)])[:, None]  # Frobenius
    Q = la.orth(F)
    iso = np.array([1.0, 1.0, 1.0, 0.0, 0.0, 0.0]) / np.sqrt(3.0)
    return bool(np.linalg.norm(Q.T @ iso) > COS_VOLUME)


def _one_blas_thread():
    """The dense steps are small (at most a few thousand squared): threaded BLAS only adds
    overhead there, and a lot of it on a busy machine (10x seen on 2 shared cores)."""
    try:
        from threadpoolctl import threadpool_limits     # installed with MDAnalysis
    except ImportError:
        return nullcontext()
    return threadpool_limits(limits=1, user_api="blas")


@dataclass(frozen=True)
class Rigidity:
    """Result of :func:`analyse` (counts exclude the 3 uniform translations)."""

    n_grains: int
    n_contacts: int
    n_rattlers: int            # grains without contacts (6 floppy modes each)
    n_floppy: int              # dim null(A) - 3
    n_floppy_nonrattler: int   # n_floppy - 6 n_rattlers
    volume_floppy: bool        # a floppy mode changes the volume (bulk modulus, free shape, = 0)
    bulk_ratio: float          # K/K_aff at a fixed isotropic strain rate, in [0, 1]
    z_c: float                 # 2 M / N
    z_c_nonrattler: float      # 2 M / (N - n_rattlers)
    rank_gap: float            # smallest rigid / largest floppy singular value (inf: no doubt)

    def line(self):
        """One line 'key value ...' of the results."""
        return (f"N {self.n_grains} contacts {self.n_contacts} z_c {self.z_c:.6g} "
                f"rattlers {self.n_rattlers} z_c_nonrattler {self.z_c_nonrattler:.6g} "
                f"floppy {self.n_floppy} floppy_nonrattler {self.n_floppy_nonrattler} "
                f"volume_floppy {'yes' if self.volume_floppy else 'no'} "
                f"bulk_ratio {self.bulk_ratio:.6g} rank_gap {self.rank_gap:.3g}")


def analyse(positions, radii, box, pairs, sticking=None):
    """Floppy-mode counts and bulk ratio of a contact network: a :class:`Rigidity`."""
    x, R, p, st = _check(positions, radii, pairs, sticking)
    A = rigidity_matrix(x, R, box, p, st)
    N, M = len(x), len(p)
    n_rattlers = int(np.sum(np.bincount(p.ravel(), minlength=N) == 0))
    if M:
        dist = np.linalg.norm(branch_vectors(x, box, p), axis=1)
        lever, length = float(np.mean(R[p])), float(np.mean(dist))
    else:
        lever = length = 1.0
    with _one_blas_thread():
        n_null, floppy_E, bulk, gap = _null_space(A, N, lever, length)
    if gap < 10:
        warnings.warn(f"rigidity: the singular values counted floppy and rigid are only a "
                      f"factor {gap:.3g} apart: the floppy count is uncertain", stacklevel=2)
    n_floppy = n_null - 3
    return Rigidity(n_grains=N, n_contacts=M, n_rattlers=n_rattlers, n_floppy=n_floppy,
                    n_floppy_nonrattler=n_floppy - 6 * n_rattlers,
                    volume_floppy=_volume_floppy(floppy_E / length), bulk_ratio=bulk,
                    z_c=2 * M / N, z_c_nonrattler=2 * M / (N - n_rattlers) if N > n_rattlers
                    else np.nan, rank_gap=gap)


def sticking_from_forces(normal_elastic, tangential, friction, rtol=1e-6):
    """True where a contact sticks: |F_T| < mu F_N^e (1 - rtol) (Coulomb on the elastic normal
    force, as in pair granular/wet); on the cone within rtol it slides."""
    fn = np.asarray(normal_elastic, float)
    ft = np.asarray(tangential, float)
    return ft < friction * fn * (1.0 - rtol)


# ------------------------------------------------------------------------------------------
# dumps and command line


def _pair_names(names, columns):
    """Dump column name of each field of _PAIR_COLUMNS."""
    if columns is not None:
        out = dict(columns)
    elif all(f in names for f in _PAIR_COLUMNS):
        out = {f: f for f in _PAIR_COLUMNS}          # dump_modify colname (inputs/assemble.in)
    else:
        ids = {}
        for name in names:
            m = re.fullmatch(r"c_(.+)\[(\d+)\]", name)
            if m:
                ids.setdefault(m.group(1), set()).add(int(m.group(2)))
        need = set(_PAIR_COLUMNS.values())
        found = [i for i, ks in ids.items() if need <= ks]
        if len(found) != 1:
            raise ValueError(f"cannot tell the granular/wet/pairs columns among {names}: pass "
                             f"columns={{field: name}} for the fields {list(_PAIR_COLUMNS)}")
        out = {f: f"c_{found[0]}[{k}]" for f, k in _PAIR_COLUMNS.items()}
    missing = [f for f in _PAIR_COLUMNS if out.get(f) not in names]
    if missing:
        raise ValueError(f"pair dump lacks the columns for {missing} (columns: {names})")
    return out


def from_dumps(atom_dump, pair_dump, friction, frame=-1, columns=None, rtol=1e-6):
    """:func:`analyse` of one frame of an atom dump (id x y z radius) and the ``dump local`` of
    compute granular/wet/pairs at the same timestep (contact rows only, sticking from the
    forces). ``columns`` maps the fields id_i, id_j, normal_elastic, tangential, contact to
    the dump's names; by default the names of inputs/assemble.in or ``c_<id>[k]``."""
    from .readers import read_dump_atoms, read_dump_local

    atoms = read_dump_atoms(atom_dump)[frame]
    if "radius" not in atoms["columns"]:
        raise ValueError(f"{atom_dump}: the atom dump has no 'radius' column")
    if tuple(atoms["boundary"]) != ("pp", "pp", "pp"):
        raise ValueError(f"{atom_dump}: the cell must be periodic in x, y, z, got "
                         f"{atoms['boundary']}")
    snaps = [e for step, e in read_dump_local(pair_dump) if step == atoms["step"]]
    if not snaps:
        raise ValueError(f"{pair_dump}: no snapshot at the atom frame's step {atoms['step']}")
    e = snaps[-1]
    names = _pair_names(list(e), columns)
    touching = e[names["contact"]] != 0
    tags = np.column_stack([e[names["id_i"]], e[names["id_j"]]])[touching].astype(np.int64)
    ids = atoms["ids"]
    pairs = np.searchsorted(ids, tags)
    if tags.size and not np.array_equal(ids[np.minimum(pairs, len(ids) - 1)], tags):
        raise ValueError(f"{pair_dump}: pairs name atoms that are not in {atom_dump}")
    sticking = sticking_from_forces(e[names["normal_elastic"]][touching],
                                    e[names["tangential"]][touching], friction, rtol)
    box = (atoms["lo"], atoms["hi"], atoms["tilt"])
    return analyse(atoms["positions"], atoms["columns"]["radius"], box, pairs, sticking)


def main(argv=None):
    """Command line: print the rigidity of the network of an atom dump + pair dump."""
    ap = argparse.ArgumentParser(
        prog="python -m granular_wet rigidity",
        description="Floppy modes and K/K_aff of the contact network of a granular/wet run "
                    "(unit springs; sliding contacts keep only their normal spring).")
    ap.add_argument("atom_dump", help="dump custom with id x y z radius")
    ap.add_argument("pair_dump", help="dump local of compute granular/wet/pairs")
    ap.add_argument("--friction", type=float, required=True, help="Coulomb coefficient mu")
    ap.add_argument("--frame", type=int, default=-1, help="atom dump frame (default: last)")
    ap.add_argument("--rtol", type=float, default=1e-6,
                    help="relative tolerance of |F_T| >= mu F_N^e for sliding (default 1e-6)")
    ap.add_argument("--columns", default=None, metavar="FIELD=NAME,...",
                    help="pair dump names of id_i, id_j, normal_elastic, tangential, contact "
                         "(default: those names or c_<id>[k])")
    args = ap.parse_args(argv)
    columns = None
    if args.columns:
        columns = dict(item.split("=", 1) for item in args.columns.split(","))
    res = from_dumps(args.atom_dump, args.pair_dump, args.friction, args.frame, columns,
                     args.rtol)
    print(res.line())
    return res


if __name__ == "__main__":
    main()
