"""Plant matrices (4)-(9), the operating point (13)-(15), (50) and the ZOH model (21)-(22)."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import OMEGA_D, TABLE2, TABLE4_T1, TABLE4_T2, TS
from scipy.signal import cont2discrete

from drillctl.plant.chain import Plant, discretise, reference


def random_plant(rng: np.random.Generator, n_bodies: int) -> Plant:
    return Plant(inertias=tuple(rng.uniform(0.05, 2.0, n_bodies)),
                 stiffness=tuple(rng.uniform(50.0, 800.0, n_bodies - 1)),
                 damping=tuple(rng.uniform(0.1, 5.0, n_bodies - 1)),
                 R_DC=rng.uniform(0.2, 1.0), L=rng.uniform(1e-3, 2e-2), K_e=rng.uniform(1.0, 8.0))


def test_matrices_structure(plant):
    A, B, D = plant.matrices((3,))
    I = np.array(plant.inertias)
    k, c = plant.stiffness, plant.damping
    assert A.shape == (9, 9) and B.shape == (9, 1) and D.shape == (9, 1)
    # (2) written out for body 1: I1 φ̈1 = k1(φ0 − φ1) − k2(φ1 − φ2) + c1(φ̇0 − φ̇1) − c2(φ̇1 − φ̇2)
    row = A[5]
    np.testing.assert_allclose(row[:4], [k[0] / I[1], -(k[0] + k[1]) / I[1], k[1] / I[1], 0.0], rtol=1e-15)
    np.testing.assert_allclose(row[4:8], [c[0] / I[1], -(c[0] + c[1]) / I[1], c[1] / I[1], 0.0], rtol=1e-15)
    assert row[8] == 0.0
    # body 0 is driven by T_D, (7) M⁻¹F_DC
    assert A[4, 8] == pytest.approx(1.0 / I[0], rel=1e-15)
    # (3)
    assert A[8, 4] == pytest.approx(-plant.K_e ** 2 / plant.L, rel=1e-15)
    assert A[8, 8] == pytest.approx(-plant.R_DC / plant.L, rel=1e-15)
    np.testing.assert_array_equal(A[:4, 4:8], np.eye(4))
    # (8), (9)
    expect_B = np.zeros(9)
    expect_B[8] = plant.K_e / plant.L
    expect_D = np.zeros(9)
    expect_D[7] = -1.0 / I[3]
    np.testing.assert_allclose(B[:, 0], expect_B, rtol=1e-15)
    np.testing.assert_allclose(D[:, 0], expect_D, rtol=1e-15)
    # (49): one column per friction body
    _, _, D2 = plant.matrices((3, 2))
    np.testing.assert_allclose(D2[:, 1], np.eye(9)[6] * (-1.0 / I[2]), rtol=1e-15)


@pytest.mark.parametrize("n_bodies", [2, 4, 6])
def test_rigid_mode(n_bodies):
    rng = np.random.default_rng(10 + n_bodies)
    p = random_plant(rng, n_bodies)
    M, C, K = p.chain_matrices()
    ones = np.ones(n_bodies)
    np.testing.assert_allclose(K @ ones, 0.0, atol=1e-12)      # springs do not resist a rigid rotation
    np.testing.assert_allclose(C @ ones, 0.0, atol=1e-12)
    np.testing.assert_allclose(K, K.T)
    np.testing.assert_allclose(C, C.T)
    assert np.all(np.linalg.eigvalsh(K)[1:] > 0)                # only one rigid mode
    A, _, _ = p.matrices((n_bodies - 1,))
    x_rigid = np.concatenate([ones, np.zeros(n_bodies + 1)])
    np.testing.assert_allclose(A @ x_rigid, 0.0, atol=1e-12)
    ev = np.linalg.eigvals(A)
    scale = np.abs(ev).max()
    assert np.sum(np.abs(ev) < 1e-9 * scale) == 1               # exactly one zero eigenvalue
    assert np.linalg.matrix_rank(A) == A.shape[0] - 1
    assert np.all(ev.real < 1e-9 * scale)                       # the rest is damped


def test_reference_single_friction_closed_form_15():
    """(15) with the corrected last term, unequal stiffnesses."""
    rng = np.random.default_rng(20)
    for _ in range(5):
        k1, k2, k3 = rng.uniform(50.0, 800.0, 3)
        p = Plant(stiffness=(k1, k2, k3), damping=tuple(rng.uniform(0.1, 5.0, 3)))
        omega_d = rng.uniform(1.0, 20.0)
        T = TABLE2.torque(omega_d)
        ref = reference(p, omega_d, (TABLE2,), (3,))
        xi = np.array([0.0, -T / k1, -T * (k1 + k2) / (k1 * k2),
                       -T * (k1 * k2 + k2 * k3 + k3 * k1) / (k1 * k2 * k3)])
        np.testing.assert_allclose(ref.xi, xi, rtol=1e-12)
        x0 = np.concatenate([xi, np.full(4, omega_d), [T]])          # (14) T_D^d = T_F(ω_d)
        np.testing.assert_allclose(ref.x0, x0, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(ref.v, np.concatenate([np.full(4, omega_d), np.zeros(5)]), atol=0)
        assert ref.u_d == pytest.approx((p.R_DC * T + p.K_e ** 2 * omega_d) / p.K_e, rel=1e-12)  # (14)
        np.testing.assert_allclose(ref.friction_d, [T], rtol=1e-15)
        np.testing.assert_allclose(ref.at(0.7), x0 + 0.7 * ref.v, rtol=1e-12)


def test_reference_two_frictions_closed_form_50():
    """(50): T1 on body 3, T2 on body 2."""
    rng = np.random.default_rng(21)
    for _ in range(5):
        k1, k2, k3 = rng.uniform(50.0, 800.0, 3)
        p = Plant(stiffness=(k1, k2, k3), damping=tuple(rng.uniform(0.1, 5.0, 3)))
        T1, T2 = TABLE4_T1.torque(OMEGA_D), TABLE4_T2.torque(OMEGA_D)
        ref = reference(p, OMEGA_D, (TABLE4_T1, TABLE4_T2), (3, 2))
        xi = np.array([0.0,
                       -(T1 + T2) / k1,
                       -(T1 + T2) * (k1 + k2) / (k1 * k2),
                       -T1 * (k1 * k2 + k2 * k3 + k3 * k1) / (k1 * k2 * k3) - T2 * (k1 + k2) / (k1 * k2)])
        np.testing.assert_allclose(ref.xi, xi, rtol=1e-12)
        assert ref.x0[8] == pytest.approx(T1 + T2, rel=1e-12)       # the motor carries both frictions
        assert ref.u_d == pytest.approx((p.R_DC * (T1 + T2) + p.K_e ** 2 * OMEGA_D) / p.K_e, rel=1e-12)


def test_reference_six_bodies_satisfies_13():
    rng = np.random.default_rng(22)
    p = random_plant(rng, 6)
    bodies = (5, 2, 3)
    laws = (TABLE2, TABLE4_T1, TABLE4_T2)
    omega_d = 7.5
    ref = reference(p, omega_d, laws, bodies)
    A, B, D = p.matrices(bodies)
    TF = np.array([law.torque(omega_d) for law in laws])
    # (13): ẋ_d = A x_d(0) + B u_d + D T_F(ω_d), and ẋ_d = [ω_d·1, 0, 0]
    lhs = A @ ref.x0 + B[:, 0] * ref.u_d + D @ TF
    np.testing.assert_allclose(lhs, ref.v, atol=1e-9 * np.abs(A).max())
    np.testing.assert_array_equal(ref.v, np.concatenate([np.full(6, omega_d), np.zeros(7)]))
    # and the statics by hand: spring j carries the frictions of every body at or beyond j
    xi = np.zeros(6)
    for j in range(1, 6):
        carried = sum(T for T, b in zip(TF, bodies) if b >= j)
        xi[j] = xi[j - 1] - carried / p.stiffness[j - 1]
    np.testing.assert_allclose(ref.xi, xi, rtol=1e-11)
    assert ref.x0[12] == pytest.approx(TF.sum(), rel=1e-12)


def test_reference_rejects_body_outside_chain(plant):
    with pytest.raises(ValueError):
        reference(plant, OMEGA_D, (TABLE2,), (4,))


@pytest.mark.parametrize("bodies", [(3,), (3, 2)])
def test_discretise_matches_cont2discrete(plant, bodies):
    A, B, D = plant.matrices(bodies)
    disc = discretise(A, B, D, TS)
    BD = np.hstack([B, D])
    Ad, Bd, *_ = cont2discrete((A, BD, np.eye(A.shape[0]), np.zeros(BD.shape)), TS, method="zoh")
    np.testing.assert_allclose(disc.A_d, Ad, rtol=1e-10, atol=1e-13 * np.abs(Ad).max())
    np.testing.assert_allclose(np.hstack([disc.B_d, disc.D_d]), Bd, rtol=1e-10, atol=1e-13 * np.abs(Bd).max())
    assert disc.Ts == TS


def test_discretise_semigroup(plant):
    """ZOH over 2Ts equals two ZOH steps over Ts (A_d(2Ts) = A_d², B_d(2Ts) = (A_d + I) B_d)."""
    A, B, D = plant.matrices((3,))
    d1, d2 = discretise(A, B, D, TS), discretise(A, B, D, 2 * TS)
    np.testing.assert_allclose(d2.A_d, d1.A_d @ d1.A_d, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(d2.B_d, (d1.A_d + np.eye(9)) @ d1.B_d, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(d2.D_d, (d1.A_d + np.eye(9)) @ d1.D_d, rtol=1e-10, atol=1e-14)


@pytest.mark.parametrize("kw", [dict(inertias=(1.0,), stiffness=(), damping=()),
                                dict(stiffness=(200.0, 200.0)),
                                dict(inertias=(1.0, -1.0, 1.0, 1.0)),
                                dict(stiffness=(200.0, 0.0, 200.0)),
                                dict(damping=(1.0, -1.0, 1.0)),
                                dict(R_DC=0.0), dict(L=-1.0), dict(u_max=0.0)])
def test_plant_validation(kw):
    with pytest.raises(ValueError):
        Plant(**kw)


def test_a_torque_drive_follows_its_command_with_its_lag():
    """drive_lag = 0.02 s: the T_D row is Ṫ_D = (u − T_D) / 0.02 s = 50 u − 50 T_D, with no
    back-emf; so at the operating point T_D = u_d = T_F(ω_d), the friction the motor carries."""
    p = Plant(drive_lag=0.02)
    A, B, _ = p.matrices((3,))
    expect = np.zeros(9)
    expect[8] = -50.0
    np.testing.assert_allclose(A[8], expect, rtol=1e-12)
    np.testing.assert_allclose(B[:, 0], 50.0 * np.eye(9)[8], rtol=1e-12)
    ref = reference(p, OMEGA_D, (TABLE2,), (3,))
    T_F = TABLE2.torque(OMEGA_D)
    assert ref.u_d == pytest.approx(T_F, rel=1e-12) and ref.x0[8] == pytest.approx(T_F, rel=1e-12)
