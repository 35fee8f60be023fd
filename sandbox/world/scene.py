"""A scene of the open sandbox: vehicles, occupants, barriers and the contact law, validated.

A scene is read from TOML (`Scene.from_toml`) in US or SI units and held in the
model's units (lb, in, s, rad; masses in lb-s^2/in).  Every key is checked once,
when the scene is made: an unknown key, a wrong type (a TOML string where a number
belongs, a number where a boolean does), a value out of range, two bodies that
overlap at t = 0, an occupant or compartment outside its vehicle, vehicles on both
sides of a wall -- each stops with a one-line `InputError` naming the key, its value,
its unit and the valid range.

The file (independent checks write such files, so the names are fixed)::

    title = "..."
    units = "US"              # US: lb, in, s, deg, mph, lb/in, lb-s^2-in.  SI: kg, m, s, deg, km/h, N/m, kg-m^2
    [run]
    dt = 0.0005               # s
    stop = 3.0                # s; the run also ends when every vehicle is at rest
    print_period = 0.01       # s, rows of the CSV; a whole number of steps
    [[vehicle]]
    name = "struck"
    weight = 3700             # lb (SI: mass = kg)
    yaw_inertia = 33800       # default: the box's, m (length^2 + width^2) / 12
    length = 190
    width = 78
    cg_to_front = 95          # CG to the front end (default: half the length)
    cg_to_front_axle = 48     # defaults: 0.3 length each, within the car
    cg_to_rear_axle = 72
    track = 62                # default 0.85 width
    position = [0.0, 0.0]     # CG, ground frame: X, Y as the report's space frame
    heading = 0.0             # deg, from X towards Y
    speed = 0.0               # along the heading
    lateral_speed = 0.0       # optional, towards the vehicle's right
    yaw_rate = 0.0            # deg/s, optional
    [vehicle.crush]           # faces: front, rear, left, right; a face left out gets the
    right = { stiffness = 4000, limit = 60000 }   # report's production car (front/rear 4000
    # front = { curve = [[0, 0], [2, 30000], [10, 45000]] }   # lb/in to 120000 lb, sides
    # front = { curve = "bumper.crush.toml" }                  # 4000 to 60000)
    # front = { curve = [[0, 0], [10, 900]], per_width = true } # lb/in of width
    # front = { A = 300, B = 90 }                             # per unit width (CRASH3)
    # any face also: restitution = 0.15   (0, or 0.001 <= e < 1; default 0, the report's plastic
    #                                      unloading)
    #                crushable_depth = 30 (in; default half the face-to-CG distance for
    #                                      front and rear, 0.7 of it for the sides)
    strips = 20               # strips across each face (1 to 500)
    [vehicle.tires]
    law = "report"            # stiffness [lb/deg per axle], limit [lb per axle]; or
    stiffness = 100           # "friction_circle": cornering_stiffness [lb/deg per tire], mu,
    limit = 500               # braking (0 rolling free, 1 locked); or "none"
    [[occupant]]
    name = "driver"           # default "occupant"
    vehicle = "struck"
    weight = 160
    position = [6.0, -22.0]   # from the vehicle's CG, in its frame
    restraint = { stiffness = 1200, limit = 1e6, damping = 0 }   # damping lb-s/in (the report: 0)
    compartment = { rear = 6, front = 18, left = 4, right = 48 }
    walls = "pass"            # or "contact" (restitution, friction, radius)
    coupled = true            # the restraint's pull acts back on the vehicle (the report: false)
    intrusion = true          # the walls move in with their side's crush at the occupant (the
                              # report's fixed limits: false)
    [[barrier]]
    kind = "wall"             # start = [x, y], end = [x, y]; the vehicles' side is open
    name = "wall"             # default "barrier k"; a name no vehicle or occupant has
    start = [400.0, -300.0]
    end = [400.0, 300.0]
    # kind = "pole": center = [x, y], radius = 6
    [contact]
    side_stiffness = 6000     # the report's side law; or friction = 0.3 (Coulomb)
    side_limit = 120000

The vehicle frame is the report's (Fig. III-1): x forward, y to the right, yaw
from x towards y.

The step is checked against the stiffest contact the scene can make (`check_step`): a
dt that leaves fewer than `STEPS_PER_CONTACT` steps in half a period of a face's
stiffest slope (on its vehicle's mass against a barrier, two faces in series on the
pair's reduced mass) is refused, naming the face, and so is a scene whose bodies could
close by more than half of a face's reserve (its face-to-CG distance less its
crushable depth) within one step.
"""

from __future__ import annotations

import itertools
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from reference import units
from reference.core import Field, InputError, num, parse_toml, shown, text_value
from reference.units import scene_factor, scene_unit
from reference.world.crush import stiffest_response
from reference.world.registry import FACE_LAWS, RESTRAINT_LAWS, TANGENTIAL_LAWS, TIRE_LAWS, Law, Param
from sandbox.world import geometry

UNIT_SYSTEMS = ("US", "SI")
FACES = ("front", "right", "rear", "left")
"""The faces of a vehicle box, in the order of `geometry.box` (FACE_FRONT ...)."""
PRODUCTION = {"front": (4000.0, 120000.0), "rear": (4000.0, 120000.0), "left": (4000.0, 60000.0),
              "right": (4000.0, 60000.0)}
"""A face left out: the report's production car (stiffness [lb/in], limit [lb]; the Appendix
A deck, lines 20-23)."""
DEFAULT_TIRES = {"law": "friction_circle"}
"""Tires left out: a friction circle per wheel with its defaults (250 lb/deg per tire, mu 0.8,
rolling free)."""
CRUSHABLE = {"front": 0.5, "rear": 0.5, "left": 0.7, "right": 0.7}
"""A face's crushable depth left out: this share of the distance from the face to the CG (the
front and rear half of their overhang from the CG, a side 70 % of the half-width: 47.5 in
for a 190 in car, 27.3 in for a 78 in wide one)."""
STRIPS = 20
"""Strips across each face unless ``crush.strips`` says otherwise."""
STEPS_PER_CONTACT = 20
"""The least number of steps in half a period of the stiffest contact a scene can make:
with fewer the first-order step misses the largest crush by more than about 1 %
(`tests/world/test_closed_forms.py` measures it)."""
RUN_LIMITS = {"dt": 0.01, "stop": 600.0, "print_period": 600.0}
"""The largest [run] dt, stop and print_period [s] (each above 0)."""
MAX_SIZE = 1e5
"""The largest coordinate of a scene [in]: about 2.5 km."""


@dataclass(frozen=True)
class Face:
    """One face's crush law: a law of `FACE_LAWS` (report, curve, campbell) with its
    parameters (model units), its restitution and the depth past which it bottoms out."""

    law: str
    values: dict
    restitution: float = 0.0
    crushable_depth: float = math.inf

    def curve(self):
        """The face's law as a `reference.world.FaceCurve`."""
        return FACE_LAWS[self.law].build(self.values)

    def residual(self, crush):
        """What of a residual crush along the face's curve [in] is its residual crush as its law
        measures it: for Campbell's A, B the total deformation less A/B (CRASH3's C), for the
        others the crush itself."""
        residual = FACE_LAWS[self.law].traits.get("residual")
        return residual(self.values, crush) if residual else np.asarray(crush)


@dataclass(frozen=True)
class Tires:
    """A vehicle's tires: a law of `TIRE_LAWS` ("report" per axle, "friction_circle" per
    wheel, "none") and its parameters (model units)."""

    law: str
    values: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Vehicle:
    """A vehicle in the model's units: a box of `length` x `width`, its CG `cg_to_front`
    behind the front end."""

    name: str
    mass: float
    yaw_inertia: float
    length: float
    width: float
    cg_to_front: float
    cg_to_front_axle: float
    cg_to_rear_axle: float
    track: float
    position: tuple[float, float]
    heading: float
    speed: float
    lateral_speed: float
    yaw_rate: float
    faces: dict[str, Face]
    tires: Tires
    strips: int = STRIPS
    """Strips across each face (`crush.strips`)."""

    @property
    def weight(self) -> float:
        """[lb]: mass times the report's g."""
        return self.mass * units.G

    @property
    def reach(self) -> dict[str, float]:
        """Each face's distance from the CG [in]."""
        return {"front": self.cg_to_front, "rear": self.length - self.cg_to_front, "left": self.width / 2,
                "right": self.width / 2}

    def outline(self) -> list[geometry.Point]:
        """The box in the vehicle's frame, counter-clockwise, faces in the order of `FACES`."""
        return geometry.box(self.cg_to_front, self.width / 2, self.length - self.cg_to_front)

    def ground_outline(self) -> list[geometry.Point]:
        """The box at t = 0 in ground coordinates."""
        return geometry.to_ground(self.outline(), self.position, self.heading)


@dataclass(frozen=True)
class Occupant:
    """An occupant: a point mass on its restraint, inside its compartment, in `vehicle`."""

    name: str
    vehicle: str
    mass: float
    position: tuple[float, float]
    """From the vehicle's CG, in its frame [in]."""
    restraint_stiffness: float
    restraint_limit: float
    compartment: tuple[float, float, float, float]
    """Distances of the rear, front, left and right walls from `position` [in]."""
    walls: str
    restitution: float
    friction: float
    radius: float
    coupled: bool
    restraint_damping: float = 0.0
    """Viscous damping along the belt [lb-s/in] (0: the report)."""
    intrusion: bool = True
    """The compartment's walls move in with the crush of their side of the vehicle at the
    occupant's station; False: the report's fixed limits."""


@dataclass(frozen=True)
class Barrier:
    """A rigid wall along a segment, thick on the side away from the vehicles, or a pole."""

    kind: str
    name: str
    """As given (letters, digits, _ and -), else "barrier k" for the k-th [[barrier]]."""
    start: tuple[float, float] = (0.0, 0.0)
    end: tuple[float, float] = (0.0, 0.0)
    center: tuple[float, float] = (0.0, 0.0)
    radius: float = 0.0
    normal: tuple[float, float] = (0.0, 0.0)
    """A wall's unit normal towards its open side (where the vehicles start)."""


@dataclass(frozen=True)
class ContactLaw:
    """The tangential law of every contact: a law of `TANGENTIAL_LAWS` (the report's side
    law, or Coulomb friction) and its parameters (model units)."""

    law: str
    values: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Scene:
    """A validated scene in the model's units; `as_read` is the scene as its file gave it,
    with the defaults filled in (the JSON's ``scene``)."""

    title: str
    units: str
    dt: float
    stop: float
    print_period: float
    vehicles: tuple[Vehicle, ...]
    occupants: tuple[Occupant, ...] = ()
    barriers: tuple[Barrier, ...] = ()
    contact: ContactLaw = ContactLaw("side", {"side_stiffness": 6000.0, "side_limit": 120000.0})
    as_read: dict = field(default_factory=dict, compare=False)
    folder: Path = field(default=Path("."), compare=False)
    """Where the file's ``curve = "file.toml"`` names are read from."""
    source: str = field(default="scene", compare=False)
    """The file's name, for messages."""

    def vehicle(self, name: str) -> Vehicle:
        return next(v for v in self.vehicles if v.name == name)

    @classmethod
    def from_toml(cls, text: str, source: str = "scene", folder: str | os.PathLike = ".") -> Scene:
        """A scene from TOML text; `folder` is where a face's ``curve = "file.toml"`` is read."""
        return _Reader(source, Path(folder)).scene(parse_toml(text, source))

    def with_run(self, *, dt: float | None = None, stop: float | None = None,
                 print_period: float | None = None, flags: dict[str, str] | None = None) -> Scene:
        """The scene with other run controls, validated as the file's; a message about one
        of them names its entry in `flags` (run key -> the command-line flag that gave it)
        rather than the file."""
        data = {**self.as_read, "run": {**self.as_read.get("run", {}),
                                        **{k: v for k, v in (("dt", dt), ("stop", stop),
                                                             ("print_period", print_period)) if v is not None}}}
        return self.from_data(data, flags)

    def from_data(self, data: dict, flags: dict[str, str] | None = None) -> Scene:
        """A scene from parsed TOML (`as_read` changed), its curve files read where this
        scene's were; `flags` as for `with_run`."""
        return _Reader(self.source, self.folder, flags).scene(data)


# -- reading -------------------------------------------------------------------------
_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_-]{0,39}")


class _Reader:
    """Reads and checks one scene's parsed TOML; every message names where the key is."""

    def __init__(self, source: str, folder: Path, flags: dict[str, str] | None = None):
        self.source = source
        self.folder = folder
        self.system = "US"
        self.flags = flags or {}

    def place(self, where: str) -> str:
        """Where a message puts a key: in the file, or on the command line (a flag)."""
        return where if where.startswith("--") else f"{self.source}: {where}".rstrip(": ")

    def fail(self, where: str, message: str):
        raise InputError(f"{self.place(where)}: {message}")

    def run_where(self, *keys: str) -> str:
        """Where a [run] value is from: the first of `keys` a flag gave, else the file."""
        return next((self.flags[k] for k in keys if k in self.flags), "[run]")

    def table(self, value, where: str, allowed: tuple[str, ...], required: tuple[str, ...] = ()) -> dict:
        if not isinstance(value, dict):
            self.fail(where, f"{shown(value)} is not a table")
        unknown = [k for k in value if k not in allowed]
        if unknown:
            self.fail(where, f"unknown key {unknown[0]!r}; valid: {', '.join(allowed)}")
        missing = [k for k in required if k not in value]
        if missing:
            self.fail(where, f"{missing[0]!r} is missing")
        return value

    def number(self, data: dict, key: str, where: str, quantity: str, lo: float, hi: float, *,
               default: float | None = None, lo_open: bool = True, hi_open: bool = False) -> float:
        """`data[key]` in the model's units; the range [lo, hi] is in the model's units too and
        the message gives it in the scene's."""
        unit = scene_unit(quantity, self.system)
        factor = scene_factor(quantity, self.system)
        spec = Field(None, unit, key, key, lo / factor, hi / factor, lo_open, hi_open, name=f"{self.place(where)}: {key}")
        if key not in data:
            if default is None:
                self.fail(where, f"{key!r} is missing")
            return default
        value = data[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(where, f"{key} = {shown(value)} is not a TOML number; valid range {spec.range_text()}")
        try:
            return spec.check(float(value)) * factor
        except OverflowError:
            self.fail(where, f"{key} = {shown(value)} is too large for a number; valid range {spec.range_text()}")

    def point(self, data: dict, key: str, where: str, *, default=None) -> tuple[float, float]:
        if key not in data:
            if default is None:
                self.fail(where, f"{key!r} is missing")
            return default
        value = data[key]
        if not (isinstance(value, list) and len(value) == 2):
            self.fail(where, f"{key} = {shown(value)} is not a point [x, y] ({scene_unit('length', self.system)})")
        pair = {"x": value[0], "y": value[1]}
        return tuple(self.number(pair, axis, f"{where}: {key}", "length", -MAX_SIZE, MAX_SIZE, lo_open=False)
                     for axis in ("x", "y"))

    def choice(self, data: dict, key: str, where: str, valid: tuple[str, ...], default: str | None = None) -> str:
        value = data.get(key, default)
        if value is None:
            self.fail(where, f"{key!r} is missing; valid: {', '.join(valid)}")
        if not isinstance(value, str) or value not in valid:
            self.fail(where, f"{key} = {shown(value)} is unknown; valid: {', '.join(valid)}")
        return value

    def name(self, data: dict, key: str, where: str, default: str | None = None) -> str:
        value = data.get(key, default)
        if value is None:
            self.fail(where, f"{key!r} is missing")
        if not isinstance(value, str) or not _NAME.fullmatch(value):
            self.fail(where, f"{key} = {shown(value)} is not a name: a letter, then letters, digits, _ "
                             "or -, at most 40")
        return value

    # -- the parts ------------------------------------------------------------------
    def scene(self, data: dict) -> Scene:
        self.table(data, "", ("title", "units", "run", "vehicle", "occupant", "barrier", "contact"), ("vehicle",))
        title = text_value(data.get("title", ""), "title", self.source)
        self.system = self.choice(data, "units", "", UNIT_SYSTEMS, "US")
        run = self.table(data.get("run", {}), "[run]", ("dt", "stop", "print_period"))
        dt, stop, print_period = (self.number(run, name, self.run_where(name), "time", 0.0, RUN_LIMITS[name],
                                              default=default)
                                  for name, default in (("dt", 0.0005), ("stop", 3.0), ("print_period", 0.01)))
        every = print_period / dt
        if abs(every - round(every)) > 1e-9 * max(every, 1.0) or round(every) < 1:
            self.fail(self.run_where("print_period", "dt"), f"print_period = {num(print_period)} s is not a whole number of steps "
                               f"(dt = {num(dt)} s); valid: multiples of dt")
        if stop < dt:
            self.fail(self.run_where("stop", "dt"), f"stop = {num(stop)} s is shorter than dt = {num(dt)} s")
        vehicles = tuple(self.vehicle(v, k) for k, v in enumerate(self.tables(data, "vehicle"), start=1))
        if not vehicles:
            self.fail("", "a scene needs at least one [[vehicle]]")
        occupants = tuple(self.occupant(o, k, vehicles)
                          for k, o in enumerate(self.tables(data, "occupant"), start=1))
        barriers = tuple(self.barrier(b, k, vehicles) for k, b in enumerate(self.tables(data, "barrier"), start=1))
        self.unique([(part, body.name) for part, bodies in (("vehicle", vehicles), ("occupant", occupants),
                                                             ("barrier", barriers)) for body in bodies])
        contact = self.contact(data.get("contact", {}))
        self.no_overlap(vehicles, barriers)
        self.check_step(dt, vehicles, bool(barriers))
        as_read = {"title": title, "units": self.system, **{k: v for k, v in data.items() if k not in ("title", "units")},
                   "run": {"dt": dt, "stop": stop, "print_period": print_period}}
        return Scene(title, self.system, dt, stop, print_period, vehicles, occupants, barriers, contact, as_read,
                     self.folder, self.source)

    def tables(self, data: dict, key: str) -> list:
        value = data.get(key, [])
        if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
            self.fail("", f"{key} must be an array of tables [[{key}]]")
        if len(value) > MAX_PARTS:
            self.fail("", f"{len(value)} [[{key}]] tables; valid: at most {MAX_PARTS} (every pair is a possible "
                          "contact, checked each step)")
        return value

    def unique(self, named: list[tuple[str, str]]) -> None:
        """Refuse a name given to two bodies (vehicles, occupants and barriers together: a
        record, a contact and a CSV column are known by the name)."""
        first: dict[str, str] = {}
        for part, name in named:
            if name in first:
                self.fail(f"[[{part}]]", f"name {name!r} is given twice ({'an' if first[name][0] in 'aeiou' else 'a'} "
                                         f"{first[name]} has it); every "
                                         "vehicle, occupant and barrier needs a name of its own")
            first[name] = part

    def vehicle(self, data: dict, k: int) -> Vehicle:
        mass_key = "weight" if self.system == "US" else "mass"
        allowed = ("name", mass_key, "yaw_inertia", "length", "width", "cg_to_front", "cg_to_front_axle",
                   "cg_to_rear_axle", "track", "position", "heading", "speed", "lateral_speed", "yaw_rate",
                   "crush", "tires")
        where = f"[[vehicle]] {k}"
        if isinstance(data.get("name"), str):
            where = f"vehicle {shown(data['name'], 44)}"
        self.table(data, where, allowed, ("name", mass_key, "length", "width", "position"))
        name = self.name(data, "name", where)
        mass = self.number(data, mass_key, where, "mass", 1e-3 / units.G, 1e6 / units.G, lo_open=False)
        length = self.number(data, "length", where, "length", 0.0, 2000.0)
        width = self.number(data, "width", where, "length", 0.0, 500.0)
        inertia_default = mass * (length ** 2 + width ** 2) / 12.0
        yaw_inertia = self.number(data, "yaw_inertia", where, "inertia", 1e-3, 1e9, lo_open=False,
                                  default=inertia_default)
        cg_to_front = self.number(data, "cg_to_front", where, "length", 0.0, length, default=length / 2,
                                  hi_open=True)
        a = self.number(data, "cg_to_front_axle", where, "length", 0.0, cg_to_front, lo_open=False,
                        default=min(0.3 * length, cg_to_front))
        b = self.number(data, "cg_to_rear_axle", where, "length", 0.0, length - cg_to_front, lo_open=False,
                        default=min(0.3 * length, length - cg_to_front))
        track = self.number(data, "track", where, "length", 0.0, width, default=0.85 * width)
        crush = data.get("crush", {})
        strips = self.count(crush if isinstance(crush, dict) else {}, "strips", f"{where} [crush]", 1, 500, STRIPS)
        reach = {"front": cg_to_front, "rear": length - cg_to_front, "left": width / 2, "right": width / 2}
        faces = self.faces(crush, where, reach)
        tires = self.tires(data.get("tires", DEFAULT_TIRES), where)
        return Vehicle(
            name, mass, yaw_inertia, length, width, cg_to_front, a, b, track, self.point(data, "position", where),
            self.number(data, "heading", where, "angle", -math.radians(360.0), math.radians(360.0),
                        default=0.0, lo_open=False),
            self.number(data, "speed", where, "speed", -200 * units.IN_PER_S_PER_MPH, 200 * units.IN_PER_S_PER_MPH,
                        default=0.0, lo_open=False),
            self.number(data, "lateral_speed", where, "speed", -200 * units.IN_PER_S_PER_MPH,
                        200 * units.IN_PER_S_PER_MPH, default=0.0, lo_open=False),
            self.number(data, "yaw_rate", where, "yaw_rate", -math.radians(3600.0), math.radians(3600.0),
                        default=0.0, lo_open=False),
            faces, tires, strips)

    def count(self, data: dict, key: str, where: str, lo: int, hi: int, default: int) -> int:
        """A whole number `data[key]` in [lo, hi]."""
        value = data.get(key, default)
        if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
            self.fail(where, f"{key} = {shown(value)} is not a whole number in [{lo}, {hi}]")
        return value

    def param(self, data: dict, p: Param, where: str) -> float:
        """A law's parameter `p` from `data`, in the model's units."""
        return self.number(data, p.key, where, p.quantity, p.lo, p.hi, lo_open=p.lo_open, hi_open=p.hi_open,
                           default=p.default)

    def law_values(self, law: Law, data: dict, where: str) -> dict:
        """Every number parameter of `law` from `data` (defaults filled in)."""
        return {p.key: self.param(data, p, where) for p in law.params}

    def faces(self, data, where: str, reach: dict[str, float]) -> dict[str, Face]:
        self.table(data, f"{where} [crush]", FACES + ("strips",))
        out = {}
        restitution, depth = FACE_LAWS.common
        for face in FACES:
            here = f"{where} crush.{face}"
            default_depth = CRUSHABLE[face] * reach[face]
            spec = data.get(face)
            if spec is None:
                k, g = PRODUCTION[face]
                out[face] = Face("report", {"stiffness": k, "limit": g}, 0.0, default_depth)
                continue
            if not isinstance(spec, dict):
                self.fail(here, f"{shown(spec)} is not a table: give {self.face_choices()}")
            law = FACE_LAWS.by_keys(spec)
            if law is None:
                self.fail(here, f"keys {sorted(spec)}; valid: {self.face_choices()}, each with restitution "
                                "and crushable_depth if wanted")
            values = self.law_values(law, spec, here)
            if law.name == "curve":
                values["per_width"] = self.flag(spec, "per_width", here, default=False)
                values["curve"] = self.curve(spec["curve"], here, per_width=values["per_width"])
            e = self.param(spec, restitution, here)
            if 0.0 < e < MIN_RESTITUTION:
                self.fail(here, f"restitution = {num(e)} is out of range; valid: 0 (plastic) or [{MIN_RESTITUTION:g}, 1): "
                                "its unloading stiffness grows as 1 / e^2")
            crushable = self.number(spec, "crushable_depth", here, "length", 0.0, reach[face], hi_open=True,
                                    default=default_depth)
            out[face] = Face(law.name, values, e, crushable)
        return out

    @staticmethod
    def face_choices() -> str:
        return "stiffness and limit (the report's law), curve (points or a crush-curve file; per_width), or A and B " \
               "(per unit width)"

    def curve(self, value, where: str, per_width: bool = False) -> tuple[tuple[float, float], ...]:
        """A face's curve: points [crush, force] (forces per unit width where `per_width`), or a
        crush-curve file (total forces)."""
        if isinstance(value, str):
            if per_width:
                self.fail(where, f"curve = {shown(value)} with per_width = true: a crush-curve file gives total "
                                 "forces; valid: points [crush, force per width], or per_width = false")
            return self.curve_file(value, where)
        if not isinstance(value, list) or len(value) < 2:
            self.fail(where, f"curve = {shown(value)}: valid: two or more points [crush, force] from [0, 0], "
                             "or the name of a crush-curve file")
        quantity = "force_per_width" if per_width else "force"
        points = []
        for n, pair in enumerate(value):
            if not (isinstance(pair, list) and len(pair) == 2):
                self.fail(where, f"curve point {n + 1} = {shown(pair)} is not [crush, force]")
            p = {"crush": pair[0], "force": pair[1]}
            points.append((self.number(p, "crush", f"{where} point {n + 1}", "length", 0.0, 1e4, lo_open=False),
                           self.number(p, "force", f"{where} point {n + 1}", quantity, 0.0, 1e9, lo_open=False)))
        return self.checked_curve(points, where)

    def checked_curve(self, points, where: str):
        if points[0] != (0.0, 0.0):
            self.fail(where, "a crush curve starts at [0, 0]")
        if any(b[0] <= a[0] for a, b in itertools.pairwise(points)):
            self.fail(where, "the crush of a curve must increase from point to point")
        if points[1][1] <= 0:
            self.fail(where, "the curve's first segment must rise (a positive initial stiffness)")
        return tuple(points)

    def curve_file(self, name: str, where: str):
        from reference.frames.crush import CrushCurve
        from sandbox.io.load import read_text

        path = self.folder / name
        try:
            curve = CrushCurve.from_toml(read_text(path, "crush-curve file"), source=str(path))
        except InputError as exc:
            self.fail(where, f"curve = {shown(name, 60)}: {exc}")
        return self.checked_curve(list(zip(curve.deflection, curve.force)), f"{where} ({path})")

    def tires(self, data, where: str) -> Tires:
        here = f"{where} [tires]"
        law = TIRE_LAWS[self.choice(data if isinstance(data, dict) else {}, "law", here, tuple(TIRE_LAWS.laws))]
        self.table(data, here, ("law",) + law.keys, tuple(law.required))
        return Tires(law.name, self.law_values(law, data, here))

    def occupant(self, data: dict, k: int, vehicles: tuple[Vehicle, ...]) -> Occupant:
        mass_key = "weight" if self.system == "US" else "mass"
        where = f"occupant {shown(data['name'], 44)}" if isinstance(data.get("name"), str) else f"[[occupant]] {k}"
        self.table(data, where, ("name", "vehicle", mass_key, "position", "restraint", "compartment", "walls",
                                 "restitution", "friction", "radius", "coupled", "intrusion"), ("vehicle", "position"))
        name = self.name(data, "name", where, "occupant")
        carrier = self.choice(data, "vehicle", where, tuple(v.name for v in vehicles))
        vehicle = next(v for v in vehicles if v.name == carrier)
        mass = self.number(data, mass_key, where, "mass", 1e-3 / units.G, 1e4 / units.G, lo_open=False,
                           default=160.0 / units.G)
        position = self.point(data, "position", where)
        belt = RESTRAINT_LAWS[self.choice(data.get("restraint", {}) if isinstance(data.get("restraint", {}), dict)
                                          else {}, "law", f"{where} restraint", tuple(RESTRAINT_LAWS.laws),
                                          "elastic_plastic")]
        restraint = self.table(data.get("restraint", {}), f"{where} restraint", ("law",) + belt.keys)
        belt_values = self.law_values(belt, restraint, f"{where} restraint")
        room = self.table(data.get("compartment", {}), f"{where} compartment", ("rear", "front", "left", "right"))
        compartment = tuple(self.number(room, side, f"{where} compartment", "length", 0.0, 500.0, default=d)
                            for side, d in zip(("rear", "front", "left", "right"), (6.0, 18.0, 4.0, 48.0)))
        walls = self.choice(data, "walls", where, ("pass", "contact"), "pass")
        coupled, intrusion = (self.flag(data, key, where) for key in ("coupled", "intrusion"))
        contact_keys = [key for key in ("restitution", "friction", "radius") if key in data]
        if walls == "pass" and contact_keys:
            self.fail(where, f"{contact_keys[0]} is for walls = \"contact\"; this occupant's walls pass")
        occupant = Occupant(
            name, carrier, mass, position, belt_values["stiffness"], belt_values["limit"], compartment, walls,
            self.number(data, "restitution", where, "ratio", 0.0, 1.0, lo_open=False, default=0.0),
            self.number(data, "friction", where, "ratio", 0.0, 10.0, lo_open=False, default=0.0),
            self.number(data, "radius", where, "length", 0.0, 12.0, default=2.0), coupled,
            belt_values["damping"], intrusion)
        self.inside(occupant, vehicle, where)
        return occupant

    def inside(self, occupant: Occupant, vehicle: Vehicle, where: str) -> None:
        """The occupant and its compartment lie inside its vehicle's box."""
        x, y = occupant.position
        rear, front, left, right = occupant.compartment
        front_end, rear_end, half = vehicle.cg_to_front, vehicle.length - vehicle.cg_to_front, vehicle.width / 2
        u = scene_unit("length", self.system)
        f = scene_factor("length", self.system)
        if not (-rear_end < x < front_end and -half < y < half):
            self.fail(where, f"position = [{num(x / f)}, {num(y / f)}] {u} is outside vehicle {vehicle.name!r}; "
                             f"valid: x in ({num(-rear_end / f)}, {num(front_end / f)}), y in ({num(-half / f)}, "
                             f"{num(half / f)}) {u} from its CG")
        if x - rear < -rear_end or x + front > front_end or y - left < -half or y + right > half:
            self.fail(where, f"the compartment (rear {num(rear / f)}, front {num(front / f)}, left {num(left / f)}, "
                             f"right {num(right / f)} {u} from the occupant) reaches outside vehicle "
                             f"{vehicle.name!r}")

    def barrier(self, data: dict, k: int, vehicles: tuple[Vehicle, ...]) -> Barrier:
        where = f"[[barrier]] {k}"
        kind = self.choice(data, "kind", where, ("wall", "pole"))
        name = self.name(data, "name", where) if "name" in data else f"barrier {k}"
        if kind == "pole":
            self.table(data, where, ("kind", "name", "center", "radius"), ("center", "radius"))
            return Barrier("pole", name, center=self.point(data, "center", where),
                           radius=self.number(data, "radius", where, "length", 0.0, 500.0))
        self.table(data, where, ("kind", "name", "start", "end"), ("start", "end"))
        start, end = self.point(data, "start", where), self.point(data, "end", where)
        length = math.hypot(end[0] - start[0], end[1] - start[1])
        if length == 0:
            self.fail(where, "start and end coincide; a wall needs length")
        normal = ((start[1] - end[1]) / length, (end[0] - start[0]) / length)
        sides = {math.copysign(1.0, (v.position[0] - start[0]) * normal[0] + (v.position[1] - start[1]) * normal[1])
                 for v in vehicles}
        if len(sides) > 1:
            self.fail(where, "vehicles start on both sides of the wall; the side they start on is its open side")
        sign = sides.pop()
        return Barrier("wall", name, start=start, end=end, normal=(sign * normal[0], sign * normal[1]))

    def flag(self, data: dict, key: str, where: str, default: bool = True) -> bool:
        value = data.get(key, default)
        if not isinstance(value, bool):
            self.fail(where, f"{key} = {shown(value)} is not a boolean (TOML true or false)")
        return value

    def contact(self, data) -> ContactLaw:
        keys = tuple(k for law in TANGENTIAL_LAWS.laws.values() for k in law.keys)
        self.table(data, "[contact]", keys)
        laws = [law for law in TANGENTIAL_LAWS.laws.values() if set(data) & set(law.keys)] or [TANGENTIAL_LAWS["side"]]
        if len(laws) > 1:
            self.fail("[contact]", "give one tangential law: " + " or ".join(
                f"{law.name} ({', '.join(law.keys)})" for law in laws))
        law = laws[0]
        return ContactLaw(law.name, self.law_values(law, data, "[contact]"))

    def check_step(self, dt: float, vehicles: tuple[Vehicle, ...], barriers: bool) -> None:
        """Refuse a step that cannot resolve the stiffest contact the scene can make.

        Stiffness: each face's stiffest response (`stiffest_response`: its steepest
        loading slope, and its unloading line where it has restitution; a face given per
        unit width over its whole length) against a barrier with its vehicle's mass, and
        two faces in series against each other with the pair's reduced mass, must leave
        `STEPS_PER_CONTACT` steps in half a period pi sqrt(m / k).  Speed: the fastest
        closing -- a vehicle's speed against a barrier, two vehicles' relative speed, each
        with its box's corners' speed from its yaw rate -- must move less in a step than half of any face's reserve between its
        crushable depth and its vehicle's CG, so that a structure that bottoms out stops
        what hits it before the CG is reached.
        """
        limit = math.pi / STEPS_PER_CONTACT  # omega dt at most
        sizes = [{"front": v.width, "rear": v.width, "left": v.length, "right": v.length} for v in vehicles]
        stiff = [{f: stiffest_response(face.curve(), face.crushable_depth, face.restitution, sizes[k][f])
                  for f, face in v.faces.items()} for k, v in enumerate(vehicles)]
        worst = None  # (omega, text)
        for k, v in enumerate(vehicles):
            face, k_face = max(stiff[k].items(), key=lambda kv: kv[1])
            if barriers:
                worst = max(worst or (0.0, ""), (math.sqrt(k_face / v.mass),
                            f"vehicle {v.name!r} crush.{face} against a barrier"))
        if len(vehicles) > 1:
            best = np.array([max(st.values()) for st in stiff])
            mass = np.array([v.mass for v in vehicles])
            series = best[:, None] * best[None, :] / (best[:, None] + best[None, :])
            omega2 = series * (1.0 / mass[:, None] + 1.0 / mass[None, :])
            np.fill_diagonal(omega2, 0.0)
            i, j = np.unravel_index(int(np.argmax(omega2)), omega2.shape)
            where = f"vehicles {vehicles[i].name!r} and {vehicles[j].name!r} against each other"
            worst = max(worst or (0.0, ""), (math.sqrt(float(omega2[i, j])), where))
        if worst and worst[0] * dt > limit:
            self.fail(self.run_where("dt"), f"dt = {num(dt)} s cannot resolve the stiffest contact, {worst[1]}: half a period "
                               f"{num(math.pi / worst[0])} s needs {STEPS_PER_CONTACT} steps; valid: dt <= "
                               f"{num(limit / worst[0])} s")
        velocity = np.array([(v.speed * math.cos(v.heading) - v.lateral_speed * math.sin(v.heading),
                              v.speed * math.sin(v.heading) + v.lateral_speed * math.cos(v.heading)) for v in vehicles])
        turning = np.array([abs(v.yaw_rate) * math.hypot(v.length, v.width) / 2 for v in vehicles])
        closing = float(np.max(np.hypot(*velocity.T) + turning)) if barriers else 0.0
        if len(vehicles) > 1:  # at most MAX_PARTS: every pair
            apart = np.hypot(*(velocity[:, None, :] - velocity[None, :, :]).transpose(2, 0, 1))
            closing = max(closing, float(np.max(apart + turning[:, None] + turning[None, :])))
        if closing == 0.0:
            return
        reserve, name = min((reach - v.faces[f].crushable_depth, f"vehicle {v.name!r} crush.{f}")
                            for v in vehicles for f, reach in v.reach.items())
        if closing * dt > 0.5 * reserve:
            u = scene_unit("length", self.system)
            f = scene_factor("length", self.system)
            self.fail(self.run_where("dt"), f"dt = {num(dt)} s: the fastest closing speed moves {num(closing * dt / f)} {u} a step, "
                               f"more than half of {name}'s {num(reserve / f)} {u} between its crushable depth and "
                               f"the CG; valid: dt <= {num(0.5 * reserve / closing)} s")

    def no_overlap(self, vehicles: tuple[Vehicle, ...], barriers: tuple[Barrier, ...]) -> None:
        outlines = [v.ground_outline() for v in vehicles]
        for i, a in enumerate(outlines):
            for j in range(i + 1, len(outlines)):
                if geometry.area_centroid(geometry.clip(a, outlines[j]))[0] > TOUCH_AREA:
                    self.fail("", f"vehicles {vehicles[i].name!r} and {vehicles[j].name!r} overlap at t = 0; "
                                  "place them apart")
            for barrier in barriers:
                if geometry.area_centroid(geometry.clip(a, barrier_polygon(barrier)))[0] > TOUCH_AREA:
                    self.fail("", f"vehicle {vehicles[i].name!r} overlaps {barrier.name} at t = 0; place it apart")


TOUCH_AREA = 1e-6
"""An overlap at t = 0 up to this area [in^2] is bodies placed touching, not overlapping
(the round-off of a heading of -90 deg puts a face 1e-14 in into another)."""
MIN_RESTITUTION = 1e-3
"""The smallest restitution of a face other than 0: below it the unloading line is too
steep for any step (1e-308 made its slope infinite)."""
MAX_PARTS = 100
"""The most vehicles, occupants or barriers a scene may have, each: the contacts are
looked for pair by pair (100 vehicles are 4950 pairs)."""
WALL_THICKNESS = 1e4
"""How far a wall reaches behind its face [in]: nothing passes it."""


def barrier_polygon(barrier: Barrier) -> list[geometry.Point]:
    """A barrier as a convex counter-clockwise polygon in ground coordinates: a wall as a
    rectangle `WALL_THICKNESS` deep behind its face, a pole as `geometry.circle_polygon`."""
    if barrier.kind == "pole":
        return geometry.circle_polygon(barrier.center, barrier.radius)
    (sx, sy), (ex, ey), (nx, ny) = barrier.start, barrier.end, barrier.normal
    back = (-nx * WALL_THICKNESS, -ny * WALL_THICKNESS)
    corners = [(sx, sy), (ex, ey), (ex + back[0], ey + back[1]), (sx + back[0], sy + back[1])]
    area = sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(corners, corners[1:] + corners[:1]))
    return corners if area > 0 else corners[::-1]
