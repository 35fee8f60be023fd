"""A planar frame for limit analysis (Part I) as validated data.

Nodes (x, y; optionally a pin joint, ``hinge = true``, where every member
end is free to rotate), members (end nodes, E, A, I, plastic moment Mp, and
optional end releases), supports (which of x, y, rz are fixed), the
reference load (forces and moments at nodes, scaled by the load factor) and
the control degree of freedom whose deflection the load-deflection curve
follows.  All numbers are in one consistent force-length unit system named
by ``units`` (``"kip-in"``: kips, inches; E in ksi, I in in^4, Mp in kip-in).

A frame is made from TOML (`Frame.from_toml`) or by the builders of
`reference.frames.builders`; validation happens once, when it is made, and
a fault raises `DeckError` with a one-line message.

References
----------
.. [1] R. P. Mayor, C. M. Theiss and D. J. Schuring, "Basic Research in Automobile
   Crashworthiness -- Analytical Studies", Cornell Aeronautical Laboratory, CAL Report
   No. YB-2684-V-5, Buffalo, NY, November 1969.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, replace
from typing import Mapping

from reference.core import DeckError, parse_toml, text_value
from reference.units import force_length_scales

DOFS = ("x", "y", "rz")
"""Degrees of freedom of a node, in order: translations along x and y, rotation about z."""


@dataclass(frozen=True)
class Node:
    id: int
    x: float
    y: float
    hinge: bool = False
    """A pin joint: every member end at this node is free to rotate."""


@dataclass(frozen=True)
class Member:
    id: int
    i: int
    j: int
    E: float
    A: float
    I: float
    Mp: float
    release_i: bool = False
    """A permanent pin at end i (no moment)."""
    release_j: bool = False


@dataclass(frozen=True)
class Support:
    node: int
    fix: tuple[str, ...]


@dataclass(frozen=True)
class Load:
    node: int
    fx: float = 0.0
    fy: float = 0.0
    mz: float = 0.0


@dataclass(frozen=True)
class Frame:
    nodes: tuple[Node, ...]
    members: tuple[Member, ...]
    supports: tuple[Support, ...]
    loads: tuple[Load, ...]
    control: tuple[int, str]
    """(node, dof) whose deflection the load-deflection curve follows."""
    units: str = ""
    title: str = ""
    node_index: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name in ("nodes", "members", "supports", "loads"):
            object.__setattr__(self, name, tuple(getattr(self, name)))
        object.__setattr__(self, "control", tuple(self.control))
        object.__setattr__(self, "node_index", {n.id: k for k, n in enumerate(self.nodes)})
        validate(self)

    def rotated(self, angle_deg: float) -> Frame:
        """The frame with every reference force turned by `angle_deg` (counterclockwise);
        moments unchanged: a change of impact direction, as Part I varies it."""
        if not math.isfinite(angle_deg) or abs(angle_deg) > 360:
            raise DeckError(f"angle = {angle_deg!r} deg is out of range; valid range [-360, 360] deg")
        c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
        loads = tuple(replace(p, fx=c * p.fx - s * p.fy, fy=s * p.fx + c * p.fy) for p in self.loads)
        return replace(self, loads=loads)

    @classmethod
    def from_toml(cls, text: str, source: str = "frame") -> Frame:
        """A frame from TOML: units, title, [[node]], [[member]], [[support]], [[load]], [control]."""
        data = parse_toml(text, source)
        known = {"units", "title", "node", "member", "support", "load", "control"}
        unknown = sorted(set(data) - known)
        if unknown:
            raise DeckError(f"{source}: unknown key {unknown[0]!r}; valid: {', '.join(sorted(known))}")
        for table in ("node", "member", "support", "load"):
            if not isinstance(data.get(table, []), list):
                raise DeckError(f"{source}: {table} must be an array of tables [[{table}]]")
        nodes = [Node(**_entry(e, source, "node", ("id", "x", "y"), ("hinge",)))
                 for e in data.get("node", [])]
        members = [Member(**_entry(e, source, "member", ("id", "i", "j", "E", "A", "I", "Mp"),
                                   ("release_i", "release_j"))) for e in data.get("member", [])]
        supports = []
        for e in data.get("support", []):
            entry = _entry(e, source, "support", ("node", "fix"), ())
            fix = entry["fix"] if isinstance(entry["fix"], list) else [entry["fix"]]
            supports.append(Support(entry["node"], tuple(fix)))
        loads = [Load(**_entry(e, source, "load", ("node",), ("fx", "fy", "mz"))) for e in data.get("load", [])]
        control = data.get("control")
        if not isinstance(control, Mapping) or set(control) != {"node", "dof"}:
            raise DeckError(f"{source}: [control] needs node and dof (one of {', '.join(DOFS)})")
        control = _entry(control, source, "control", ("node", "dof"), ())
        units, title = (text_value(data.get(key, ""), key, source) for key in ("units", "title"))
        return cls(nodes, members, supports, loads, (control["node"], control["dof"]), units=units, title=title)

    def to_toml(self) -> str:
        """The frame as TOML in the schema of `from_toml`."""
        out = [f"units = {json.dumps(self.units)}", f"title = {json.dumps(self.title)}", ""]
        for n in self.nodes:
            out.append(f"[[node]]\nid = {n.id}\nx = {n.x!r}\ny = {n.y!r}" + ("\nhinge = true" if n.hinge else ""))
        for m in self.members:
            extra = "".join(f"\n{k} = true" for k in ("release_i", "release_j") if getattr(m, k))
            out.append(f"[[member]]\nid = {m.id}\ni = {m.i}\nj = {m.j}\nE = {m.E!r}\nA = {m.A!r}\n"
                       f"I = {m.I!r}\nMp = {m.Mp!r}{extra}")
        for s in self.supports:
            out.append(f"[[support]]\nnode = {s.node}\nfix = {json.dumps(list(s.fix))}")
        for p in self.loads:
            out.append(f"[[load]]\nnode = {p.node}\nfx = {p.fx!r}\nfy = {p.fy!r}\nmz = {p.mz!r}")
        out.append(f'[control]\nnode = {self.control[0]}\ndof = "{self.control[1]}"')
        return "\n\n".join(out) + "\n"


MAX_MAGNITUDE = 1e15
"""The largest magnitude of a coordinate, section property or load [frame units]: beyond
it the stiffness products leave float64's range."""
_TYPES = {"id": "integer", "i": "integer", "j": "integer", "node": "integer", "x": "number",
          "y": "number", "E": "number", "A": "number", "I": "number", "Mp": "number", "fx": "number",
          "fy": "number", "mz": "number", "hinge": "boolean", "release_i": "boolean",
          "release_j": "boolean", "fix": "list of dof names", "dof": "dof name"}
"""The TOML type each key of a frame must have (booleans are TOML's true/false)."""


def field_unit(name: str, units: str) -> str:
    """The unit of a frame quantity in the frame's units ("kip-in": E in kip/in^2 ...); ''
    for a frame in unnamed consistent units."""
    force, _, length = units.partition("-")
    if not units:
        return ""
    return {"E": f"{force}/{length}^2", "A": f"{length}^2", "I": f"{length}^4", "Mp": f"{force}-{length}",
            "x": length, "y": length, "fx": force, "fy": force, "mz": f"{force}-{length}"}.get(name, "")


def _typed(key: str, value, where: str, source: str):
    kind = _TYPES[key]
    ok = {"integer": isinstance(value, int) and not isinstance(value, bool),
          "number": isinstance(value, (int, float)) and not isinstance(value, bool),
          "boolean": isinstance(value, bool),
          "dof name": isinstance(value, str),
          "list of dof names": isinstance(value, str) or (isinstance(value, list)
                                                         and all(isinstance(v, str) for v in value))}[kind]
    if not ok:
        raise DeckError(f"{source}: {where}: {key} = {value!r} is not a{'n' if kind[0] == 'i' else ''} "
                        f"{kind}" + (" (TOML true or false)" if kind == "boolean" else ""))
    return value


def _entry(e, source: str, table: str, required: tuple, optional: tuple) -> dict:
    if not isinstance(e, Mapping):
        raise DeckError(f"{source}: [[{table}]] entries must be tables")
    label = e.get("id", e.get("node", "?"))
    where = f"[[{table}]] {label if isinstance(label, int) and not isinstance(label, bool) else '?'}"
    unknown = sorted(set(e) - set(required) - set(optional))
    if unknown:
        raise DeckError(f"{source}: {where}: unknown key {unknown[0]!r}; valid: "
                        f"{', '.join(required + optional)}")
    missing = [k for k in required if k not in e]
    if missing:
        raise DeckError(f"{source}: {where}: {missing[0]!r} is missing")
    return {k: _typed(k, v, where, source) for k, v in e.items()}


def _in_range(value, what: str, unit: str, *, positive: bool) -> None:
    if not math.isfinite(value) or abs(value) > MAX_MAGNITUDE or (positive and value <= 0):
        valid = f"(0, {MAX_MAGNITUDE:g}]" if positive else f"[-{MAX_MAGNITUDE:g}, {MAX_MAGNITUDE:g}]"
        raise DeckError(f"{what} = {value!r} {unit} is out of range; valid range {valid} {unit}"
                        .replace("  ", " ").rstrip())


MAX_STIFFNESS_SPAN = 1e12
"""The largest ratio of one member stiffness term (EA/L, EI/L^3) to another in one frame."""


def _stiffness_span(frame: Frame, where: dict) -> tuple[float, str, str]:
    """The ratio of the largest member stiffness term (EA/L or EI/L^3) to the smallest,
    and which they are."""
    terms = []
    for m in frame.members:
        (xi, yi), (xj, yj) = where[m.i], where[m.j]
        length = math.hypot(xj - xi, yj - yi)
        terms += [(m.E * m.A / length, f"EA/L of member {m.id}"), (m.E * m.I / length ** 3, f"EI/L^3 of member {m.id}")]
    (high, stiffest), (low, softest) = max(terms), min(terms)
    return high / low, stiffest, softest


def validate(frame: Frame) -> None:
    """Check a frame; raise DeckError on the first fault.  (A frame that is a mechanism
    before any hinge forms is found by the analysis, which needs its stiffness.)"""
    if frame.units:
        try:
            force_length_scales(frame.units)
        except ValueError as exc:
            raise DeckError(str(exc)) from None
    unit = lambda name: field_unit(name, frame.units)  # noqa: E731
    ids = [n.id for n in frame.nodes]
    if not ids:
        raise DeckError("a frame needs nodes")
    if len(set(ids)) != len(ids):
        raise DeckError(f"node ids {ids} repeat one")
    for n in frame.nodes:
        for name in ("x", "y"):
            _in_range(getattr(n, name), f"node {n.id}: {name}", unit(name), positive=False)
    mids = [m.id for m in frame.members]
    if not mids:
        raise DeckError("a frame needs members")
    if len(set(mids)) != len(mids):
        raise DeckError(f"member ids {mids} repeat one")
    where = {n.id: (n.x, n.y) for n in frame.nodes}
    for m in frame.members:
        for end in (m.i, m.j):
            if end not in where:
                raise DeckError(f"member {m.id}: node {end!r} does not exist; nodes are {sorted(ids)}")
        (xi, yi), (xj, yj) = where[m.i], where[m.j]
        if math.hypot(xj - xi, yj - yi) == 0:
            raise DeckError(f"member {m.id}: zero length (nodes {m.i} and {m.j} coincide)")
        for name in ("E", "A", "I", "Mp"):
            _in_range(getattr(m, name), f"member {m.id}: {name}", unit(name), positive=True)
    span, stiffest, softest = _stiffness_span(frame, where)
    if span > MAX_STIFFNESS_SPAN:
        raise DeckError(f"the members' stiffnesses span a factor {span:.2g} ({stiffest} to {softest}); valid: "
                        f"at most {MAX_STIFFNESS_SPAN:g}, beyond which float64 cannot resolve the softer "
                        "members (the analysis would see a mechanism)")
    seen: dict[tuple[float, float], int] = {}
    for n in frame.nodes:
        other = seen.setdefault((n.x, n.y), n.id)
        if other != n.id:
            raise DeckError(f"nodes {other} and {n.id} are both at ({n.x:g}, {n.y:g}) {unit('x')}; a joint "
                            "is one node (use hinge = true on it for a pin)".replace(" ;", ";"))
    fixed = set()
    for s in frame.supports:
        if s.node not in where:
            raise DeckError(f"support on node {s.node!r}: no such node; nodes are {sorted(ids)}")
        for d in s.fix:
            if d not in DOFS:
                raise DeckError(f"support on node {s.node}: unknown dof {d!r}; valid: {', '.join(DOFS)}")
            fixed.add((s.node, d))
    if not frame.loads or all(p.fx == 0 and p.fy == 0 and p.mz == 0 for p in frame.loads):
        raise DeckError("the frame has no load: give at least one [[load]] with fx, fy or mz")
    for p in frame.loads:
        if p.node not in where:
            raise DeckError(f"load on node {p.node!r}: no such node; nodes are {sorted(ids)}")
        for name in ("fx", "fy", "mz"):
            _in_range(getattr(p, name), f"load on node {p.node}: {name}", unit(name), positive=False)
    if all((p.node, d) in fixed for p in frame.loads for d, v in zip(DOFS, (p.fx, p.fy, p.mz)) if v != 0):
        raise DeckError("every load acts on a dof that a support fixes, so it moves nothing; "
                        "load a free dof")
    node, dof = frame.control
    if node not in where:
        raise DeckError(f"control node {node!r} does not exist; nodes are {sorted(ids)}")
    if dof not in DOFS:
        raise DeckError(f"control dof {dof!r} is unknown; valid: {', '.join(DOFS)}")
    if (node, dof) in fixed:
        raise DeckError(f"the control dof {dof} of node {node} is fixed by a support; choose a free dof")
