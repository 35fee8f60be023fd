"""The side impact in a Pymunk space.

Three Pymunk bodies carry vehicle 1 (struck), vehicle 2 (striking) and the
occupant (a point mass: ``moment=inf``; a small circle when the compartment
walls are physical).  Each interacting pair -- the two cars, vehicle 1 and
the road (its tires), vehicle 1 and its occupant (the restraint) -- is a
passive Pymunk constraint (a `DampedSpring` of zero stiffness and damping,
which applies nothing) whose callback evaluates that pair's law from
`reference.side_impact.model`.  When the three are evaluated,
`model.apply_forces` adds their forces to the bodies: the laws are written
once, in `reference`, and applied in one place.

Pymunk's step, as measured on pymunk 7.4 (``tests/side_impact/test_engine.py::test_pymunk_step_order``)
and as Munk2D's cpSpaceStep / cpBody.c read:

1. every body's ``position_func`` (default ``p += (v + v_bias) dt``,
   ``angle += (w + w_bias) dt``);
2. every constraint's ``pre_solve``, in the order the constraints were
   added: it sees the new positions and the velocities of the previous step
   (the half-step velocity of the leapfrog reading of semi-implicit Euler);
3. every body's ``velocity_func`` (default ``v = v damping + (g + f/m) dt``,
   then force and torque are cleared);
4. the contact solver's impulses, then every constraint's ``post_solve``: new
   positions and new velocities.

Two integration schemes, the methods ``"pymunk-report"`` and ``"pymunk"`` of
`reference.side_impact.simulate` (`run_engine` is registered for both):

``report``
    The CTVDYN scheme of the report, carried by Pymunk's own hooks.  The
    forces are evaluated in the pairs' ``post_solve`` at the end of a step
    (and by hand at t = 0), as CTFORC and CT0CC run after CTVDYN.  The next
    step's ``position_func`` sets the body's velocity to CTVDYN's step
    velocity ``V + dv/2`` (dv = (a_new + a_old) dt/2, a_new = F/M) and lets
    Pymunk move the body, ``p + (V + dv/2) dt`` -- CTVDYN 210 to the bit;
    ``velocity_func`` then sets ``V + dv`` (CTVDYN 220).  Appendix A comes
    out bit-identical to the reference.
``pymunk``
    Pymunk's native semi-implicit Euler: the forces are evaluated in the
    pairs' ``pre_solve`` (new positions, old velocities) and Pymunk's
    default hooks integrate them.  First order; what a sandbox user gets.

Units are the report's (lb, in, s, rad); the space frame is the report's
(X forward, Y to vehicle 1's right, yaw from X towards Y), which Pymunk's
rotation convention matches.
"""

from __future__ import annotations

import math

import numpy as np
import pymunk

from reference.side_impact.deck import DeckBatch
from reference.side_impact.fields import INDEX
from reference.side_impact.model import (
    YAW,
    Diagnostics,
    SideImpactModel,
    X,
    Y,
    apply_forces,
)
from reference.side_impact.monitor import Monitor
from reference.side_impact.result import SideImpactResult
from reference.side_impact.runner import step_counts
from sandbox.engine.options import SCHEMES, EngineOptions

WALL, OCCUPANT_SHAPE = 1, 2
"""Collision types of the compartment walls and the occupant's circle."""


class SideImpactSpace:
    """One side-impact scenario as a Pymunk space.

    Parameters
    ----------
    values : ndarray, shape (32, 1)
        A validated deck.
    mode : str
        The law set (`reference.side_impact.modes`).
    options : EngineOptions
    scheme : str
        ``"report"`` or ``"pymunk"`` (`options.SCHEMES`).
    """

    def __init__(self, values: np.ndarray, mode: str, options: EngineOptions, scheme: str):
        self.model = model = SideImpactModel(values, mode)
        self.options = options
        self.scheme = scheme
        self.dt = float(values[INDEX["calc_period"], 0])
        self.space = space = pymunk.Space()  # no gravity: the ground plane; sleeping stays off
        space.collision_slop = 0.01  # [in]
        # Pymunk's default removes 10 % of an overlap per 1/60 s, 0.6 % per 1 ms step: too
        # slow against CTVDYN's half-step term (a dt^2/2 a step).  Remove 20 % per step.
        space.collision_bias = (1.0 - 0.2) ** (1.0 / self.dt)
        m = model.mass[:, 0]
        self.inertia = ((m[0], m[0], m[6]), (m[1], m[1], m[7]), (m[2], m[2], math.inf))
        self.bodies = [pymunk.Body(mass=mx, moment=i) for mx, _, i in self.inertia]
        S, V = model.initial_state()
        for k, body in enumerate(self.bodies):
            body.position = (S[X, k, 0], S[Y, k, 0])
            body.angle = S[YAW, k, 0]
            body.velocity = (V[X, k, 0], V[Y, k, 0])
            body.angular_velocity = V[YAW, k, 0]
        space.add(*self.bodies)
        self.A = np.zeros((3, 3, 1))  # CTVDYN's A(J,K): the acceleration held
        self.F = np.zeros((3, 3, 1))  # the forces for the next step (report scheme)
        self.memory = model.initial_memory()
        self.k = 0  # steps taken
        self.wall_impulse = 0.0  # [lb-s] this step
        self.contact_began = False
        self.contacts: list[dict] = []  # every wall contact: time, wall, impulse
        self._touching: dict[str, dict] = {}  # the contacts going on, by wall
        self._pending: dict[str, object] = {}
        self._step_velocity: list[tuple] = [()] * 3
        struck, striking, occupant = self.bodies
        pairs = (("contact", struck, striking), ("tires", struck, space.static_body),
                 ("restraint", struck, occupant))
        for name, a, b in pairs:
            joint = pymunk.DampedSpring(a, b, (0, 0), (0, 0), 0.0, 0.0, 0.0)
            callback = self._pair_callback(name)
            if self.scheme == "report":
                joint.post_solve = callback
            else:
                joint.pre_solve = callback
            space.add(joint)
        if self.scheme == "report":
            for k, body in enumerate(self.bodies):
                body.position_func = self._report_position(k)
                body.velocity_func = self._report_velocity(k)
        if options.walls == "contact":
            self._add_walls()

    # -- state -------------------------------------------------------------
    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """Positions S and velocities V of the three bodies, each (3, 3, 1)."""
        S = np.empty((3, 3, 1))
        V = np.empty((3, 3, 1))
        for k, body in enumerate(self.bodies):
            p, v = body.position, body.velocity
            S[:, k, 0] = p.x, p.y, body.angle
            V[:, k, 0] = v.x, v.y, body.angular_velocity
        return S, V

    # -- the pairs ---------------------------------------------------------
    def _pair_callback(self, name: str):
        def callback(constraint, space):
            self._evaluate(name)
        return callback

    def _evaluate(self, name: str) -> None:
        """One pair's law at the bodies' present state; once all three are in, apply them."""
        S, V = self.state()
        rot = self.model.rotations(S)
        if name == "contact":
            self._pending[name], self.memory = self.model.vehicle_contact(S, rot, self.memory)
        elif name == "tires":
            self._pending[name] = self.model.tires(V, rot)
        else:
            self._pending[name], self.memory = self.model.restraint(S, rot, self.memory)
            self._pending["rot"] = rot
        if len(self._pending) == 4:
            self._apply()

    def _apply(self) -> None:
        p = self._pending
        contact, tires, restraint = p["contact"], p["tires"], p["restraint"]
        self.diagnostics = Diagnostics.of(p["rot"], contact, tires, restraint)
        if self.options.walls == "contact":
            self.diagnostics = self.diagnostics._replace(outside=np.array([self.contact_began]))
        self._pending = {}
        self.F.fill(0.0)

        def add(k, fx, fy, moment):
            self.F[X, k] += fx
            self.F[Y, k] += fy
            self.F[YAW, k] += moment

        apply_forces(add, contact, tires, restraint)
        if self.scheme == "pymunk":
            for k, body in enumerate(self.bodies):
                body.force += (float(self.F[X, k, 0]), float(self.F[Y, k, 0]))
                body.torque += float(self.F[YAW, k, 0])
                self.A[:, k, 0] = [f / m for f, m in zip(self.F[:, k, 0], self.inertia[k])]

    def evaluate_all(self) -> None:
        """Evaluate the three pairs now (the t = 0 pass, CTDV03's first loop with Z9 = 0)."""
        for name in ("contact", "tires", "restraint"):
            self._evaluate(name)
        if self.scheme == "pymunk":
            for body in self.bodies:  # at t = 0 the forces are for the record only
                body.force = (0.0, 0.0)
                body.torque = 0.0
            self.A[...] = 0.0

    # -- the report scheme: CTVDYN in Pymunk's hooks -----------------------
    def _report_position(self, k: int):
        inertia = self.inertia[k]

        def position_func(body, dt):
            v, w = body.velocity, body.angular_velocity
            dv = []
            for j, m in enumerate(inertia):
                if math.isinf(m):
                    dv.append((0.0, 0.0))
                    continue
                a_new = float(self.F[j, k, 0]) / m  # CTVDYN 190
                dv.append((a_new, (a_new + float(self.A[j, k, 0])) * (dt / 2)))  # CTVDYN 200
            self._step_velocity[k] = (v.x, v.y, w, dv)
            body.velocity = (dv[X][1] * 0.5 + v.x, dv[Y][1] * 0.5 + v.y)
            body.angular_velocity = dv[YAW][1] * 0.5 + w
            pymunk.Body.update_position(body, dt)  # CTVDYN 210: S + (V + 0.5 B) T2

        return position_func

    def _report_velocity(self, k: int):
        inertia = self.inertia[k]

        def velocity_func(body, gravity, damping, dt):
            vx, vy, w, dv = self._step_velocity[k]
            body.velocity = (vx + dv[X][1], vy + dv[Y][1])  # CTVDYN 220
            body.angular_velocity = w + dv[YAW][1]
            for j, m in enumerate(inertia):
                if not math.isinf(m):
                    self.A[j, k, 0] = dv[j][0]  # CTVDYN 240

        return velocity_func

    # -- physical compartment walls -------------------------------------
    def _add_walls(self) -> None:
        """The four compartment limits as segments on vehicle 1, offset outward by the
        occupant's radius so that its centre stops at the limits (lines 28-31)."""
        model, opt = self.model, self.options
        r = opt.occupant_radius
        x0, y0 = float(model.x30[0]), float(model.y30[0])
        rear, front, left, right = (float(w[0]) for w in model.walls)
        xa, xb, ya, yb = x0 - rear - r, x0 + front + r, y0 - left - r, y0 + right + r
        struck, _, occupant = self.bodies
        corners = [(xa, ya), (xb, ya), (xb, yb), (xa, yb)]
        for name, p, q in zip(("left", "front", "right", "rear"), corners, corners[1:] + corners[:1]):
            wall = pymunk.Segment(struck, p, q, 0.0)
            wall.collision_type = WALL
            wall.elasticity = opt.wall_restitution
            wall.friction = opt.wall_friction
            wall.wall_name = name
            self.space.add(wall)
        circle = pymunk.Circle(occupant, r)
        circle.collision_type = OCCUPANT_SHAPE
        circle.elasticity = 1.0  # the arbiter takes the product: the wall's restitution
        circle.friction = 1.0
        self.space.add(circle)
        self.space.on_collision(WALL, OCCUPANT_SHAPE, begin=self._contact_begin,
                                post_solve=self._contact_impulse, separate=self._contact_end)

    def _contact_begin(self, arbiter, space, data) -> None:
        self.contact_began = True
        wall = arbiter.shapes[0].wall_name
        self._touching[wall] = {"time_s": self.k * self.dt, "wall": wall, "impulse_lb_s": 0.0}
        self.contacts.append(self._touching[wall])

    def _contact_impulse(self, arbiter, space, data) -> None:
        impulse = arbiter.total_impulse.length  # [lb-s]
        self.wall_impulse += impulse
        self._touching[arbiter.shapes[0].wall_name]["impulse_lb_s"] += impulse

    def _contact_end(self, arbiter, space, data) -> None:
        self._touching.pop(arbiter.shapes[0].wall_name, None)

    # -- stepping ------------------------------------------------------------
    def step(self) -> None:
        """One calculation period."""
        self.k += 1
        self.wall_impulse = 0.0
        self.contact_began = False
        self.space.step(self.dt)


def run_engine(batch: DeckBatch, *, mode: str, record: str, options: EngineOptions | None = None,
               workers: int | None = None, method: str = "pymunk-report") -> SideImpactResult:
    """The engine methods of `reference.side_impact.simulate` ("pymunk-report", "pymunk"):
    the scenarios of the batch one Pymunk space at a time.  `workers` is the reference's
    option and is not used here."""
    options = options or EngineOptions()
    values = batch.as_array()
    parts = [_run_one(values[:, i:i + 1], batch.identification, mode, options, record, method)
             for i in range(values.shape[1])]
    return parts[0] if len(parts) == 1 else SideImpactResult.concatenate(parts)


def _run_one(values, identification, mode, options: EngineOptions, record: str, method: str) -> SideImpactResult:
    engine = SideImpactSpace(values, mode, options, SCHEMES[method])
    n_steps, n_print = step_counts(values)
    contact = options.walls == "contact"
    monitor = Monitor(values[INDEX["calc_period"]], n_steps, n_print, record, oc_once=not contact,
                      extra_fields=("wall_impulse",) if contact else ())
    extra = (lambda: (np.array([engine.wall_impulse]),)) if contact else tuple
    engine.evaluate_all()  # t = 0
    S, V = engine.state()
    monitor.observe(0, S, V, engine.A, engine.memory, engine.diagnostics, extra())
    for k in range(1, int(n_steps[0]) + 1):
        engine.step()
        S, V = engine.state()
        monitor.observe(k, S, V, engine.A, engine.memory, engine.diagnostics, extra())
    extras = ({"wall_contacts": engine.contacts} if contact else {},)
    return monitor.result(values, identification, mode, method, (S, V), extras)
