"""The hybrid plant integrator against independent solutions: scipy's Radau on the
non-smooth ODE, and exact matrix-exponential solutions where the friction is (piecewise) linear."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import (
    OMEGA_D,
    Q_DEFAULT,
    TABLE2,
    TABLE3_STAGE1,
    TABLE3_STAGE2,
    TABLE4_T1,
    TABLE4_T2,
    TS,
    make_problem,
    rel_err,
)
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from drillctl.controllers import AdaptiveLQR
from drillctl.plant.chain import reference
from drillctl.plant.friction import STICK, FrictionLaw
from drillctl.plant.integrator import HybridIntegrator
from drillctl.sim.simulate import simulate

T_END = 0.3
N_SAMPLES = int(round(T_END / TS))


def hybrid_run(plant, bodies, laws_at, x0, u_of, noise_of, xd0, vd, substeps, splits=()):
    """Drive HybridIntegrator sample by sample (splitting at ``splits`` inside a sample)."""
    integ = HybridIntegrator(plant, bodies, TS, substeps, Q_DEFAULT)
    st = integ.initial_state(x0, laws_at(0.0))
    X = [st.x.copy()]
    J = 0.0
    for k in range(N_SAMPLES):
        t0, t1 = k * TS, (k + 1) * TS
        cuts = [t0] + [s for s in splits if t0 < s < t1] + [t1]
        for a, b in zip(cuts, cuts[1:]):
            st, dJ = integ.advance(st, a, b, u_of(t0), noise_of(t0), laws_at(a), xd0, vd)
            J += dJ
        X.append(st.x.copy())
    return np.array(X), J, st


def radau_run(plant, bodies, laws_at, x0, u_of, noise_of, xd0, vd, pieces):
    """Reference: solve_ivp(Radau) on ẋ = A x + B u + D (T_F(φ̇_b) + n) with T_F from
    FrictionLaw.torque, and J̇ = εᵀQε as an extra state; restarted at every piece boundary
    (where u, the noise or the law jump). Returns states at the sample times, J and a dense
    record of the friction bodies' speeds."""
    A, B, D = plant.matrices(bodies)
    vel = [plant.velocity_index(b) for b in bodies]
    t_samples = np.arange(N_SAMPLES + 1) * TS
    z = np.concatenate([x0, [0.0]])
    X = np.zeros((N_SAMPLES + 1, len(x0)))
    X[0] = x0
    dense_t, dense_w = [], []
    for a, b in zip(pieces, pieces[1:]):
        u, noise, laws = u_of(a), noise_of(a), laws_at(a)

        def rhs(t, z, u=u, noise=noise, laws=laws):
            x = z[:-1]
            TF = np.array([law.torque(x[i]) for law, i in zip(laws, vel)]) + noise
            e = x - (xd0 + vd * t)
            return np.concatenate([A @ x + B[:, 0] * u + D @ TF, [e @ Q_DEFAULT @ e]])

        inside = (t_samples > a + 1e-12) & (t_samples <= b + 1e-12)
        sol = solve_ivp(rhs, (a, b), z, method="Radau", rtol=1e-10, atol=1e-12, max_step=1e-3,
                        dense_output=True)
        assert sol.success
        X[inside] = sol.sol(t_samples[inside])[:-1].T
        tt = np.linspace(a, b, 4001)
        dense_t.append(tt)
        dense_w.append(sol.sol(tt)[vel].T)
        z = sol.y[:, -1]
    return X, z[-1], np.concatenate(dense_t), np.concatenate(dense_w)


def mode_changes(laws_at, t, w) -> int:
    """Number of band crossings seen on the reference trajectory."""
    count = 0
    for j in range(w.shape[1]):
        modes = np.array([laws_at(s)[j].mode(x) for s, x in zip(t, w[:, j])])
        count += int(np.count_nonzero(np.diff(modes)))
    return count


def assert_close_states(X, X_ref):
    # scipy-style error scaled by atol + rtol·|y|, rtol a little above the reference's own
    scale = 1e-8 + 1e-8 * np.abs(X_ref)
    assert np.max(np.abs(X - X_ref) / scale) < 1.0


def piecewise(values, breaks):
    def f(t):
        for v, b in zip(values, list(breaks) + [np.inf]):
            if t < b - 1e-12:
                return v
        return values[-1]
    return f


def test_single_friction_vs_radau(plant):
    """Table 2 friction from rest: sticks, breaks away, sticks again when the voltage reverses,
    breaks away again."""
    bodies, laws = (3,), (TABLE2,)
    laws_at = lambda t: laws
    ref = reference(plant, OMEGA_D, laws, bodies)
    u_of = piecewise([150.0, -100.0, 120.0], [0.1, 0.2])
    noise_of = lambda t: np.zeros(1)
    x0 = np.zeros(9)
    X_ref, J_ref, tt, ww = radau_run(plant, bodies, laws_at, x0, u_of, noise_of, ref.x0, ref.v,
                                     [0.0, 0.1, 0.2, T_END])
    n_changes = mode_changes(laws_at, tt, ww)
    assert n_changes >= 3                     # stick → slip → stick → slip: the case is non-trivial
    X, J, st = hybrid_run(plant, bodies, laws_at, x0, u_of, noise_of, ref.x0, ref.v, substeps=20)
    assert_close_states(X, X_ref)
    assert J == pytest.approx(J_ref, rel=1e-8)
    assert st.events == n_changes
    assert st.modes == (TABLE2.mode(X_ref[-1, 7]),)


def test_two_frictions_with_noise_vs_radau(plant):
    """Table 4: T1 on body 3, T2 on body 2, piecewise-constant voltage and friction noise."""
    bodies, laws = (3, 2), (TABLE4_T1, TABLE4_T2)
    laws_at = lambda t: laws
    ref = reference(plant, OMEGA_D, laws, bodies)
    rng = np.random.default_rng(11)
    noise_vals = [rng.uniform(-20, 20, 2) for _ in range(3)]
    u_of = piecewise([180.0, -120.0, 150.0], [0.1, 0.2])
    noise_of = piecewise(noise_vals, [0.1, 0.2])
    x0 = np.zeros(9)
    X_ref, J_ref, tt, ww = radau_run(plant, bodies, laws_at, x0, u_of, noise_of, ref.x0, ref.v,
                                     [0.0, 0.1, 0.2, T_END])
    n_changes = mode_changes(laws_at, tt, ww)
    assert n_changes >= 4
    X, J, st = hybrid_run(plant, bodies, laws_at, x0, u_of, noise_of, ref.x0, ref.v, substeps=20)
    assert_close_states(X, X_ref)
    assert J == pytest.approx(J_ref, rel=1e-8)
    assert st.events == n_changes


def test_stage_switch_inside_a_sample_vs_radau(plant):
    """Table 3: the law switches at t = 0.1525 s, in the middle of a sampling interval."""
    bodies = (3,)
    t_sw = 0.1525
    laws_at = lambda t: (TABLE3_STAGE1,) if t < t_sw - 1e-12 else (TABLE3_STAGE2,)
    ref = reference(plant, OMEGA_D, (TABLE3_STAGE1,), bodies)
    u_of = piecewise([200.0, 60.0], [0.1])
    noise_of = lambda t: np.zeros(1)
    x0 = np.zeros(9)
    X_ref, J_ref, tt, ww = radau_run(plant, bodies, laws_at, x0, u_of, noise_of, ref.x0, ref.v,
                                     [0.0, 0.1, t_sw, T_END])
    X, J, st = hybrid_run(plant, bodies, laws_at, x0, u_of, noise_of, ref.x0, ref.v, substeps=20,
                          splits=(t_sw,))
    assert mode_changes(laws_at, tt, ww) >= 1
    assert_close_states(X, X_ref)
    assert J == pytest.approx(J_ref, rel=1e-8)


def exact_linear(A_lin, B, d, x0, u_seq, xd0, vd, Ts):
    """Exact ZOH solution of ẋ = A_lin x + B u + d and of ∫ εᵀQε (Van Loan's block exponential)
    for a state z = [x, u, 1, t]."""
    nx = len(x0)
    nz = nx + 3
    M = np.zeros((nz, nz))
    M[:nx, :nx] = A_lin
    M[:nx, nx] = B[:, 0]
    M[:nx, nx + 1] = d
    M[nx + 2, nx + 1] = 1.0                      # ṫ = 1
    C = np.zeros((nx, nz))
    C[:, :nx] = np.eye(nx)
    C[:, nx + 1] = -xd0
    C[:, nx + 2] = -vd                           # ε = x − (xd0 + vd t)
    W = C.T @ Q_DEFAULT @ C
    VL = np.zeros((2 * nz, 2 * nz))
    VL[:nz, :nz] = -M.T
    VL[:nz, nz:] = W
    VL[nz:, nz:] = M
    E = expm(VL * Ts)
    F12, F22 = E[:nz, nz:], E[nz:, nz:]
    gram = F22.T @ F12                           # ∫_0^Ts e^(Mᵀs) W e^(Ms) ds
    x, J = np.asarray(x0, dtype=float).copy(), 0.0
    X = [x.copy()]
    for k, u in enumerate(u_seq):
        z = np.concatenate([x, [u, 1.0, k * Ts]])
        J += z @ gram @ z
        x = (F22 @ z)[:nx]
        X.append(x.copy())
    return np.array(X), J


@pytest.mark.parametrize("case", ["linear_through_band", "affine_slipping"])
def test_exact_linear_solutions(plant, case):
    """Friction laws that are linear (T_C = T_B = 0: T_F = f_T ω everywhere, band included) or
    affine while slipping (T_C = T_B: T_F = T_C + f_T ω for ω > φ_c): the state must match the
    matrix exponential, and Jx must converge at order 4 (Simpson) to the exact integral."""
    A, B, D = plant.matrices((3,))
    rng = np.random.default_rng(4)
    if case == "linear_through_band":
        law = FrictionLaw(0.0, 0.0, 0.05, 5.0, 1e-4)
        x0 = np.zeros(9)
        u_seq = rng.uniform(0.0, 150.0, N_SAMPLES)
        d = np.zeros(9)
    else:
        law = FrictionLaw(60.0, 60.0, 0.05, 0.001, 1e-4)
        r = reference(plant, OMEGA_D, (law,), (3,))
        x0 = r.x0.copy()
        u_seq = r.u_d + rng.uniform(-20.0, 20.0, N_SAMPLES)
        d = D[:, 0] * law.T_C
    A_lin = A + np.outer(D[:, 0], np.eye(9)[7]) * law.f_T
    ref = reference(plant, OMEGA_D, (law,), (3,))
    X_ex, J_ex = exact_linear(A_lin, B, d, x0, u_seq, ref.x0, ref.v, TS)
    if case == "affine_slipping":
        assert np.all(X_ex[:, 7] > law.phi_c)    # it never re-enters the band
    errs_x, errs_J = [], []
    for sub in (5, 10, 20):
        X, J, st = hybrid_run(plant, (3,), lambda t: (law,), x0, lambda t: u_seq[int(round(t / TS))],
                              lambda t: np.zeros(1), ref.x0, ref.v, substeps=sub)
        errs_x.append(rel_err(X, X_ex))
        errs_J.append(abs(J - J_ex) / J_ex)
        if case == "linear_through_band":
            assert st.events == 1                  # leaves the band once, from rest
        else:
            assert st.events == 0
    assert errs_x[-1] < 1e-12
    ratios = np.array(errs_J[:-1]) / np.array(errs_J[1:])
    assert np.all((ratios > 12.0) & (ratios < 20.0)), ratios     # h⁴: halving h divides by 16
    assert errs_J[-1] < 1e-7


def test_sticking_is_exact_linear(plant):
    """With a voltage too small to break the Table 2 friction loose, body 3 stays in the band,
    where T_F = c_s ω: the solution is the exponential of A + c_s D e_ωᵀ."""
    A, B, D = plant.matrices((3,))
    law = TABLE2
    A_stick = A + np.outer(D[:, 0], np.eye(9)[7]) * law.stick_slope
    u_seq = np.full(N_SAMPLES, 8.0)
    ref = reference(plant, OMEGA_D, (law,), (3,))
    # (Van Loan's cost block would overflow here: −Aᵀ has eigenvalues ≈ +c_s/I_3; states only.)
    Phi = expm(np.block([[A_stick, B], [np.zeros((1, 10))]]) * TS)
    X_ex = [np.zeros(9)]
    for u in u_seq:
        X_ex.append(Phi[:9] @ np.concatenate([X_ex[-1], [u]]))
    X_ex = np.array(X_ex)
    X, J, st = hybrid_run(plant, (3,), lambda t: (law,), np.zeros(9), lambda t: 8.0,
                          lambda t: np.zeros(1), ref.x0, ref.v, substeps=5)
    assert st.events == 0 and st.modes == (STICK,)
    assert np.all(np.abs(X_ex[:, 7]) < law.phi_c)
    assert rel_err(X, X_ex) < 1e-12


def test_advance_edge_cases(plant):
    integ = HybridIntegrator(plant, (3,), TS, 5, Q_DEFAULT)
    st = integ.initial_state(np.zeros(9), (TABLE2,))
    same, J = integ.advance(st, 0.1, 0.1, 10.0, np.zeros(1), (TABLE2,), np.zeros(9), np.zeros(9))
    assert same is st and J == 0.0
    with pytest.raises(ValueError):
        HybridIntegrator(plant, (3,), TS, 0, Q_DEFAULT)


def test_closed_loop_substep_convergence(single_friction_traces):
    """8 s single-friction closed loop: substeps = 5 and 40 give the same Jx (1e-4 relative)."""
    coarse = single_friction_traces["adaptive"]
    fine = simulate(make_problem("single_friction", 8.0, substeps=40), AdaptiveLQR("adaptive"))
    assert coarse.status == fine.status == "ok"
    assert abs(coarse.Jx[-1] - fine.Jx[-1]) / fine.Jx[-1] < 1e-4
    assert np.max(np.abs(coarse.eps - fine.eps)) < 1e-3 * np.max(np.abs(fine.eps))


def test_grazing_event_is_taken_at_the_node(plant):
    """When the cached propagator flags a node that the recomputed exponential puts inside the
    mode (a ~1 ulp disagreement), _locate takes the crossing at the node instead of failing."""
    integ = HybridIntegrator(plant, (3,), TS, 5, Q_DEFAULT)
    x = np.zeros(9)
    x[7] = 10.0                                     # slipping forwards, far from the band
    coeffs = np.concatenate([[60.0], [TABLE2.slip_branch(10.0, 1)], [0.0, 0.0], [0.0, 0.0]])
    tau, j, new_mode = integ._locate(x, integ.h, (1,), (TABLE2,), coeffs, 1.0)
    assert (tau, j, new_mode) == (integ.h, 0, STICK)


@pytest.mark.parametrize("asked, applied", [(1e4, 200.0), (-1e4, -200.0), (-150.0, -150.0)])
def test_the_loop_clips_the_voltage_both_ways(asked, applied):
    """ClosedLoop.advance holds u clipped to ±u_max = ±200 V (Table 1); the energy (45) of the
    interval is then u²/R_DC · Ts with the applied u."""
    from drillctl.plant.chain import Plant
    from drillctl.plant.friction import FrictionSchedule
    from drillctl.sim.simulate import ClosedLoop, Problem

    p = Plant()
    problem = Problem(p, (FrictionSchedule.constant(3, FrictionLaw(60.0, 190.0, 0.05, 0.001, 1e-4)),),
                      omega_d=10.0, Ts=0.005, duration=0.02, Q=np.eye(9), R=1.0)
    loop = ClosedLoop(problem)
    loop.reset()
    loop.advance(asked)
    assert loop.u == applied
    assert loop.Eu == pytest.approx(applied ** 2 / p.R_DC * 0.005, rel=1e-12)
