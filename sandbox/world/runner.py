"""The one verb of the open sandbox: `simulate(scene)` runs a scene in Pymunk to its stop
time or until every vehicle has come to rest, recording every step."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from reference import units
from reference.core import InputError, methods
from reference.severity.pulse import pdof
from sandbox.world.result import SandboxResult, SceneRun, channels
from sandbox.world.scene import FACES, Scene
from sandbox.world.space import HOLD, LOAD, REST_SPEED, UNLOAD, SandboxSpace

PROGRAM = "sandbox"
"""The program's name in the method registry."""


def step_count(scene: Scene) -> int:
    """Steps to the stop time (fewer if every vehicle comes to rest first)."""
    return math.floor(scene.stop / scene.dt * (1 + 1e-9))


def simulate(scenes: Scene | Sequence[Scene], *, dt: float | None = None, t_stop: float | None = None,
             print_period: float | None = None, method: str = "pymunk", options=None,
             workers: int | None = None) -> SandboxResult:
    """Run one scene or several, each to its stop time or until every vehicle is at rest.

    Parameters
    ----------
    scenes : Scene or sequence of Scene
    dt, t_stop, print_period : float, optional
        Override the scenes' step, stop time and print period [s].
    method : str
        ``"pymunk"``: Pymunk's semi-implicit Euler, forces evaluated inside its step.
    options, workers
        Taken for the one signature of every program's verb; the sandbox has no engine
        options, and runs scenes one after another.

    Returns
    -------
    SandboxResult

    Examples
    --------
    A car at 30 mph into a rigid wall on a linear front: the largest crush is
    v sqrt(m/k) (here 528 in/s * sqrt(9.5756/4000) = 25.8 in):

    >>> from sandbox.world import Scene, simulate
    >>> scene = Scene.from_toml('''
    ... [run]
    ... dt = 0.0001
    ... stop = 0.2
    ... [[vehicle]]
    ... name = "car"
    ... weight = 3700
    ... length = 190
    ... width = 78
    ... position = [0.0, 0.0]
    ... speed = 30
    ... crush.front = { stiffness = 4000, limit = 1e9 }
    ... tires.law = "none"
    ... [[barrier]]
    ... kind = "wall"
    ... start = [96.0, -200.0]
    ... end = [96.0, 200.0]
    ... ''')
    >>> result = simulate(scene)
    >>> round(result.summary_dict()["contacts"][0]["max_crush_in"], 1)
    25.8
    """
    runner = methods.runner(PROGRAM, method)
    scenes = [scenes] if isinstance(scenes, Scene) else list(scenes)
    if not scenes:
        raise InputError("simulate needs at least one scene")
    if dt is not None or t_stop is not None or print_period is not None:
        scenes = [s.with_run(dt=dt, stop=t_stop, print_period=print_period) for s in scenes]
    return runner(scenes, options=options, workers=workers)


def _run_pymunk(scenes: Sequence[Scene], *, options=None, workers=None) -> SandboxResult:
    if options is not None:
        raise InputError("the sandbox takes no engine options (its laws are in the scene)")
    return SandboxResult(tuple(run_scene(s) for s in scenes), "pymunk")


FINITE_CHECK = 64
"""Steps between the checks that the record is finite (a run whose numbers overflow ends
at the first such step, status -1)."""


def run_scene(scene: Scene) -> SceneRun:
    """One scene in a `SandboxSpace`, every step recorded."""
    world = SandboxSpace(scene)
    names = channels(scene)
    n = step_count(scene)
    record = np.empty((n + 1, len(names)))
    contact_rows: list[list] = []
    record[0] = _row(world, None)
    energy = _energy_terms(world, names)
    _fill_kinetic_energy(record[:1], energy)
    steps = 0
    status = 0
    checked = 0
    for k in range(1, n + 1):
        previous = world.occupants_after
        world.step()
        record[k] = _row(world, previous)
        _contact_rows(world, k, contact_rows)
        steps = k
        if k - checked >= FINITE_CHECK or k == n:
            _fill_kinetic_energy(record[checked + 1:k + 1], energy)
            bad = np.flatnonzero(~np.isfinite(record[checked + 1:k + 1]).all(axis=1))
            if len(bad):
                steps, status = checked + 1 + int(bad[0]), -1
                break
            checked = k
        if world.all_at_rest():
            status = 1
            break
    if status == 1:
        _fill_kinetic_energy(record[checked + 1:steps + 1], energy)
        if not np.isfinite(record[checked + 1:steps + 1]).all():
            status = -1
    record = dict(zip(names, record[:steps + 1].T.copy()))
    contacts, collisions = [], []
    for pair in world.contacts:
        contact, mine = _contact_summary(world, pair, contact_rows[pair.index] if pair.index < len(contact_rows)
                                         else [], record)
        contacts.append(contact)
        collisions += mine
    events = sorted([*world.events, *((c["max_crush_s"], "max crush", tuple(c["bodies"])) for c in collisions
                                      if c["kind"] == "impact")],
                    key=lambda e: e[0])
    damage = tuple({face: world.damage[k][f] for f, face in enumerate(FACES)} for k in range(len(scene.vehicles)))
    return SceneRun(scene, record, tuple(contacts), tuple(events), tuple(world.wall_contacts),
                    status, round(scene.print_period / scene.dt), damage,
                    tuple(sorted(collisions, key=lambda c: c["start_s"])))


def _row(world: SandboxSpace, previous) -> list[float]:
    """The record of the step just taken (the bodies' state after it, its forces); the
    kinetic energy left 0, for `_fill_kinetic_energy` to work out from the velocities."""
    row = [world.t]
    for state, (m, moment), force, collision, tire in zip(world.after, world.masses, world.vehicle_force,
                                                         world.collision_force, world.tire_force):
        row += state
        row += (force[0] / m, force[1] / m, force[2] / moment)
        row += collision
        row += tire
    for k, ((x, y, _, vx, vy, _), m) in enumerate(zip(world.occupants_after, world.occupant_masses)):
        if previous is None:
            ax, ay = world.occupant_force[k][0] / m, world.occupant_force[k][1] / m
        else:
            ax, ay = (vx - previous[k][3]) / world.dt, (vy - previous[k][4]) / world.dt
        row += (x, y, vx, vy, ax, ay)
        row += world.restraint[k]
    w = world.work
    row += (w["crush"], w["tangential"], w["tires"], w["restraint"], 0.0)
    return row


def _energy_terms(world: SandboxSpace, names: tuple[str, ...]) -> list[tuple[float, float, int, int, int | None]]:
    """For each body its mass, yaw moment of inertia and the record's columns of its
    velocity and yaw rate (None for an occupant)."""
    column = {name: k for k, name in enumerate(names)}
    terms = [(m, moment, column[f"{v.name}.vx"], column[f"{v.name}.vy"], column[f"{v.name}.yaw_rate"])
             for v, (m, moment) in zip(world.scene.vehicles, world.masses)]
    return terms + [(m, 0.0, column[f"{o.name}.vx"], column[f"{o.name}.vy"], None)
                    for o, m in zip(world.scene.occupants, world.occupant_masses)]


def _fill_kinetic_energy(rows: np.ndarray, terms) -> None:
    """The last column of the record's `rows`: the kinetic energy of every body [lb-in]."""
    energy = np.zeros(len(rows))
    for m, moment, vx, vy, w in terms:
        energy += 0.5 * m * (rows[:, vx] ** 2 + rows[:, vy] ** 2)
        if w is not None:
            energy += 0.5 * moment * rows[:, w] ** 2
    rows[:, -1] = energy


def _contact_rows(world: SandboxSpace, k: int, rows: list[list]) -> None:
    for pair in world.pairs.values():
        while len(rows) <= pair.index:
            rows.append([])
        rows[pair.index].append((k, pair.force, pair.crush, pair.max_crush, pair.tangential, pair.crush_struck,
                                 pair.crush_other, *pair.push, pair.mode, pair.depth_struck, pair.depth_other))


HISTORY = ("step", "force", "crush", "crush_max", "tangential", "crush_struck", "crush_other", "fx", "fy", "mode",
           "depth_struck", "depth_other")
"""A contact's record at each step it lasted: the step index; its normal force [lb]; the
mean crush of its engaged strips, both faces [in], its largest so far; the tangential
force [lb]; each face's mean crush [in]; the force on the other body (normal and
tangential), ground frame [lb]; what it did (`space.MODES`); each face's deepest crush now
[in]."""


def _contact_summary(world: SandboxSpace, pair, rows, record: dict[str, np.ndarray]) -> tuple[dict, list[dict]]:
    """A contact's summary and its collisions (`_collisions`); its largest crush is at the peak
    of its impacts' (`PEAK_SHARE`), or where its crush first reached its largest if it had
    none that counts."""
    history = np.array(rows, dtype=float).reshape(-1, len(HISTORY))
    struck, other = world.names(pair)
    h = dict(zip(HISTORY, history.T))
    h["step"] = h["step"].astype(int)
    h["mode"] = h["mode"].astype(int)
    struck_work, other_work = pair.crush_work()
    residual = [0.0, 0.0]  # each face's, as its law measures it (a barrier's none)
    if pair.memory is not None:
        for k, (face, crush) in enumerate(zip(pair.faces, pair.memory.residual(pair.restitution))):
            residual[k] = float(face.residual(crush).max(initial=0.0))
    contact = {
        "bodies": [struck, other],
        "faces": [FACES[pair.struck_face], FACES[pair.other_face] if pair.other_face is not None else None],
        "start_s": pair.start,
        "max_crush_in": pair.max_crush,
        "max_crush_struck_in": float(h["crush_struck"].max(initial=0.0)),
        "dynamic_crush_in": [float(h["depth_struck"].max(initial=0.0)), float(h["depth_other"].max(initial=0.0))],
        "residual_crush_in": residual,
        "peak_force_lb": pair.peak_force,
        "end_s": pair.end,
        "crush_work_in_lb": [struck_work, other_work],
        "bottomed_out": sorted(face for _, face in pair.bottomed),
        "history": h,
    }
    collisions = _collisions(contact, world, record)
    impacts = [c for c in collisions if c["kind"] == "impact"]
    if impacts:
        top = max(c["crush_max_in"] for c in impacts)
        contact["max_crush_s"] = next(c["max_crush_s"] for c in impacts if c["crush_max_in"] >= PEAK_SHARE * top)
    else:
        contact["max_crush_s"] = int(h["step"][int(np.argmax(h["crush_max"]))]) * world.dt if len(h["step"]) \
            else pair.start
    return contact, collisions




def _pulses(mode: np.ndarray) -> list[tuple[int, int, int]]:
    """A contact's force history cut into collisions: (first row, row of its largest crush,
    row after its last), rows of the contact's history.

    A collision begins when the force rises from zero (one that changes no vehicle's
    velocity by more than `space.REST_SPEED` is a touch, which `_collisions` leaves out).  Its compression lasts while the
    contact loads along its law -- or, before it has loaded, while it is held (pressed
    against a dent already there, or bottomed out); a plastic contact's last loading step,
    held to what stops the approach, is its largest crush and still its own.  Its
    restitution follows while the force falls along the faces' unloading (empty for
    plastic faces, e = 0).  It ends when the force is zero again, at separation (the end
    of the history), or when the contact loads or is held again after its largest crush:
    pushing, sliding and a later rise are collisions of their own.
    """
    out = []
    start = peak = None
    loaded = restoring = False
    for i, m in enumerate(mode.tolist()):
        if start is not None:
            if restoring:
                over, last = m != UNLOAD, i
            elif m == LOAD:
                loaded, peak, over = True, i, False
            elif m == HOLD:
                over, last = loaded, i + 1  # the step that stops the approach belongs to the impact
                peak = i if loaded else peak
            else:
                restoring = m == UNLOAD
                over, last = not restoring, i
            if over:
                out.append((start, peak if peak is not None else last - 1, last))
                start = None
                if last > i:
                    continue
        if start is None and m:
            start, peak, loaded, restoring = i, i if m == LOAD else None, m == LOAD, False
    if start is not None:
        out.append((start, peak if peak is not None else len(mode) - 1, len(mode)))
    return out


def _collisions(contact: dict, world: SandboxSpace, record: dict[str, np.ndarray]) -> list[dict]:
    """A contact's collisions (`_pulses`): bodies, faces, its kind -- "impact" where the force
    rose from zero, "push" where it goes on from an impact's end without the bodies parting
    (pushing, sliding) --, when, each vehicle's delta-V in its own frame (the contact's own
    force on it over the collision, over its mass) and PDOF, and the peak force.  A pulse that
    changes no vehicle's velocity by more than `space.REST_SPEED` is a touch, left out."""
    h = contact["history"]
    names = [v.name for v in world.vehicles]
    dt = world.dt
    out = []
    for first, peak, after in _pulses(h["mode"]):
        rows = slice(first, after)
        steps = h["step"][rows]
        delta_v, direction, largest = {}, {}, 0.0
        for name, sign in zip(contact["bodies"], (-1.0, 1.0)):
            if name not in names:
                continue
            k = names.index(name)
            heading = record[f"{name}.heading"][np.minimum(steps, len(record["t"]) - 1)]
            fx, fy = sign * h["fx"][rows], sign * h["fy"][rows]
            c, sn = np.cos(heading), np.sin(heading)
            mass = world.masses[k][0]
            along = float((fx * c + fy * sn).sum() * dt / mass)
            across = float((fy * c - fx * sn).sum() * dt / mass)
            largest = max(largest, math.hypot(along, across))
            delta_v[name] = {"longitudinal": units.mph_from_in_s(along), "lateral": units.mph_from_in_s(across),
                             "magnitude": units.mph_from_in_s(math.hypot(along, across))}
            direction[name] = pdof(along, across).angle if along or across else None
        if largest <= REST_SPEED:
            continue
        end = int(h["step"][after]) * dt if after < len(h["step"]) else contact["end_s"]
        out.append({"bodies": list(contact["bodies"]), "faces": list(contact["faces"]),
                    "kind": "push" if first > 0 and h["mode"][first - 1] else "impact",
                    "start_s": int(h["step"][first]) * dt, "end_s": end,
                    "max_crush_s": int(h["step"][peak]) * dt, "crush_max_in": float(h["crush_max"][peak]),
                    "delta_v_mph": delta_v, "pdof_deg": direction,
                    "peak_force_lb": float(h["force"][rows].max(initial=0.0))})
    return out


PEAK_SHARE = 0.99
"""A contact's largest crush is at the peak of its first impact that brings the crush to this
share of the largest any of its impacts reached: bodies turning against each other after an
impact creep on by thousandths of an inch in single held steps, and pushing goes on after
it; neither is when the contact peaked."""


methods.register(PROGRAM, "pymunk", _run_pymunk)
