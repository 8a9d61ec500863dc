"""The reference model that ``drillctl run``'s latency is measured against (issue #38 item 4):
the same scenario and the same controllers (drillctl's own, stepped in Python), with the plant
integrated the way a researcher would first write it: ``scipy.integrate.solve_ivp(method="LSODA")``
over each sampling interval, the friction law (1) evaluated as a function of the bit's speed (its
sticking band is stiff, slope T_B/φ_c, which LSODA meets by switching to BDF), and the cost Jx (44)
integrated as one more state. Nothing is written.

It is a yardstick for the time a user waits, not a test of the numbers; it prints each
controller's Jx beside drillctl's so that one can see it solves the same problem (within LSODA's
tolerances: a stick-slip trajectory is not reproduced to the digit).

Usage: ``python benchmarks/reference_model.py [SCENARIO] [--compare]``.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

ROOT = Path(__file__).resolve().parents[1]
RTOL, ATOL = 1e-6, 1e-9


class LsodaPlant:
    """ẋ = A x + B u + Σ_j D_j (T_F,j(φ̇_bj) + n_j), with ∫ εᵀQε dt, by LSODA on each interval."""

    def __init__(self, plant, bodies: tuple[int, ...], Q: np.ndarray):
        self.A, B, self.D = plant.matrices(bodies)
        self.B = B[:, 0]
        self.vel = [plant.velocity_index(b) for b in bodies]
        self.Q = Q

    def advance(self, x, t0, t1, u, noise, laws, xd0, vd):
        """x at t1 and ∫ εᵀQε dt over [t0, t1], with u [V] and the noise [N m] held."""
        def rhs(t, z):
            x = z[:-1]
            torque = np.array([law.torque_at(x[i], t) for law, i in zip(laws, self.vel)]) + noise
            e = x - (xd0 + vd * t)
            return np.append(self.A @ x + self.B * u + self.D @ torque, e @ self.Q @ e)

        sol = solve_ivp(rhs, (t0, t1), np.append(x, 0.0), method="LSODA", rtol=RTOL, atol=ATOL)
        if not sol.success:
            raise RuntimeError(sol.message)
        return sol.y[:-1, -1], float(sol.y[-1, -1])


def run(problem, controller) -> float:
    """Jx (44) at the end of ``controller``'s run of ``problem`` on the LSODA plant: at each
    sample t_k the controller gets ε_k = x − x_d(t_k) and f_k = T_F(φ̇_b) − T_F(ω_d) + n_k, as in
    drillctl's loop (the same noise Generator), and its voltage is held over [t_k, t_k+1)."""
    from drillctl.plant.chain import reference
    from drillctl.plant.stages import StageTable
    from drillctl.sim.simulate import design_for

    plant, frictions, Q, _ = problem.integrated
    stages = StageTable(plant, problem.omega_d, frictions, reference)
    model = LsodaPlant(plant, tuple(fr.body for fr in frictions), Q)
    m = len(frictions)
    controller.reset(design_for(problem))
    rng = np.random.default_rng(problem.noise.seed)
    x, Jx, Ts = np.zeros(plant.n_states), 0.0, problem.Ts
    for k in range(problem.n_samples):
        t0, t1 = k * Ts, (k + 1) * Ts
        stage = stages.at(t0)
        noise = problem.noise.draw(rng, m)
        torque = np.array([law.torque_at(x[i], t0) for law, i in zip(stage.laws, model.vel)])
        f = torque - stage.ref.friction_d + noise
        u = float(np.clip(controller.step(x - stage.ref.at(t0), f, stage.ref.u_d), -plant.u_max, plant.u_max))
        for a, b, seg in stages.segments(t0, t1):
            x, dJ = model.advance(x, a, b, u, noise, seg.laws, seg.ref.x0, seg.ref.v)
            Jx += dJ
    return Jx


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", type=Path, default=ROOT / "scenarios" / "single_friction.yaml")
    ap.add_argument("--compare", action="store_true", help="also print drillctl's Jx of each controller")
    args = ap.parse_args(argv)
    from drillctl.scenario import load_scenario

    scn = load_scenario(args.scenario)
    problem = scn.to_problem()
    for ctrl in scn.build_controllers():
        t0 = time.perf_counter()
        Jx = run(problem, ctrl)
        line = f"{ctrl.name}: Jx = {Jx:.6g} (LSODA, {time.perf_counter() - t0:.2f} s)"
        if args.compare:
            from drillctl.sim.simulate import simulate

            line += f"; drillctl {float(simulate(problem, ctrl).Jx[-1]):.6g}"
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
