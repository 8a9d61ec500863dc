"""drillctl.pickled.renewed: what came through pickle, made anew (its speed: benchmarks/unpickled.py)."""
from __future__ import annotations

import dataclasses
import enum
import pickle
from pathlib import Path

import numpy as np

from drillctl.core.simulate import simulate
from drillctl.pickled import renewed
from drillctl.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]


def _drillctl_objects(obj, seen=None) -> list:
    """Every drillctl instance reachable through attributes, tuples, lists and dicts."""
    seen = {} if seen is None else seen
    if id(obj) in seen:
        return []
    seen[id(obj)] = obj
    if isinstance(obj, (tuple, list)):
        return [o for x in obj for o in _drillctl_objects(x, seen)]
    if isinstance(obj, dict):
        return [o for x in obj.values() for o in _drillctl_objects(x, seen)]
    if type(obj).__module__.startswith("drillctl.") and hasattr(obj, "__dict__"):
        return [obj] + [o for x in vars(obj).values() for o in _drillctl_objects(x, seen)]
    return []


def test_renewed_objects_are_new_instances_with_the_same_attributes_and_simulate_the_same():
    """A scenario's problem and controllers, unpickled then renewed: every drillctl object in
    them is a new instance of the same class with equal attributes (other objects, numpy
    arrays, are the very same); they simulate exactly what the objects as built simulate."""
    scn = load_scenario(ROOT / "scenarios" / "step_friction.yaml", ["duration=0.5"])
    built = (scn.to_problem(), scn.build_controllers())
    loaded = pickle.loads(pickle.dumps(built, protocol=pickle.HIGHEST_PROTOCOL))
    new = renewed(loaded)
    before, after = _drillctl_objects(loaded), _drillctl_objects(new)
    assert len(before) == len(after) >= 6              # problem, plant, friction schedule(s), 2 controllers, ...
    assert not {id(o) for o in before} & {id(o) for o in after}
    for a, b in zip(before, after):
        assert type(a) is type(b)
        assert vars(a).keys() == vars(b).keys()
        for k, v in vars(a).items():
            w = vars(b)[k]
            if type(v).__module__.startswith("drillctl."):
                assert type(w) is type(v) and w is not v
            elif isinstance(v, np.ndarray):
                assert w is v
            else:
                assert w == v or (v != v and w != w), k
    assert new[0].Q is loaded[0].Q
    for c_built, c_new in zip(built[1], new[1]):
        a, b = simulate(built[0], c_built), simulate(new[0], c_new)
        for f in dataclasses.fields(a):
            x, y = getattr(a, f.name), getattr(b, f.name)
            if isinstance(x, np.ndarray) and f.name != "ctrl_ns":
                np.testing.assert_array_equal(x, y, err_msg=f.name)


@dataclasses.dataclass
class _Node:                       # a drillctl-like object for the sharing and cycle cases
    value: object = None
    other: object = None


_Node.__module__ = "drillctl.tests_only"


def test_renewed_keeps_shared_objects_shared_and_follows_cycles():
    leaf = _Node(1.5)
    root = _Node([leaf, leaf], {"a": (leaf,)})
    root.value.append(root)                            # a cycle through a list
    root.value.append(root.value)                      # a list in itself
    leaf.other = root.other                            # a dict met twice
    new = renewed(root)
    assert new is not root and new.value[0] is new.value[1] is new.other["a"][0] is not leaf
    assert new.value[2] is new and new.value[0].value == 1.5
    assert new.value[3] is new.value is not root.value and new.value[0].other is new.other is not root.other
    assert renewed("text") == "text" and renewed(None) is None


class _Kind(enum.Enum):
    A = "a"


class _Text(str):
    pass


class _Slotted:
    __slots__ = ("a", "__dict__")

    def __init__(self):
        self.a, self.b = 1, 2


for _cls in (_Kind, _Text, _Slotted):
    _cls.__module__ = "drillctl.tests_only"


def test_renewed_keeps_what_it_cannot_copy_plainly():
    """An Enum member, a subclass of a built-in type and an object with slots, all of drillctl
    modules, are kept as they are (copying them attribute by attribute would lose or break them)."""
    kept = [_Kind.A, _Text("advance_smooth"), _Slotted()]
    new = renewed(_Node(kept))
    assert all(a is b for a, b in zip(new.value, kept))
    assert new.value[1] == "advance_smooth" and new.value[2].a == 1
