"""Pictures of a sandbox run: a top-down GIF and time-history plots.

Drawing never steps physics: it reads a `SandboxResult` (every step is in it)
and draws, to scale in the report's space frame (X to the right, Y down, as
the side impact's GIF), the barriers, each vehicle in its own colour with each
face drawn crushed strip by strip (its crush at that time, from the undeformed
face), the marks of sliding wheels, the occupants inside their compartments
(cut by the crushed outline: intrusion pushes them in), every body labelled by
name beside it, and a header of the time, the title, every vehicle's speed and
deepest crush and every occupant's lateral acceleration, wrapped onto as many
lines as they need, then the latest events with the bodies they concern.  One
frame at any time is `ScenePainter.draw` (the GIF and the live window draw with
it).  The view, font, header, colours, grid, encoder and frame timing are
`sandbox.render.gif`'s.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.patches import Circle

from reference import units
from reference.world.registry import TIRE_LAWS
from sandbox.render.figure import figure, png_bytes
from reference.core.formats import number
from sandbox.render.gif import (
    BASE_PALETTE,
    BODY_COLOURS,
    Header,
    View,
    body_palette,
    encode,
    event_line,
    font,
    grid,
    label,
    palette_frames,
    pygame,
    scale_label,
)
from sandbox.render.settings import GifSettings
from sandbox.world.geometry import clip, strip_centres
from sandbox.world.result import SandboxResult
from sandbox.world.scene import FACES, barrier_polygon

PALETTE = {**BASE_PALETTE, "barrier": (85, 87, 83), "barrier_fill": (186, 189, 182), "mark": (60, 60, 60),
           "occupant": (0, 0, 0), "restraint": (78, 154, 6), "wall": (136, 138, 133), **body_palette("vehicle")}
"""Each vehicle's edge and label ``vehicle_<k>`` and fill ``vehicle_<k>_fill`` are `BODY_COLOURS`' k-th, in
the scene's order, repeating after 20."""
INDEX = {name: i for i, name in enumerate(PALETTE)}
SLIDING = math.tan(math.radians(6.0))
"""A wheel leaves a mark while it slides: its slip angle beyond 6 deg, or locked and moving."""


def bounds(result: SandboxResult, i: int) -> tuple[np.ndarray, np.ndarray]:
    """The box [in] that holds every vehicle over the whole run of scene i, with a margin."""
    run = result.runs[i]
    r = run.record
    lo, hi = np.full(2, np.inf), np.full(2, -np.inf)
    for v in run.scene.vehicles:
        reach = math.hypot(max(v.cg_to_front, v.length - v.cg_to_front), v.width / 2)
        for k, axis in enumerate(("x", "y")):
            values = r[f"{v.name}.{axis}"]
            lo[k], hi[k] = min(lo[k], values.min() - reach), max(hi[k], values.max() + reach)
    return lo - 24.0, hi + 24.0


def _to_ground(points, x, y, angle) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    p = np.asarray(points, dtype=float)
    return np.stack([x + c * p[:, 0] - s * p[:, 1], y + s * p[:, 0] + c * p[:, 1]], axis=1)


def _dented(outline, dents: dict[int, np.ndarray]) -> np.ndarray:
    """The box `outline` (vehicle frame, faces in order, counter-clockwise) with each face in
    `dents` pushed in by its crush, strip by strip: a point at each strip's centre, and
    each corner moved in by the crush at the ends of both faces that meet there (a side
    crushed to its end takes the corner with it, leaving no spur)."""
    n = len(outline)
    corners = np.array(outline, dtype=float)
    along_face = np.roll(corners, -1, axis=0) - corners
    lengths = np.hypot(along_face[:, 0], along_face[:, 1])
    along_face /= lengths[:, None]
    inward = np.stack([-along_face[:, 1], along_face[:, 0]], axis=1)  # counter-clockwise: inward is left
    ends = [(p[0], p[-1]) if p is not None and p.any() else (0.0, 0.0) for p in (dents.get(f) for f in range(n))]
    out = []
    for face in range(n):
        out.append(corners[face] + inward[face] * ends[face][0] + inward[face - 1] * ends[face - 1][1])
        profile = dents.get(face)
        if profile is not None and profile.any():
            along = strip_centres(float(lengths[face]), len(profile))
            out.extend(corners[face] + along_face[face] * s + inward[face] * d for s, d in zip(along, profile))
    return np.array(out)


def _dents_at(result: SandboxResult, i: int, step: int) -> dict[int, dict[int, np.ndarray]]:
    """Each vehicle's faces' crush at a step, strip by strip [in], by face index (the faces
    no contact has touched left out)."""
    return {k: {f: faces[face].at_step(step) for f, face in enumerate(FACES)}
            for k, faces in enumerate(result.runs[i].damage)}


def _sliding_wheels(result: SandboxResult, i: int) -> list[np.ndarray]:
    """Per vehicle, the ground positions of its wheels at the steps they slide, (steps, 4, 2)
    with NaN where a wheel rolls."""
    run = result.runs[i]
    r = run.record
    out = []
    for v in run.scene.vehicles:
        n = v.name
        heading = r[f"{n}.heading"]
        c, s = np.cos(heading), np.sin(heading)
        u = r[f"{n}.vx"] * c + r[f"{n}.vy"] * s
        w = -r[f"{n}.vx"] * s + r[f"{n}.vy"] * c
        yaw = r[f"{n}.yaw_rate"]
        wheels = np.array([(v.cg_to_front_axle, -v.track / 2), (v.cg_to_front_axle, v.track / 2),
                           (-v.cg_to_rear_axle, -v.track / 2), (-v.cg_to_rear_axle, v.track / 2)])
        marks = np.full((len(heading), 4, 2), np.nan)
        for k, (px, py) in enumerate(wheels):
            wu, wv = u - yaw * py, w + yaw * px
            speed = np.hypot(wu, wv)
            law = TIRE_LAWS[v.tires.law]
            locked = law.traits["locked"](v.tires.values)
            slide = (speed > 1.0) & (locked | (np.abs(wv) > SLIDING * np.abs(wu)))
            if law.build is None:  # no tires, no marks
                slide[:] = False
            gx = r[f"{n}.x"] + c * px - s * py
            gy = r[f"{n}.y"] + s * px + c * py
            marks[slide, k] = np.stack([gx[slide], gy[slide]], axis=1)
        out.append(marks)
    return out


class ScenePainter:
    """The frame of scene i at any time (`draw`); `view` keeps another view (the live
    window's), else the view holds every vehicle over the whole run."""

    palette = PALETTE

    def __init__(self, result: SandboxResult, i: int, settings: GifSettings, view: View | None = None):
        self.result, self.i, self.settings = result, i, settings
        self.run = run = result.runs[i]
        self.scene, self.record = run.scene, run.record
        self.t_end = float(run.record["t"][-1])
        self.print_period = run.scene.print_period
        shown = [event for event in run.events if event[1] != "max crush"]
        self.events = [(te, code) for te, code, _ in shown]
        self.ticker = [event_line(te, code, (" ".join(bodies),) if code == "bottomed out" else bodies)
                       for te, code, bodies in shown]
        self.carrier = {v.name: n for n, v in enumerate(self.scene.vehicles)}
        self.polygons = [barrier_polygon(b) for b in self.scene.barriers]
        self.lateral = [units.g_from_in_s2(result.occupant_in_vehicle_frame(i, o)[1]) for o in self.scene.occupants]
        self.font = font(settings.height)
        self.header = Header(self.font, settings, self.readouts(0.0, 0, _dents_at(result, i, 0)), len(self.events))
        self.view = view or View(*bounds(result, i), settings, self.header.top)
        w, h = settings.width, settings.height
        self.marks = []  # per vehicle: the pixels of its wheels' marks, (steps, 4, 2), -1 where none
        for marks in _sliding_wheels(result, i):
            finite = np.isfinite(marks[..., 0])
            px = np.full(marks.shape, -1, dtype=int)
            px[finite] = np.rint(marks[finite] * self.view.scale + self.view.offset).astype(int)
            inside = finite & (px[..., 0] >= 0) & (px[..., 0] < w) & (px[..., 1] >= 0) & (px[..., 1] < h)
            px[~inside] = -1
            self.marks.append(px)

    def step(self, t: float) -> int:
        """The last recorded step at or before `t` [s]."""
        r = self.record["t"]
        return int(np.clip(np.searchsorted(r, t + 1e-12, side="right") - 1, 0, len(r) - 1))

    def shapes(self, dents: dict[int, dict[int, np.ndarray]]) -> tuple[list[np.ndarray], list[np.ndarray]]:
        """Each vehicle's outline and each occupant's compartment, in its vehicle's frame
        [in], at a step's `dents` (`_dents_at`): the box with each face pushed in by its
        crush strip by strip (`_dented`), and the compartment's limits cut by that same
        outline (a side crushed past the compartment's edge pushes the compartment in)."""
        outlines = [_dented(v.outline(), dents[n]) for n, v in enumerate(self.scene.vehicles)]
        rooms = []
        for o in self.scene.occupants:
            rear, front, left, right = o.compartment
            px, py = o.position
            room = [(px - rear, py - left), (px + front, py - left), (px + front, py + right), (px - rear, py + right)]
            rooms.append(np.array(clip([tuple(p) for p in outlines[self.carrier[o.vehicle]]], room)))
        return outlines, rooms

    def draw(self, surface, t: float) -> None:
        """The frame at time `t` [s] onto the 8-bit `surface` of `palette`."""
        scene, r, view = self.scene, self.record, self.view
        k = self.step(t)
        surface.fill(INDEX["background"])
        grid(surface, view, INDEX)
        for barrier, poly in zip(scene.barriers, self.polygons):
            if barrier.kind == "pole":
                centre = view.screen(barrier.center)[0]
                pygame.draw.circle(surface, INDEX["barrier_fill"], centre, max(2, int(barrier.radius * view.scale)))
                pygame.draw.circle(surface, INDEX["barrier"], centre, max(2, int(barrier.radius * view.scale)), 2)
            else:
                pygame.draw.polygon(surface, INDEX["barrier_fill"], view.screen(poly))
                pygame.draw.line(surface, INDEX["barrier"], *view.screen([barrier.start, barrier.end]), 3)
        pixels = pygame.surfarray.pixels2d(surface)
        for marks in self.marks:
            upto = marks[:k + 1].reshape(-1, 2)
            upto = upto[upto[:, 0] >= 0]
            pixels[upto[:, 0], upto[:, 1]] = INDEX["mark"]
        del pixels  # unlocks the surface
        dents = _dents_at(self.result, self.i, k)
        outlines, rooms = self.shapes(dents)
        poses = [tuple(r[f"{v.name}.{q}"][k] for q in ("x", "y", "heading")) for v in scene.vehicles]
        bodies = []
        for n, (outline, pose) in enumerate(zip(outlines, poses)):
            body = view.screen(_to_ground(outline, *pose))
            colour = n % len(BODY_COLOURS)
            pygame.draw.polygon(surface, INDEX[f"vehicle_{colour}_fill"], body)
            pygame.draw.polygon(surface, INDEX[f"vehicle_{colour}"], body, 2)
            bodies.append(body)
        occupants = []
        for o, room in zip(scene.occupants, rooms):
            pose = poses[self.carrier[o.vehicle]]
            if len(room) > 2:
                pygame.draw.polygon(surface, INDEX["wall"], view.screen(_to_ground(room, *pose)), 1)
            seat = view.screen(_to_ground([o.position], *pose))[0]
            here = view.screen((r[f"{o.name}.x"][k], r[f"{o.name}.y"][k]))[0]
            radius = max(3, int(6 * view.scale))
            pygame.draw.line(surface, INDEX["restraint"], seat, here, 2)
            pygame.draw.circle(surface, INDEX["occupant"], here, radius)
            occupants.append([(here[0], here[1] - radius), (here[0], here[1] + radius)])
        top = view.top
        for barrier, poly in zip(scene.barriers, self.polygons):
            label(surface, self.font, barrier.name, PALETTE["barrier"], view.screen(poly), top)
        for n, (v, body) in enumerate(zip(scene.vehicles, bodies)):
            label(surface, self.font, v.name, PALETTE[f"vehicle_{n % len(BODY_COLOURS)}"], body, top,
                  avoid=bodies[:n] + bodies[n + 1:])
        for o, at in zip(scene.occupants, occupants):
            label(surface, self.font, o.name, PALETTE["occupant"], at, top, ("below", "above", "right", "left"),
                  box=False)
        past = sum(1 for te, _ in self.events if te <= t + 1e-12)
        self.header.draw(surface, PALETTE, self.readouts(t, k, dents), self.ticker[:past], top)
        scale_label(surface, self.font, self.settings)

    def readouts(self, t: float, k: int, dents: dict[int, dict[int, np.ndarray]]) -> list[str]:
        """The header's readouts at time `t` (step `k`): the time and title; each vehicle's
        speed and deepest crush; each occupant's lateral acceleration in its vehicle's frame."""
        scene, r = self.scene, self.record
        speed, length = (units.scene_factor(q, scene.units) for q in ("speed", "length"))
        speed_unit, length_unit = (units.scene_unit(q, scene.units) for q in ("speed", "length"))
        digits = "5.2f" if length_unit == "in" else "5.3f"
        vehicles = [
            f"{v.name} {number(math.hypot(r[f'{v.name}.vx'][k], r[f'{v.name}.vy'][k]) / speed, '5.1f')}"
            f" {speed_unit} crush {number(max((float(d.max()) for d in dents[n].values()), default=0.0) / length, digits)}"
            f" {length_unit}" for n, v in enumerate(scene.vehicles)]
        occupants = [f"{o.name} lateral {number(lateral[k], '6.2f')} g"
                     for o, lateral in zip(scene.occupants, self.lateral)]
        return [f"t = {number(t, '.3f')} s", *([scene.title] if scene.title else []), *vehicles, *occupants]


def frames(result: SandboxResult, i: int = 0, settings: GifSettings | None = None) -> np.ndarray:
    """All frames of scene i as palette indices, (n_frames, height, width), uint8."""
    return palette_frames(ScenePainter(result, i, settings or GifSettings(fps=200.0, speed=0.1)))


def gif_bytes(result: SandboxResult, i: int = 0, settings: GifSettings | None = None) -> bytes:
    """The animation of scene i as GIF bytes."""
    settings = settings or GifSettings(fps=200.0, speed=0.1)
    return encode(frames(result, i, settings), PALETTE, settings)


def plot_barriers(ax, scene, per: float) -> None:
    """The scene's walls and poles on matplotlib axes, in model units over `per` (the
    scene's length unit)."""
    for barrier in scene.barriers:
        if barrier.kind == "pole":
            ax.add_patch(Circle(np.divide(barrier.center, per), barrier.radius / per, color="0.5"))
        else:
            ax.plot(*(np.array([barrier.start, barrier.end]).T / per), color="0.3", lw=3)


def scene_png(result: SandboxResult, i: int = 0, dpi: int = 110) -> bytes:
    """Top view of the paths; each vehicle's speed, acceleration (vehicle frame) and the
    contacts' crush forces; the occupants' lateral acceleration."""
    run = result.runs[i]
    scene, r = run.scene, run.record
    t = r["t"]
    fig = figure(10.0, 9.0, dpi)
    paths, speed, accel, force = fig.subplots(2, 2).ravel()
    per_length, per_speed, per_force = (units.scene_factor(q, scene.units) for q in ("length", "speed", "force"))
    for n, v in enumerate(scene.vehicles):
        colour = tuple(c / 255 for c in BODY_COLOURS[n % len(BODY_COLOURS)])
        paths.plot(r[f"{v.name}.x"] / per_length, r[f"{v.name}.y"] / per_length, color=colour, label=v.name)
        speed.plot(t, np.hypot(r[f"{v.name}.vx"], r[f"{v.name}.vy"]) / per_speed, color=colour, label=v.name)
        ax, ay = (result.filtered(i, a) for a in result.in_vehicle_frame(i, v.name, "a"))
        accel.plot(t, units.g_from_in_s2(ax), color=colour, label=f"{v.name} x")
        accel.plot(t, units.g_from_in_s2(ay), color=colour, ls="--", label=f"{v.name} y")
    for o in scene.occupants:
        _, ay = (result.filtered(i, a) for a in result.occupant_in_vehicle_frame(i, o))
        accel.plot(t, units.g_from_in_s2(ay), color="0.3", ls=":", label=f"{o.name} y")
    for k, c in enumerate(run.contacts, start=1):
        h = c["history"]
        force.plot(t[h["step"]], h["force"] / per_force / 1000, label=f"{k}: {' / '.join(c['bodies'])}")
    plot_barriers(paths, scene, per_length)
    paths.set_aspect("equal", adjustable="datalim")  # a straight path keeps the panel's size
    paths.invert_yaxis()  # Y to the vehicle's right, drawn down as in the GIF
    length, speed_unit = (units.scene_unit(q, scene.units) for q in ("length", "speed"))
    paths.set_title(f"paths of the CGs (X right, Y down) [{length}]", fontsize=9)
    speed.set_title(f"speed [{speed_unit}]", fontsize=9)
    accel.set_title("acceleration in the vehicle's frame [g]", fontsize=9)
    force.set_title(f"crush force of each contact [{'kip' if scene.units == 'US' else 'kN'}]", fontsize=9)
    for ax in (paths, speed, accel, force):
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    for ax in (speed, accel, force):
        ax.set_xlabel("time [s]")
    fig.suptitle(scene.title or "scene", fontsize=10)
    return png_bytes(fig)
