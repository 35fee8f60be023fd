"""The one verb of the open sandbox: `simulate(scene)` runs a scene in Pymunk to its stop
time or until every vehicle has come to rest, recording every step."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from reference.core import InputError, methods
from sandbox.world.result import SandboxResult, SceneRun, channels
from sandbox.world.scene import FACES, Scene
from sandbox.world.space import SandboxSpace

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
    contacts = tuple(_contact_summary(world, pair, contact_rows[pair.index] if pair.index < len(contact_rows) else [])
                     for pair in world.contacts)
    events = sorted([*world.events, *((c["max_crush_s"], "max crush", tuple(c["bodies"])) for c in contacts)],
                    key=lambda e: e[0])
    return SceneRun(scene, record, contacts, tuple(events), tuple(world.wall_contacts),
                    status, round(scene.print_period / scene.dt))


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
        rows[pair.index].append((k, pair.force, pair.crush, pair.max_crush, pair.tangential, pair.crush_struck, pair.crush_other,
                                 pair.chord, *pair.mid_struck, *pair.mid_other))


PEAK_PAUSE = 0.002
"""[s] A contact loads in phases, parted by pauses of its crush growth longer than this ..."""
PEAK_SHARE = 0.99
"""... and the time of its maximum crush is the end of the first phase that brings the crush
to this share of its maximum.  Two bodies stuck together and pushed (a braked car shoved by
another) creep on at their maximum for seconds, by hundredths of an inch, and that is not
when the impact peaked; a side slap that loads in bursts peaks at its last large one."""


def _contact_summary(world: SandboxSpace, pair, rows) -> dict:
    history = np.array(rows, dtype=float).reshape(-1, 12)
    struck, other = world.names(pair)
    steps = history[:, 0]
    grew = np.flatnonzero(np.diff(history[:, 3]) > 0.0) + 1
    if len(grew):
        ends = grew[np.append(np.flatnonzero(np.diff(steps[grew]) * world.dt > PEAK_PAUSE), len(grew) - 1)]
        reached = ends[history[ends, 3] >= PEAK_SHARE * pair.max_crush]
        max_time = float(steps[reached[0]]) * world.dt
    else:
        max_time = pair.start
    return {
        "bodies": [struck, other],
        "faces": [FACES[pair.struck_face], FACES[pair.other_face] if pair.other_face is not None else None],
        "start_s": pair.start,
        "max_crush_s": max_time,
        "max_crush_in": pair.max_crush,
        "max_crush_struck_in": float(history[:, 5].max(initial=0.0)),
        "max_crush_other_in": float(history[:, 6].max(initial=0.0)),
        "peak_force_lb": pair.peak_force,
        "end_s": pair.end,
        "history": {"step": history[:, 0].astype(int), "force": history[:, 1], "crush": history[:, 2],
                    "crush_max": history[:, 3], "tangential": history[:, 4], "crush_struck": history[:, 5],
                    "crush_other": history[:, 6], "chord": history[:, 7], "mid_struck": history[:, 8:10],
                    "mid_other": history[:, 10:12]},
    }


methods.register(PROGRAM, "pymunk", _run_pymunk)
