"""drillctl's Python API in a script (or a notebook cell): Section 4.1, shortened to 3 s, with
the paper's adaptive LQR, an LQG given as an object, the plain LQR, the industry PI baseline
and a user's own controller; everything in memory (pass ``out=`` to write drillctl run's files).

Run from the repository root:  .venv/bin/python examples/api_example.py
(tests/sim/test_api.py runs it.)
"""
from drillctl import api
from drillctl.controllers import LQG

scn = api.load("scenarios/single_friction.yaml", ["duration=3.0"])
lqg = LQG("lqg")                                         # a controller object, like any entry
out = api.run(scn, controllers=[
    {"kind": "adaptive"},
    lqg,
    {"kind": "lqr"},
    {"kind": "pi_speed"},
    {"kind": "python", "name": "my_pi", "class": "examples.pi_antiwindup:PIAntiWindup",
     "params": {"Kp": 2.0, "Ki": 5.0}},
])
print(out.summary[["controller", "Jx", "Eu", "ssi", "t_stuck", "i_peak", "status"]].to_string(index=False))
bit = out.traces["my_pi"]["x"].isel(state=7)             # bit speed φ̇_3 [rad/s] over time (xarray)
print(f"my_pi: bit speed at T = {float(bit.isel(time=-1)):.4f} rad/s, Jx = {out.row('my_pi')['Jx']:.4f}")
print(f"lqg: K {lqg.K.shape}, Kalman gain L {lqg.L.shape}; its last samples:")
print(out.to_pandas("lqg")[["t", "u", "x_dphi3", "Jx"]].tail(3).to_string())
