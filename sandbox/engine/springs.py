"""The spring network of RMN12 in a Pymunk space.

Each mass is a Pymunk body on the X axis (a point mass, ``moment=inf``);
mass 0, the wall, is the space's static body.  Each spring is a passive
Pymunk constraint (a `DampedSpring` of zero stiffness and damping) between
its two bodies whose ``pre_solve`` evaluates that spring's law
(`reference.springs.laws.spring_force`) at the new positions and adds its
force, tension positive, to its lower end and takes it from its upper end;
one more constraint per loaded mass adds the external force.  The step order
is Pymunk's (see `sandbox.engine.side_impact`): positions, constraint
pre_solve, velocities.  That is RMN12's own order (lines 920-970: positions,
forces at the new positions, velocities), so:

``report``
    RMN12's scheme in Pymunk's hooks: ``position_func`` sets
    X + V T + B T^2/2 and ``velocity_func`` sets V + (A + B) T/2 with the
    acceleration of the forces just added -- bit-identical to the reference.
``pymunk``
    Pymunk's own semi-implicit Euler on the same forces.

As RMN12 does, a network no spring ties to the wall is carried in the frame
moving at its rigid-body velocity R5; results are in the ground frame.
"""

from __future__ import annotations

import math

import numpy as np
import pymunk

from reference.core import InputError
from reference.springs.laws import SpringWorkspace, spring_force
from reference.springs.model import SpringBatch
from reference.springs.monitor import SpringMonitor
from reference.springs.result import SpringResult
from reference.springs.runner import step_counts
from sandbox.engine.options import SCHEMES, EngineOptions


class SpringSpace:
    """One spring network as a Pymunk space.

    Parameters
    ----------
    batch : SpringBatch
        A batch of one network.
    scheme : str
        ``"report"`` or ``"pymunk"`` (`options.SCHEMES`).
    """

    def __init__(self, batch: SpringBatch, scheme: str = "report"):
        self.batch = batch
        self.scheme = scheme
        self.dt = batch.deck.dt
        self.k = 0
        self.space = space = pymunk.Space()
        self.rigid = batch.rigid_body_velocity()
        m = batch.params["mass"][:, 0]
        x0, v0 = batch.params["x0"][:, 0], batch.params["v0"][:, 0] - self.rigid[0]  # RMN12 390-410
        self.mass = [float(v) for v in m]
        self.bodies = [pymunk.Body(mass=float(mj), moment=math.inf) for mj in m]
        for body, x, v in zip(self.bodies, x0, v0):
            body.position = (float(x), 0.0)
            body.velocity = (float(v), 0.0)
        space.add(*self.bodies)
        self.ends = [space.static_body] + self.bodies  # index 0: the wall
        n_springs = len(batch.from_mass)
        self.offset = np.zeros((n_springs, 1))  # S(I,2)
        self.force = np.zeros((n_springs, 1))
        self.u = np.zeros((n_springs, 1))
        self._law = SpringWorkspace((1,))
        self.total = [0.0] * len(m)  # D + F(J) of each mass this step
        self.A = np.zeros((len(m), 1))
        self._b = [0.0] * len(m)
        for s in range(n_springs):
            joint = pymunk.DampedSpring(self.ends[batch.from_mass[s]], self.ends[batch.to_mass[s]],
                                        (0, 0), (0, 0), 0.0, 0.0, 0.0)
            joint.pre_solve = self._spring_callback(s)
            space.add(joint)
        for j in np.flatnonzero(batch.external_force(0.0)[:, 0] != 0) if not batch.tables else range(len(m)):
            joint = pymunk.DampedSpring(self.bodies[j], space.static_body, (0, 0), (0, 0), 0.0, 0.0, 0.0)
            joint.pre_solve = self._external_callback(int(j))
            space.add(joint)
        if scheme == "report":
            for j, body in enumerate(self.bodies):
                body.position_func = self._report_position(j)
                body.velocity_func = self._report_velocity(j)
        self._evaluate_at_start()

    # -- the laws -------------------------------------------------------------
    def _spring(self, s: int) -> None:
        """Spring s's law at the bodies' present positions (RMN12 1070-1260)."""
        batch, p = self.batch, self.batch.params
        a, b = batch.from_mass[s], batch.to_mass[s]
        self.u[s, 0] = self.ends[b].position.x - self.ends[a].position.x  # RMN12 1090
        spring_force(self.u[s], self.offset[s], p["rate"][s], p["yield_force"][s], p["delay"][s],
                     batch.reach[s], out=(self.force[s], self.offset[s]), work=self._law)
        f = float(self.force[s, 0])
        if a:
            self._add(a - 1, f)  # RMN12 1390: the lower end gets +P
        if b:
            self._add(b - 1, -f)  # RMN12 1370

    def _add(self, j: int, f: float) -> None:
        self.total[j] += f
        if self.scheme == "pymunk":
            self.bodies[j].force += (f, 0.0)

    def _spring_callback(self, s: int):
        def callback(constraint, space):
            if s == 0:
                self.total = [0.0] * len(self.bodies)
            self._spring(s)
        return callback

    def _external(self, j: int) -> None:
        self._add(j, float(self.batch.external_force(self.k * self.dt)[j, 0]))

    def _external_callback(self, j: int):
        def callback(constraint, space):
            self._external(j)
        return callback

    def _evaluate_at_start(self) -> None:
        """The forces and accelerations at t = 0 (RMN12 680-690)."""
        self.total = [0.0] * len(self.bodies)
        for s in range(len(self.batch.from_mass)):
            self._spring(s)
        forced = self.batch.external_force(0.0)[:, 0]
        for j in range(len(self.bodies)):
            self.total[j] += float(forced[j])
            self.bodies[j].force = (0.0, 0.0)
        self.A[:, 0] = [t / m for t, m in zip(self.total, self.mass)]

    # -- the report scheme: RMN12 880-980 in Pymunk's hooks ---------------------
    def _report_position(self, j: int):
        def position_func(body, dt):
            b = float(self.A[j, 0])  # RMN12 910
            self._b[j] = b
            x, v = body.position.x, body.velocity.x
            body.position = (x + v * dt + b * dt * dt / 2, 0.0)  # RMN12 920
        return position_func

    def _report_velocity(self, j: int):
        def velocity_func(body, gravity, damping, dt):
            a = self.total[j] / self.mass[j]  # RMN12 1420
            body.velocity = (body.velocity.x + (a + self._b[j]) * (dt / 2), 0.0)  # RMN12 970
            self.A[j, 0] = a
        return velocity_func

    # -- stepping ---------------------------------------------------------------
    def step(self) -> None:
        """One step T."""
        self.k += 1
        self.space.step(self.dt)
        if self.scheme == "pymunk":
            self.A[:, 0] = [t / m for t, m in zip(self.total, self.mass)]

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """Displacements and velocities (frame moving at R5), each (J1, 1)."""
        return (np.array([[b.position.x] for b in self.bodies]),
                np.array([[b.velocity.x] for b in self.bodies]))


def run_engine(batch: SpringBatch, *, record: str, options: EngineOptions | None = None,
               workers: int | None = None, method: str = "pymunk-report") -> SpringResult:
    """The engine methods of `reference.springs.simulate` ("pymunk-report", "pymunk"): the
    networks of the batch one Pymunk space at a time.  A network has no occupant, so the
    options must be the defaults; `workers` is the reference's option, unused here."""
    if options is not None and not options.is_default:
        raise InputError("the engine's wall options are for a side impact's occupant; a spring network "
                         "takes the defaults")
    parts = [_run_one(batch.subset(slice(i, i + 1)), record, method) for i in range(batch.n)]
    return parts[0] if len(parts) == 1 else SpringResult.concatenate(parts)


def _run_one(batch: SpringBatch, record: str, method: str) -> SpringResult:
    engine = SpringSpace(batch, SCHEMES[method])
    steps = step_counts(batch.deck)
    monitor = SpringMonitor(engine.batch, record, engine.rigid, steps)
    x, v = engine.state()
    monitor.observe(0, 0.0, x, v, engine.A, engine.force, engine.u, engine.offset)  # it copies what it keeps
    for k in range(1, steps + 1):
        engine.step()
        x, v = engine.state()
        monitor.observe(k, k * batch.deck.dt, x, v, engine.A, engine.force, engine.u, engine.offset)
    return monitor.result(method)
