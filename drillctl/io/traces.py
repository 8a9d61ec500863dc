"""HDF5 result files: one group per controller, netCDF-compatible.

Layout of a file written by :func:`write_traces`::

    /                         root attributes (scenario, resolved YAML, version, seed, ...)
    /<controller>/            attributes: controller, status, message, events
        time      (time)              [s]     dimension scale
        state     (state)             str     dimension scale: phi0.., dphi0.., T_D; attrs labels, units_per_state
        state_label (state)           str     the same names (a coordinate of x and eps)
        friction  (friction)          index   dimension scale: body of each friction torque
        ar_lag    (ar_lag)            index   dimension scale (when an AR diagnostic is present)
        x, eps    (time, state)       [rad | rad/s | N m]
        u         (time)              [V]
        f         (time, friction)    [N m]
        Jx        (time)              Q-weighted ε² integrated over time
        Eu        (time)              [J]
        ctrl_ns   (time)              [ns]
        <info>    (time, ...)         controller diagnostics (ar_order, ar_theta, ar_cond)
    with sensors (a scenario's ``sensors:``), also:
        output    (output)            str     dimension scale: the measured signals (sensors.measured)
        y         (time, output)      [rad | rad/s | N m]  measured outputs; attr units_per_output
        x_hat     (time, state)       [rad | rad/s | N m]  state estimate eps_hat + x_d acted on
        f_true    (time, friction)    [N m]   disturbance read off the plant (f: the measured one)
    with a bit-rock law (``friction: [{kind: bit_rock}]``), also:
        bit_rop, bit_wob, bit_tob (time)   [m/s, N, N m]  means over the interval to t_k
        bit_depth, bit_delay, bit_position (time)  [m, s, m]  depth of cut, t_n, U at t_k

Every dataset has ``units`` and ``description`` attributes and every dimension is a
dimension scale attached with h5py's dims API, so
``xarray.open_dataset(path, group=name, engine="h5netcdf")`` gives named dimensions, and a state
is selected by its name: ``ds["x"].sel(state="dphi3")``. The names are variable-length UTF-8
strings: xarray and :func:`read_traces` give str, h5py itself bytes unless read with
``.asstr()`` (``h5["adaptive/state"].asstr()[()]``).
"""
from __future__ import annotations

import io
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

import h5py
import numpy as np

from ..plant.bitrock_step import RECORDED as BIT_RECORDED
from ..plant.chain import Plant, state_labels, state_units
from ..sim.simulate import Trace
from .atomic import atomic_path
from .names import group_name_problem

__all__ = ["write_traces", "read_traces", "read_attrs", "load_traces", "check_traces", "state_labels", "state_units",
           "group_layout", "scale_attrs", "GROUP_ATTRS", "STATE_LABEL", "STATE_LABEL_DESCRIPTION"]

TIME, STATE, FRICTION, AR_LAG, OUTPUT = "time", "state", "friction", "ar_lag", "output"
SCALES = (TIME, STATE, FRICTION, AR_LAG, OUTPUT)
GROUP_ATTRS = ("controller", "status", "message", "events")
#: the coordinate that names each state entry, and its description
STATE_LABEL = "state_label"
STATE_LABEL_DESCRIPTION = "name of each state entry (phi_j angle, dphi_j velocity, T_D motor torque)"


@dataclass(frozen=True)
class _Meta:
    dims: tuple[str, ...]
    units: str
    description: str


_STATE_UNITS = "rad | rad/s | N m"
_JX_UNITS = "Q-weighted eps^2 s (rad^2 s + rad^2/s for Q = diag(I, 0))"

_CORE: dict[str, _Meta] = {
    "x": _Meta((TIME, STATE), _STATE_UNITS, "plant state x at t_k (see state:labels, units_per_state)"),
    "eps": _Meta((TIME, STATE), _STATE_UNITS, "error eps = x - x_d at t_k (16)"),
    "u": _Meta((TIME,), "V", "motor voltage applied on [t_k, t_k+1) (zero-order hold)"),
    "f": _Meta((TIME, FRICTION), "N m", "measured disturbance T_F^eps = T_F(w_b) - T_F(w_d) + noise (20)"),
    "Jx": _Meta((TIME,), _JX_UNITS, "cumulative cost Jx(t) = int_0^t eps' Q eps ds (44)"),
    "Eu": _Meta((TIME,), "J", "cumulative energy Eu(t) = int_0^t u^2 / R_DC ds (45)"),
    "ctrl_ns": _Meta((TIME,), "ns", "wall time of the controller call at t_k; -1: not timed (a built-in "
                     "controller on the compiled path)"),
    "mode": _Meta((TIME, FRICTION), "1", "friction mode of each friction body at t_k: 0 sticking "
                  "(|w| < phi_c), +1 slipping forwards, -1 slipping backwards"),
    "y": _Meta((TIME, OUTPUT), _STATE_UNITS, "with sensors: the measured outputs y = C eps + w the controller "
               "was given at t_k, in state units, one per signal of the scenario's sensors.measured"),
    "x_hat": _Meta((TIME, STATE), _STATE_UNITS, "with sensors: the state estimate x_hat = eps_hat + x_d(t_k) the "
                   "controller acted on at t_k (eps_hat its Kalman estimate, or y itself when it was given every "
                   "state unfiltered; NaN for an output-feedback law that keeps no estimate)"),
    "f_true": _Meta((TIME, FRICTION), "N m", "with sensors: the true disturbance T_F^eps read off the plant, what "
                    "the controllers would be given without sensors (f is what the sensors gave them; with "
                    "disturbance: observer f is the plant's, and they act on their filter's estimate instead)"),
}
#: the Trace attribute behind each core dataset whose name differs
_ATTR = {"mode": "modes"}

#: ``u`` and ``Eu`` of a run on a torque drive (a rig's top drive, ``Plant.drive_lag`` > 0), in
#: place of the DC motor's
_TORQUE_DRIVE: dict[str, _Meta] = {
    "u": _Meta((TIME,), "N m", "top drive torque command applied on [t_k, t_k+1) (zero-order hold)"),
    "Eu": _Meta((TIME,), "J", "cumulative drive work Eu(t) = int_0^t |u phi0'| ds (u the torque command)"),
}

#: diagnostics the controllers record (drillctl.controllers.AdaptiveLQR); others get generic dims

_INFO: dict[str, _Meta] = {
    "ar_order": _Meta((TIME, FRICTION), "1",
                      "order of the AR model used at t_k, after the cond(H) and rho(G) guards; "
                      "0 = no model yet, or no forecast beyond f_i"),
    "ar_theta": _Meta((TIME, FRICTION, AR_LAG), "1",
                      "AR weights theta (37), theta_j multiplies f_(i-j+1); zero beyond ar_order"),
    "ar_cond": _Meta((TIME, FRICTION), "1", "condition number of the Hankel matrix H (38); NaN = no fit"),
}

# a bit-rock plant's values (drillctl.plant.bitrock_step.RECORDED): per sample, with their units
_INFO.update({key: _Meta((TIME,), units, description) for key, (units, description) in BIT_RECORDED.items()})

_SCALE_META: dict[str, tuple[str, str]] = {
    TIME: ("s", "sample time t_k = k Ts"),
    STATE: ("1", "name of each entry of the state vector x = [phi_0.., dphi_0.., T_D]"),
    FRICTION: ("1", "index of the body each friction torque acts on (0 = motor side)"),
    AR_LAG: ("1", "lag j of the AR weight theta_j"),
    OUTPUT: ("1", "name of each measured signal, in the order of the scenario's sensors.measured (state order)"),
}


def _info_meta(key: str, value: np.ndarray) -> _Meta:
    meta = _INFO.get(key)
    if meta is not None and len(meta.dims) == value.ndim:
        return meta
    dims = (TIME,) + tuple(f"{key}_dim{i}" for i in range(1, value.ndim))
    return _Meta(dims, "1", f"controller diagnostic {key!r} (no registered metadata)")


def _validate(traces: Mapping[str, Trace], plant: Plant, friction_bodies: tuple[int, ...]) -> None:
    nx, m = plant.n_states, len(friction_bodies)
    for name, tr in traces.items():
        if not name or "/" in name or name in (".", ".."):
            raise ValueError(f"controller name {name!r} cannot be an HDF5 group name")
        K = len(tr.t)
        shapes = {"x": (K, nx), "eps": (K, nx), "u": (K,), "f": (K, m), "Jx": (K,), "Eu": (K,),
                  "ctrl_ns": (K,)}
        for key, shape in shapes.items():
            got = np.shape(getattr(tr, key))
            if got != shape:
                raise ValueError(f"trace {name!r}: {key} has shape {got}, expected {shape}")
        for key, val in tr.info.items():
            if key in _CORE or key in SCALES or key in GROUP_ATTRS:
                raise ValueError(f"trace {name!r}: info key {key!r} clashes with a reserved name")
            if np.shape(val)[:1] != (K,):
                raise ValueError(f"trace {name!r}: info {key!r} has shape {np.shape(val)}, "
                                 f"expected ({K}, ...)")


def _attr_value(key: str, value: Any) -> Any:
    if isinstance(value, (str, bool, int, float, np.generic, np.ndarray)):
        return value
    if isinstance(value, (list, tuple)):
        return np.asarray(value)
    raise TypeError(f"attribute {key!r}: cannot store a {type(value).__name__} in HDF5")


def group_layout(name: str, tr: Trace, n_states: int, friction_bodies: tuple[int, ...], torque_drive: bool = False
                 ) -> tuple[dict[str, tuple[np.ndarray, _Meta]], dict[str, np.ndarray]]:
    """What the group of ``tr`` holds: ``(data, scales)`` with data = dataset name → (array,
    dims, units, description) and scales = dimension → its coordinate values, in file order
    (``torque_drive``: ``u`` a torque command [N m], ``Eu`` the drive's work).
    The one definition :func:`write_traces` and :func:`drillctl.io.frames.trace_dataset` share."""
    core = {**_CORE, **(_TORQUE_DRIVE if torque_drive else {})}
    data: dict[str, tuple[np.ndarray, _Meta]] = {
        key: (np.asarray(getattr(tr, _ATTR.get(key, key))), meta) for key, meta in core.items()
        if getattr(tr, _ATTR.get(key, key)) is not None}
    for key, val in tr.info.items():
        arr = np.asarray(val)
        data[key] = (arr, _info_meta(key, arr))

    # dimension sizes, checked for agreement between every dataset that uses a dimension
    sizes: dict[str, int] = {TIME: len(tr.t), STATE: n_states, FRICTION: len(friction_bodies)}
    for key, (arr, meta) in data.items():
        for dim, size in zip(meta.dims, arr.shape):
            if sizes.setdefault(dim, size) != size:
                raise ValueError(f"{name}/{key}: dimension {dim!r} has size {size}, "
                                 f"other datasets have {sizes[dim]}")

    scales: dict[str, np.ndarray] = {}
    for dim, size in sizes.items():
        if dim == TIME:
            scales[dim] = np.asarray(tr.t, dtype=float)
        elif dim == FRICTION:
            scales[dim] = np.asarray(friction_bodies, dtype=np.int64)
        elif dim == AR_LAG:
            scales[dim] = np.arange(1, size + 1, dtype=np.int64)
        elif dim == STATE:              # the names, so that a state is selected by name in xarray
            scales[dim] = np.array(state_labels((size - 1) // 2), dtype=object)
        elif dim == OUTPUT and tr.outputs is not None:      # the signals, selected by name: sel(output="phi0")
            scales[dim] = np.array(list(tr.outputs), dtype=object)
        else:
            scales[dim] = np.arange(size, dtype=np.int64)
    return data, scales


def output_units(outputs: Sequence[str]) -> list[str]:
    """The unit of each measured output of y, in state units: rad (phi), rad/s (dphi), N m
    (``current``: y holds the motor torque T_D = K_e i, not the current in A; ``tob``: the
    string's torque at the bit)."""
    return ["N m" if s in ("current", "tob") else "rad/s" if s.startswith("dphi") else "rad" for s in outputs]


def scale_attrs(dim: str) -> tuple[str, str]:
    """(units, description) of the dimension scale ``dim``."""
    return _SCALE_META.get(dim, ("1", f"index along {dim}"))


def _write_group(grp: h5py.Group, name: str, tr: Trace, plant: Plant,
                 friction_bodies: tuple[int, ...]) -> None:
    n = plant.n_bodies
    grp.attrs["controller"] = name
    grp.attrs["status"] = tr.status
    grp.attrs["message"] = tr.message
    grp.attrs["events"] = int(tr.events)

    data, scale_values = group_layout(name, tr, plant.n_states, friction_bodies, plant.drive_lag > 0)
    scales: dict[str, h5py.Dataset] = {}
    for dim, values in scale_values.items():
        ds = grp.create_dataset(dim, data=values, dtype=h5py.string_dtype() if values.dtype == object else None)
        units, description = scale_attrs(dim)
        ds.attrs["units"] = units
        ds.attrs["description"] = description
        if dim == STATE:
            ds.attrs["labels"] = ",".join(state_labels(n))
            ds.attrs["units_per_state"] = np.array(state_units(n), dtype=h5py.string_dtype())
        ds.make_scale(dim)
        scales[dim] = ds
    labels = grp.create_dataset(STATE_LABEL, data=np.array(state_labels(n), dtype=h5py.string_dtype()))
    labels.attrs["units"] = "1"
    labels.attrs["description"] = STATE_LABEL_DESCRIPTION
    labels.dims[0].attach_scale(scales[STATE])

    for key, (arr, meta) in data.items():
        ds = grp.create_dataset(key, data=arr)
        ds.attrs["units"] = meta.units
        ds.attrs["description"] = meta.description
        if STATE in meta.dims:
            ds.attrs["units_per_state"] = np.array(state_units(n), dtype=h5py.string_dtype())
            ds.attrs["coordinates"] = STATE_LABEL           # CF: xarray shows the names on the axis
        if OUTPUT in meta.dims and tr.outputs is not None:
            ds.attrs["units_per_output"] = np.array(output_units(tr.outputs), dtype=h5py.string_dtype())
        for axis, dim in enumerate(meta.dims):
            ds.dims[axis].attach_scale(scales[dim])


def write_traces(path: str | os.PathLike[str], traces: Mapping[str, Trace], plant: Plant,
                 friction_bodies: tuple[int, ...], root_attrs: Mapping[str, Any]) -> Path:
    """Write the runs of one scenario to an HDF5 file, atomically.

    Parameters
    ----------
    path : destination file; written as a temporary file in the same directory, fsynced and
        renamed over ``path``, so a file with this name is always complete. On any exception
        the temporary file is removed and the exception propagates.
    traces : controller name → its run; one group each, in this order.
    plant : the simulated plant (state size and labels).
    friction_bodies : body index of each friction torque, the ``friction`` coordinate.
    root_attrs : file attributes (scenario name, resolved YAML, drillctl version, seed, ...);
        str, bool, int, float or sequences of them; a value of None is left out.
        ``n_bodies`` and ``friction_bodies`` are added and may not be given here.

    Returns
    -------
    The path written.
    """
    friction_bodies = tuple(int(b) for b in friction_bodies)
    _validate(traces, plant, friction_bodies)
    reserved = {"n_bodies", "friction_bodies"} & set(root_attrs)
    if reserved:
        raise ValueError(f"root attributes {sorted(reserved)} are written by write_traces")
    attrs = {k: _attr_value(k, v) for k, v in root_attrs.items() if v is not None}
    path = Path(path)
    # built in memory and written to disk in one plain write: HDF5 never meets a failed write
    # (a full disk), after which closing the file crashed the process inside libhdf5; a failed
    # write is then an ordinary OSError, and atomic_path removes the partial file
    image = io.BytesIO()
    with h5py.File(image, "w", track_order=True) as h5:
        h5.attrs["n_bodies"] = plant.n_bodies
        h5.attrs["friction_bodies"] = np.asarray(friction_bodies, dtype=np.int64)
        for key, value in attrs.items():
            h5.attrs[key] = value
        for name, tr in traces.items():
            if why := group_name_problem(name):
                raise ValueError(f"controller name {name!r} {why}")
            _write_group(h5.create_group(name, track_order=True), name, tr, plant, friction_bodies)
    with atomic_path(path) as tmp:
        tmp.write_bytes(image.getbuffer())
    return path


def _decode(value: Any) -> Any:
    if isinstance(value, bytes):
        return value.decode("utf-8")
    if isinstance(value, np.ndarray) and value.dtype.kind in "OS":
        return [v.decode("utf-8") if isinstance(v, bytes) else v for v in value.tolist()]
    if isinstance(value, np.generic):
        return value.item()
    return value


def read_traces(path: str | os.PathLike[str]) -> dict[str, dict[str, np.ndarray]]:
    """Every dataset of every controller group: ``{controller: {dataset: array}}``, in
    file order; includes the dimension scales (``time``, ``state``, ``friction``, ...). String
    datasets (``state``, ``state_label``) are arrays of str, not of the bytes h5py gives."""
    out: dict[str, dict[str, np.ndarray]] = {}
    with h5py.File(path, "r") as h5:
        for name, grp in h5.items():
            if isinstance(grp, h5py.Group):
                out[name] = {key: _read(ds) for key, ds in grp.items() if isinstance(ds, h5py.Dataset)}
    return out


def _outputs(grp: h5py.Group) -> tuple[str, ...] | None:
    """The names of y's columns (None without sensors, or in a file whose output scale is numbered)."""
    if OUTPUT not in grp or h5py.check_string_dtype(grp[OUTPUT].dtype) is None:
        return None
    return tuple(grp[OUTPUT].asstr()[()].tolist())


def _read(ds: h5py.Dataset) -> np.ndarray:
    return ds.asstr()[()] if h5py.check_string_dtype(ds.dtype) is not None else ds[()]


def read_attrs(path: str | os.PathLike[str]) -> dict[str, dict[str, Any]]:
    """Attributes of the file (key ``"/"``) and of each controller group (key = its name)."""
    with h5py.File(path, "r") as h5:
        out: dict[str, dict[str, Any]] = {"/": {k: _decode(v) for k, v in h5.attrs.items()}}
        for name, grp in h5.items():
            if isinstance(grp, h5py.Group):
                out[name] = {k: _decode(v) for k, v in grp.attrs.items()}
    return out


def load_traces(path: str | os.PathLike[str]) -> dict[str, Trace]:
    """The runs of a file written by :func:`write_traces`, as :class:`Trace` objects
    (every dataset that is neither a core array nor a dimension scale goes to ``info``)."""
    out: dict[str, Trace] = {}
    with h5py.File(path, "r") as h5:
        for name, grp in h5.items():
            if not isinstance(grp, h5py.Group):
                continue
            d = {k: ds[()] for k, ds in grp.items() if isinstance(ds, h5py.Dataset)}
            info = {k: v for k, v in d.items()
                    if k not in _CORE and k != "state_label" and not h5py.h5ds.is_scale(grp[k].id)}
            a = {k: _decode(v) for k, v in grp.attrs.items()}
            out[name] = Trace(t=d[TIME], x=d["x"], eps=d["eps"], u=d["u"], f=d["f"], Jx=d["Jx"],
                              Eu=d["Eu"], ctrl_ns=d["ctrl_ns"], info=info, events=int(a["events"]),
                              status=str(a["status"]), message=str(a["message"]), modes=d.get("mode"),
                              y=d.get("y"), x_hat=d.get("x_hat"), f_true=d.get("f_true"),
                              outputs=_outputs(grp))
    return out


#: what load_traces reads of each controller's group: dataset -> its dimensions; the optional
#: ones are there with sensors (y, x_hat, f_true) or friction modes
_N, _NX, _M, _P = "samples", "states", "frictions", "outputs"
_READ_SHAPES = {TIME: (_N,), "x": (_N, _NX), "eps": (_N, _NX), "u": (_N,), "f": (_N, _M),
                "Jx": (_N,), "Eu": (_N,), "ctrl_ns": (_N,)}
_READ_OPTIONAL = {"mode": (_N, _M), "y": (_N, _P), "x_hat": (_N, _NX), "f_true": (_N, _M)}


def _group_problem(grp: h5py.Group, n_states: int | None) -> str:
    """Why the controller group ``grp`` is not one :func:`load_traces` reads ("" when it is):
    a dataset missing, not numeric, or of a shape that disagrees with the others; an attribute
    missing or of the wrong type."""
    missing = [k for k in _READ_SHAPES if k not in grp]
    missing += [f"attribute {a}" for a in ("events", "status", "message") if a not in grp.attrs]
    if missing:
        return f"lacks {', '.join(missing)}"
    sizes: dict[str, int] = {} if n_states is None else {_NX: n_states}
    for key, dims in [*_READ_SHAPES.items(), *((k, d) for k, d in _READ_OPTIONAL.items() if k in grp)]:
        ds = grp[key]
        if not isinstance(ds, h5py.Dataset) or ds.dtype.kind not in "biuf":
            return f"has {key!r} that is not a numeric dataset"
        if len(ds.shape) != len(dims):
            return f"has {key!r} of shape {ds.shape}, expected {len(dims)} dimension(s) ({', '.join(dims)})"
        for dim, size in zip(dims, ds.shape):
            if sizes.setdefault(dim, size) != size:
                return f"has {key!r} of shape {ds.shape}: {size} {dim}, where the run has {sizes[dim]}"
    if sizes[_N] == 0:
        return "has no samples"
    events = grp.attrs["events"]
    if not isinstance(events, (int, np.integer)) or isinstance(events, bool):
        return f"has events = {_decode(events)!r}, not an integer"
    bad = [a for a in ("status", "message") if not isinstance(_decode(grp.attrs[a]), str)]
    return f"has a {bad[0]} that is not text" if bad else ""


def check_traces(path: str | os.PathLike[str], n_states: int | None = None) -> None:
    """InputError naming ``path`` unless it is a traces.h5 that :func:`load_traces` reads: an
    HDF5 file (not cut short, e.g. to 0 bytes by a full disk or an editor) with the resolved
    scenario drillctl stores as text and, in each controller's group, every dataset of a run,
    numeric, of shapes that agree (``n_states`` states when given: the scenario's plant). When
    the folder's run.json records the file's sha256 (:mod:`drillctl.io.digest`), that is checked
    too: a file changed since it was written is refused even when it still reads."""
    from ..errors import InputError
    from .digest import run_damage

    path = Path(path)
    folder = path.parent
    if (folder / "run.json").is_file():
        damage = run_damage(folder)
        if damage and "records no sha256" not in damage:
            raise InputError(f"{damage}; run `drillctl run` into {folder} again (--force)")
    try:
        with h5py.File(path, "r") as h5:
            if not isinstance(_decode(h5.attrs.get("scenario_yaml")), str):
                raise InputError(f"{path}: not a traces.h5 written by drillctl (no scenario_yaml text attribute)")
            for name, grp in h5.items():
                why = _group_problem(grp, n_states) if isinstance(grp, h5py.Group) else ""
                if why:
                    raise InputError(f"{path}: the run {name!r} {why}: not a complete traces.h5 of drillctl")
    except OSError as err:
        raise InputError(f"{path}: cannot be read as HDF5 ({err}): it is damaged, cut short or no "
                         "traces.h5 of drillctl") from None
