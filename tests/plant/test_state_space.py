"""The plant as a labelled state-space model, checked against python-control (an implementation
other than ours): its ZOH sampling gives our discretisation (22), its dlqr our LQR gain, its
dlqe our Kalman gain; the labels and shapes survive the trip into control.ss."""
from __future__ import annotations

import numpy as np
import pytest

from drillctl.api import to_control
from drillctl.control.contract import Design
from drillctl.control.lqr import dlqr
from drillctl.controllers import LQG
from drillctl.plant.chain import Plant, discretise

control = pytest.importorskip("control")

Q = np.diag([1.0] * 8 + [0.0])
R = 1e-4
TS = 0.005


def rel(a, b) -> float:
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max())


@pytest.mark.parametrize("bodies", [(3,), (3, 2)])
def test_control_sample_zoh_equals_discretise(bodies):
    """control.ss(...).sample(Ts, 'zoh'): A_D and [B_D D_D] of (22) to 1e-12 relative."""
    plant = Plant()
    A, B, D = plant.matrices(bodies)
    disc = discretise(A, B, D, TS)
    sysd = to_control(plant.ss(bodies)).sample(TS, method="zoh")
    assert sysd.dt == TS
    assert rel(sysd.A, disc.A_d) < 1e-12
    assert rel(sysd.B, np.hstack([disc.B_d, disc.D_d])) < 1e-12
    assert rel(sysd.B[:, 1:], disc.D_d) < 1e-12          # the friction columns alone (they are small)
    np.testing.assert_array_equal(sysd.C, np.eye(plant.n_states))
    np.testing.assert_array_equal(sysd.D, 0.0)


def test_the_state_space_is_the_paper_model():
    """B = [B D] of (8), (9), C = I, D = 0, and the read-only copies do not alias the cache."""
    plant = Plant()
    sys = plant.ss((3, 2))
    A, B, D = plant.matrices((3, 2))
    np.testing.assert_array_equal(sys.A, A)
    np.testing.assert_array_equal(sys.B, np.hstack([B, D]))
    assert sys.B[8, 0] == plant.K_e / plant.L and sys.B[7, 1] == -1.0 / plant.inertias[3]
    assert sys.B[6, 2] == -1.0 / plant.inertias[2]
    np.testing.assert_array_equal(sys.C, np.eye(9))
    np.testing.assert_array_equal(sys.D, np.zeros((9, 3)))
    with pytest.raises(ValueError):
        sys.A[0, 0] = 1.0


def test_control_dlqr_equals_our_gain():
    plant = Plant()
    disc = discretise(*plant.matrices((3,)), TS)
    K_ours, P_ours = dlqr(disc.A_d, disc.B_d, Q, R)
    K, S, E = control.dlqr(disc.A_d, disc.B_d, Q, np.array([[R]]))
    assert K.shape == K_ours.shape == (1, 9)
    assert rel(K_ours, K) < 1e-12
    assert rel(P_ours, S) < 1e-12


@pytest.mark.parametrize("reading", ["printed", "textbook"])
def test_control_dlqe_is_the_lqg_gain_in_predictor_form(reading):
    """python-control's L (x̂⁺ = A x̂ + B u + L(y − C x̂)) is A_d times ours (the filter form of
    Algorithm 3), for both readings of (43); and the LQG's K is control.dlqr's."""
    plant = Plant()
    disc = discretise(*plant.matrices((3,)), TS)
    c = LQG("lqg", reading=reading)
    c.reset(Design(disc=disc, Q=Q, R=R, u_max=plant.u_max, plant=plant))
    if reading == "printed":
        L, _, _ = control.dlqe(disc.A_d, np.eye(9), c.C, c.W * np.eye(9), c.V * np.eye(9))
    else:
        L, _, _ = control.dlqe(disc.A_d, disc.D_d, c.C, c.V * np.eye(1), c.W * np.eye(9))
    assert rel(disc.A_d @ c.L, L) < 1e-8
    assert rel(c.K, control.dlqr(disc.A_d, disc.B_d, Q, np.array([[R]]))[0]) < 1e-9


def test_labels_round_trip():
    plant = Plant(inertias=(0.1, 0.2, 0.3), stiffness=(100.0, 100.0), damping=(1.0, 1.0))
    sys = plant.ss(friction_bodies=(2, 1))
    ctl = to_control(sys)
    assert tuple(ctl.state_labels) == sys.states == ("phi0", "phi1", "phi2", "dphi0", "dphi1", "dphi2", "T_D")
    assert tuple(ctl.input_labels) == sys.inputs == ("u", "T_F2", "T_F1")
    assert tuple(ctl.output_labels) == sys.outputs == sys.states
    sysd = ctl.sample(TS, method="zoh")
    assert tuple(sysd.input_labels) == sys.inputs and tuple(sysd.state_labels) == sys.states
    # a label names the column it labels: T_F2 drives φ̇2, u drives T_D
    j = sys.inputs.index("T_F2")
    assert sys.B[sys.states.index("dphi2"), j] == -1.0 / 0.3
    assert sys.B[sys.states.index("T_D"), sys.inputs.index("u")] == plant.K_e / plant.L


def test_a_state_space_checks_its_shapes():
    from drillctl.plant.chain import StateSpace

    with pytest.raises(ValueError, match="B has shape"):
        StateSpace(A=np.eye(2), B=np.ones((2, 2)), C=np.eye(2), D=np.zeros((2, 1)),
                   states=("a", "b"), inputs=("u",), outputs=("a", "b"))
