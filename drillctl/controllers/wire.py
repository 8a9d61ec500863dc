"""The wire between drillctl and a user controller's process (:mod:`.isolated`): each message is
its length (4 bytes, little-endian), a kind byte (``P`` pickled, ``S`` a step's inputs, ``U`` its
output) and its body; a step's inputs and its voltage and info arrays go as their float64 bytes,
so that the numbers are those of an in-process run, to the bit."""
from __future__ import annotations

import os
import pickle
import struct
from typing import Any

import numpy as np

_LEN, _STEP, _U = struct.Struct("<I"), struct.Struct("<dII"), struct.Struct("<d")


def _send(fd: int, kind: bytes, body: bytes) -> None:
    """One message: its length, a kind byte (``P`` pickled, ``S`` a step's inputs, ``U`` its output)."""
    data = memoryview(_LEN.pack(len(body) + 1) + kind + body)
    while data:
        data = data[os.write(fd, data):]


def _send_obj(fd: int, obj: Any) -> None:
    _send(fd, b"P", pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL))


def _recv(fd: int) -> tuple[bytes, memoryview] | None:
    """(kind, body) of the next message (the body a view of a buffer of its own, writable); None
    when the other end is gone."""
    buf = bytearray()
    while len(buf) < 4 or len(buf) < _LEN.unpack_from(buf)[0] + 4:
        more = os.read(fd, 1 << 16)
        if not more:
            return None
        buf += more
    return bytes(buf[4:5]), memoryview(buf)[5:]


_F64 = np.dtype(np.float64)


def _floats(a: Any) -> bool:
    return isinstance(a, np.ndarray) and a.dtype == _F64


def _send_step(fd: int, eps: np.ndarray, f: np.ndarray, u_d: float) -> None:
    """A step's inputs, as raw float64 bytes (pickled when they are not float64 vectors)."""
    if _floats(eps) and _floats(f) and eps.ndim == f.ndim == 1:
        _send(fd, b"S", _STEP.pack(u_d, eps.size, f.size) + eps.tobytes() + f.tobytes())
    else:
        _send_obj(fd, ("step", eps, f, u_d))


def _decode_step(body: memoryview) -> tuple:
    u_d, ne, nf = _STEP.unpack_from(body)
    return ("step", np.ndarray((ne,), _F64, body, _STEP.size), np.ndarray((nf,), _F64, body, _STEP.size + 8 * ne),
            u_d)


def _send_output(fd: int, u: float, info: dict[str, np.ndarray]) -> None:
    """A step's voltage and info arrays (in ``info_fields`` order) as raw float64 bytes, else pickled."""
    if all(_floats(a) for a in info.values()):
        _send(fd, b"U", _U.pack(u) + b"".join(a.tobytes() for a in info.values()))
    else:
        _send_obj(fd, ("ok", u, info))


def _layout(fields: dict[str, tuple]) -> list[tuple[str, tuple, int]]:
    """(key, shape, byte offset) of each info array in a step's output."""
    out, at = [], _U.size
    for key, shape in fields.items():
        out.append((key, tuple(shape), at))
        at += 8 * int(np.prod(shape, dtype=np.int64))
    return out


def _decode_output(body: memoryview, layout: list[tuple[str, tuple, int]]) -> tuple:
    return "ok", _U.unpack_from(body)[0], {key: np.ndarray(shape, _F64, body, at) for key, shape, at in layout}
