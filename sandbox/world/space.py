"""A scene in a Pymunk space: bodies, contacts found by Pymunk, forces from the laws, face by face.

Pymunk carries every rigid body: each vehicle is a dynamic body with a box
polygon, each occupant a point mass (``moment=inf``; a small circle when its
compartment walls are physical), each barrier a static wall (a thick
rectangle behind its face) or pole (a circle).  Pymunk's collision detection
says which shapes touch; its ``begin`` handlers set
``arbiter.process_collision = False``, which holds until the pair separates, so
that it applies no rigid response.  The forces come from the laws in
`reference`, evaluated from the geometry (`sandbox.world.geometry`):

- crush, by strips from the undeformed body: the struck face (fixed at first
  contact; a new contact when either body turns another face to it) is a row
  of strips; each strip's crush is how deep the other body reaches into it
  from the undeformed face, along the face's normal, where the other body
  reaches the strip's surface (`geometry.strip_depths`; between two vehicles
  the other's hitting face is what reaches).  A per-width law (Campbell's A,
  B; a per-width curve) gives each strip its force from its own crush, two
  faces in series per strip (`reference.world.crush_force`); a total-force
  law (the report's stiffness and limit, a total curve) acts on the mean
  crush over the engaged strips (`reference.world.mean_crush_force`).  The
  law's memory is per strip or per contact (loading past the largest crush,
  then plastic unloading or the faces' restitution); a face's crush is kept
  strip by strip across contacts (`FaceDamage`), and a contact on a dented
  face starts from it.  The force on each strip acts along the face's normal
  at its crushed area's centroid;
- the plastic law's last step: a plastic contact (both faces e = 0) loads
  with no more than stops the approach within the step (m_eff v / dt): at the
  end of an impact it does not kick the bodies apart, and two bodies pressed
  together at their largest crush carry their push (held while they close,
  up to the force it last loaded to) instead of chattering between no force
  and the full force;
- bottoming out: past a face's crushable depth the structure is rigid: the
  contact's force at least stops the approach there within the step (event
  ``bottomed out``), so nothing passes through anything;
- tangential: the report's side law on how far the middle of the footprint
  on the struck face's line has moved since first contact, or Coulomb
  friction; a force along the sliding is none, and neither may reverse the
  sliding within a step (it is limited to what stops it), so neither does
  positive work;
- tires: a law of `reference.world.registry.TIRE_LAWS` (the report's lumped
  axles, or a friction circle per wheel), batched;
- occupants: the restraint (Sec. 3.6, elastic-perfectly-plastic, with the
  belt's damping) relative to the vehicle, its reaction on the vehicle unless
  ``coupled = false``; the compartment limits passed (OC) or physical walls,
  moved in by the crush of their side at the occupant (intrusion).

Where the forces are evaluated: in the ``pre_solve`` of one passive
constraint, which Pymunk runs after it has moved the bodies and found the
contacts and before it integrates the velocities (measured:
``tests/world/test_space.py``).  So the step is semi-implicit Euler: x_{n+1}
= x_n + v_n dt, F = F(x_{n+1}, v_n), v_{n+1} = v_n + F/m dt -- first order,
and free of the energy growth that forces applied before `space.step`
(explicit Euler) would give an oscillator.

The work of each law is tallied by the trapezoid rule over the step on the
generalized forces, (F_n + F_{n+1}) / 2 . v_n dt: along the step's path
(x_{n+1} - x_n = v_n dt) this is the area under each law's force, and the
change of kinetic energy equals the sum of the works up to (F_N v_N - F_0
v_0) dt / 2 at the ends, so the audit's residual shows what falls outside
the laws (the rest clamp, the occupants' wall impulses) and unresolved steps.

Units: the model's (lb, in, s, rad); the ground frame is the report's space
frame (X, Y, yaw from X towards Y), which Pymunk's angle convention matches.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field

import numpy as np
import pymunk

from reference.side_impact.laws import LinearToLimit, restraint_force_elastic_plastic, side_force
from reference.world import RELOAD, CrushMemory, coulomb_friction, crush_force, mean_crush_force, series_curve
from reference.world.crush import loads, mean_memory
from reference.world.registry import TANGENTIAL_LAWS, TIRE_LAWS
from sandbox.world import geometry
from sandbox.world.scene import FACES, Scene, barrier_polygon

VEHICLE, BARRIER, OCCUPANT, COMPARTMENT = 1, 2, 3, 4
"""Collision types."""
_SET_FORCE, _SET_TORQUE = pymunk.Body.force.fset, pymunk.Body.torque.fset
"""The bodies' force and torque setters (`forces` calls them directly)."""
REST_SPEED = 1.0
"""A vehicle is at rest below this speed [in/s] (0.06 mph) ..."""
REST_YAW_RATE = 0.01
"""... and this yaw rate [rad/s], touching nothing but barriers and vehicles that are slow too."""
_IN_CONTACT = np.array([True])
"""The side law's contact flag for one pair (a pair's forces are taken only while it touches)."""
TURNED = math.radians(50.0)
"""A vehicle in contact that turns its hitting face more than this from the struck face
(past 45 deg, where the next face faces it better, with a margin against flicker) hits
with another face: a secondary impact, on the same struck face's strips."""
MODES = ("none", "load", "hold", "unload")
"""What a contact does in a step: no force; loading along its law; held (the plastic law's
last step held to what stops the approach, a push pressed on the largest crush, a
bottomed-out stop); unloading along its restitution."""
LOAD, HOLD, UNLOAD = (MODES.index(mode) for mode in ("load", "hold", "unload"))


@dataclass
class FaceDamage:
    """One vehicle face's crush, strip by strip, across all its contacts [in]."""

    length: float
    n: int
    residual: np.ndarray
    """What stays when no contact pushes."""
    dynamic: np.ndarray
    """The largest crush each strip reached."""
    current: np.ndarray
    """The crush now (the residual where no contact presses)."""
    extent: list[float] | None = None
    """The part of the face any contact reached [in from its start]."""
    span: np.ndarray | None = None
    """The part of each strip any contact crushed [from, to, in along the face], (n, 2)."""
    history: list[tuple[int, np.ndarray]] = field(default_factory=list)
    """(step, current) after each step a contact crushed it: what the renderer draws."""

    @classmethod
    def of(cls, length: float, n: int) -> FaceDamage:
        z = np.zeros(n)
        return cls(length, n, z, z.copy(), z.copy(), span=np.tile([np.inf, -np.inf], (n, 1)))

    @property
    def centres(self) -> np.ndarray:
        """The strips' centres along the face [in]."""
        return geometry.strip_centres(self.length, self.n)

    def at_step(self, step: int) -> np.ndarray:
        """Each strip's crush after `step` [in] (the last change at or before it; none before)."""
        j = bisect.bisect_right(self.history, step, key=lambda h: h[0]) - 1
        return self.history[j][1] if j >= 0 else np.zeros(self.n)

    def strip_of(self, s) -> np.ndarray:
        """The strip holding each position `s` along the face [in]."""
        return np.clip((np.asarray(s) * (self.n / self.length)).astype(int), 0, self.n - 1)

    def at(self, s: float) -> float:
        """The crush now at position `s` along the face [in], linear between the strips'
        centres (the end strips' crush beyond them)."""
        x = s * self.n / self.length - 0.5
        if x <= 0.0:
            return float(self.current[0])
        if x >= self.n - 1:
            return float(self.current[-1])
        i = int(x)
        return float(self.current[i] + (x - i) * (self.current[i + 1] - self.current[i]))

    def strip_ends(self, strips: np.ndarray) -> tuple[float, float]:
        """Where the strips from the first to the last of `strips` begin and end [in]."""
        step = self.length / self.n
        return float(strips.min()) * step, (float(strips.max()) + 1.0) * step

    def reach(self, lo: float, hi: float) -> None:
        self.extent = [lo, hi] if self.extent is None else [min(self.extent[0], lo), max(self.extent[1], hi)]


@dataclass(slots=True)
class ContactPair:
    """One contact between two vehicles or a vehicle and a barrier: what was fixed at
    first contact, the laws' memory, this step's forces and the record."""

    index: int
    struck: int
    """The vehicle whose face is struck (against a barrier: the vehicle)."""
    other: int | None
    """The other vehicle, or None against a barrier."""
    barrier: int | None
    struck_face: int
    other_face: int | None
    faces: tuple
    """The struck face's `Face` and the other's (None against a barrier)."""
    mean: bool
    """A total-force law is in the pair: it acts on the mean crush (`mean_crush_force`)."""
    curve: object
    """The faces in series (`series_curve`): per unit width where not `mean`; None where a
    face given per unit width enters a mean law (then made each step for the width)."""
    restitution: tuple[float, float]
    start: float
    plastic: bool = True
    """Both faces unload plastically (e = 0): their loading is limited to what stops the
    approach (`crush_force`)."""
    memory: CrushMemory | None = None
    """The law's memory: per strip, or (a total-force law) of the contact's mean."""
    strip_last: np.ndarray | None = None
    """A total-force law's strips: each one's crush at the last loading (`mean_crush_force`) ..."""
    strip_max: np.ndarray | None = None
    """... and its largest."""
    other_strip: np.ndarray | None = None
    """The other face's strip facing each strip of the struck face (at first contact) ..."""
    facing: np.ndarray | None = None
    """... and the other face's strips that face one of the struck face's ..."""
    struck_strip: np.ndarray | None = None
    """... and the struck face's strip facing each of those, so that where the other's
    strips are the narrower, each takes the crush of the strip facing it."""
    bearing: float | None = None
    """Against a pole: the bearing of the vehicle's CG from the pole at first contact, in
    the vehicle's frame [rad] (`SandboxSpace._turned_from_barrier`)."""
    quiet: dict | None = None
    """While an idle contact of a total-force law is out of reach of loading: the bounds of
    `SandboxSpace._quiet_from`; None: its strips are evaluated every step."""
    anchor: float | None = None
    """The middle of the other body's footprint on the struck face's line at first contact
    [in along the face] (where the report's vehicle 2 axis meets vehicle 1's side, for a
    box; the middle of the engaged strips where the other body no longer crosses the face
    line, a pole pressed past it): the side law's deformation is how far it has moved since."""
    side_max: np.ndarray = field(default_factory=lambda: np.zeros(1))
    side_min: np.ndarray = field(default_factory=lambda: np.zeros(1))
    end: float | None = None
    # this step
    force: float = 0.0
    tangential: float = 0.0
    crush: float = 0.0
    """The mean total crush of the engaged strips [in] (both faces) ..."""
    seen: int = -1
    """... at this step, when the strips were last evaluated (at first, the step before the
    contact began: its crush grew from nothing in one step)."""
    crush_struck: float = 0.0
    crush_other: float = 0.0
    point: tuple[float, float] = (0.0, 0.0)
    """Where the contact's force acts (ground) [in]."""
    push: tuple[float, float] = (0.0, 0.0)
    """The contact's force on the other body (ground) [lb]: normal and tangential."""
    mode: int = 0
    """This step's `MODES` index."""
    depth_struck: float = 0.0
    """The deepest strip's crush of each face now [in]."""
    depth_other: float = 0.0
    # over the contact
    max_crush: float = 0.0
    peak_force: float = 0.0
    work_normal: float = 0.0
    """Work the normal force took from the bodies [lb-in] (trapezoid, `SandboxSpace._tally`)."""
    reach: np.ndarray | None = None
    """The largest engaged width of each strip [in]: with the memory's energies per width,
    how the normal work splits between the faces (`crush_work`)."""
    bottomed: set = field(default_factory=set)

    def crush_work(self) -> tuple[float, float]:
        """The normal work [lb-in] taken up by the struck face and by the other: the work
        split as the faces' energies (what each absorbed on loading, strip by strip)."""
        if self.memory is None:
            return 0.0, 0.0
        if self.mean:
            e1, e2 = float(self.memory.energy_1[0]), float(self.memory.energy_2[0])
        else:
            e1, e2 = float(self.reach.dot(self.memory.energy_1)), float(self.reach.dot(self.memory.energy_2))
        share = e1 / (e1 + e2) if e1 + e2 > 0.0 else 1.0
        return self.work_normal * share, self.work_normal * (1.0 - share)


class _Tires:
    """The tires of the vehicles of one law of `TIRE_LAWS`, batched: one call of the law a
    step for all of them.  The wheels' velocities along and across their vehicles are a
    constant matrix J times the vehicles' (u, v, yaw rate) in their frames; by virtual work
    J's transpose turns the wheels' forces into each vehicle's force along, across and yaw
    moment."""

    def __init__(self, law, vehicles: list[tuple[int, object]]):
        self.index = [k for k, _ in vehicles]
        rows, values, owner = [], [], []
        for n, (_, v) in enumerate(vehicles):
            wheels = law.traits["wheels"](v, v.tires.values)
            rows += wheels
            values += [v.tires.values] * len(wheels)
            owner += [3 * n] * len(wheels)
        table = np.array(rows, dtype=float).reshape(-1, 3)
        self.wheels = n = len(table)
        wheel, owner = np.arange(n), np.array(owner, dtype=int)
        self.jacobian = jacobian = np.zeros((2 * n, 3 * len(vehicles)))
        jacobian[wheel, owner] = 1.0  # u_wheel = u - r y
        jacobian[wheel, owner + 2] = -table[:, 1]
        jacobian[n + wheel, owner + 1] = 1.0  # v_wheel = v + r x
        jacobian[n + wheel, owner + 2] = table[:, 0]
        self.transpose = jacobian.T.copy()
        self.tires = law.build(rows, values)

    def forces(self, state: list[tuple[float, ...]], resting: list[bool]) -> list[float]:
        """Each vehicle's tire force along and across it [lb] and yaw moment [lb-in], three
        a vehicle in the order of `index`, from the vehicles' `state`
        (`SandboxSpace.state`); none on a vehicle at rest (its wheels taken as standing,
        where the laws give no force)."""
        motion = []
        for k in self.index:
            if resting[k]:
                motion += (0.0, 0.0, 0.0)
            else:
                c, sn, vx, vy, r = state[k][3:]
                motion += (vx * c + vy * sn, vy * c - vx * sn, r)  # the vehicle frame
        velocity = self.jacobian.dot(motion)  # (ndarray.dot: half the overhead of @ on a few numbers)
        n = self.wheels
        wheel = np.concatenate(self.tires.forces(velocity[:n], velocity[n:]))
        return self.transpose.dot(wheel).tolist()


class SandboxSpace:
    """A scene as a Pymunk space, stepped by `step`; the state and forces of the last step
    are read off it by the runner."""

    def __init__(self, scene: Scene):
        self.scene = scene
        self.dt = scene.dt
        self.t = 0.0
        self.steps = 0
        self.space = space = pymunk.Space()  # the ground plane: no gravity; sleeping stays off
        self.vehicles = scene.vehicles
        self.bodies: list[pymunk.Body] = []
        self.outlines = [v.outline() for v in scene.vehicles]
        self.normals = [geometry.outward_normals(outline) for outline in self.outlines]
        for k, v in enumerate(scene.vehicles):
            body = pymunk.Body(mass=v.mass, moment=v.yaw_inertia)
            body.position = v.position
            body.angle = v.heading
            c, s = math.cos(v.heading), math.sin(v.heading)
            body.velocity = (v.speed * c - v.lateral_speed * s, v.speed * s + v.lateral_speed * c)
            body.angular_velocity = v.yaw_rate
            shape = pymunk.Poly(body, self.outlines[k])
            shape.collision_type = VEHICLE
            shape.index = k
            shape.filter = pymunk.ShapeFilter(categories=1, mask=1)
            space.add(body, shape)
            self.bodies.append(body)
        self.masses = [(b.mass, b.moment) for b in self.bodies]
        self.barrier_polygons = [barrier_polygon(b) for b in scene.barriers]
        for k, barrier in enumerate(scene.barriers):
            if barrier.kind == "pole":
                shape = pymunk.Circle(space.static_body, barrier.radius, barrier.center)
            else:
                shape = pymunk.Poly(space.static_body, self.barrier_polygons[k])
            shape.collision_type = BARRIER
            shape.index = k
            shape.filter = pymunk.ShapeFilter(categories=1, mask=1)
            space.add(shape)
        self.face_curves = [{face: v.faces[face].curve() for face in FACES} for v in scene.vehicles]
        self.damage = [[FaceDamage.of(math.dist(self.outlines[k][i], self.outlines[k][(i + 1) % 4]), v.strips)
                        for i, f in enumerate(FACES)] for k, v in enumerate(scene.vehicles)]
        self.tire_laws = [_Tires(TIRE_LAWS[law], [(k, v) for k, v in enumerate(scene.vehicles) if v.tires.law == law])
                          for law in TIRE_LAWS.laws
                          if TIRE_LAWS[law].build and any(v.tires.law == law for v in scene.vehicles)]
        law = scene.contact
        tangential = TANGENTIAL_LAWS[law.law].build(law.values)
        self.side_spring = tangential if law.law == "side" else None
        self.friction = tangential if law.law == "friction" else 0.0
        self.restraint_spring = LinearToLimit.of(np.array([o.restraint_stiffness for o in scene.occupants]),
                                                 np.array([o.restraint_limit for o in scene.occupants]))
        self.restraint_damping = np.array([o.restraint_damping for o in scene.occupants])
        self.damped = bool(self.restraint_damping.any())
        self.restraint_memory = np.zeros(len(scene.occupants))
        self.state: list[tuple[float, ...]] = []
        self.occupant_bodies: list[pymunk.Body] = []
        self.carrier = [next(i for i, v in enumerate(scene.vehicles) if v.name == o.vehicle)
                        for o in scene.occupants]
        self.wall_contacts: list[dict] = []  # every wall contact: occupant, wall, time, impulse
        self._walls_touching: dict[tuple[int, str], dict] = {}  # those going on, by occupant and wall
        self._wall_began = [False] * len(scene.occupants)
        self.walls: list[dict] = [{} for _ in scene.occupants]  # a physical compartment's segments by name
        for k, o in enumerate(scene.occupants):
            self._add_occupant(k, o)
        self.limits = [o.compartment for o in scene.occupants]
        """Each occupant's compartment now (rear, front, left, right) [in]: moved in by intrusion."""
        self.damaged = [0] * len(scene.vehicles)
        """How many contact steps have crushed each vehicle's faces (intrusion is worked out again
        when it has grown)."""
        self._limits_at = [-1] * len(scene.occupants)
        self.touching: set[tuple] = set()
        self.pairs: dict[tuple, ContactPair] = {}
        self.contacts: list[ContactPair] = []
        self.events: list[tuple[float, str, tuple[str, ...]]] = []
        self.flagged_outside = [False] * len(scene.occupants)
        self.moved = [math.hypot(*b.velocity) > REST_SPEED or abs(b.angular_velocity) > REST_YAW_RATE
                      for b in self.bodies]
        self.resting = [False] * len(self.bodies)
        self.work = {"crush": 0.0, "tangential": 0.0, "tires": 0.0, "restraint": 0.0}
        self._last: dict[tuple, tuple[str, list]] = {}  # each force element's generalized forces last step
        # This step's forces, plain lists (the step's arithmetic is scalar; numpy's overhead per
        # call would exceed it): per vehicle [fx, fy, mz] (ground frame [lb], [lb-in]) ...
        self.vehicle_force = [[0.0, 0.0, 0.0] for _ in self.bodies]
        self.collision_force = [[0.0, 0.0, 0.0] for _ in self.bodies]
        self.tire_force = [[0.0, 0.0, 0.0] for _ in self.bodies]
        # ... per occupant the restraint's pull [fx, fy] (ground) and dx, dy, bx, by (its vehicle's frame)
        self.occupant_force = [[0.0, 0.0] for _ in scene.occupants]
        self.restraint = [[0.0, 0.0, 0.0, 0.0] for _ in scene.occupants]
        space.on_collision(VEHICLE, VEHICLE, begin=self._touch, separate=self._part)
        space.on_collision(VEHICLE, BARRIER, begin=self._touch, separate=self._part)
        if any(o.walls == "contact" for o in scene.occupants):
            space.on_collision(COMPARTMENT, OCCUPANT, begin=self._wall_begin, post_solve=self._wall_impulse,
                               separate=self._wall_end)
        hook = pymunk.DampedSpring(space.static_body, self.bodies[0], (0, 0), (0, 0), 0.0, 0.0, 0.0)
        hook.pre_solve = lambda constraint, space: self.forces(apply=True)
        space.add(hook)
        self.occupant_masses = [b.mass for b in self.occupant_bodies]
        self.occupant_positions = [body.position for body in self.occupant_bodies]
        self.after = self._read(self.bodies)
        self.occupants_after = self._read(self.occupant_bodies)
        self.forces(apply=False)  # t = 0: for the record

    # -- occupants ------------------------------------------------------------------
    def _add_occupant(self, k: int, o) -> None:
        vehicle = self.bodies[self.carrier[k]]
        body = pymunk.Body(mass=o.mass, moment=math.inf)
        body.position = vehicle.local_to_world(o.position)
        body.velocity = vehicle.velocity_at_local_point(o.position)
        self.space.add(body)
        self.occupant_bodies.append(body)
        if o.walls != "contact":
            return
        bit = 1 << (2 + 2 * k)
        for name, (p, q) in self._wall_ends(o, o.compartment).items():
            wall = pymunk.Segment(vehicle, p, q, 0.0)
            wall.collision_type = COMPARTMENT
            wall.filter = pymunk.ShapeFilter(categories=bit, mask=bit << 1)
            wall.elasticity, wall.friction = o.restitution, o.friction
            wall.wall_name, wall.occupant = name, k
            self.space.add(wall)
            self.walls[k][name] = wall
        circle = pymunk.Circle(body, o.radius)
        circle.collision_type = OCCUPANT
        circle.filter = pymunk.ShapeFilter(categories=bit << 1, mask=bit)
        circle.elasticity, circle.friction = 1.0, 1.0  # the arbiter takes the products: the wall's
        self.space.add(circle)

    @staticmethod
    def _wall_ends(o, compartment) -> dict[str, tuple]:
        """A physical compartment's four walls (vehicle frame), a radius out from the limits."""
        x0, y0 = o.position
        rear, front, left, right = compartment
        r = o.radius
        xa, xb, ya, yb = x0 - rear - r, x0 + front + r, y0 - left - r, y0 + right + r
        corners = [(xa, ya), (xb, ya), (xb, yb), (xa, yb)]
        return {name: (p, q) for name, p, q in zip(("left", "front", "right", "rear"), corners,
                                                   corners[1:] + corners[:1])}

    def _wall_begin(self, arbiter, space, data) -> None:
        wall = arbiter.shapes[0]
        self._wall_began[wall.occupant] = True
        contact = {"occupant": self.scene.occupants[wall.occupant].name, "wall": wall.wall_name,
                   "time_s": self.t + self.dt, "impulse_lb_s": 0.0}
        self.wall_contacts.append(contact)
        self._walls_touching[wall.occupant, wall.wall_name] = contact

    def _wall_impulse(self, arbiter, space, data) -> None:
        wall = arbiter.shapes[0]
        self._walls_touching[wall.occupant, wall.wall_name]["impulse_lb_s"] += arbiter.total_impulse.length

    def _wall_end(self, arbiter, space, data) -> None:
        wall = arbiter.shapes[0]
        self._walls_touching.pop((wall.occupant, wall.wall_name), None)

    def _intrusion(self, k: int, o) -> tuple[float, float, float, float]:
        """Occupant k's compartment now: each wall moved in to where its side of the
        vehicle is crushed at the occupant's station (its face's crush there, from the
        undeformed face), never out."""
        v = self.vehicles[self.carrier[k]]
        damage = self.damage[self.carrier[k]]
        x0, y0 = o.position
        reach = v.reach
        front_end, rear_end, half = reach["front"], reach["rear"], reach["left"]
        rear, front, left, right = o.compartment
        # the faces run counter-clockwise: front from left to right, right from front to rear ...
        return (min(rear, rear_end - damage[2].at(half - y0) + x0),
                min(front, front_end - damage[0].at(y0 + half) - x0),
                min(left, half - damage[3].at(x0 + rear_end) + y0),
                min(right, half - damage[1].at(front_end - x0) - y0))

    # -- contacts -------------------------------------------------------------------
    @staticmethod
    def _key(arbiter) -> tuple:
        a, b = arbiter.shapes
        if b.collision_type == BARRIER:
            return ("barrier", a.index, b.index)
        return ("vehicles", min(a.index, b.index), max(a.index, b.index))

    def _touch(self, arbiter, space, data) -> None:
        arbiter.process_collision = False  # Pymunk ignores the pair until it separates
        self.touching.add(self._key(arbiter))

    def _part(self, arbiter, space, data) -> None:
        self.touching.discard(self._key(arbiter))

    def polygon(self, k: int) -> list[geometry.Point]:
        """Vehicle k's box in ground coordinates, at the state of this step (made once a step)."""
        box = self._polygons.get(k)
        if box is None:
            x, y, _, c, sn = self.state[k][:5]
            box = self._polygons[k] = [(x + c * px - sn * py, y + sn * px + c * py) for px, py in self.outlines[k]]
        return box

    def to_local(self, k: int, point) -> tuple[float, float]:
        x, y, _, c, sn = self.state[k][:5]
        dx, dy = point[0] - x, point[1] - y
        return (c * dx + sn * dy, -sn * dx + c * dy)

    def velocity_at(self, k: int, point) -> tuple[float, float]:
        x, y, _, _, _, vx, vy, w = self.state[k]
        return (vx - w * (point[1] - y), vy + w * (point[0] - x))

    def _relative_velocity(self, other: int | None, struck: int, point) -> tuple[float, float]:
        """The velocity of the other body (None: a barrier) less the struck vehicle's at `point`."""
        sx, sy = self.velocity_at(struck, point)
        if other is None:
            return -sx, -sy
        ox, oy = self.velocity_at(other, point)
        return ox - sx, oy - sy

    def _effective_mass(self, struck: int, other: int | None, point, direction) -> float:
        """The mass [lb-s^2/in] that a force along `direction` at `point` moves: the two
        bodies' translation and turning in series (a barrier adds nothing)."""
        dx, dy = direction
        inverse = 0.0
        for k in (struck, other):
            if k is None:
                continue
            m, moment = self.masses[k]
            x, y = self.state[k][:2]
            arm = (point[0] - x) * dy - (point[1] - y) * dx
            inverse += 1.0 / m + arm * arm / moment
        return 1.0 / inverse

    def _stopping(self, pair: ContactPair, a, u, inward, at: float, closing: float) -> float:
        """The normal force [lb] at `at` along the struck face (from its start `a`, direction
        `u`) that stops the bodies' closing speed `closing` along `inward` within the step; none
        where they part."""
        point = (a[0] + u[0] * at, a[1] + u[1] * at)
        return self._effective_mass(pair.struck, pair.other, point, inward) * max(closing, 0.0) / self.dt

    def _read_state(self) -> None:
        """Each vehicle's x, y, angle, cos, sin, vx, vy, yaw rate: the positions read from
        Pymunk once, the velocities those the last step ended with (moving the bodies does
        not change them)."""
        self.state = []
        self._polygons = {}
        for body, (*_, vx, vy, w) in zip(self.bodies, self.after):
            (x, y), angle = body.position, body.angle
            self.state.append((x, y, angle, math.cos(angle), math.sin(angle), vx, vy, w))

    def _first_contact(self, key: tuple) -> ContactPair | None:
        """Fix the struck body and face of a contact beginning; None while the bodies' boxes
        do not overlap."""
        kind, i, j = key
        other_poly = self.barrier_polygons[j] if kind == "barrier" else self.polygon(j)
        area, centroid = geometry.area_centroid(geometry.clip(self.polygon(i), other_poly))
        if area <= 0.0:
            return None
        if kind == "barrier":
            barrier = self.scene.barriers[j]
            angle = self.state[i][2]
            if barrier.kind == "wall":
                struck = geometry.struck_face_wall(self.polygon(i), angle, barrier.normal)
            else:
                struck = geometry.struck_face_pole(self.polygon(i), angle, barrier.center, centroid)
            return self._new_pair(key, i, None, j, struck.face, None)
        struck = geometry.struck_face_pair(self.polygon(i), self.polygon(j), self.state[i][2], self.state[j][2],
                                           self._relative_velocity(j, i, centroid))
        s_idx, o_idx = (i, j) if struck.body == 0 else (j, i)
        c, sn = self.state[s_idx][3:5]
        nx, ny = c * struck.normal[0] - sn * struck.normal[1], sn * struck.normal[0] + c * struck.normal[1]
        return self._new_pair(key, s_idx, o_idx, None, struck.face,
                              geometry.most_opposed_face(self.polygon(o_idx), (nx, ny)))

    def _new_pair(self, key: tuple, s_idx: int, o_idx: int | None, b_idx: int | None, struck_face: int,
                  other_face: int | None) -> ContactPair:
        """A contact beginning on these faces: its laws and its event; its memory is made at
        its first step, from the faces' damage."""
        faces = [self.vehicles[s_idx].faces[FACES[struck_face]]]
        curves = [self.face_curves[s_idx][FACES[struck_face]]]
        if o_idx is not None:
            faces.append(self.vehicles[o_idx].faces[FACES[other_face]])
            curves.append(self.face_curves[o_idx][FACES[other_face]])
        per_width = [bool(c.per_width[0]) for c in curves]
        mean = not all(per_width)
        if not mean:
            curve = series_curve(*curves, width=np.ones(1))
        else:
            curve = None if any(per_width) else series_curve(*curves)
        restitution = (faces[0].restitution, faces[1].restitution if o_idx is not None else 0.0)
        pair = ContactPair(len(self.contacts), s_idx, o_idx, b_idx, struck_face, other_face, tuple(faces), mean, curve,
                           restitution, self.t, plastic=not any(restitution), seen=self.steps - 1)
        pair.reach = np.zeros(self.vehicles[s_idx].strips)
        self.contacts.append(pair)
        self.pairs[key] = pair
        self.events.append((self.t, "contact", self.names(pair)))
        return pair

    def _turned(self, pair: ContactPair) -> int | None:
        """The other vehicle's face now facing the struck face, where it has turned from the
        one that hit (its normal more than `TURNED` from the struck face's), else None."""
        c, sn = self.state[pair.struck][3:5]
        lnx, lny = self.normals[pair.struck][pair.struck_face]
        nx, ny = c * lnx - sn * lny, sn * lnx + c * lny
        c, sn = self.state[pair.other][3:5]
        # the box's outward normals in the order of FACES: front +x, right +y, rear -x, left -y
        along, across = nx * c + ny * sn, ny * c - nx * sn
        dots = [along, across, -along, -across]
        if dots[pair.other_face] <= -math.cos(TURNED):
            return None
        return min(range(4), key=dots.__getitem__)

    def _turned_from_barrier(self, pair: ContactPair) -> int | None:
        """The vehicle's face now facing the barrier, where it has turned more than `TURNED`
        from the contact's first bearing (a car spinning along a wall, turning round a pole),
        else None.  Against a wall the struck face's normal is held against the wall's;
        against a pole the bearing of the vehicle's CG from the pole's centre, in the
        vehicle's frame, against its bearing at first contact."""
        barrier = self.scene.barriers[pair.barrier]
        x, y, _, c, sn = self.state[pair.struck][:5]
        if barrier.kind == "wall":
            lnx, lny = self.normals[pair.struck][pair.struck_face]
            if (c * lnx - sn * lny) * barrier.normal[0] + (sn * lnx + c * lny) * barrier.normal[1] <= -math.cos(TURNED):
                return None
            return geometry.most_opposed_face(self.polygon(pair.struck), barrier.normal)
        dx, dy = x - barrier.center[0], y - barrier.center[1]
        bearing = math.atan2(-sn * dx + c * dy, c * dx + sn * dy)  # in the vehicle's frame
        if pair.bearing is None:
            pair.bearing = bearing
        if abs(math.remainder(bearing - pair.bearing, math.tau)) <= TURNED:
            return None
        return geometry.most_opposed_face(self.polygon(pair.struck), (dx, dy))

    def names(self, pair: ContactPair) -> tuple[str, ...]:
        other = (self.vehicles[pair.other].name if pair.other is not None else self.scene.barriers[pair.barrier].name)
        return (self.vehicles[pair.struck].name, other)

    def _facing_strips(self, pair: ContactPair, a, u, inward, strips) -> tuple[np.ndarray, ...]:
        """The other face's strip facing each strip of the struck face (where the other
        body's surface is along each strip's line, projected on the other face); the other
        face's strips whose centre projects on the struck face, and the struck face's strip
        there."""
        damage = self.damage[pair.other][pair.other_face]
        poly = self.polygon(pair.other)
        oa, ob = poly[pair.other_face], poly[(pair.other_face + 1) % 4]
        length = math.dist(oa, ob)
        ox, oy = (ob[0] - oa[0]) / length, (ob[1] - oa[1]) / length
        px = a[0] + u[0] * strips.centre + inward[0] * strips.depth
        py = a[1] + u[1] * strips.centre + inward[1] * strips.depth
        other = damage.strip_of((px - oa[0]) * ox + (py - oa[1]) * oy)
        centres = damage.centres
        along = (oa[0] + ox * centres - a[0]) * u[0] + (oa[1] + oy * centres - a[1]) * u[1]
        struck = self.damage[pair.struck][pair.struck_face]
        facing = np.flatnonzero((along >= 0.0) & (along <= struck.length))
        return other, facing, struck.strip_of(along[facing])

    def _contact(self, key: tuple, add) -> bool:
        """One touching pair's forces; False if the bodies no longer reach the struck face
        (a separation)."""
        pair = self.pairs.get(key)
        if pair is None:
            pair = self._first_contact(key)
            if pair is None:
                return True
        struck, other = pair.struck, pair.other
        if other is not None:
            turned = self._turned(pair)
            if turned is not None:  # a secondary impact: the other face now, on the struck face's dents
                self._separate(key)
                pair = self._new_pair(key, struck, other, None, pair.struck_face, turned)
        else:
            turned = self._turned_from_barrier(pair)
            if turned is not None:  # the vehicle turned another face to the barrier
                self._separate(key)
                pair = self._new_pair(key, struck, None, pair.barrier, turned, None)
        poly = self.polygon(struck)
        a, b = poly[pair.struck_face], poly[(pair.struck_face + 1) % 4]
        o_poly = self.polygon(other) if other is not None else self.barrier_polygons[pair.barrier]
        damage = self.damage[struck][pair.struck_face]
        length = damage.length
        u = ((b[0] - a[0]) / length, (b[1] - a[1]) / length)
        inward = (-u[1], u[0])
        # the relative velocity along the face is linear in s: r0 + (w_o - w_s) s inward
        r0 = self._relative_velocity(other, struck, a)
        spin = (self.state[other][7] if other is not None else 0.0) - self.state[struck][7]
        approach = r0[0] * inward[0] + r0[1] * inward[1]
        sliding = r0[0] * u[0] + r0[1] * u[1]
        if pair.quiet is not None and self._still_quiet(pair, approach, spin, sliding):
            return self._quiet_step(pair, a, b, u, o_poly, sliding, add)
        pair.quiet = None
        surface = damage.residual if pair.memory is None else pair.strip_max if pair.mean else pair.memory.crush_max
        hitting = (o_poly[pair.other_face], o_poly[(pair.other_face + 1) % 4]) if other is not None else None
        strips = geometry.strip_depths(a, b, o_poly, damage.n, surface, damage.span, hitting)
        if strips.extent is None:  # nothing reaches the struck face: apart, or touching elsewhere only
            pair.force = pair.tangential = 0.0
            pair.mode = 0
            return geometry.area_centroid(geometry.clip(poly, o_poly))[0] > 0.0
        other_damage = self.damage[other][pair.other_face] if other is not None else None
        if other is not None and pair.other_strip is None:
            pair.other_strip, pair.facing, pair.struck_strip = self._facing_strips(pair, a, u, inward, strips)
        if pair.memory is None:  # a dent already there is met again, not crushed anew
            before = damage.residual.copy()
            if other_damage is not None:
                before += other_damage.residual[pair.other_strip]
            share = np.where(before > 0.0, damage.residual / np.where(before > 0.0, before, 1.0), 1.0)
            if pair.mean:
                pair.strip_last, pair.strip_max = before, before.copy()
                pair.memory = CrushMemory.zeros(1)
            else:
                pair.memory = CrushMemory.zeros(damage.n, before)._replace(share=share)
        width = strips.width
        area = width * strips.depth
        crushed = float(area.sum())
        centroid = float(area.dot(strips.centre)) / crushed if crushed > 0.0 else 0.0
        if pair.plastic and self._idle(pair, strips, crushed, approach + spin * centroid > 0.0, approach, spin):
            # no strip loads and nothing springs back: no force, the memory and the damage as they were
            total = moment = 0.0
            mode = 0
            if pair.mean and (other is not None or self.scene.barriers[pair.barrier].kind == "wall"):
                pair.quiet = self._quiet_from(pair, strips, crushed, a, u, o_poly, hitting)
        else:
            total, moment, mode = self._crush(pair, strips, area, centroid, a, u, inward, approach, spin, damage,
                                              other_damage)
        engaged = float(width.sum())
        at = moment / total if total > 0.0 else centroid if crushed > 0.0 else 0.5 * (strips.extent[0] + strips.extent[1])
        point = (a[0] + u[0] * at, a[1] + u[1] * at)
        ft = self._tangential(pair, a, b, u, o_poly, sliding, total, point, strips.extent)  # where the force acts
        # on the other body the normal force out of the struck face and ft along it; the struck body the opposite
        fx, fy = -inward[0] * total + u[0] * ft, -inward[1] * total + u[1] * ft
        if other is not None:
            add(other, fx, fy, point)
        add(struck, -fx, -fy, point)
        normal = (-inward[0] * total, -inward[1] * total)
        self._tally(("normal", pair.index), "crush", self._generalized(struck, other, normal, point), pair)
        self._tally(("tangential", pair.index), "tangential",
                    self._generalized(struck, other, (u[0] * ft, u[1] * ft), point))
        pair.force, pair.tangential, pair.point, pair.push = total, ft, point, (fx, fy)
        pair.crush = crushed / engaged
        pair.seen = self.steps
        pair.peak_force = max(pair.peak_force, total)
        pair.mode = mode if total > 0.0 else 0
        return True

    QUIET_STEPS = 64
    """The most steps a quiet contact (`_quiet_from`) goes without its strips' geometry."""

    def _quiet_from(self, pair: ContactPair, strips, crushed: float, a, u, o_poly, hitting) -> dict | None:
        """What bounds how soon an idle contact of a total-force law could load again.

        The law loads when the crushed area A of the engaged strips exceeds their memory
        H = sum w_i l_i (`mean_crush_force`).  The bodies close along the face's normal at
        v(s) = approach + spin s at s along it.  Over a step, the engaged part's ends move
        along the face by at most (|sliding| + |spin| t + q |v|) dt (t the reach's depth, q
        the steepest tangent of the other body's sides to the normal, v where the ends can
        be), and the reach inward by at most (max(v, 0) + k (|sliding| + |spin| t)) dt over
        the span the engaged part can have reached (k the reach's slope); so H - A falls by
        at most W times the second plus both ends' move times (t + the largest memory).  While the slack
        H - A at the last evaluation exceeds those bounds summed (twice, for safety), no
        strip can load, and the contact needs no geometry (`_still_quiet`).  A total-force
        law against a vehicle's face or a wall (straight reaches); never for a pole."""
        barrier = self.scene.barriers[pair.barrier] if hitting is None else None
        line = hitting if hitting is not None else (barrier.start, barrier.end)  # the reach: a face, a wall's face
        (s0, t0), (s1, t1) = [((x - a[0]) * u[0] + (y - a[1]) * u[1], (y - a[1]) * u[0] - (x - a[0]) * u[1])
                              for x, y in line]
        if s1 == s0:
            return None
        slope = (t1 - t0) / (s1 - s0)
        length = self.damage[pair.struck][pair.struck_face].length
        t0, t1 = t0 + slope * (max(min(s0, s1), 0.0) - s0), t0 + slope * (min(max(s0, s1), length) - s0)
        deep = max(t0, t1, 0.0)
        steep = 0.0  # the other body's sides against the face's normal
        n = len(o_poly)
        side_faces = ((pair.other_face - 1) % n, (pair.other_face + 1) % n) if hitting is not None else range(n)
        for k in side_faces:
            (x0, y0), (x1, y1) = o_poly[k], o_poly[(k + 1) % n]
            ds, dt = (x1 - x0) * u[0] + (y1 - y0) * u[1], (y1 - y0) * u[0] - (x1 - x0) * u[1]
            if abs(dt) > 1e-9 * (abs(ds) + 1.0):
                steep = max(steep, abs(ds / dt))
            elif hitting is not None:
                return None
        return {"slack": float(strips.old_width.dot(pair.strip_last)) - crushed, "width": float(strips.width.sum()),
                "deep": deep, "held": float(pair.strip_last.max()), "slope": abs(slope),
                "steep": steep, "spent": 0.0, "moved": 0.0, "steps": 0, "extent": strips.extent}

    def _still_quiet(self, pair: ContactPair, approach: float, spin: float, sliding: float) -> bool:
        """Whether a quiet contact stays out of reach of loading this step too (`_quiet_from`)."""
        q = pair.quiet
        if q["steps"] >= self.QUIET_STEPS:
            return False
        lo, hi = q["extent"]
        near, far = approach + spin * (lo - q["moved"]), approach + spin * (hi + q["moved"])
        normal = max(abs(near), abs(far))  # the normal speed where the engaged part can end
        along = abs(sliding) + abs(spin) * q["deep"]
        moved = q["moved"] + 2.0 * (along + q["steep"] * normal) * self.dt
        inward = max(approach + spin * (lo - moved), approach + spin * (hi + moved), 0.0)  # over all it can span
        spent = q["spent"] + 2.0 * ((q["width"] + 2.0 * moved) * (inward + q["slope"] * along) * self.dt
                                    + 2.0 * (along + q["steep"] * normal) * self.dt * (q["deep"] + q["held"]))
        if q["slack"] - spent <= RELOAD * (q["width"] + 2.0 * moved):
            return False
        q["spent"], q["moved"] = spent, moved
        q["steps"] += 1
        return True

    def _quiet_step(self, pair: ContactPair, a, b, u, o_poly, sliding: float, add) -> bool:
        """A quiet contact's step: no crush force, the memory and the damage as they were; the
        tangential law on the footprint's move, where the force last acted."""
        struck, other = pair.struck, pair.other
        ft = self._tangential(pair, a, b, u, o_poly, sliding, 0.0, pair.point, pair.quiet["extent"])
        fx, fy = u[0] * ft, u[1] * ft
        if other is not None:
            add(other, fx, fy, pair.point)
        add(struck, -fx, -fy, pair.point)
        self._tally(("normal", pair.index), "crush", [], pair)
        self._tally(("tangential", pair.index), "tangential",
                    self._generalized(struck, other, (fx, fy), pair.point) if ft else [])
        pair.force, pair.tangential, pair.push, pair.mode = 0.0, ft, (fx, fy), 0
        return True

    def _tangential(self, pair: ContactPair, a, b, u, o_poly, sliding: float, normal: float, point,
                    extent) -> float:
        """The tangential force on the other body along the face [lb]: the report's side law on
        how far the middle of the footprint on the face line has moved since first contact
        (CTFORC 490-500; where the other body no longer crosses the line, the middle of the
        engaged strips `extent`), or Coulomb friction on the sliding; never giving work (a
        force with the sliding is none) and never reversing the sliding within the step."""
        if self.side_spring is not None:
            chord, mid = geometry.chord(a, b, o_poly)
            if chord > 0.0:
                middle = (mid[0] - a[0]) * u[0] + (mid[1] - a[1]) * u[1]
            elif extent is not None:
                middle = 0.5 * (extent[0] + extent[1])
            else:
                return 0.0
            if pair.anchor is None:
                pair.anchor = middle
            tangential, pair.side_max, pair.side_min = side_force(np.array([middle - pair.anchor]), pair.side_max,
                                                                  pair.side_min, self.side_spring, _IN_CONTACT)
            ft = float(tangential[0])
        elif normal:
            ft = float(coulomb_friction(np.array([sliding]), np.array([normal]), self.friction)[0])
        else:  # no normal force, no friction: the law's mu N v / |v| is 0
            return 0.0
        if ft * sliding > 0.0:  # the footprint moves one way, the bodies slide the other: no work is given
            return 0.0
        if ft:
            stop = self._effective_mass(pair.struck, pair.other, point, u) * abs(sliding) / self.dt
            if abs(ft) > stop:
                ft = math.copysign(stop, ft)
        return ft

    def _idle(self, pair: ContactPair, strips, crushed: float, closing: bool, approach: float, spin: float) -> bool:
        """Whether no strip of a plastic contact can load this step (so it has no force and
        nothing changes): the mean crush not past its memory, or no strip past its own, or
        not closing -- the law's loading test (`crush_force`, `mean_crush_force`); a
        total-force law held last step and closing still is pressed on its largest crush
        (`_crush`)."""
        width = strips.width
        if pair.memory is None:
            return False
        if pair.mean:
            if not closing:
                return True
            return pair.mode != HOLD and not loads(crushed / float(width.sum()),
                                                   mean_memory(width, pair.strip_last, strips.old_width))
        return not (loads(strips.depth, pair.memory.crush_max, approach + spin * strips.centre > 0.0)
                    & (width > 0.0)).any()

    def _crush(self, pair: ContactPair, strips, area, centroid: float, a, u, inward, approach: float, spin: float,
               damage: FaceDamage, other_damage) -> tuple[float, float, int]:
        """The crush law of a contact this step: its strips' forces (the plastic law's held
        to what stops the approach), bottoming out, the faces' damage; the total normal
        force [lb], its moment about the face's start [lb-in], the contact's `MODES`."""
        struck, other = pair.struck, pair.other
        width = strips.width
        touched = width > 0.0
        engaged = float(width.sum())
        if pair.mean:
            curve = pair.curve if pair.curve is not None else series_curve(
                *(self.face_curves[k][FACES[f]] for k, f in ((struck, pair.struck_face), (other, pair.other_face))
                  if k is not None), width=np.array([engaged]))
            step = mean_crush_force(strips.depth, width, pair.strip_last, pair.strip_max, pair.memory, curve,
                                    held_width=strips.old_width,
                                    closing=approach + spin * centroid > 0.0, restitution=pair.restitution)
            memory, pair.strip_last, pair.strip_max = step.contact.memory, step.strip_last, step.strip_max
            loaded = bool(step.contact.loading[0])
            loading = touched if loaded else np.zeros(width.shape, dtype=bool)
            residual_1, residual_2 = step.residual_1, step.residual_2
        else:
            step = crush_force(strips.depth, pair.memory, pair.curve, closing=(approach + spin * strips.centre > 0.0)
                               & touched, restitution=pair.restitution)
            memory = step.memory
            loading = step.loading & touched
            loaded = bool(loading.any())
            residual_1, residual_2 = memory.residual(pair.restitution)
        pair.memory = memory
        crush_1, crush_2 = step.crush_1, step.crush_2
        force = width * step.force  # on each strip [lb]
        held = False
        if pair.plastic and loaded:  # the rigid-plastic law: no more than stops the approach
            pushing = force if pair.mean else np.where(loading, force, 0.0)
            pushed = float(pushing.sum())
            at = float(pushing.dot(strips.centre)) / pushed if pushed > 0.0 else 0.0
            closing = approach + spin * at
            if pair.mean:  # the mean law's approach is its mean crush's: slower where the bodies turn
                closing = min(closing, (float(area.sum()) / engaged - pair.crush) / (self.dt * (self.steps - pair.seen)))
            stop = self._stopping(pair, a, u, inward, at, closing)
            if pushed > stop:
                force = force * (stop / pushed) if pair.mean else np.where(loading, force * (stop / pushed), force)
                held = True
        elif pair.plastic and pair.mean and pair.mode == HOLD:
            # pressed on its largest crush (held last step, closing, the mean not past its memory
            # but for the geometry's rounding at the footprint's edges): rigid, up to the force it
            # last loaded to -- a push goes on as one force, not as a load every other step
            pressed = min(self._stopping(pair, a, u, inward, centroid, approach + spin * centroid),
                          float(memory.force_max[0]))
            force = area * (pressed / float(area.sum()))
            held = pressed > 0.0
        total = float(force.sum())
        moment = float(force.dot(strips.centre))
        # bottoming out: past a face's crushable depth the contact stops the approach there
        limit_1 = pair.faces[0].crushable_depth
        limit_2 = pair.faces[1].crushable_depth if other is not None else math.inf
        if float(crush_1.max()) > limit_1 or float(crush_2.max()) > limit_2:
            deep_1, deep_2 = (crush_1 > limit_1) & touched, (crush_2 > limit_2) & touched
            deep = deep_1 | deep_2
        else:
            deep = None
        if deep is not None and deep.any():
            at = float(strips.centre[deep].mean())
            stop = self._stopping(pair, a, u, inward, at, approach + spin * at)
            if stop > total:
                moment += (stop - total) * at
                total = stop
                held = held or not loaded
            for owner, face, hit in ((struck, FACES[pair.struck_face], deep_1.any()),
                                     (other, FACES[pair.other_face] if other is not None else None, deep_2.any())):
                if hit and (owner, face) not in pair.bottomed:
                    pair.bottomed.add((owner, face))
                    self.events.append((self.t, "bottomed out", (self.vehicles[owner].name, face)))
        pair.crush_struck = float(width.dot(crush_1)) / engaged
        pair.crush_other = float(width.dot(crush_2)) / engaged if other is not None else 0.0
        if loaded:
            pair.max_crush = max(pair.max_crush, float(area.sum()) / engaged)
        np.maximum(pair.reach, width, out=pair.reach)
        self._damage(pair, damage, other_damage, strips, touched, crush_1, crush_2, residual_1, residual_2)
        return total, moment, HOLD if held else LOAD if loaded else UNLOAD

    def _damage(self, pair: ContactPair, damage: FaceDamage, other_damage, strips, touched, crush_1, crush_2,
                residual_1, residual_2) -> None:
        """The faces' crush after this step of a contact."""
        np.maximum(damage.residual, np.where(touched, residual_1, 0.0), out=damage.residual)
        crushed = np.where(touched, crush_1, 0.0)
        np.maximum(damage.dynamic, crushed, out=damage.dynamic)
        np.maximum(damage.residual, crushed, out=damage.current)
        damage.reach(*strips.extent)
        span = damage.span
        np.minimum(span[:, 0], np.where(touched, strips.lo, np.inf), out=span[:, 0])
        np.maximum(span[:, 1], np.where(touched, strips.hi, -np.inf), out=span[:, 1])
        self.damaged[pair.struck] += 1
        damage.history.append((self.steps, damage.current.copy()))
        pair.depth_struck = float(damage.current.max())
        if other_damage is None:
            return
        # each touched strip's crush goes to the other's strip facing it, and each of the
        # other's strips facing a touched strip takes its crush (the narrower strips all get one)
        facing = touched[pair.struck_strip]
        opposite = pair.struck_strip[facing]
        hit = np.concatenate((pair.other_strip[touched], pair.facing[facing]))
        residual = np.concatenate((residual_2[touched], residual_2[opposite]))
        crush = np.concatenate((crush_2[touched], crush_2[opposite]))
        # several strips of the struck face may face one of the other's: the deepest counts
        np.maximum.at(other_damage.residual, hit, residual)
        np.maximum.at(other_damage.dynamic, hit, crush)
        current = other_damage.residual.copy()
        np.maximum.at(current, hit, crush)
        other_damage.current = current
        other_damage.reach(*other_damage.strip_ends(hit))
        other_damage.history.append((self.steps, current.copy()))
        self.damaged[pair.other] += 1
        pair.depth_other = float(current.max())

    def _generalized(self, struck: int, other: int | None, force, point) -> list:
        """A force on the other body at `point` and its opposite on the struck one, as
        (body, fx, fy, mz) rows."""
        fx, fy = force
        rows = []
        for k, sign in ((struck, -1.0), (other, 1.0)):
            if k is None:
                continue
            x, y = self.state[k][:2]
            rows.append((k, sign * fx, sign * fy, sign * ((point[0] - x) * fy - (point[1] - y) * fx)))
        return rows

    def _power(self, rows) -> float:
        """The power of generalized forces (`_generalized`) at the velocities the step began
        with [lb-in/s]; a body index k >= 0 is a vehicle, ~k an occupant."""
        power = 0.0
        for k, fx, fy, mz in rows:
            if k >= 0:
                v = self.state[k]
                power += fx * v[5] + fy * v[6] + mz * v[7]
            else:
                v = self.occupants_after[~k]
                power += fx * v[3] + fy * v[4]
        return power

    def _tally(self, key: tuple, law: str, rows: list, pair: ContactPair | None = None) -> None:
        """The work a force element took from the bodies this step, by the trapezoid rule:
        -(F_n + F_{n+1}) / 2 . v_n dt on the generalized forces, into `work[law]` (and the
        pair's normal work)."""
        last = self._last.get(key)
        done = -0.5 * (self._power(rows) + (self._power(last[1]) if last else 0.0)) * self.dt
        self.work[law] += done
        if pair is not None:
            pair.work_normal += done
        self._last[key] = (law, rows)
        self._tallied.add(key)

    # -- tires ----------------------------------------------------------------------
    def _tires(self) -> None:
        """Every vehicle's tire forces, into `tire_force` (ground frame): one call of each
        tire law for all its vehicles."""
        for n_law, tires in enumerate(self.tire_laws):
            load = tires.forces(self.state, self.resting)
            rows = []
            for n, vehicle in enumerate(tires.index):
                c, sn = self.state[vehicle][3:5]
                gx, gy, moment = load[3 * n:3 * n + 3]
                self.tire_force[vehicle] = force = [gx * c - gy * sn, gx * sn + gy * c, moment]
                rows.append((vehicle, *force))
            self._tally(("tires", n_law), "tires", rows)

    # -- the step -------------------------------------------------------------------
    def forces(self, *, apply: bool) -> None:
        """Every force of this step at the bodies' present state (positions new, velocities of
        the last step); applied to the bodies where `apply`, else only recorded (t = 0)."""
        self._read_state()
        self._tallied: set[tuple] = set()
        n = len(self.bodies)
        self.collision_force = collision = [[0.0, 0.0, 0.0] for _ in range(n)]
        self.tire_force = [[0.0, 0.0, 0.0] for _ in range(n)]
        state = self.state

        def add(k, fx, fy, point):
            """On vehicle k the force (fx, fy) at `point` (ground frame)."""
            x, y = state[k][:2]
            total = collision[k]
            total[0] += fx
            total[1] += fy
            total[2] += (point[0] - x) * fy - (point[1] - y) * fx

        parted = [key for key in sorted(self.touching) if not self._contact(key, add)]
        for key in list(self.pairs):
            if key in parted or key not in self.touching:
                self._separate(key)
        self._tires()
        self.vehicle_force = [[c[0] + t[0], c[1] + t[1], c[2] + t[2]] for c, t in zip(collision, self.tire_force)]
        if self.scene.occupants:
            self._restraints()
        for key in [key for key in self._last if key not in self._tallied]:  # forces that ended: their last half step
            law, rows = self._last.pop(key)
            self.work[law] -= 0.5 * self._power(rows) * self.dt
            if key[0] == "normal":
                self.contacts[key[1]].work_normal -= 0.5 * self._power(rows) * self.dt
        if apply:  # through the properties' setters: pymunk's attribute guard costs as much again
            for body, (fx, fy, mz) in zip(self.bodies, self.vehicle_force):
                _SET_FORCE(body, (fx, fy))
                _SET_TORQUE(body, mz)
            for body, force in zip(self.occupant_bodies, self.occupant_force):
                _SET_FORCE(body, tuple(force))

    def _separate(self, key: tuple) -> None:
        pair = self.pairs.pop(key)
        pair.end = self.t
        pair.force = pair.tangential = 0.0
        pair.mode = 0
        self.events.append((self.t, "separation", self.names(pair)))

    def _restraints(self) -> None:
        """Every occupant's restraint force (one call of the law for all) and reaction, and the
        compartment check (OC) against the compartment as intrusion has left it."""
        occupants = self.scene.occupants
        self.occupant_positions = positions = []
        dx, dy, vx, vy = [], [], [], []
        damped = self.damped
        for k, (body, carrier, o) in enumerate(zip(self.occupant_bodies, self.carrier, occupants)):
            positions.append(body.position)
            lx, ly = self.to_local(carrier, positions[-1])
            dx.append(lx - o.position[0])
            dy.append(ly - o.position[1])
            if damped:  # the occupant's velocity relative to the vehicle, in its frame
                c, sn = self.state[carrier][3:5]
                sx, sy = self.velocity_at(carrier, positions[-1])
                ox, oy = self.occupants_after[k][3:5]
                vx.append(c * (ox - sx) + sn * (oy - sy))
                vy.append(-sn * (ox - sx) + c * (oy - sy))
        bx, by, self.restraint_memory = restraint_force_elastic_plastic(
            np.array(dx), np.array(dy), self.restraint_spring, self.restraint_memory,
            **({"vx": np.array(vx), "vy": np.array(vy), "damping": self.restraint_damping} if damped else {}))
        rows = []
        for k, (o, fx, fy) in enumerate(zip(occupants, bx.tolist(), by.tolist())):
            x, y = dx[k], dy[k]
            self.restraint[k] = [x, y, fx, fy]
            carrier = self.carrier[k]
            c, sn = self.state[carrier][3:5]
            px, py = fx * c - fy * sn, fx * sn + fy * c
            self.occupant_force[k] = [px, py]
            rows.append((~k, px, py, 0.0))
            if o.coupled:  # the reaction on the vehicle where the occupant is: no couple, L conserved
                where = positions[k]
                ax, ay = where[0] - self.state[carrier][0], where[1] - self.state[carrier][1]
                total = self.vehicle_force[carrier]
                total[0] -= px
                total[1] -= py
                total[2] -= ax * py - ay * px
                rows.append((carrier, -px, -py, -(ax * py - ay * px)))
            if o.intrusion and self._limits_at[k] != self.damaged[carrier]:
                self._limits_at[k] = self.damaged[carrier]
                self.limits[k] = limits = self._intrusion(k, o)
                if o.walls == "contact" and limits != o.compartment:
                    for name, (p, q) in self._wall_ends(o, limits).items():
                        self.walls[k][name].unsafe_set_endpoints(p, q)
            rear, front, left, right = self.limits[k]
            outside = x < -rear or x > front or y < -left or y > right  # CT0CC 320-350 (outside_compartment)
            hit = outside if o.walls == "pass" else self._wall_began[k]
            if hit and not (o.walls == "pass" and self.flagged_outside[k]):
                self.events.append((self.t, "OC", (o.name,)))
                self.flagged_outside[k] = True
            self._wall_began[k] = False
        self._tally(("restraint",), "restraint", rows)

    def step(self) -> None:
        """One step of dt: Pymunk moves the bodies, finds the contacts, calls `forces`
        (the hook's pre_solve) and integrates the velocities; then the state after the step
        is read (`after`), and a vehicle slowed below the rest speed stops."""
        self.t += self.dt
        self.steps += 1
        self.space.step(self.dt)
        # positions moved before `forces` read them; only the velocities changed since
        self.after = [(x, y, angle, *body.velocity, body.angular_velocity)
                      for (x, y, angle, *_), body in zip(self.state, self.bodies)]
        slow = [math.hypot(vx, vy) <= REST_SPEED and abs(w) <= REST_YAW_RATE for (*_, vx, vy, w) in self.after]
        for k, (x, y, angle, vx, vy, w) in enumerate(self.after):
            if not slow[k]:
                self.moved[k] = True
                self.resting[k] = False
            elif self.moved[k] and not self.resting[k] and self._may_rest(k, slow) \
                    and self.vehicles[k].tires.law != "none":
                self.resting[k] = True
                self.events.append((self.t, "rest", (self.vehicles[k].name,)))
            if self.resting[k] and slow[k]:
                self.bodies[k].velocity = (0.0, 0.0)
                self.bodies[k].angular_velocity = 0.0
                self.after[k] = (x, y, angle, 0.0, 0.0, 0.0)
        self.occupants_after = [(x, y, 0.0, *body.velocity, 0.0)
                                for (x, y), body in zip(self.occupant_positions, self.occupant_bodies)]

    @staticmethod
    def _read(bodies) -> list[tuple[float, ...]]:
        """x, y, angle, vx, vy, angular velocity of each body, read from Pymunk once."""
        out = []
        for body in bodies:
            (x, y), (vx, vy) = body.position, body.velocity
            out.append((x, y, body.angle, vx, vy, body.angular_velocity))
        return out

    def _may_rest(self, k: int, slow: list[bool]) -> bool:
        """Whether vehicle k, slow, may come to rest: every contact pushing on it is with a
        barrier or a vehicle that is slow too (a car pushed against a wall or a stopped car
        stops; one still being shoved does not)."""
        for p in self.pairs.values():
            if k in (p.struck, p.other) and (p.force or p.tangential):
                partner = p.other if p.struck == k else p.struck
                if partner is not None and not slow[partner]:
                    return False
        return True

    def all_at_rest(self) -> bool:
        """Every vehicle that has moved is at rest, and no contact moves any."""
        return all(r or not m for r, m in zip(self.resting, self.moved))
