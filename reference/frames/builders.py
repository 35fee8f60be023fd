"""Builders for the common frames: a new configuration in a few arguments (Part I, Sec. 3).

Every builder takes a `Section` (E, A, I, Mp) -- or one for the beams and
one for the columns -- and returns a validated `Frame`; the loads are the
reference load (scaled by the load factor in the analysis).  Coordinates: x
to the right, y up; gravity loads are -y.
"""

from __future__ import annotations

from typing import NamedTuple

from reference.frames.frame import Frame, Load, Member, Node, Support

FIXED = ("x", "y", "rz")
PINNED = ("x", "y")
ROLLER = ("y",)
SUPPORTS = {"fixed": FIXED, "pinned": PINNED, "roller": ROLLER, "free": ()}


class Section(NamedTuple):
    """A member's properties: modulus E, area A, second moment I, plastic moment Mp."""

    E: float
    A: float
    I: float
    Mp: float


def _members(pairs, section: Section, start: int = 1) -> list[Member]:
    return [Member(start + k, i, j, *section) for k, (i, j) in enumerate(pairs)]


def beam(length: float, section: Section, *, load_at: float = 0.5, ends=("fixed", "fixed"),
         load: float = 1.0, units: str = "", title: str = "") -> Frame:
    """A straight beam with a point load `load` (downward) at `load_at` of its length.

    ``ends`` are the supports at x = 0 and x = length: fixed, pinned, roller or free.
    """
    if not 0 < load_at < 1:
        raise ValueError(f"load_at = {load_at!r} must lie in (0, 1)")
    nodes = [Node(1, 0.0, 0.0), Node(2, load_at * length, 0.0), Node(3, length, 0.0)]
    supports = [Support(n, SUPPORTS[kind]) for n, kind in ((1, ends[0]), (3, ends[1])) if SUPPORTS[kind]]
    return Frame(nodes, _members([(1, 2), (2, 3)], section), supports, [Load(2, fy=-load)], (2, "y"),
                 units, title or f"{ends[0]}-{ends[1]} beam, load at {load_at:g} of the span")


def portal(span: float, height: float, section: Section, *, columns: Section | None = None,
           horizontal: float = 1.0, vertical: float = 0.0, bases: str = "fixed",
           units: str = "", title: str = "") -> Frame:
    """A single-bay portal: columns `height`, beam `span`, a horizontal load at the top
    of the left column and a vertical (downward) load at mid-span."""
    columns = columns or section
    nodes = [Node(1, 0.0, 0.0), Node(2, 0.0, height), Node(3, span / 2, height), Node(4, span, height),
             Node(5, span, 0.0)]
    members = (_members([(1, 2)], columns) + _members([(2, 3), (3, 4)], section, 2)
               + _members([(4, 5)], columns, 4))
    loads = [Load(2, fx=horizontal)] + ([Load(3, fy=-vertical)] if vertical else [])
    return Frame(nodes, members, [Support(1, SUPPORTS[bases]), Support(5, SUPPORTS[bases])], loads,
                 (2, "x"), units, title or f"portal {span:g} x {height:g}, H = {horizontal:g}, V = {vertical:g}")


def multi_bay(bays: int, storeys: int, span: float, height: float, section: Section, *,
              columns: Section | None = None, horizontal: float = 1.0, vertical: float = 1.0,
              units: str = "", title: str = "") -> Frame:
    """A frame of `bays` bays and `storeys` storeys with fixed bases: at every floor a
    horizontal load at the left end and a vertical (downward) load at each beam's mid-span.
    The control is the top-left node's sway."""
    if bays < 1 or storeys < 1:
        raise ValueError("a multi-bay frame needs at least one bay and one storey")
    columns = columns or section
    nodes, members, loads = [], [], []
    grid = {}
    nid = 1
    for level in range(storeys + 1):
        for col in range(bays + 1):
            nodes.append(Node(nid, col * span, level * height))
            grid[level, col] = nid
            nid += 1
    mid = {}
    for level in range(1, storeys + 1):
        for bay in range(bays):
            nodes.append(Node(nid, (bay + 0.5) * span, level * height))
            mid[level, bay] = nid
            nid += 1
    mid_id = 1
    for level in range(storeys):
        for col in range(bays + 1):
            members.append(Member(mid_id, grid[level, col], grid[level + 1, col], *columns))
            mid_id += 1
    for level in range(1, storeys + 1):
        for bay in range(bays):
            for a, b in ((grid[level, bay], mid[level, bay]), (mid[level, bay], grid[level, bay + 1])):
                members.append(Member(mid_id, a, b, *section))
                mid_id += 1
            if vertical:
                loads.append(Load(mid[level, bay], fy=-vertical))
        if horizontal:
            loads.append(Load(grid[level, 0], fx=horizontal))
    supports = [Support(grid[0, col], FIXED) for col in range(bays + 1)]
    return Frame(nodes, members, supports, loads, (grid[storeys, 0], "x"), units,
                 title or f"{bays}-bay, {storeys}-storey frame")


def gable(span: float, height: float, rise: float, section: Section, *, columns: Section | None = None,
          horizontal: float = 0.0, vertical: float = 1.0, units: str = "", title: str = "") -> Frame:
    """A pitched portal (gable frame) with fixed bases: columns `height`, a ridge `rise`
    above the eaves at mid-span; a horizontal load at the left eave and a vertical
    (downward) load at the ridge."""
    columns = columns or section
    nodes = [Node(1, 0.0, 0.0), Node(2, 0.0, height), Node(3, span / 2, height + rise),
             Node(4, span, height), Node(5, span, 0.0)]
    members = (_members([(1, 2)], columns) + _members([(2, 3), (3, 4)], section, 2)
               + _members([(4, 5)], columns, 4))
    loads = ([Load(2, fx=horizontal)] if horizontal else []) + ([Load(3, fy=-vertical)] if vertical else [])
    return Frame(nodes, members, [Support(1, FIXED), Support(5, FIXED)], loads, (3, "y"), units,
                 title or f"gable {span:g} x {height:g}, rise {rise:g}")


def bumper(width: float, depth: float, bar: Section, bracket: Section, *, brackets: float = 0.5,
           splay: float = 0.0, strut: Section | None = None, divisions: int = 8, load: float = 1.0,
           angle: float = 0.0, units: str = "", title: str = "") -> Frame:
    """A bumper bar across the car's front on two brackets to fixed supports behind it.

    The bar runs along x over `width` at y = 0, in `divisions` equal segments.  The
    brackets leave the bar at x = +-`brackets` * width / 2 and run back to supports at
    y = -`depth`, `splay` further out (a negative splay leans them inwards); the supports
    are fixed (the report's welded plate).  With a `strut` section, a strut also runs from
    each end of the bar to its bracket's support.  The impact load (`load`, rearwards, -y)
    acts at the bar's centre, turned by `angle` degrees; the control is the centre's
    rearward deflection.
    """
    if divisions % 2 or divisions < 4:
        raise ValueError("divisions must be an even number >= 4 (a node at the centre)")
    half = width / 2
    xs = [-half + k * width / divisions for k in range(divisions + 1)]
    nodes = [Node(k + 1, x, 0.0) for k, x in enumerate(xs)]
    members = _members([(k + 1, k + 2) for k in range(divisions)], bar)
    centre = divisions // 2 + 1
    supports = []
    for side in (-1, 1):
        k = min(range(len(xs)), key=lambda n: abs(xs[n] - side * brackets * half))
        root = len(nodes) + 1
        nodes.append(Node(root, xs[k] + side * splay, -depth))
        members += _members([(k + 1, root)], bracket, len(members) + 1)
        if strut is not None:
            end = 1 if side < 0 else divisions + 1
            members += _members([(end, root)], strut, len(members) + 1)
        supports.append(Support(root, FIXED))
    frame = Frame(nodes, members, supports, [Load(centre, fy=-load)], (centre, "y"), units,
                  title or f"bumper {width:g} wide on brackets {depth:g} deep")
    return frame.rotated(angle) if angle else frame
