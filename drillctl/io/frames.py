"""A run's trace in memory, as the tables a notebook works with: an ``xarray.Dataset`` laid out
as its group of traces.h5 (:func:`trace_dataset`; the same names, dimensions and attributes
that ``xarray.open_dataset(path, group=name, engine="h5netcdf")`` gives) and a pandas DataFrame
with one row per sample (:func:`trace_frame`).

xarray and pandas are imported inside the functions (``pip install 'drillctl[api]'`` for
xarray). The core's :class:`~drillctl.sim.simulate.Trace` has no ``to_xarray`` method of its
own: the core imports no layer above it (tests/test_architecture.py); :class:`drillctl.api.ApiRun`
offers ``to_xarray`` / ``to_pandas`` by controller name.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Sequence

import numpy as np

from ..plant.chain import state_labels, state_units
from ..sim.simulate import Trace
from .traces import OUTPUT, STATE, STATE_LABEL, STATE_LABEL_DESCRIPTION, group_layout, output_units, scale_attrs

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    import xarray as xr

__all__ = ["trace_dataset", "trace_frame"]


def _n_bodies(tr: Trace) -> int:
    nx = np.shape(tr.x)[1]
    if nx % 2 != 1:
        raise ValueError(f"the state has {nx} entries; a chain of n bodies has 2n + 1")
    return (nx - 1) // 2


def _friction_bodies(tr: Trace, friction_bodies: Sequence[int] | None) -> tuple[int, ...]:
    m = np.shape(tr.f)[1]
    if friction_bodies is None:
        return tuple(range(m))
    bodies = tuple(int(b) for b in friction_bodies)
    if len(bodies) != m:
        raise ValueError(f"{len(bodies)} friction bodies for a trace of {m} friction torques")
    return bodies


def trace_dataset(tr: Trace, friction_bodies: Sequence[int] | None = None, name: str = "",
                  torque_drive: bool = False) -> "xr.Dataset":
    """``tr`` as an ``xarray.Dataset``: the group ``name`` of the traces.h5 that
    :func:`drillctl.io.traces.write_traces` would write, without writing it.

    Parameters
    ----------
    tr : Trace
        The run.
    friction_bodies : sequence of int, optional
        The body of each friction torque (the ``friction`` coordinate); default 0..m−1, the
        column index (pass the problem's ``friction_bodies`` to match the file).
    name : str
        The controller's name (attribute ``controller``).
    torque_drive : bool, optional
        A run on a torque drive: ``u`` is its torque command [N m] and ``Eu`` its work.

    Returns
    -------
    xarray.Dataset
        Dimensions ``time`` [s], ``state`` (coordinate ``state_label``: phi0.., dphi0.., T_D),
        ``friction`` (and ``ar_lag`` for the AR diagnostics); variables ``x``, ``eps``
        [rad | rad/s | N m], ``u`` [V], ``f`` [N m], ``Jx``, ``Eu`` [J], ``ctrl_ns`` [ns],
        ``mode`` and the controller's diagnostics, each with ``units`` and ``description``
        attributes; the group attributes ``controller``, ``status``, ``message``, ``events``.

    Examples
    --------
    >>> from drillctl.sim.simulate import Trace
    >>> ds = trace_dataset(Trace.empty(9, 1, "error", "raised"), friction_bodies=(3,), name="mine")
    >>> dict(ds.sizes), ds.attrs["status"], ds["u"].attrs["units"]
    ({'time': 0, 'state': 9, 'friction': 1}, 'error', 'V')
    """
    import xarray as xr

    n = _n_bodies(tr)
    bodies = _friction_bodies(tr, friction_bodies)
    data, scales = group_layout(name, tr, 2 * n + 1, bodies, torque_drive)
    units_per_state = state_units(n)
    coords: dict[str, xr.Variable] = {}
    for dim, values in scales.items():
        units, description = scale_attrs(dim)
        attrs = {"units": units, "description": description}
        if dim == STATE:
            attrs = {"description": description, "labels": ",".join(state_labels(n)), "units": units,
                     "units_per_state": list(units_per_state)}
        coords[dim] = xr.Variable((dim,), values, attrs)
    coords[STATE_LABEL] = xr.Variable((STATE,), np.array(state_labels(n)),
                                      {"units": "1", "description": STATE_LABEL_DESCRIPTION})
    variables = {}
    for key, (arr, meta) in data.items():
        attrs = {"units": meta.units, "description": meta.description}
        if STATE in meta.dims:
            attrs["units_per_state"] = list(units_per_state)
        if OUTPUT in meta.dims and tr.outputs is not None:
            attrs["units_per_output"] = output_units(tr.outputs)
        variables[key] = xr.Variable(meta.dims, arr, attrs)
    return xr.Dataset(variables, coords=coords,
                      attrs={"controller": name, "status": tr.status, "message": tr.message,
                             "events": np.int64(tr.events)})


def trace_frame(tr: Trace, friction_bodies: Sequence[int] | None = None, torque_drive: bool = False) -> "pd.DataFrame":
    """``tr`` as a pandas DataFrame, one row per sample k (the index, named ``k``).

    Columns: ``t`` [s], ``u`` [V], ``Jx``, ``Eu`` [J], ``ctrl_ns`` [ns], then ``x_<label>``
    and ``eps_<label>`` for every state entry (labels phi0.., dphi0.., T_D; [rad | rad/s |
    N m]), ``f_<j>`` [N m] and ``mode_<j>`` for every friction torque (``j`` the body of the
    friction when ``friction_bodies`` is given, ``f_body3``, else its column index, ``f_0``),
    and each controller diagnostic flattened by index (``ar_theta_0_2``: friction column 0,
    third lag). With sensors also ``x_hat_<label>`` (the state estimate the controller acted
    on), ``f_true_<j>`` (the disturbance read off the plant; ``f_<j>`` is the measured one) and
    ``y_<signal>`` (the measured outputs by name, ``y_phi0``, ``y_current`` [N m: T_D]). The
    unit of each column is in ``df.attrs["units"]``.

    Examples
    --------
    >>> from drillctl.sim.simulate import Trace
    >>> df = trace_frame(Trace.empty(9, 1, "error", "raised"), friction_bodies=(3,))
    >>> list(df.columns[:7]), df.attrs["units"]["x_dphi3"]
    (['t', 'u', 'Jx', 'Eu', 'ctrl_ns', 'x_phi0', 'x_phi1'], 'rad/s')
    """
    import pandas as pd

    n = _n_bodies(tr)
    labels, units_per_state = state_labels(n), state_units(n)
    m = np.shape(tr.f)[1]
    fric = ([f"body{b}" for b in _friction_bodies(tr, friction_bodies)] if friction_bodies is not None
            else [str(j) for j in range(m)])
    data, _ = group_layout("", tr, 2 * n + 1, tuple(range(m)), torque_drive)          # the units of traces.h5
    cols: dict[str, np.ndarray] = {"t": np.asarray(tr.t, dtype=float)}
    units = {"t": scale_attrs("time")[0]}
    for key in ("u", "Jx", "Eu", "ctrl_ns"):
        cols[key], units[key] = data[key][0], data[key][1].units
    for var in ("x", "eps", "x_hat"):
        if getattr(tr, var) is None:
            continue
        arr = np.asarray(getattr(tr, var))
        for i, (label, unit) in enumerate(zip(labels, units_per_state)):
            cols[f"{var}_{label}"], units[f"{var}_{label}"] = arr[:, i], unit
    for var in ("f", "f_true"):
        if getattr(tr, var) is None:
            continue
        f = np.asarray(getattr(tr, var))
        for j, tag in enumerate(fric):
            cols[f"{var}_{tag}"], units[f"{var}_{tag}"] = f[:, j], "N m"
    if tr.y is not None:
        y = np.asarray(tr.y)
        names = list(tr.outputs) if tr.outputs is not None else [str(i) for i in range(y.shape[1])]
        for i, (sig, unit) in enumerate(zip(names, output_units(names))):
            cols[f"y_{sig}"], units[f"y_{sig}"] = y[:, i], unit
    if tr.modes is not None:
        modes = np.asarray(tr.modes)
        for j, tag in enumerate(fric):
            cols[f"mode_{tag}"], units[f"mode_{tag}"] = modes[:, j], "1"
    for key, val in tr.info.items():
        arr = np.asarray(val)
        for idx in np.ndindex(*arr.shape[1:]):
            col = key + "".join(f"_{i}" for i in idx)
            cols[col], units[col] = arr[(slice(None),) + idx], "1"
    df = pd.DataFrame(cols, index=pd.RangeIndex(len(tr.t), name="k"))
    df.attrs["units"] = units
    return df
