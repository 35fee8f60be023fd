"""A scene in a Pymunk space: bodies, contacts found by Pymunk, forces from the report's laws.

Pymunk carries every rigid body: each vehicle is a dynamic body with a box
polygon, each occupant a point mass (``moment=inf``; a small circle when its
compartment walls are physical), each barrier a static wall (a thick
rectangle behind its face) or pole (a circle).  Pymunk's collision detection
says which shapes touch; its ``begin`` handlers set
``arbiter.process_collision = False``, which holds until the pair separates, so
that it applies no rigid response.  The forces come from the laws in
`reference`, evaluated from the geometry of each overlap
(`sandbox.world.geometry`):

- crush: the overlap's area over its chord on the struck face, along the
  struck face's outward normal fixed in the struck body's frame at first
  contact, at the overlap's centroid; the faces' curves in series, capped at
  the lesser limit, with the report's plastic unloading and memory per
  contact pair (`reference.world.crush`); against a barrier the face alone.
  The faces load only while they close (the bodies' relative velocity at
  the centroid points into the struck face): two bodies stuck together and
  turning grow their overlap without approaching, and must not be kicked
  apart by the full force for a step;
- tangential: the report's side law (Sec. 3.4) on the sliding of the chord's
  midpoint along the struck face since first contact -- where the report
  takes the point at which vehicle 2's axis meets vehicle 1's side (CTFORC
  490-500), the middle of the other body's footprint on the face -- or
  Coulomb friction on the two bodies' relative velocity there;
- tires: the report's lumped axles (Sec. 3.5) or a friction circle per wheel
  (`reference.world.tires`);
- occupants: the restraint (Sec. 3.6, elastic-perfectly-plastic: the
  documented law) relative to the vehicle, its reaction on the vehicle unless
  ``coupled = false``; the compartment limits passed (OC) or physical walls.

Where the forces are evaluated: in the ``pre_solve`` of one passive
constraint, which Pymunk runs after it has moved the bodies and found the
contacts and before it integrates the velocities (measured:
``tests/world/test_space.py``).  So the step is semi-implicit Euler: x_{n+1}
= x_n + v_n dt, F = F(x_{n+1}, v_n), v_{n+1} = v_n + F/m dt -- first order,
and free of the energy growth that forces applied before `space.step`
(explicit Euler) would give an oscillator.

Units: the model's (lb, in, s, rad); the ground frame is the report's space
frame (X, Y, yaw from X towards Y), which Pymunk's angle convention matches.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pymunk

from reference.side_impact.laws import (
    LinearToLimit,
    restraint_force_elastic_plastic,
    side_force,
    tire_force,
)
from reference.world import (
    CrushMemory,
    FrictionCircle,
    bilinear_face,
    campbell_face,
    coulomb_friction,
    crush_force,
    curve_face,
    series_curve,
    static_wheel_loads,
)
from sandbox.world import geometry
from sandbox.world.scene import FACES, Face, Scene, barrier_polygon

VEHICLE, BARRIER, OCCUPANT, COMPARTMENT = 1, 2, 3, 4
"""Collision types."""
_SET_FORCE, _SET_TORQUE = pymunk.Body.force.fset, pymunk.Body.torque.fset
"""The bodies' force and torque setters (`forces` calls them directly)."""
REST_SPEED = 1.0
"""A vehicle is at rest below this speed [in/s] (0.06 mph) ..."""
REST_YAW_RATE = 0.01
"""... and this yaw rate [rad/s], out of contact."""
_IN_CONTACT = np.array([True])
"""The side law's contact flag for one pair (a pair's forces are taken only while it touches)."""
TURNED = math.radians(50.0)
"""A vehicle in contact that turns its hitting face more than this from the struck face
(past 45 deg, where the next face faces it better, with a margin against flicker) hits
with another face: a secondary impact, with its own memory."""


def face_curve(face: Face):
    """A face's law as a `reference.world.FaceCurve`."""
    if face.law == "report":
        return bilinear_face(face.stiffness, face.limit)
    if face.law == "curve":
        crush, force = zip(*face.curve)
        return curve_face(np.array(crush), np.array(force))
    return campbell_face(face.a, face.b)


@dataclass(slots=True)
class ContactPair:
    """One contact between two vehicles or a vehicle and a barrier: what was fixed at
    first contact, the laws' memory, and the record."""

    index: int
    struck: int
    """The vehicle whose face is struck (against a barrier: the vehicle)."""
    other: int | None
    """The other vehicle, or None against a barrier."""
    barrier: int | None
    struck_face: int
    other_face: int | None
    normal: tuple[float, float]
    """Outward normal of the struck face in the struck vehicle's frame."""
    faces: tuple
    per_width: bool
    curve: object
    anchor: tuple[float, float]
    """The chord's midpoint at first contact, in the struck vehicle's frame."""
    pole: bool
    start: float
    memory: CrushMemory = field(default_factory=lambda: CrushMemory.zeros(1))
    side_max: np.ndarray = field(default_factory=lambda: np.zeros(1))
    side_min: np.ndarray = field(default_factory=lambda: np.zeros(1))
    crush: float = 0.0
    end: float | None = None
    max_crush: float = 0.0
    peak_force: float = 0.0
    force: float = 0.0
    tangential: float = 0.0
    crush_struck: float = 0.0
    crush_other: float = 0.0
    chord: float = 0.0
    mid_struck: tuple[float, float] = (0.0, 0.0)
    """The chord's midpoint in the struck vehicle's frame (where its dent is drawn)."""
    mid_other: tuple[float, float] = (0.0, 0.0)
    """The same point in the other vehicle's frame."""
    offset: float = 0.0
    """The overlap's crush when a secondary impact began: crushed already, it is not loaded
    again; the new faces' crush counts from it."""


class _Tires:
    """The tires of the vehicles of one law, batched: the report's lumped axles (two per
    vehicle, on its centre line) or a friction circle per wheel (four per vehicle).  One
    call of the law a step for all of them.  The wheels' velocities along and across
    their vehicles are a constant matrix J times the vehicles' (u, v, yaw rate) in their
    frames; by virtual work J's transpose turns the wheels' forces into each vehicle's
    force along, across and yaw moment."""

    def __init__(self, law: str, vehicles: list[tuple[int, object]]):
        self.law = law
        self.index = [k for k, _ in vehicles]
        rows = []
        for _, v in vehicles:
            t, a, b = v.tires, v.cg_to_front_axle, v.cg_to_rear_axle
            if law == "report":
                rows += [(a, 0.0, t.stiffness, t.limit, 0.0, 0.0), (-b, 0.0, t.stiffness, t.limit, 0.0, 0.0)]
            else:
                loads = static_wheel_loads(v.weight, a, b)
                for (x, y), load in zip(((a, -v.track / 2), (a, v.track / 2), (-b, -v.track / 2), (-b, v.track / 2)),
                                        loads):
                    rows.append((x, y, t.cornering, t.mu, t.braking, load))
        table = np.array(rows, dtype=float).reshape(-1, 6)
        self.wheels = n = len(table)
        wheel = np.arange(n)
        owner = 3 * (wheel // (2 if law == "report" else 4))
        self.jacobian = jacobian = np.zeros((2 * n, 3 * len(vehicles)))
        jacobian[wheel, owner] = 1.0  # u_wheel = u - r y
        jacobian[wheel, owner + 2] = -table[:, 1]
        jacobian[n + wheel, owner + 1] = 1.0  # v_wheel = v + r x
        jacobian[n + wheel, owner + 2] = table[:, 0]
        self.transpose = jacobian.T.copy()
        if law == "report":
            self.spring = LinearToLimit.of(table[:, 2], table[:, 3])
            self.no_braking = np.zeros(n)
        else:
            self.tires = FrictionCircle.of(table[:, 5], table[:, 2], table[:, 3], table[:, 4])

    def forces(self, state: list[tuple[float, ...]], resting: list[bool]) -> tuple[list[float], float]:
        """Each vehicle's tire force along and across it [lb] and yaw moment [lb-in], three
        a vehicle in the order of `index`, and the power the tires take from the motion
        [lb-in/s], from the vehicles' `state` (`SandboxSpace.state`); none on a vehicle at
        rest (its wheels taken as standing, where both laws give no force)."""
        motion = []
        for k in self.index:
            if resting[k]:
                motion += (0.0, 0.0, 0.0)
            else:
                c, sn, vx, vy, r = state[k][3:]
                motion += (vx * c + vy * sn, vy * c - vx * sn, r)  # the vehicle frame
        velocity = self.jacobian.dot(motion)  # (ndarray.dot: half the overhead of @ on a few numbers)
        n = self.wheels
        u, v = velocity[:n], velocity[n:]
        if self.law == "report":
            wheel = np.concatenate((self.no_braking, tire_force(v, np.abs(u), self.spring)))  # CTFORC 700-820
        else:
            wheel = np.concatenate(self.tires.forces(u, v))
        return self.transpose.dot(wheel).tolist(), float(wheel.dot(velocity))


class SandboxSpace:
    """A scene as a Pymunk space, stepped by `step`; the state and forces of the last step
    are read off it by the runner."""

    def __init__(self, scene: Scene):
        self.scene = scene
        self.dt = scene.dt
        self.t = 0.0
        self.space = space = pymunk.Space()  # the ground plane: no gravity; sleeping stays off
        self.vehicles = scene.vehicles
        self.bodies: list[pymunk.Body] = []
        self.outlines = [v.outline() for v in scene.vehicles]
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
        self.face_curves = [{face: face_curve(v.faces[face]) for face in FACES} for v in scene.vehicles]
        self.tire_laws = [_Tires(law, [(k, v) for k, v in enumerate(scene.vehicles) if v.tires.law == law])
                          for law in ("report", "friction_circle")
                          if any(v.tires.law == law for v in scene.vehicles)]
        law = scene.contact
        self.side_spring = LinearToLimit.of(law.side_stiffness, law.side_limit) if law.law == "side" else None
        self.restraint_spring = LinearToLimit.of(np.array([o.restraint_stiffness for o in scene.occupants]),
                                                 np.array([o.restraint_limit for o in scene.occupants]))
        self.restraint_memory = np.zeros(len(scene.occupants))
        self.state: list[tuple[float, ...]] = []
        self.occupant_bodies: list[pymunk.Body] = []
        self.carrier = [next(i for i, v in enumerate(scene.vehicles) if v.name == o.vehicle)
                        for o in scene.occupants]
        self.wall_contacts: list[dict] = []  # every wall contact: occupant, wall, time, impulse
        self._walls_touching: dict[tuple[int, str], dict] = {}  # those going on, by occupant and wall
        self._wall_began = [False] * len(scene.occupants)
        for k, o in enumerate(scene.occupants):
            self._add_occupant(k, o)
        self.touching: set[tuple] = set()
        self.pairs: dict[tuple, ContactPair] = {}
        self.contacts: list[ContactPair] = []
        self.events: list[tuple[float, str, tuple[str, ...]]] = []
        self.flagged_outside = [False] * len(scene.occupants)
        self.moved = [math.hypot(*b.velocity) > REST_SPEED or abs(b.angular_velocity) > REST_YAW_RATE
                      for b in self.bodies]
        self.resting = [False] * len(self.bodies)
        self.work = {"crush": 0.0, "tangential": 0.0, "tires": 0.0, "restraint": 0.0}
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
        self.occupant_positions = [body.position for body in self.occupant_bodies]
        self.after = self._read(self.bodies)
        self.occupants_after = self._read(self.occupant_bodies)
        self.forces(apply=False)  # t = 0: for the record
        self.masses = [(b.mass, b.moment) for b in self.bodies]
        self.occupant_masses = [b.mass for b in self.occupant_bodies]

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
        x0, y0 = o.position
        rear, front, left, right = o.compartment
        r = o.radius
        xa, xb, ya, yb = x0 - rear - r, x0 + front + r, y0 - left - r, y0 + right + r
        corners = [(xa, ya), (xb, ya), (xb, yb), (xa, yb)]
        for name, p, q in zip(("left", "front", "right", "rear"), corners, corners[1:] + corners[:1]):
            wall = pymunk.Segment(vehicle, p, q, 0.0)
            wall.collision_type = COMPARTMENT
            wall.filter = pymunk.ShapeFilter(categories=bit, mask=bit << 1)
            wall.elasticity, wall.friction = o.restitution, o.friction
            wall.wall_name, wall.occupant = name, k
            self.space.add(wall)
        circle = pymunk.Circle(body, r)
        circle.collision_type = OCCUPANT
        circle.filter = pymunk.ShapeFilter(categories=bit << 1, mask=bit)
        circle.elasticity, circle.friction = 1.0, 1.0  # the arbiter takes the products: the wall's
        self.space.add(circle)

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

    def _read_state(self) -> None:
        """Each vehicle's x, y, angle, cos, sin, vx, vy, yaw rate: the positions read from
        Pymunk once, the velocities those the last step ended with (moving the bodies does
        not change them)."""
        self.state = []
        self._polygons = {}
        for body, (*_, vx, vy, w) in zip(self.bodies, self.after):
            (x, y), angle = body.position, body.angle
            self.state.append((x, y, angle, math.cos(angle), math.sin(angle), vx, vy, w))

    def _first_contact(self, key: tuple, overlap) -> ContactPair | None:
        """Fix the struck body and face, the normal and the anchors of a contact beginning."""
        kind, i, j = key
        area, centroid = geometry.area_centroid(overlap)
        if area <= 0.0:
            return None
        if kind == "barrier":
            barrier = self.scene.barriers[j]
            angle = self.state[i][2]
            if barrier.kind == "wall":
                struck = geometry.struck_face_wall(self.polygon(i), angle, barrier.normal)
            else:
                struck = geometry.struck_face_pole(self.polygon(i), angle, barrier.center, centroid)
            s_idx, o_idx, b_idx, other_face = i, None, j, None
        else:
            struck = geometry.struck_face_pair(self.polygon(i), self.polygon(j), self.state[i][2], self.state[j][2],
                                               self._relative_velocity(j, i, centroid))
            s_idx, o_idx = (i, j) if struck.body == 0 else (j, i)
            b_idx = None
            c, sn = self.state[s_idx][3:5]
            nx, ny = c * struck.normal[0] - sn * struck.normal[1], sn * struck.normal[0] + c * struck.normal[1]
            other_face = geometry.most_opposed_face(self.polygon(o_idx), (nx, ny))
        return self._new_pair(key, s_idx, o_idx, b_idx, struck.face, other_face, struck.normal, centroid)

    def _new_pair(self, key: tuple, s_idx: int, o_idx: int | None, b_idx: int | None, struck_face: int,
                  other_face: int | None, normal, centroid, offset: float = 0.0) -> ContactPair:
        """A contact beginning on these faces: its laws, anchor and memory, and its event."""
        face_a, face_b = self._face_segment(s_idx, struck_face)
        other_poly = self.polygon(o_idx) if o_idx is not None else self.barrier_polygons[b_idx]
        _, mid = geometry.chord(face_a, face_b, other_poly)
        mid = mid if mid is not None else centroid
        faces = [self.face_curves[s_idx][FACES[struck_face]]]
        if o_idx is not None:
            faces.append(self.face_curves[o_idx][FACES[other_face]])
        per_width = any(bool(f.per_width[0]) for f in faces)
        curve = None if per_width else series_curve(*faces)
        pair = ContactPair(len(self.contacts), s_idx, o_idx, b_idx, struck_face, other_face, normal,
                           tuple(faces), per_width, curve, self.to_local(s_idx, mid),
                           b_idx is not None and self.scene.barriers[b_idx].kind == "pole", self.t, offset=offset)
        self.contacts.append(pair)
        self.pairs[key] = pair
        self.events.append((self.t, "contact", self.names(pair)))
        return pair

    def _turned(self, pair: ContactPair, nx: float, ny: float) -> int | None:
        """The other vehicle's face now facing the struck face, where it has turned from the
        one that hit (its normal more than `TURNED` from -n), else None."""
        c, sn = self.state[pair.other][3:5]
        # the box's outward normals in the order of FACES: front +x, right +y, rear -x, left -y
        along, across = nx * c + ny * sn, ny * c - nx * sn
        dots = [along, across, -along, -across]
        if dots[pair.other_face] <= -math.cos(TURNED):
            return None
        return min(range(4), key=dots.__getitem__)

    def names(self, pair: ContactPair) -> tuple[str, ...]:
        other = (self.vehicles[pair.other].name if pair.other is not None else f"barrier {pair.barrier + 1}")
        return (self.vehicles[pair.struck].name, other)

    def _face_segment(self, k: int, face: int):
        poly = self.polygon(k)
        return poly[face], poly[(face + 1) % 4]

    def _contact(self, key: tuple, add) -> bool:
        """One touching pair's forces; False if the overlap has gone (a separation)."""
        kind, i, j = key
        other_poly = self.barrier_polygons[j] if kind == "barrier" else self.polygon(j)
        overlap = geometry.clip(self.polygon(i), other_poly)
        pair = self.pairs.get(key)
        if pair is None:
            pair = self._first_contact(key, overlap)
            if pair is None:
                return True
        struck, other = pair.struck, pair.other
        o_poly = self.polygon(other) if other is not None else self.barrier_polygons[pair.barrier]
        area, centroid = geometry.area_centroid(overlap)
        if area <= 0.0:
            return False
        poly = self.polygon(struck)
        length, mid = geometry.chord(poly[pair.struck_face], poly[(pair.struck_face + 1) % 4], o_poly)
        c, sn = self.state[struck][3:5]
        lnx, lny = pair.normal
        nx, ny = c * lnx - sn * lny, sn * lnx + c * lny
        if pair.pole:
            length, mid = self._pole_width(overlap, length, mid, (-ny, nx))
        if length <= 0.0:  # the other body no longer reaches the struck face: no force this step
            pair.force = pair.tangential = 0.0
            return True
        # the mean depth over the chord, at most the overlap's deepest point behind the face
        # line: once the other body slides off the face's end the chord shrinks to a sliver
        # while the overlap keeps its area
        fx, fy = poly[pair.struck_face]
        deepest = max([(fx - px) * nx + (fy - py) * ny for px, py in overlap])
        crush = min(area / length, deepest)
        turned = self._turned(pair, nx, ny) if other is not None else None
        if turned is not None:
            self._separate(key)
            pair = self._new_pair(key, struck, other, None, pair.struck_face, turned, pair.normal, centroid, crush)
        crush = max(crush - pair.offset, 0.0)
        pair.chord = length
        pair.mid_struck = self.to_local(struck, mid)
        if other is not None:
            pair.mid_other = self.to_local(other, mid)
        curve = pair.curve if not pair.per_width else series_curve(*pair.faces, width=np.array([length]))
        rx, ry = self._relative_velocity(other, struck, centroid)
        approach = rx * nx + ry * ny  # < 0: the other body moves into the struck face
        force, memory = crush_force(np.array([crush]), pair.memory, curve, closing=approach < 0.0)
        f = float(force[0])
        self.work["crush"] -= f * approach * self.dt  # the power the force takes from the bodies
        pair.memory = memory
        pair.crush, pair.force = crush, f
        pair.crush_struck, pair.crush_other = float(memory.crush_1[0]), float(memory.crush_2[0])
        pair.max_crush = float(memory.crush_max[0])
        pair.peak_force = max(pair.peak_force, f)
        tx, ty = -ny, nx  # along the face, from vertex face to face + 1
        # the tangential law at the chord's midpoint, on its sliding along the face (CTFORC 490-500)
        slide = (pair.mid_struck[0] - pair.anchor[0]) * -lny + (pair.mid_struck[1] - pair.anchor[1]) * lnx
        if self.side_spring is not None:
            tangential, pair.side_max, pair.side_min = side_force(np.array([slide]), pair.side_max, pair.side_min,
                                                                  self.side_spring, _IN_CONTACT)
            ft = float(tangential[0])
        rx, ry = self._relative_velocity(other, struck, mid)
        sliding = rx * tx + ry * ty
        if self.side_spring is None:  # (no normal force, no friction: the law's mu N v / |v| is 0)
            ft = float(coulomb_friction(np.array([sliding]), np.array([f]), self.scene.contact.friction)[0]) if f \
                else 0.0
        self.work["tangential"] -= ft * sliding * self.dt
        pair.tangential = ft
        # on the other body +F n at the centroid and ft t at the chord's midpoint; the struck body the opposite
        fx, fy, gx, gy = f * nx, f * ny, ft * tx, ft * ty
        if other is not None:
            add(other, fx, fy, centroid, gx, gy, mid)
        add(struck, -fx, -fy, centroid, -gx, -gy, mid)
        return True

    # -- tires ----------------------------------------------------------------------
    @staticmethod
    def _pole_width(overlap, chord: float, mid, along_face):
        """A pole's footprint: the overlap's width across the crush direction (along the
        face, `along_face`).  Up to the pole's radius it is the chord on the face; deeper, the
        face's chord shrinks again (the face line leaves the circle behind its centre) while
        the footprint stays the pole's diameter, and area over the face's chord would grow
        without bound."""
        tx, ty = along_face
        along = [px * tx + py * ty for px, py in overlap]
        width = max(along) - min(along)
        if width <= chord:
            return chord, mid
        return width, mid if mid is not None else geometry.area_centroid(overlap)[1]

    def _tires(self) -> None:
        """Every vehicle's tire forces, into `tire_force` (ground frame): one call of each
        tire law for all its vehicles."""
        for tires in self.tire_laws:
            load, power = tires.forces(self.state, self.resting)
            self.work["tires"] -= power * self.dt
            for n, vehicle in enumerate(tires.index):
                c, sn = self.state[vehicle][3:5]
                gx, gy, moment = load[3 * n:3 * n + 3]
                self.tire_force[vehicle] = [gx * c - gy * sn, gx * sn + gy * c, moment]

    # -- the step -------------------------------------------------------------------
    def forces(self, *, apply: bool) -> None:
        """Every force of this step at the bodies' present state (positions new, velocities of
        the last step); applied to the bodies where `apply`, else only recorded (t = 0)."""
        self._read_state()
        n = len(self.bodies)
        self.collision_force = collision = [[0.0, 0.0, 0.0] for _ in range(n)]
        self.tire_force = [[0.0, 0.0, 0.0] for _ in range(n)]
        state = self.state

        def add(k, fx, fy, point, gx, gy, at):
            """On vehicle k the force (fx, fy) at `point` and (gx, gy) at `at` (ground frame)."""
            x, y = state[k][:2]
            total = collision[k]
            total[0] += fx + gx
            total[1] += fy + gy
            total[2] += (point[0] - x) * fy - (point[1] - y) * fx + (at[0] - x) * gy - (at[1] - y) * gx

        parted = [key for key in sorted(self.touching) if not self._contact(key, add)]
        for key in list(self.pairs):
            if key in parted or key not in self.touching:
                self._separate(key)
        self._tires()
        self.vehicle_force = [[c[0] + t[0], c[1] + t[1], c[2] + t[2]] for c, t in zip(collision, self.tire_force)]
        if self.scene.occupants:
            self._restraints()
        if apply:  # through the properties' setters: pymunk's attribute guard costs as much again
            for body, (fx, fy, mz) in zip(self.bodies, self.vehicle_force):
                _SET_FORCE(body, (fx, fy))
                _SET_TORQUE(body, mz)
            for body, force in zip(self.occupant_bodies, self.occupant_force):
                _SET_FORCE(body, tuple(force))

    def _separate(self, key: tuple) -> None:
        pair = self.pairs.pop(key)
        pair.end = self.t
        self.events.append((self.t, "separation", self.names(pair)))

    def _restraints(self) -> None:
        """Every occupant's restraint force (one call of the law for all) and reaction, and the
        compartment check (OC)."""
        occupants = self.scene.occupants
        self.occupant_positions = positions = []
        dx, dy = [], []
        for body, carrier, o in zip(self.occupant_bodies, self.carrier, occupants):
            positions.append(body.position)
            lx, ly = self.to_local(carrier, positions[-1])
            dx.append(lx - o.position[0])
            dy.append(ly - o.position[1])
        bx, by, self.restraint_memory = restraint_force_elastic_plastic(np.array(dx), np.array(dy),
                                                                         self.restraint_spring, self.restraint_memory)
        for k, (o, fx, fy) in enumerate(zip(occupants, bx.tolist(), by.tolist())):
            x, y = dx[k], dy[k]
            self.restraint[k] = [x, y, fx, fy]
            carrier = self.carrier[k]
            c, sn = self.state[carrier][3:5]
            px, py = fx * c - fy * sn, fx * sn + fy * c
            self.occupant_force[k] = [px, py]
            vx, vy = self.occupants_after[k][3:5]  # (the last step's: the velocities the force acts on)
            power = px * vx + py * vy  # the restraint's power into the occupant ...
            if o.coupled:  # the reaction on the vehicle where the occupant is: no couple, L conserved
                where = positions[k]
                ax, ay = where[0] - self.state[carrier][0], where[1] - self.state[carrier][1]
                total = self.vehicle_force[carrier]
                total[0] -= px
                total[1] -= py
                total[2] -= ax * py - ay * px
                sx, sy = self.velocity_at(carrier, where)
                power -= px * sx + py * sy  # ... and its reaction's into the vehicle
            self.work["restraint"] -= power * self.dt
            rear, front, left, right = o.compartment
            outside = x < -rear or x > front or y < -left or y > right  # CT0CC 320-350 (outside_compartment)
            hit = outside if o.walls == "pass" else self._wall_began[k]
            if hit and not (o.walls == "pass" and self.flagged_outside[k]):
                self.events.append((self.t, "OC", (o.name,)))
                self.flagged_outside[k] = True
            self._wall_began[k] = False

    def step(self) -> None:
        """One step of dt: Pymunk moves the bodies, finds the contacts, calls `forces`
        (the hook's pre_solve) and integrates the velocities; then the state after the step
        is read (`after`), and a vehicle slowed below the rest speed out of contact stops."""
        self.t += self.dt
        self.space.step(self.dt)
        # positions moved before `forces` read them; only the velocities changed since
        self.after = [(x, y, angle, *body.velocity, body.angular_velocity)
                      for (x, y, angle, *_), body in zip(self.state, self.bodies)]
        for k, (x, y, angle, vx, vy, w) in enumerate(self.after):
            if math.hypot(vx, vy) > REST_SPEED or abs(w) > REST_YAW_RATE:
                self.moved[k] = True
                self.resting[k] = False
            elif self.moved[k] and not self.resting[k] and not self._in_contact(k) \
                    and self.vehicles[k].tires.law != "none":
                self.resting[k] = True
                self.bodies[k].velocity = (0.0, 0.0)
                self.bodies[k].angular_velocity = 0.0
                self.after[k] = (x, y, angle, 0.0, 0.0, 0.0)
                self.events.append((self.t, "rest", (self.vehicles[k].name,)))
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

    def _in_contact(self, k: int) -> bool:
        """Whether a contact pushes on vehicle k this step (a touching contact of no force --
        dented cars come to rest against each other -- does not keep it moving)."""
        return any(k in (p.struck, p.other) and (p.force or p.tangential) for p in self.pairs.values())

    def all_at_rest(self) -> bool:
        """Every vehicle that has moved is at rest, and no contact pushes on any."""
        return (all(r or not m for r, m in zip(self.resting, self.moved))
                and not any(p.force or p.tangential for p in self.pairs.values()))
