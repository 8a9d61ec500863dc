"""The industry controllers tuned for the string they act on (issue #36, item 3): each rule against a
closed form (the pipe's impedance ζ = J √(G ρ), the first mode of the clamped-top string)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from drillctl.controllers.industry import (
    SOFT_SPEED_CORNER,
    PISpeed,
    TorqueFeedback,
    clamped_top_frequency,
    rule_gains,
    stick_slip_frequency,
    string_data,
)
from drillctl.plant.distributed import DistributedString, Drive, FieldString, Section

ROOT = Path(__file__).resolve().parents[2]
PIPE = Section(length=2000.0, od=0.127, id=0.1086, G=77e9, rho=7850.0)        # 5" drill pipe


def test_impedance_is_the_polar_moment_times_root_G_rho():
    J = math.pi * (0.127 ** 4 - 0.1086 ** 4) / 32.0
    assert PIPE.impedance == pytest.approx(J * math.sqrt(77e9 * 7850.0), rel=1e-12)
    assert PIPE.impedance == pytest.approx(292.0, abs=1.0)         # the notes' 5" pipe, about 290 N m s/rad


@pytest.mark.parametrize("ratio", [0.5, 2.0, 10.0])
def test_clamped_top_first_mode_solves_beta_tan_beta(ratio):
    # one uniform pipe, the top clamped, a bit inertia I_b at the bottom: β tan β = I_pipe / I_b, ω = β c / L
    I_pipe = PIPE.rho * PIPE.J * PIPE.length
    I_b = I_pipe / ratio
    beta = brentq(lambda b: b * math.tan(b) - ratio, 1e-9, math.pi / 2 - 1e-12)
    assert clamped_top_frequency((PIPE,), I_b) == pytest.approx(beta * PIPE.c / PIPE.length, rel=1e-9)


def test_clamped_top_first_mode_without_a_bit_is_the_quarter_wave():
    assert clamped_top_frequency((PIPE,)) == pytest.approx(math.pi * PIPE.c / (2 * PIPE.length), rel=1e-10)


def test_clamped_top_first_mode_of_the_field_string_is_the_fine_chain_s():
    # the field case's five sections and bit: the transfer-matrix root against the 2000-cell chain with its
    # top node held (an independent numerical path: the lumped eigenproblem), to the chain's O(dx^2)
    from drillctl.scenario.load import load_scenario

    fs = load_scenario(ROOT / "scenarios" / "field_well_b.yaml").plant.field()
    st = fs.string
    from scipy.linalg import eigh_tridiagonal

    ch = DistributedString(st.sections, st.top_inertia, cells=4000, bit_inertia=st.bit_inertia).chain()
    I, k = ch["inertia"][1:], ch["stiffness"]              # node 0 held: K of nodes 1..N, tridiagonal
    diag = k.copy()
    diag[:-1] += k[1:]
    s = 1.0 / np.sqrt(I)
    w2 = eigh_tridiagonal(diag * s * s, -k[1:] * s[:-1] * s[1:], eigvals_only=True, select="i", select_range=(0, 0))
    assert clamped_top_frequency(st.sections, st.bit_inertia) == pytest.approx(math.sqrt(w2[0]), rel=1e-5)
    # and the lumped chain's own rule (stick_slip_frequency) on a chain of 200 cells, to its O(dx^2)
    coarse = FieldString(DistributedString(st.sections, st.top_inertia, cells=200, bit_inertia=st.bit_inertia),
                         Drive.torque(lag=0.005, u_max=6e4), model_elements=len(st.sections)).chain_plant()
    assert stick_slip_frequency(coarse) == pytest.approx(math.sqrt(w2[0]), rel=1e-3)


class _Design:
    """The fields a rule reads."""

    def __init__(self, field=None, plant=None):
        self.field, self.plant = field, plant


def _field_design():
    from drillctl.scenario.load import load_scenario

    fs = load_scenario(ROOT / "scenarios" / "field_well_b.yaml").plant.field()
    return _Design(field=fs, plant=fs.model_plant()), fs


def test_rules_tune_on_the_string_impedance_and_first_mode():
    design, fs = _field_design()
    st = fs.string
    zeta, omega_s, J_td = string_data(design)
    assert zeta == pytest.approx(st.sections[0].impedance, rel=1e-12)              # the drill pipe's
    assert omega_s == pytest.approx(clamped_top_frequency(st.sections, st.bit_inertia), rel=1e-12)
    assert J_td == st.top_inertia
    # soft torque: the top drive's impedance Kp + i(ω J_td − Ki/ω) is ζ, purely resistive, at ω_s
    kp, ki = rule_gains("soft_torque", design)
    Z = kp + 1j * (omega_s * J_td - ki / omega_s)
    assert abs(Z - zeta) < 1e-9 * zeta
    # soft speed: Kp = ζ, the integral corner Ki/Kp below the first mode
    kp, ki = rule_gains("soft_speed", design)
    assert kp == pytest.approx(zeta) and ki / kp == pytest.approx(SOFT_SPEED_CORNER * omega_s) and ki / kp < omega_s


def test_z_torque_matches_the_impedance_fully_and_lab_tunings_stay():
    tf = TorqueFeedback("z", tf_rule="z_torque")
    assert tf.alpha == 1.0                                   # Dwars (2015): the top an endless pipe
    assert TorqueFeedback("t").alpha == 0.25                 # the lab's (Simulator4nDOF's) default
    with pytest.raises(ValueError, match="rule"):
        PISpeed("p", rule="stiff")


def test_controllers_take_the_rule_gains_on_reset():
    from drillctl.plant.chain import discretise

    design, fs = _field_design()
    A, B, D = design.plant.matrices((design.plant.n_bodies - 1,))
    from drillctl.control.contract import Design

    real = Design(discretise(A, B, D, 0.01), np.eye(A.shape[0]), 1e-8, 6e4, plant=design.plant, field=fs)
    for rule in ("soft_speed", "soft_torque"):
        c = PISpeed("p", rule=rule)
        c.reset(real)
        assert (c.Kp, c.Ki) == pytest.approx(rule_gains(rule, design))
    z = TorqueFeedback("z", tf_rule="z_torque")
    z.reset(real)
    assert z.zeta == pytest.approx(fs.string.sections[0].impedance)


# -- each industry controller removes stick-slip on a case its source says it should (issue #36, item 3) --------
#
# The sources' claim is about the string's first mode: a top drive whose impedance at the stick-slip frequency
# is the pipe's characteristic impedance ζ absorbs the first mode's up-going wave instead of reflecting it, and
# the damping that adds outweighs a velocity-weakening bit, which a stiff speed loop (a reflecting top) leaves
# in stick-slip. Soft torque (Kyllingstad & Nessjøen, SPE/IADC 119660, 2009) makes Kp + i(ω J_td − Ki/ω) = ζ
# at ω_s; Z-Torque (Dwars, SPE/IADC 173037, 2015) makes the top an endless pipe (α = 1); soft speed, Kp = ζ
# with a low integral corner, is that match only where the top drive's own reactance ω_s J_td is small against
# ζ. The case: field_well_b's string, its velocity-weakening bit (6 -> 3 kN m) at 40 rpm, in a vertical hole
# (the sources' models carry bit friction only: with the inclination 0 the side-friction law of
# plant/wave_kernel._side is in the run but its normal force, and so its torque, is zero). On the shipped 60°
# hole no tuning claims, and none does, break the string free of the side friction's hold (the league).
# The stick-slip is chaotic: every claim is over 5 replicates of a 1 N m rms bit-torque noise (the league's
# perturbation), each the whole run from rest.

VERTICAL = ["plant.side_friction.inclination.degrees=[0.0, 0.0, 0.0, 0.0]", "noise.variance=1.0"]
#: the end state the claims ask: the stick-slip severity over the last two periods of the first mode below
#: this, and the bit within 10 % of ω_d over them (``steady``)
CURED_SSI = 0.05


def _ensemble(make, sets, replicates=5):
    """(ssi_cycles, steady, least bit speed over the last 10 s [rad/s]) of ``make()`` on field_well_b with
    ``sets``, per replicate (noise seed r)."""
    from drillctl.analysis.metrics import summary_metrics
    from drillctl.scenario import load_scenario
    from drillctl.sim.simulate import simulate

    out = []
    for seed in range(replicates):
        problem = load_scenario(ROOT / "scenarios" / "field_well_b.yaml", [*sets, f"noise.seed={seed}"]).to_problem()
        n = problem.plant.n_bodies
        tr = simulate(problem, make())
        m = summary_metrics(tr, problem.plant)
        out.append((m["ssi_cycles"], m["steady"], float(tr.x[-int(10.0 / problem.Ts):, 2 * n - 1].min())))
    return out


def _stick_slips(runs):
    """The stiff loop's runs: in stick-slip to the end, the bit stopping (below 0.1 rad/s) in the last 10 s of
    every replicate, and the severity's 95 % interval above 0.8 (a full stick-slip is 1)."""
    from drillctl.analysis.stats import t_interval

    ssi = np.array([r[0] for r in runs])
    assert all(r[2] < 0.1 for r in runs) and not any(r[1] for r in runs), runs
    assert t_interval(ssi)[1] > 0.8, runs


def _cured(runs):
    assert all(r[0] < CURED_SSI and r[1] for r in runs), runs


@pytest.mark.slow
def test_soft_torque_and_z_torque_remove_the_stick_slip_the_stiff_loop_leaves_on_the_vertical_string():
    """90 s from rest (the soft torque's top absorbs at ω_s only, and the stick-slip decays over ~60 s:
    its severity per 10 s window falls 0.8, 0.5, 0.4, 0.17, 0.07, 0.03, 0.015 on one replicate). The stiff
    rig loop (Aarsnes & Shor's, Kp 76 ζ) keeps the bit sticking and slipping to the end; both tuned
    controllers end steady with the severity below CURED_SSI in every replicate."""
    sets = [*VERTICAL, "duration=90"]
    _stick_slips(_ensemble(lambda: PISpeed("rig"), sets))
    _cured(_ensemble(lambda: PISpeed("soft_torque", rule="soft_torque"), sets))
    _cured(_ensemble(lambda: TorqueFeedback("z_torque", tf_rule="z_torque"), sets))


@pytest.mark.slow
def test_soft_speed_removes_the_stick_slip_where_it_is_an_impedance_match():
    """A light top drive (100 kg m², a rotary table's order: ω_s J_td = 0.23 ζ, so Kp = ζ leaves
    |Z(iω_s) − ζ| under a fifth of ζ), 60 s: Aarsnes & Shor's stiff PI, their gains as published
    (Kp 38 kN m s/rad, Ki 100 kN m/rad), stick-slips to the end; soft speed ends steady in every replicate.
    (On the 2900 kg m² top drive of the shipped string ω_s J_td is 6.7 ζ, the top stays a reflecting mass,
    and soft speed does not cure the case above: the rule is not a match there, which soft torque's Ki is for.)"""
    sets = [*VERTICAL, "duration=60", "plant.top_inertia=100.0"]
    from drillctl.scenario import load_scenario

    fs = load_scenario(ROOT / "scenarios" / "field_well_b.yaml", sets).plant.field()
    design = _Design(field=fs, plant=fs.model_plant())
    zeta, omega_s, J_td = string_data(design)
    kp, ki = rule_gains("soft_speed", design)
    _stick_slips(_ensemble(lambda: PISpeed("stiff", Kp=38e3, Ki=100e3), sets))
    _cured(_ensemble(lambda: PISpeed("soft_speed", rule="soft_speed"), sets))
    assert abs(kp + 1j * (omega_s * J_td - ki / omega_s) - zeta) < 0.2 * zeta
