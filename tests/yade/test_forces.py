"""densus_yade's forces on plain arrays (no YADE): drag against SPEC §3.1 in YADE's frame, the
all-pairs lubrication (densus cell list, sheared periodic box) against a brute-force sum over
Lees-Edwards images of SPEC §3.2 written out in reference.py, and input errors."""
import math

import numpy as np
import pytest

import reference as ref
import densus_yade as dy


def test_drag_shear_is_relative_to_yade_field():
    rng = np.random.default_rng(1)
    n = 20
    x = rng.uniform(-30, 30, (n, 3))  # unwrapped, as YADE keeps them
    v, w = rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
    a = rng.choice([1.0, 1.4], n)
    s = dy.Spheres(np.arange(n), a, -np.ones(n, np.int64), x, v, w)
    cell = dy.Cell(True, (10.0, 12.0, 10.0), le_offset=3.0, shear_rate=0.04)
    r = dy.StokesDrag("shear", eta=0.8).compute(s, cell)
    U = np.zeros((n, 3))
    U[:, 0] = 0.04 * x[:, 1]  # YADE: U = velGrad . r
    Om = np.array([0, 0, -0.02])
    np.testing.assert_allclose(r["force"], 6 * math.pi * 0.8 * a[:, None] * (U - v), rtol=1e-13,
                               atol=1e-13)
    np.testing.assert_allclose(r["torque"], 8 * math.pi * 0.8 * a[:, None] ** 3 * (Om - w),
                               rtol=1e-13, atol=1e-13)


def test_drag_sinusoidal_needs_fixed_cell():
    s = dy.Spheres(np.arange(1), np.ones(1), -np.ones(1, np.int64), np.ones((1, 3)),
                   np.zeros((1, 3)), np.zeros((1, 3)))
    with pytest.raises(ValueError, match="sheared"):
        dy.StokesDrag("sinusoidal", kappa=0.1).compute(s, dy.Cell(True, (5, 5, 5), 0, 0.1))
    r = dy.StokesDrag("sinusoidal", kappa=0.1).compute(s, dy.Cell(True, (5, 5, 5)))
    assert r["force"][0, 0] == pytest.approx(6 * math.pi * 0.1 * math.sin(2 * math.pi / 5))


def brute_force(x, v, w, a, group, L, offset, le_vel, log_term):
    n = len(a)
    F, T = np.zeros((n, 3)), np.zeros((n, 3))
    for i in range(n):
        for j in range(i + 1, n):
            if group[i] >= 0 and group[i] == group[j]:
                continue
            best = None
            for ky in (-2, -1, 0, 1, 2):
                for kx in range(-6, 7):
                    for kz in (-1, 0, 1):
                        xj = x[j] + np.array([kx * L[0] + ky * offset, ky * L[1], kz * L[2]])
                        d = np.linalg.norm(xj - x[i])
                        if best is None or d < best[0]:
                            best = (d, xj, v[j] + np.array([ky * le_vel, 0, 0]))
            f, ti, tj = ref.lubrication(x[i], best[1], v[i], best[2], w[i], w[j], a[i], a[j],
                                        log_term=log_term)
            F[i] += f
            F[j] -= f
            T[i] += ti
            T[j] += tj
    return F, T


@pytest.mark.parametrize("log_term", [True, False])
def test_all_pairs_match_brute_force_across_sheared_boundary(log_term):
    rng = np.random.default_rng(7)
    L = np.array([7.0, 8.0, 6.5])
    n = 40
    a = rng.choice([0.5, 0.7], n)
    x = rng.uniform(0, 1, (n, 3)) * L
    x += rng.integers(-1, 2, (n, 1)) * np.array([L[0], 0, 0])  # unwrapped in x
    v, w = rng.normal(size=(n, 3)) * 0.1, rng.normal(size=(n, 3)) * 0.1
    group = -np.ones(n, np.int64)
    group[:3] = 100  # a clump of three: never paired
    offset, rate = 2.9, 0.05
    s = dy.Spheres(np.arange(n), a, group, x, v, w)
    lub = dy.Lubrication(log_term=log_term)
    r = lub.compute(s, dy.Cell(True, tuple(L), le_offset=offset, shear_rate=rate))
    F, T = brute_force(x, v, w, a, group, L, offset, rate * L[1], log_term)
    assert r["pairs"] > 5
    np.testing.assert_allclose(r["force"], F, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(r["torque"], T, rtol=1e-10, atol=1e-12)
    # A second call reuses the neighbour list (skin) and still agrees.
    x2 = x + rng.normal(size=(n, 3)) * 0.01
    r2 = lub.compute(dy.Spheres(np.arange(n), a, group, x2, v, w),
                     dy.Cell(True, tuple(L), le_offset=offset + 0.01, shear_rate=rate))
    F2, _ = brute_force(x2, v, w, a, group, L, offset + 0.01, rate * L[1], log_term)
    np.testing.assert_allclose(r2["force"], F2, rtol=1e-10, atol=1e-12)


def test_open_domain_pair():
    x = np.array([[0.0, 0.0, 0.0], [2.05, 0.0, 0.0]])
    v = np.array([[0.1, 0, 0], [-0.1, 0, 0]])
    s = dy.Spheres(np.arange(2), np.ones(2), -np.ones(2, np.int64), x, v, np.zeros((2, 3)))
    r = dy.Lubrication(log_term=False).compute(s, dy.Cell(False, (0, 0, 0)))
    f, _, _ = ref.lubrication(x[0], x[1], v[0], v[1], [0, 0, 0], [0, 0, 0], 1.0, 1.0,
                              log_term=False)
    np.testing.assert_allclose(r["force"][0], f, rtol=1e-12)


def test_bad_input_names_parameter():
    with pytest.raises(ValueError, match="h_c"):
        dy.Lubrication(h_c=-1)
    with pytest.raises(ValueError, match="flow"):
        dy.Lubrication(ambient_strain=True, flow="couette")
    with pytest.raises(ValueError, match="flow"):
        dy.StokesDrag("couette")
    with pytest.raises(ValueError, match="eta"):
        dy.StokesDrag("shear", eta=0)


def test_ambient_strain_squeeze_relative_to_the_imposed_strain():
    """SPEC §3.2 variant: v_n -> v_n - h n.E.n, simple shear n.E.n = gammadot n_x n_y. A pair
    that moves affinely with the shear (v_j - v_i = gammadot dy x^) feels a squeeze
    proportional to (1 - h/r)-ish: exactly zeta (v_n - h gammadot n_x n_y)."""
    g, ai, aj = 0.04, 1.0, 1.4
    n = np.array([0.6, 0.8, 0.0])
    h = 0.05
    xi = np.array([3.0, 3.0, 3.0])
    xj = xi + (ai + aj + h) * n
    v = np.zeros((2, 3))
    v[:, 0] = g * np.array([xi[1], xj[1]])  # affine: U = gammadot y
    s = dy.Spheres(np.arange(2), np.array([ai, aj]), -np.ones(2, np.int64), np.array([xi, xj]),
                   v, np.zeros((2, 3)))
    cell = dy.Cell(True, (20.0, 20.0, 20.0), shear_rate=g)
    plain = dy.Lubrication(log_term=False).compute(s, cell)["force"][0]
    amb = dy.Lubrication(log_term=False, ambient_strain=True).compute(s, cell)["force"][0]
    zeta = 6 * math.pi * (ai * aj / (ai + aj)) ** 2 / h
    vn = g * (xj[1] - xi[1]) * n[0]
    np.testing.assert_allclose(plain, zeta * vn * n, rtol=1e-12)
    np.testing.assert_allclose(amb, zeta * (vn - h * g * n[0] * n[1]) * n, rtol=1e-12)
