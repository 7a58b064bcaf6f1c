"""granular_wet.rigidity on toy networks whose floppy modes are known by hand.

Counting rule used in the derivations: unknowns are 6 per grain + 6 strain rates; dim null(A) =
unknowns - rank(A); n_floppy = dim null(A) - 3 (the uniform translations). Equal spheres of
radius 1/2 (touching centres 1 apart) unless said otherwise.
"""

import itertools
import subprocess
import sys

import numpy as np
import pytest
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation

from conftest import REPO
from granular_wet.rigidity import (analyse, from_dumps, main, rigidity_matrix,
                                   sticking_from_forces)

R = 0.5


@pytest.fixture(autouse=True)
def one_blas_thread():
    # the dense checks are small: threaded BLAS only slows them down (10x on a busy machine)
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        yield
        return
    with threadpool_limits(limits=1, user_api="blas"):
        yield


def cube(L):
    return (np.zeros(3), np.full(3, float(L)), np.zeros(3))


def unknowns(u_grains, E=None):
    """Flatten per-grain (N, 6) [v, w] and a strain rate (6,) into A's column vector."""
    return np.concatenate([np.asarray(u_grains, float).ravel(),
                           np.zeros(6) if E is None else np.asarray(E, float)])


def dense_null(A):
    return A.shape[1] - np.linalg.matrix_rank(A.toarray())


def tetrahedron(centre=10.0):
    v = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], float)
    pairs = np.array(list(itertools.combinations(range(4), 2)))
    return v / np.linalg.norm(v[0] - v[1]) + centre, pairs


def simple_cubic(n, axes=(0, 1, 2)):
    """n^3 touching spheres on a simple cubic lattice in a periodic cube of side n; contacts
    along the given axes only."""
    g = np.array(list(itertools.product(range(n), repeat=3)))
    index = {tuple(a): k for k, a in enumerate(g)}
    pairs = []
    for a in g:
        for ax in axes:
            b = a.copy()
            b[ax] = (b[ax] + 1) % n
            pairs.append((index[tuple(a)], index[tuple(b)]))
    return g + 0.5, cube(n), np.array(pairs), g


def periodic_chain(n, angle=0.0):
    """n grains along x (zig-zag of bond angle `angle` to x if nonzero, n even), bonds of
    length 1 closing through the x boundary."""
    h, d = np.cos(angle), np.sin(angle)
    x = np.array([[k * h, (k % 2) * d, 0.0] for k in range(n)]) + [0.1, 5.0, 5.0]
    box = (np.zeros(3), np.array([n * h, 10.0, 10.0]), np.zeros(3))
    return x, box, np.array([(k, (k + 1) % n) for k in range(n)])


def random_network(N, seed, z=5.5, f_stick=0.8):
    """Random positions in a periodic cube, contacts = pairs closer than R_i + R_j."""
    rng = np.random.default_rng(seed)
    radii = R * (1 + 0.1 * rng.uniform(-1, 1, N))
    L = (N * 4 / 3 * np.pi / z) ** (1 / 3)
    x = rng.uniform(0, L, (N, 3))
    pairs = cKDTree(x, boxsize=L).query_pairs(1.2, output_type="ndarray")
    d = x[pairs[:, 1]] - x[pairs[:, 0]]
    d -= L * np.round(d / L)
    pairs = pairs[np.linalg.norm(d, axis=1) < radii[pairs].sum(axis=1)]
    return x, radii, cube(L), pairs, rng.uniform(size=len(pairs)) < f_stick


# --------------------------------------------------------------------------------------------
# signs of the contact kinematics


def test_rotation_rolling_and_gear_of_a_touching_pair_are_floppy():
    Ri, Rj = 0.5, 0.8
    n = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    x = np.array([[4.0, 5.0, 6.0], [4.0, 5.0, 6.0] + (Ri + Rj) * n])
    A = rigidity_matrix(x, [Ri, Rj], cube(20), [[0, 1]])
    assert A.shape == (3, 18)
    rng = np.random.default_rng(1)
    Om, c = rng.standard_normal(3), rng.standard_normal(3) + 5
    rotation = [np.r_[np.cross(Om, x[k] - c), Om] for k in range(2)]
    w = np.cross(n, rng.standard_normal(3))                    # a spin in the tangent plane
    rolling = [np.zeros(6), np.r_[np.cross(w, Rj * n), w]]     # j rolls on a fixed i
    gear = [np.r_[0, 0, 0, w], np.r_[0, 0, 0, -w * Ri / Rj]]   # equal surface speeds
    for mode in (rotation, rolling, gear):
        np.testing.assert_allclose(A @ unknowns(mode), 0, atol=1e-12)
    # and what must not be floppy: both spinning the same way, pulling j away along n
    same = A @ unknowns([np.r_[0, 0, 0, w], np.r_[0, 0, 0, w]])
    np.testing.assert_allclose(np.linalg.norm(same), (Ri + Rj) * np.linalg.norm(w))
    pull = A @ unknowns([np.zeros(6), np.r_[n, 0, 0, 0]])
    np.testing.assert_allclose(pull, [1, 0, 0], atol=1e-15)   # row 0 is the normal row
    # overlapping or apart, a rigid rotation and the gear stay floppy (the lever arms split
    # |r| in the ratio R_i : R_j, as in pair granular/wet)
    for dist in (0.9 * (Ri + Rj), 1.1 * (Ri + Rj)):
        y = np.array([x[0], x[0] + dist * n])
        A = rigidity_matrix(y, [Ri, Rj], cube(20), [[0, 1]])
        rotation = [np.r_[np.cross(Om, y[k] - c), Om] for k in range(2)]
        for mode in (rotation, gear):
            np.testing.assert_allclose(A @ unknowns(mode), 0, atol=1e-12)


def test_strain_acts_on_the_minimum_image_branch_vector():
    L = 10.0
    x = np.array([[0.2, 5.0, 5.0], [9.8, 5.0, 5.0]])    # touching through the x boundary
    A = rigidity_matrix(x, [0.2, 0.2], cube(L), [[0, 1]])
    iso = unknowns(np.zeros((2, 6)), [1, 1, 1, 0, 0, 0])
    np.testing.assert_allclose(A @ iso, [0.4, 0, 0], atol=1e-12)   # r = -0.4 x, n = -x
    # the affine field v = -E x cancels E.r inside the cell, not across the boundary
    # (leaving n . shift = L)
    back = unknowns(np.c_[-x, np.zeros((2, 3))], [1, 1, 1, 0, 0, 0])
    np.testing.assert_allclose(A @ back, [L, 0, 0], atol=1e-12)
    xy = unknowns(np.zeros((2, 6)), [0, 0, 0, 0, 0, 1])   # E_xy: E.r = (0, r_x E_xy, 0)
    assert np.isclose(np.linalg.norm(A @ xy), 0.4)
    # a general symmetric E on a general branch vector: the rows are n, t1, t2 . (E r)
    rng = np.random.default_rng(2)
    M = rng.standard_normal((3, 3))
    E = M + M.T
    x = np.array([[3.0, 4.0, 5.0], [3.0, 4.0, 5.0] + rng.standard_normal(3)])
    r = x[1] - x[0]
    A = rigidity_matrix(x, [0.5, 0.5], cube(L), [[0, 1]])
    Er = A @ unknowns(np.zeros((2, 6)), E[[0, 1, 2, 1, 0, 0], [0, 1, 2, 2, 2, 1]])
    assert np.isclose(Er[0], r @ E @ r / np.linalg.norm(r))
    assert np.isclose(np.linalg.norm(Er), np.linalg.norm(E @ r))


# --------------------------------------------------------------------------------------------
# isolated clusters


def test_tetrahedron_has_only_rigid_motions_and_free_strain():
    # 4 x 6 + 6 = 30 unknowns, 6 x 3 = 18 independent rows -> null 12 = 6 rigid-body motions
    # + 6 strain rates (v_i = -E x_i cancels E.r inside an isolated cluster) -> n_floppy 9
    x, pairs = tetrahedron()
    A = rigidity_matrix(x, np.full(4, R), cube(20), pairs)
    assert A.shape == (18, 30) and dense_null(A) == 12
    res = analyse(x, np.full(4, R), cube(20), pairs)
    assert (res.n_floppy, res.n_rattlers, res.n_floppy_nonrattler) == (9, 0, 9)
    assert res.volume_floppy and res.bulk_ratio < 1e-10
    assert res.z_c == 3.0
    # a far grain without contacts adds 6
    res = analyse(np.r_[x, [[2.0, 2, 2]]], np.full(5, R), cube(20), pairs)
    assert (res.n_floppy, res.n_rattlers, res.n_floppy_nonrattler) == (15, 1, 9)
    assert res.z_c == pytest.approx(12 / 5) and res.z_c_nonrattler == 3.0


def test_chain_of_three_spins_about_its_axis():
    # 18 + 6 = 24 unknowns, 2 x 3 independent rows -> null 18 -> n_floppy 15
    x = np.array([[9.0, 10, 10], [10, 10, 10], [11, 10, 10]])
    pairs = [[0, 1], [1, 2]]
    A = rigidity_matrix(x, np.full(3, R), cube(20), pairs)
    spin = np.zeros((3, 6))
    spin[1, 3] = 1.0                       # middle grain about the chain axis x
    np.testing.assert_allclose(A @ unknowns(spin), 0, atol=1e-14)
    spin[1, 3:] = [0, 1, 0]                # ... but not about y
    assert np.linalg.norm(A @ unknowns(spin)) > 0.5
    assert dense_null(A) == 18
    assert analyse(x, np.full(3, R), cube(20), pairs).n_floppy == 15


def test_sliding_chain_keeps_normal_rows_only():
    # 4 grains, 3 sliding contacts: 30 unknowns - 3 rows -> null 27 -> n_floppy 24
    x = np.array([[8.0, 10, 10], [9, 10, 10], [10, 10, 10], [11, 10, 10]])
    pairs = [[0, 1], [1, 2], [2, 3]]
    A = rigidity_matrix(x, np.full(4, R), cube(20), pairs, [False] * 3)
    assert A.shape == (3, 30)
    res = analyse(x, np.full(4, R), cube(20), pairs, [False] * 3)
    assert res.n_floppy == 24 and dense_null(A) == 27
    # one contact sticking again: 2 more rows
    assert analyse(x, np.full(4, R), cube(20), pairs, [False, True, False]).n_floppy == 22


# --------------------------------------------------------------------------------------------
# periodic networks


def test_periodic_chains_volume_modes():
    # straight chain of 3 spanning x, sticking: 24 unknowns - 9 rows -> n_floppy 12; E_yy
    # (a volume change) is floppy, but an isotropic strain must compress the bonds: K = K_aff
    x, box, pairs = periodic_chain(3)
    res = analyse(x, np.full(3, R), box, pairs)
    assert res.n_floppy == 12 and res.volume_floppy
    assert res.bulk_ratio == pytest.approx(1.0, abs=1e-9)
    # straight chain of 4, sliding: 30 - 4 -> n_floppy 23, still K = K_aff
    x, box, pairs = periodic_chain(4)
    res = analyse(x, np.full(4, R), box, pairs, [False] * 4)
    assert res.n_floppy == 23 and res.volume_floppy
    assert res.bulk_ratio == pytest.approx(1.0, abs=1e-9)
    # a zig-zag folds under isotropic compression: the bulk modulus vanishes
    x, box, pairs = periodic_chain(4, angle=np.pi / 6)
    res = analyse(x, np.full(4, R), box, pairs, [False] * 4)
    assert res.n_floppy == 23 and res.volume_floppy and res.bulk_ratio < 1e-10


def test_simple_cubic_lattice_sticking():
    # 3^3, sticking. Bloch analysis: with a_k = e^{iq_k} - 1 and b_k = R (1 + e^{iq_k}) != 0
    # (n odd), any q != 0 fixes v and w; at q = 0 the rows fix w and all E: only the 3
    # translations are left -> n_floppy 0; by inversion symmetry the affine motion is relaxed.
    x, box, pairs, _ = simple_cubic(3)
    res = analyse(x, np.full(len(x), R), box, pairs)
    assert (res.n_grains, res.n_contacts, res.z_c) == (27, 81, 6.0)
    assert res.n_floppy == 0 and not res.volume_floppy
    assert res.bulk_ratio == pytest.approx(1.0, abs=1e-9)
    # 4^3 is bipartite: for q = (pi, pi, q_z) the spin w_z is free (gears in xy, the contacts
    # along z sit on the spin axis), 4 values of q_z, 3 axis pairs -> 12 floppy modes
    x, box, pairs, g = simple_cubic(4)
    A = rigidity_matrix(x, np.full(len(x), R), box, pairs)
    gear = np.zeros((len(x), 6))
    gear[:, 5] = (-1.0) ** (g[:, 0] + g[:, 1])
    np.testing.assert_allclose(A @ unknowns(gear), 0, atol=1e-13)
    res = analyse(x, np.full(len(x), R), box, pairs)
    assert res.n_floppy == 12 and not res.volume_floppy
    assert res.bulk_ratio == pytest.approx(1.0, abs=1e-9)


def test_simple_cubic_lattice_sliding():
    # frictionless 3^3: 81 free spins + 27 line translations (v_k free where q_k = 0, 9 q's
    # per axis; the 3 uniform translations among them) + 3 free shear rates -> 108
    x, box, pairs, _ = simple_cubic(3)
    st = np.zeros(len(pairs), bool)
    res = analyse(x, np.full(len(x), R), box, pairs, st)
    assert res.n_floppy == 108 and not res.volume_floppy    # shear only: no volume change
    assert res.bulk_ratio == pytest.approx(1.0, abs=1e-9)
    # without the z contacts: spins 81 + v_x, v_y (9 each) + v_z (27) + E_zz + 3 shears
    # = 130 -> 127; the 54 rows have rank 38 (x rows: 18 with q_x != 0 + 1 for E_xx)
    x, box, pairs, _ = simple_cubic(3, axes=(0, 1))
    A = rigidity_matrix(x, np.full(len(x), R), box, pairs, np.zeros(len(pairs), bool))
    assert A.shape[0] == 54 and dense_null(A) == 130
    res = analyse(x, np.full(len(x), R), box, pairs, np.zeros(len(pairs), bool))
    assert res.n_floppy == 127 and res.volume_floppy       # E_zz is free
    assert res.bulk_ratio == pytest.approx(1.0, abs=1e-9)  # but x and y bonds resist E = I


def test_triclinic_cells():
    # nearest images in a cell tilted to the LAMMPS limits, grains also outside the cell:
    # the stretch n.(E r) of each normal spring at E = I is |r|; compare with a brute force
    rng = np.random.default_rng(3)
    lo, tilt = np.array([1.0, -2.0, 0.0]), np.array([1.5, -1.5, 1.5])
    H = np.array([[3.0, tilt[0], tilt[1]], [0, 3.0, tilt[2]], [0, 0, 3.0]])
    xt = lo + rng.uniform(-1, 2, (40, 3)) @ H.T
    pt = np.c_[np.arange(0, 40, 2), np.arange(1, 40, 2)]
    A = rigidity_matrix(xt, np.full(40, R), (lo, lo + 3.0, tilt), pt)
    images = np.array(list(itertools.product(range(-4, 5), repeat=3))) @ H.T
    d = xt[pt[:, 1]] - xt[pt[:, 0]]
    nearest = np.linalg.norm(d[:, None, :] + images[None], axis=2).min(axis=1)
    np.testing.assert_allclose(A[:20] @ unknowns(np.zeros((40, 6)), [1, 1, 1, 0, 0, 0]), nearest,
                               rtol=1e-12)

    x, box, pairs, _ = simple_cubic(3)
    A = rigidity_matrix(x, np.full(27, R), box, pairs)
    # the same lattice of images: a, a + b, a + b + c (tilts beyond LAMMPS' usual half); the
    # tangent directions may be chosen differently, the stiffness matrix A^T A may not
    same = (box[0], box[1], np.array([3.0, 3.0, 3.0]))
    B = rigidity_matrix(x, np.full(27, R), same, pairs)
    np.testing.assert_allclose((B.T @ B).toarray(), (A.T @ A).toarray(), atol=1e-12)
    np.testing.assert_allclose(B[:81].toarray(), A[:81].toarray(), atol=1e-12)
    # an oblique Bravais lattice: grains at H (i, j, k)/3, contacts along a/3, b/3, c/3;
    # inversion symmetry makes the affine compression the relaxed one: K = K_aff
    lo, tilt = np.array([-1.0, 2.0, 0.5]), np.array([0.7, -0.4, 0.3])
    H = np.array([[3.0, tilt[0], tilt[1]], [0, 3.0, tilt[2]], [0, 0, 3.0]])
    _, _, pairs, g = simple_cubic(3)
    xo = lo + g @ H.T / 3 + 0.37 * np.array([3.0, 1.0, 2.0])     # an arbitrary offset
    obox = (lo, lo + 3.0, tilt)
    A = rigidity_matrix(xo, np.full(27, R), obox, pairs)
    # E = I stretches each normal spring at n.r = |r|: the nearest images are a/3, b/3, c/3
    stretch = A[:81] @ unknowns(np.zeros((27, 6)), [1, 1, 1, 0, 0, 0])
    np.testing.assert_allclose(stretch, np.tile(np.linalg.norm(H.T / 3, axis=1), 27),
                               rtol=1e-12)
    res = analyse(xo, np.full(27, R), obox, pairs)
    assert res.n_floppy == dense_null(A) - 3
    assert not res.volume_floppy and res.bulk_ratio == pytest.approx(1.0, abs=1e-9)


def test_counts_do_not_depend_on_orientation():
    # a tetrahedron with two more grains, mixed sticking, rotated about the box centre
    x, pairs = tetrahedron(15.0)
    p2 = x[0] + x[1] - x[2]                      # touches 0 and 1 (a rhombus with 2)
    p3 = p2 + np.array([0.2, 0.9, -0.3]) / np.linalg.norm([0.2, 0.9, -0.3])
    x = np.r_[x, [p2, p3]]
    pairs = np.r_[pairs, [[4, 0], [4, 1], [5, 4]]]
    st = np.array([True] * 6 + [False, True, True])
    ref = analyse(x, np.full(6, R), cube(30), pairs, st)
    for seed in range(3):
        Q = Rotation.random(random_state=seed).as_matrix()
        res = analyse(15.0 + (x - 15.0) @ Q.T, np.full(6, R), cube(30), pairs, st)
        assert (res.n_floppy, res.volume_floppy) == (ref.n_floppy, ref.volume_floppy)
    # a lattice turned by a 90 degree permutation of the axes (z contacts -> x contacts)
    x, box, pairs, _ = simple_cubic(3, axes=(0, 1))
    st = np.zeros(len(pairs), bool)
    ref = analyse(x, np.full(27, R), box, pairs, st)
    res = analyse(x[:, [2, 0, 1]], np.full(27, R), box, pairs, st)
    assert (res.n_floppy, res.volume_floppy) == (ref.n_floppy, ref.volume_floppy) == (127, True)
    assert res.bulk_ratio == pytest.approx(ref.bulk_ratio)


def test_random_network_maxwell_count():
    N = 300
    x, radii, box, pairs, st = random_network(N, seed=0)
    res = analyse(x, radii, box, pairs, st)
    rows = rigidity_matrix(x, radii, box, pairs, st).shape[0]
    assert res.n_contacts == len(pairs) and res.z_c == pytest.approx(2 * len(pairs) / N)
    assert 5 < res.z_c < 6.5
    assert res.n_rattlers == np.sum(np.bincount(pairs.ravel(), minlength=N) == 0) > 0
    assert res.n_floppy >= 6 * N + 6 - rows - 3           # rank <= rows
    assert res.n_floppy_nonrattler == res.n_floppy - 6 * res.n_rattlers
    assert 0 < res.bulk_ratio < 1 and not res.volume_floppy


def test_random_network_counts_and_bulk_agree_with_dense_linear_algebra():
    # N = 120 in a small cell: it happens to have floppy volume changes, yet K > 0 at fixed shape
    N = 120
    x, radii, box, pairs, st = random_network(N, seed=1)
    res = analyse(x, radii, box, pairs, st)
    Ad = rigidity_matrix(x, radii, box, pairs, st).toarray()
    # dense SVD: the zero singular values are well separated from the others here
    _, s, Vt = np.linalg.svd(Ad)
    assert not np.any((s > 1e-10 * s[0]) & (s < 1e-5 * s[0]))
    null = np.r_[Vt[len(s):], Vt[:len(s)][s < 1e-7 * s[0]]]
    assert res.n_floppy == len(null) - 3 and res.rank_gap > 1e3
    # the strain parts of the null vectors: do they contain a volume change (Frobenius)?
    E = null[:, -6:].T * np.array([1, 1, 1, np.sqrt(2), np.sqrt(2), np.sqrt(2)])[:, None]
    U, sv, _ = np.linalg.svd(E, full_matrices=False)
    U = U[:, sv > 1e-8 * sv.max()]
    assert res.volume_floppy == (np.linalg.norm(U.T @ [1, 1, 1, 0, 0, 0]) > 1e-6)
    assert res.volume_floppy
    # K/K_aff by a dense least-squares relaxation of the grains at E = I
    b = Ad[:, -6:] @ [1, 1, 1, 0, 0, 0]
    u = np.linalg.lstsq(Ad[:, :-6], -b, rcond=1e-9)[0]
    relaxed = np.sum((Ad[:, :-6] @ u + b) ** 2) / np.sum(b ** 2)
    assert 0 < res.bulk_ratio < 1 and res.bulk_ratio == pytest.approx(relaxed, rel=1e-6)


# --------------------------------------------------------------------------------------------
# forces, dumps, command line


def test_sticking_from_forces():
    fn = np.array([1.0, 1.0, 1.0, 2.0, 0.0])
    ft = np.array([0.1, 0.3, 0.3 * (1 - 1e-7), 0.5, 0.0])
    np.testing.assert_array_equal(sticking_from_forces(fn, ft, 0.3),
                                  [True, False, False, True, False])
    assert not sticking_from_forces(fn, ft, 0.0).any()          # frictionless: all slide
    assert sticking_from_forces(fn, ft, 0.3, rtol=0)[2]


def write_dumps(tmp_path, x, radii, lo, hi, tilt, ids, rows, names, step=100):
    """An atom dump (two frames) and a dump local (entries `rows`, columns `names`)."""
    xy, xz, yz = tilt
    bounds = [(lo[0] + min(0, xy, xz, xy + xz), hi[0] + max(0, xy, xz, xy + xz), xy),
              (lo[1] + min(0, yz), hi[1] + max(0, yz), xz), (lo[2], hi[2], yz)]
    head = "ITEM: BOX BOUNDS xy xz yz pp pp pp\n" + "".join(
        f"{a:.17g} {b:.17g} {t:.17g}\n" for a, b, t in bounds)
    order = np.random.default_rng(0).permutation(len(x))
    atoms = ""
    for s in (0, step):
        atoms += f"ITEM: TIMESTEP\n{s}\nITEM: NUMBER OF ATOMS\n{len(x)}\n" + head
        atoms += "ITEM: ATOMS id x y z radius\n" + "".join(
            f"{ids[k]} " + " ".join(f"{v:.17g}" for v in (*x[k], radii[k])) + "\n"
            for k in order)
    local = (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ENTRIES\n{len(rows)}\n" + head +
             "ITEM: ENTRIES " + " ".join(names) + "\n" +
             "".join(" ".join(f"{v:.17g}" for v in r) + "\n" for r in rows))
    (tmp_path / "grains").write_text(atoms)
    (tmp_path / "pairs").write_text(local)
    return tmp_path / "grains", tmp_path / "pairs"


def same(a, b):
    """Equal Rigidity results (the box read back from a dump may differ in the last bit)."""
    for k, v in vars(a).items():
        assert v == pytest.approx(vars(b)[k], rel=1e-9) if isinstance(v, float) else v == vars(b)[k]


def test_from_dumps_and_cli(tmp_path, capsys):
    # the oblique lattice of test_triclinic_cells, ids 10 k + 3, a third of the contacts on
    # the Coulomb cone, and bridge-only rows (contact flag 0) that must be skipped
    lo, tilt = np.array([-1.0, 2.0, 0.5]), np.array([0.7, -0.4, 0.3])
    H = np.array([[3.0, tilt[0], tilt[1]], [0, 3.0, tilt[2]], [0, 0, 3.0]])
    _, _, pairs, g = simple_cubic(3)
    x = lo + (g + 0.5) @ H.T / 3
    x += 0.02 * np.random.default_rng(5).uniform(-1, 1, x.shape)   # not quite a lattice
    radii = np.full(27, R)
    ids = 10 * np.arange(27) + 3
    mu = 0.3
    fn = 1.0 + np.arange(len(pairs)) % 5
    ft = np.where(np.arange(len(pairs)) % 3 == 0, mu * fn, 0.5 * mu * fn)
    rows = [[ids[i], ids[j], -1e-3, fn[c], 0.1, ft[c], 1, 1, 0.5, 0.5]
            for c, (i, j) in enumerate(pairs)]
    rows += [[ids[0], ids[13], 0.05, 0, 0.1, 0, 1, 0, 0.5, 0]]   # a distant bridge
    expect = analyse(x, radii, (lo, lo + 3.0, tilt), pairs, ft < mu * fn * (1 - 1e-6))

    names = [f"c_p[{k}]" for k in range(1, 11)]
    atom_dump, pair_dump = write_dumps(tmp_path, x, radii, lo, lo + 3.0, tilt, ids, rows, names)
    same(from_dumps(atom_dump, pair_dump, mu), expect)
    with pytest.raises(ValueError, match="no snapshot"):
        from_dumps(atom_dump, pair_dump, mu, frame=0)
    main([str(atom_dump), str(pair_dump), "--friction", str(mu)])
    line = capsys.readouterr().out
    assert line.count("\n") == 1 and f"floppy {expect.n_floppy} " in line

    # the colname of inputs/assemble.in, and an explicit mapping
    named = ["id_i", "id_j", "gap", "normal_elastic", "capillary", "tangential", "bridge",
             "contact", "bridge_age", "contact_age"]
    atom_dump, pair_dump = write_dumps(tmp_path, x, radii, lo, lo + 3.0, tilt, ids, rows, named)
    same(from_dumps(atom_dump, pair_dump, mu), expect)
    odd = [f"col{k}" for k in range(10)]
    atom_dump, pair_dump = write_dumps(tmp_path, x, radii, lo, lo + 3.0, tilt, ids, rows, odd)
    with pytest.raises(ValueError, match="cannot tell"):
        from_dumps(atom_dump, pair_dump, mu)
    mapping = "id_i=col0,id_j=col1,normal_elastic=col3,tangential=col5,contact=col7"
    main([str(atom_dump), str(pair_dump), "--friction", str(mu), "--columns", mapping])
    assert f"floppy {expect.n_floppy} " in capsys.readouterr().out


def test_module_help():
    out = subprocess.run([sys.executable, "-m", "granular_wet.rigidity", "--help"], cwd=REPO,
                         capture_output=True, text=True, check=True).stdout
    assert "--friction" in out and "pair_dump" in out
