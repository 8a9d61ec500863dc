"""A user's controller class run in a process of its own, so that what its code does by mistake
(an exit, a crash, a hang, a flood of output) cannot end, hang or flood drillctl.

:class:`IsolatedController` is the controller a ``kind: python`` entry builds: a proxy that
forwards ``reset`` and each ``step`` over a pipe to a child process (standard library
multiprocessing), where :class:`drillctl.controllers.user.UserController` builds the user's class
and checks what it returns, as it did in drillctl's own process. :class:`RemoteInstance` is one
bare instance of the class in a child, for ``drillctl check-controller``'s rules.

What the child's end becomes, for the controller that ran there (drillctl goes on):

- any exit (``sys.exit``, ``os._exit``, a signal, a crash of the interpreter): a
  :class:`ControllerProcessError` naming the controller, the exit code or signal and the call
  (``at step 11``, ``in its constructor``);
- a call that takes longer than ``step_timeout`` [s] (its reply read whole within it: a length
  with no body behind it is no hang), or a run whose calls take longer than ``run_timeout`` [s]
  in all: the child is killed (SIGKILL) and the error says which limit;
- what it prints (its stdout and stderr, file descriptors 1 and 2): passed on to drillctl's
  stderr up to :data:`OUTPUT_CAP` bytes per process, the rest counted and dropped, with a note,
  its terminal control characters escaped by the process that relays it.

The child leads a process group of its own, and a kill is of the group: a process the user's
code starts (``subprocess``, ``os.fork``) ends with it, when drillctl kills it, closes it, or is
itself gone. What this does not stop, and nothing short of another user account can: code that
means harm (a process that leaves the group with ``setsid``, a signal to drillctl's pid, a
reply pickled to run code in drillctl when it is read, files written anywhere the user may).

The child is started by ``fork`` on Linux (a copy of drillctl's process: it starts in
milliseconds, imports nothing again, and a class of ``__main__`` or a notebook is there as it is
here; ``spawn`` elsewhere), ignores Ctrl-C (drillctl handles it and kills the child) and ends
itself when drillctl's process is gone.
The numbers are those of an in-process run, to the bit: a step's inputs go across as their
float64 bytes and the voltage and info arrays come back the same way (anything else pickled).
"""
from __future__ import annotations

import codecs
import math
import os
import pickle
import select
import signal
import sys
import threading
import time
import traceback
from typing import Any

import numpy as np

from ..control.contract import Controller, Design
from ..text import terminal_safe
from .user import UserCodeError, UserController, check_step_value, import_class
from .wire import _LEN, _decode_output, _decode_step, _layout, _recv, _send_obj, _send_output, _send_step

__all__ = ["IsolatedController", "RemoteInstance", "ControllerProcessError", "STEP_TIMEOUT", "RUN_TIMEOUT",
           "OUTPUT_CAP", "class_path"]

#: [s] the most one call into the user's code may take (the constructor, reset, one step)
STEP_TIMEOUT = 10.0
#: [s] the most all calls of one run (from reset to the last step) may take together
RUN_TIMEOUT = 600.0
#: [bytes] what is kept and shown of a child's output (stdout and stderr together)
OUTPUT_CAP = 64 * 1024
#: [s] the most a child may take to start (the process, not the user's code)
START_TIMEOUT = 60.0
#: [s] what a child is given to end by itself when it is closed, before it is killed
EXIT_GRACE = 2.0
#: [bytes] the longest reply a child may send (its length is read first): a longer one is an error
REPLY_CAP = 256 * 1024 * 1024


class ControllerProcessError(UserCodeError):
    """The process of a user's controller ended, or was killed at a time limit."""

    @property
    def short(self) -> str:
        """What happened, as check-controller reports it: the message itself."""
        return str(self)


class RemoteError(UserCodeError):
    """An exception raised by the user's code in the child: ``short`` is its type, message and the
    line that raised it (what check-controller reports).

    Parameters
    ----------
    type_name : str
        The name of the exception's type in the child.
    message : str
        Its message.
    where : str
        Where it was raised, ``(at file:line)`` after a space, or an empty string.
    """

    def __init__(self, type_name: str, message: str, where: str):
        super().__init__(message)
        self.type_name, self.short = type_name, f"{type_name}: {message}{where}"


def class_path(cls: type) -> str:
    """``package.module:Qualified.Name`` of a class.

    Parameters
    ----------
    cls : type
        The class.

    Returns
    -------
    str
        Its path, as :func:`drillctl.controllers.user.import_class` reads it.
    """
    return f"{cls.__module__}:{cls.__qualname__}"


# ------------------------------------------------------------------ the child's side

def _where(err: BaseException) -> str:
    frames = traceback.extract_tb(err.__traceback__)[-1:]
    return f" (at {frames[0].filename}:{frames[0].lineno})" if frames else ""


class _Wrapped:
    """The child of an :class:`IsolatedController`: a :class:`UserController` (its checks and
    messages), stepped without the base's saturation (the proxy saturates)."""

    def __init__(self, cls: type, name: str, params: dict, where: str):
        self.uc = UserController(name, cls, params, where)

    def construct(self):
        self.uc.build()
        return ("ok",)

    def reset(self, design: Design):
        self.uc.reset(design)
        return ("ok", self.uc.info_fields)

    def step(self, eps: np.ndarray, f: np.ndarray, u_d: float):
        return ("step-output", self.uc._step_impl(eps, f, u_d), self.uc.info())


class _Raw:
    """The child of a :class:`RemoteInstance`: the user's instance itself, as check-controller
    calls it; each step says how long the call took and whether it changed its inputs."""

    def __init__(self, cls: type, name: str, params: dict, where: str):
        self.cls, self.name, self.params = cls, name, params

    def construct(self):
        self.inner = self.cls(self.name, **self.params)
        return ("ok", dict(getattr(self.inner, "info_fields", {}) or {}))

    def reset(self, design: Design):
        self.inner.reset(design)
        return ("ok", dict(getattr(self.inner, "info_fields", {}) or {}))

    def step(self, eps: np.ndarray, f: np.ndarray, u_d: float):
        e0, f0 = eps.copy(), f.copy()
        t0 = time.perf_counter_ns()
        raw = self.inner.step(eps, f, u_d)
        ns = time.perf_counter_ns() - t0
        changed = not (np.array_equal(eps, e0) and np.array_equal(f, f0))
        return ("ok", check_step_value(raw, "the controller"), ns, changed)

    def info(self):
        info = self.inner.info() if callable(getattr(self.inner, "info", None)) else {}
        if not isinstance(info, dict):
            raise TypeError(f"info() returned {type(info).__name__}, expected a dict")
        return ("ok", {str(k): np.asarray(v) for k, v in info.items()})


def _watch_parent() -> None:
    """End this process when the one that started it is gone (killed before it could stop us)."""
    import multiprocessing as mp

    parent = mp.parent_process()
    if parent is None:                      # pragma: no cover - always started by multiprocessing
        return

    def orphaned() -> None:
        parent.join()
        os.killpg(0, signal.SIGKILL)        # this process and all it started (its group)
        os._exit(70)                        # pragma: no cover - killed the line before

    threading.Thread(target=orphaned, daemon=True, name="drillctl-parent-watch").start()


def _child_main(ends: tuple, spec: dict) -> None:
    """The child: output to the capture pipe, Ctrl-C ignored, one BLAS thread (as
    :func:`drillctl.run.scenario.run_controller`), then one reply per request until ``exit``.
    ``ends``: (requests, replies, output, drillctl's three ends), connections or descriptors;
    ``spec``: the class (or None: import ``target``), ``mode``, the constructor's ``name`` and
    ``params``, the scenario key ``where``, the ``label`` of messages, drillctl's ``cwd`` and
    ``path`` (sys.path)."""
    os.setpgid(0, 0)                        # a group of its own: what it starts is killed with it
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    null = os.open(os.devnull, os.O_RDONLY)  # out of the terminal's foreground group: no terminal input
    os.dup2(null, 0)
    os.close(null)
    req, rep, out = (e if isinstance(e, int) else e.fileno() for e in ends[:3])
    for fd in ends[3:]:                     # drillctl's ends (a forked copy): EOF must mean it is gone
        os.close(fd)
    for fd in (1, 2):
        os.dup2(out, fd)
    sys.stdout = open(1, "w", buffering=1, closefd=False, errors="backslashreplace")
    sys.stderr = open(2, "w", buffering=1, closefd=False, errors="backslashreplace")
    _watch_parent()
    os.chdir(spec["cwd"])
    sys.path[:] = spec["path"]
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1, user_api="blas")
    _send_obj(rep, ("ready",))
    try:
        cls = spec["cls"] or import_class(spec["target"])
        server = (_Wrapped if spec["mode"] == "wrapped" else _Raw)(cls, spec["name"], spec["params"], spec["where"])
        failed = None
    except ValueError as err:               # the class cannot be imported here
        server, failed = None, ("raised", "UserCodeError", f"{spec['label']}: class: {err}", "")
    while (msg := _recv(req)) is not None:
        msg = _decode_step(msg[1]) if msg[0] == b"S" else pickle.loads(msg[1])
        if msg[0] == "exit":
            return
        try:
            reply = failed or getattr(server, msg[0])(*msg[1:])
        except SystemExit:                  # sys.exit in the user's code: this process ends with its code
            raise
        except BaseException as err:        # the user's error (or a contract check): the reply; Ctrl-C
            reply = ("raised", type(err).__name__, str(err), _where(err))     # is ignored here: the user's too
        try:
            _send_output(rep, *reply[1:]) if reply[0] == "step-output" else _send_obj(rep, reply)
        except Exception as err:            # a value that does not pickle
            _send_obj(rep, ("raised", "TypeError", f"{spec['label']}: {msg[0]} returned what cannot be sent "
                                                   f"back: {type(err).__name__}: {err}", ""))
    # the requests ended without "exit": drillctl is gone without closing us. This process and what
    # the user's code started end together now; returning would leave those to _watch_parent's
    # thread, which the interpreter's exit can beat (a `sleep` the constructor started outlived it)
    os.killpg(0, signal.SIGKILL)


# ------------------------------------------------------------------ drillctl's side

def _context():
    """The multiprocessing context of a child: ``fork`` on Linux (a copy of this process: nothing
    is imported again, nothing of ``__main__`` runs again, and a class of a notebook or a script
    is there as it is here), else ``spawn`` (the class is imported by its path)."""
    import multiprocessing as mp  # imported when a controller is started: validate does not need it
    if sys.platform.startswith("linux") and "fork" in mp.get_all_start_methods():
        return mp.get_context("fork")
    return mp.get_context("spawn")


def _kill(proc) -> None:
    """SIGKILL ``proc``'s process group (``proc`` and every process it started that stayed in the
    group, also when ``proc`` itself has ended) and reap ``proc``."""
    if proc.pid is None:
        return
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):   # the group is empty (or never formed)
        pass
    if proc.exitcode is None:
        try:
            os.kill(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.join(5.0)


def _start(proc) -> None:
    """``proc.start()``, also from a daemonic process (a Dask worker), which multiprocessing
    refuses children: the child ends itself when its parent is gone (:func:`_watch_parent`)."""
    import multiprocessing as mp

    config = mp.current_process()._config
    daemonic = config.get("daemon", False)
    config["daemon"] = False
    try:
        proc.start()
    finally:
        if daemonic:
            config["daemon"] = daemonic


class _Child:
    """One child process running the user's class: requests, the time limits, the captured
    output. ``spec``: as :func:`_child_main` takes it."""

    def __init__(self, spec: dict, step_timeout: float, run_timeout: float):
        from multiprocessing.connection import Connection
        from multiprocessing.util import Finalize

        ctx = _context()
        fork = ctx.get_start_method() == "fork"          # the class travels in memory, else by its path
        spec = {**{k: v for k, v in spec.items() if k != "cls_object"}, "cls": spec["cls_object"] if fork else None}
        self.label, self.name = spec["label"], spec["name"]
        self.step_timeout, self.run_timeout, self.used = step_timeout, run_timeout, 0.0
        self.kept, self.total = 0, 0
        self._decode = codecs.getincrementaldecoder("utf-8")(errors="replace")
        (req_r, self.req), (self.rep, rep_w), (self.out, out_w) = os.pipe(), os.pipe(), os.pipe()
        theirs = (req_r, rep_w, out_w)
        ends = (*theirs, self.req, self.rep, self.out) if fork else \
            tuple(Connection(fd, readable=fd == req_r, writable=fd != req_r) for fd in theirs)
        self.proc = ctx.Process(target=_child_main, args=(ends, spec), name=f"drillctl-user {self.name}")
        try:
            _start(self.proc)
            try:                             # as the child does (whichever runs first): a kill
                os.setpgid(self.proc.pid, self.proc.pid)    # of the group never misses it
            except OSError:                  # it did already (EACCES), or it ended (ESRCH)
                pass
        finally:
            for end in ends[:3]:             # the child's ends: only the child holds them now
                os.close(end) if fork else end.close()
        self._finalizer = Finalize(self, _kill, (self.proc,), exitpriority=10)
        self.poller = select.poll()
        for fd in (self.rep, self.out):
            self.poller.register(fd, select.POLLIN)
        try:
            if self._receive(START_TIMEOUT, "while starting", []) is None:
                self.kill()
                raise ControllerProcessError(f"{self.label}: its process did not start within {START_TIMEOUT:g} s")
        except BaseException:
            self.kill()
            self.close()
            raise

    @property
    def alive(self) -> bool:
        return self.proc.exitcode is None and self.req is not None

    def call(self, msg: tuple, phase: str, layout: list | None = None) -> tuple:
        """Send ``msg``, wait for the reply within the limits; the reply, or
        :class:`ControllerProcessError` (the child ended or was killed), or :class:`RemoteError`
        (the user's code raised: ``("raised", type, message, where)``). ``layout``: how a
        step's output is decoded (:func:`_layout` of ``info_fields``)."""
        limit = min(self.step_timeout, self.run_timeout - self.used)
        t0 = time.monotonic()
        try:
            try:
                _send_step(self.req, *msg[1:]) if msg[0] == "step" else _send_obj(self.req, msg)
            except OSError:                  # it is gone already: say how
                raise self._ended(phase) from None
            reply = self._receive(limit, phase, layout or [])
            self.used += time.monotonic() - t0
            if reply is None or self.used > self.run_timeout:
                self.kill()
                which = (f"step_timeout = {self.step_timeout:g} s" if reply is None and limit == self.step_timeout
                         else f"run_timeout = {self.run_timeout:g} s (all its calls in this run)")
                raise ControllerProcessError(f"{self.label}: controller {self.name!r} ran past {which} {phase}: "
                                             "its process was killed")
        except BaseException:                # Ctrl-C included: nothing of it is left running
            self.kill()
            self.close()
            raise
        if reply[0] == "raised":
            raise RemoteError(*reply[1:])
        return reply

    def _receive(self, timeout: float, phase: str, layout: list) -> tuple | None:
        """The next reply, decoded (``layout``: as :meth:`call` takes it), read whole within
        ``timeout`` [s] (its length, then its body: a length with no body behind it is a
        timeout), the child's output passed on meanwhile; None at the time limit.
        :class:`ControllerProcessError` when the child is gone or sent what is no reply."""
        deadline = time.monotonic() + max(timeout, 0.0)
        buf = bytearray()
        while len(buf) < 4 or len(buf) < _LEN.unpack_from(buf)[0] + 4:
            if len(buf) >= 4 and _LEN.unpack_from(buf)[0] > REPLY_CAP:
                self.kill()
                raise ControllerProcessError(f"{self.label}: controller {self.name!r} sent a reply of "
                                             f"{_LEN.unpack_from(buf)[0]} bytes {phase}, more than the "
                                             f"{REPLY_CAP} a reply may have: its process was killed")
            ready = self.poller.poll(max(math.ceil((deadline - time.monotonic()) * 1000), 0))
            if not ready:
                return None
            if any(fd == self.out for fd, _ in ready):
                self._read_output()
            if any(fd == self.rep for fd, _ in ready):
                try:
                    more = os.read(self.rep, 1 << 16)
                except OSError:
                    more = b""
                if not more:
                    raise self._ended(phase)
                buf += more
        kind, body = bytes(buf[4:5]), memoryview(buf)[5:]
        try:
            return _decode_output(body, layout) if kind == b"U" else pickle.loads(body)
        except Exception as err:
            self.kill()
            raise ControllerProcessError(f"{self.label}: controller {self.name!r} sent a reply drillctl cannot "
                                         f"read {phase} ({type(err).__name__}): its process was killed") from None

    def _ended(self, phase: str) -> ControllerProcessError:
        """The error for a child that is gone (its last output drained first)."""
        self._drain(EXIT_GRACE)
        self.proc.join(EXIT_GRACE)
        code = self.proc.exitcode
        if code is None:
            self.kill()
            how = "closed its connection to drillctl"
        elif code < 0:
            how = f"was killed by signal {-code} ({signal.Signals(-code).name})" if -code in signal.valid_signals() \
                else f"was killed by signal {-code}"
        else:
            how = f"exited with code {code}"
        return ControllerProcessError(f"{self.label}: controller {self.name!r} {how} {phase} (its process ended: "
                                      "sys.exit, os._exit, a signal or a crash)")

    def _read_output(self) -> None:
        """One read of the child's output: shown up to :data:`OUTPUT_CAP` bytes, the rest counted;
        its terminal control characters escaped here (:func:`drillctl.text.terminal_safe`), in
        whichever process relays it (a sweep's worker too, whose streams are not the CLI's)."""
        try:
            data = os.read(self.out, 1 << 16)
        except OSError:
            data = b""
        if not data:
            self.poller.unregister(self.out)
            os.close(self.out)
            self.out = None
            return
        keep = data[:max(OUTPUT_CAP - self.kept, 0)]
        self.kept, self.total = self.kept + len(keep), self.total + len(data)
        if keep:
            sys.stderr.write(terminal_safe(self._decode.decode(keep)))
            sys.stderr.flush()

    def _drain(self, timeout: float) -> None:
        """Read the child's output until it is closed (the child ended) or ``timeout`` [s]."""
        deadline = time.monotonic() + timeout
        while self.out is not None:
            ready = select.select([self.out], [], [], max(deadline - time.monotonic(), 0.0))[0]
            if not ready:
                return
            self._read_output()

    def kill(self) -> None:
        _kill(self.proc)

    def close(self) -> None:
        """Ask the child to end, kill it if it does not within :data:`EXIT_GRACE`, and say how
        much of its output was not shown. Idempotent."""
        if self.alive:
            try:
                _send_obj(self.req, ("exit",))
            except OSError:
                pass
            deadline = time.monotonic() + EXIT_GRACE    # its output read until it ends (not until
            while self.out is not None and self.proc.exitcode is None and time.monotonic() < deadline:
                self._drain(0.02)                       # the pipe closes: what it started holds it)
            self.proc.join(max(deadline - time.monotonic(), 0.0))
        self.kill()
        self._drain(0.0)
        self._finalizer.cancel()
        for fd in (self.req, self.rep, self.out):
            if fd is not None:
                os.close(fd)
        self.req = self.rep = self.out = None
        if self.total > self.kept:
            sys.stderr.write(f"\n[{self.label}: its output was cut: {self.total} bytes printed, the first "
                             f"{self.kept} shown (the limit is {OUTPUT_CAP} bytes per process)]\n")
            sys.stderr.flush()
            self.total = self.kept


def _spec(cls: type, target: str | None, mode: str, name: str, params: dict, where: str,
          label: str) -> dict:
    """What :func:`_child_main` takes; ``cls_object`` is used when the child is forked (else the
    child imports ``target``, default the class's path)."""
    return {"cls": None, "cls_object": cls, "target": target or class_path(cls), "mode": mode, "name": name,
            "params": dict(params), "where": where, "label": label, "cwd": os.getcwd(), "path": list(sys.path)}


_RAISED = {"TypeError": TypeError, "ValueError": ValueError}


class IsolatedController(Controller):
    """A user's controller class run in a child process (what ``kind: python`` builds).

    Parameters
    ----------
    name : str
        The run's name.
    cls : type
        The user's class; built in the child as ``cls(name, **params)`` on every ``reset``.
    params : dict of str to Any or None, optional
        Keyword arguments of the class.
    where : str, optional
        The scenario key path of its entry (``controllers.2``), for messages.
    target : str or None, optional
        ``package.module:Name`` a spawned child imports (default: the class's own path; a
        forked child has the class itself).
    step_timeout, run_timeout : float, optional
        The limits of one call and of all calls of one run [s], > 0.

    The measurements go to the user's class as they come (``output_feedback``): a subclass of
    Controller estimates in its own ``step``, in its process, as it would in drillctl's.
    """

    output_feedback = True

    def __init__(self, name: str, cls: type, params: dict[str, Any] | None = None, where: str = "", *,
                 target: str | None = None, step_timeout: float = STEP_TIMEOUT, run_timeout: float = RUN_TIMEOUT):
        super().__init__(name)
        for key, v in (("step_timeout", step_timeout), ("run_timeout", run_timeout)):
            if not v > 0:
                raise ValueError(f"{key} must be > 0 s, not {v!r}")
        self.cls, self.params, self.where, self.target = cls, dict(params or {}), where, target
        self.step_timeout, self.run_timeout = float(step_timeout), float(run_timeout)
        self.who = f"{where} ({name}, {cls.__module__}.{cls.__qualname__})" if where else \
            f"{name} ({cls.__module__}.{cls.__qualname__})"
        self.info_fields = {}
        self._info: dict[str, np.ndarray] = {}
        self._layout: list = []
        self._child: _Child | None = None
        self._k = 0

    def _reset_impl(self, design: Design) -> None:
        if self._child is None or not self._child.alive:
            spec = _spec(self.cls, self.target, "wrapped", self.name, self.params, self.where, self.who)
            self._child = _Child(spec, self.step_timeout, self.run_timeout)
        self._child.used, self._k = 0.0, 0
        self._call(("construct",), "in its constructor")
        fields = self._call(("reset", design), "in reset")[1]
        self.info_fields = {str(k): tuple(v) for k, v in fields.items()}
        self._info = {k: np.zeros(s) for k, s in self.info_fields.items()}
        self._layout = _layout(self.info_fields)

    def _step_impl(self, eps: np.ndarray, f: np.ndarray, u_d: float) -> float:
        self._k += 1
        reply = self._call(("step", eps, f, float(u_d)), f"at step {self._k}", self._layout)
        self._info = reply[2]
        return reply[1]

    def _call(self, msg: tuple, phase: str, layout: list | None = None) -> tuple:
        if self._child is None:
            raise ControllerProcessError(f"{self.who}: its process has ended; reset starts a new one")
        try:
            return self._child.call(msg, phase, layout)
        except RemoteError as err:          # the exception the user's code (or a check) raised, as it was
            raise _RAISED.get(err.type_name, UserCodeError)(str(err)) from None
        except BaseException:
            self._child = None
            raise

    def info(self) -> dict[str, np.ndarray]:
        """The user's diagnostics of the last step, as the child's checks passed them.

        Returns
        -------
        dict of str to numpy.ndarray
            Each of the user's ``info_fields``, of its declared shape.
        """
        return self._info

    def close(self) -> None:
        """End the child (a run is over); the next ``reset`` starts a new one."""
        if self._child is not None:
            self._child.close()
            self._child = None


class RemoteInstance:
    """One instance of a user's controller class in a child process, called as the instance
    itself would be (``reset``, ``step``, ``info``, ``info_fields``): what check-controller's
    rules call. ``last_ns`` is the duration of the last step in the child [ns] and
    ``changed_inputs`` whether it changed its ``eps`` or ``f``; an error is a
    :class:`RemoteError` or :class:`ControllerProcessError` whose ``short`` says what happened.

    Parameters
    ----------
    cls : type
        The user's class, built in the child as ``cls(name, **params)`` when this is made.
    name : str
        The name the constructor is given.
    params : dict of str to Any or None, optional
        Keyword arguments of the class.
    target : str or None, optional
        ``package.module:Name`` a spawned child imports (default: the class's own path).
    label : str, optional
        The controller in messages (default: ``target`` or the class's path).
    step_timeout, run_timeout : float, optional
        The limits of one call and of all calls of one run [s].
    """

    def __init__(self, cls: type, name: str, params: dict[str, Any] | None = None, *, target: str | None = None,
                 label: str = "", step_timeout: float = STEP_TIMEOUT, run_timeout: float = RUN_TIMEOUT):
        spec = _spec(cls, target, "raw", name, dict(params or {}), "", label or (target or class_path(cls)))
        self._child = _Child(spec, step_timeout, run_timeout)
        self.last_ns, self.changed_inputs, self._k = 0, False, 0
        self.info_fields = self._child.call(("construct",), "in its constructor")[1]

    def reset(self, design: Design) -> None:
        """The instance's ``reset(design)``, in the child; reads its ``info_fields`` again.

        Parameters
        ----------
        design : Design
            What it is designed on.
        """
        self._k = 0
        self.info_fields = self._child.call(("reset", design), "in reset")[1]

    def step(self, eps: np.ndarray, f: np.ndarray, u_d: float) -> float:
        """The instance's ``step``, in the child; sets ``last_ns`` and ``changed_inputs``.

        Parameters
        ----------
        eps : numpy.ndarray
            Error ε [rad, rad/s, N m] (or the measured outputs).
        f : numpy.ndarray
            Measured disturbances [N m].
        u_d : float
            Operating-point voltage [V].

        Returns
        -------
        float
            What it returned, checked as a finite voltage [V] (not saturated).
        """
        self._k += 1
        _, u, self.last_ns, changed = self._child.call(("step", eps, f, float(u_d)), f"at step {self._k}")
        self.changed_inputs = self.changed_inputs or changed
        return u

    def info(self) -> dict[str, np.ndarray]:
        """The instance's ``info()``, in the child (a dict required, its shapes not checked).

        Returns
        -------
        dict of str to numpy.ndarray
            Its diagnostics, each made an array.
        """
        return self._child.call(("info",), "in info()")[1]

    def close(self) -> None:
        """End the child."""
        self._child.close()
