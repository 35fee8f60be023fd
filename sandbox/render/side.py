"""Off-screen GIF animation of a side-impact result, from either backend.

Drawing never steps physics: it reads a `SideImpactResult` (recorded with
``record="steps"`` for smooth motion; any result works) and draws, top down
and to scale, vehicle 1 (the struck car) with its wheels and its crushed side
(a dent of depth f1 where vehicle 2's front is), vehicle 2 (the striking car)
with its front shortened by f2, the occupant on its restraint inside the
compartment limits -- pushed in where the dent is deeper than the compartment's
edge -- each body labelled, motion trails, the readouts (time, accelerations,
crush, speeds, force) and the events as they happen, each with the bodies it
concerns.  The output is a deterministic function of the result and the
settings.  One frame at any time is `SideImpactScene.draw`; the GIF and the live
window (`sandbox.render.live`) both draw with it, and share the view, font,
header and encoder of `sandbox.render.gif`.

Drawing assumptions (the report gives neither): a car's overhangs are 30 %
(front) and 40 % (rear) of vehicle 1's wheelbase, and vehicle 2, which the
model treats as a line, is drawn with vehicle 1's width and length.  The
compartment drawn is the deck's limits cut by the dented side; the model's
occupant check (OC) uses the deck's limits as they are.
"""

from __future__ import annotations

import numpy as np

from reference import units
from reference.side_impact import events as event_codes
from reference.side_impact.result import SideImpactResult
from reference.core.formats import number
from sandbox.render.gif import (
    BASE_PALETTE,
    BODY_COLOURS,
    Header,
    View,
    encode,
    event_line,
    font,
    grid,
    label,
    palette_frames,
    pygame,
    scale_label,
    tint,
)
from sandbox.render.settings import GifSettings
from sandbox.world.geometry import clip

NAMES = {1: "struck car", 2: "striking car", 3: "occupant"}
"""The bodies as labelled and named in the event ticker (the histories' suffixes)."""
PALETTE: dict[str, tuple[int, int, int]] = {
    **BASE_PALETTE,
    "struck": BODY_COLOURS[0],
    "struck_fill": tint(BODY_COLOURS[0]),
    "striking": BODY_COLOURS[1],
    "striking_fill": tint(BODY_COLOURS[1]),
    "wheel": (46, 52, 54),
    "occupant": (0, 0, 0),
    "restraint": (78, 154, 6),
    "yielded": (164, 0, 0),
    "wall": (136, 138, 133),
    "trail_struck": (150, 180, 220),
    "trail_striking": (230, 150, 150),
    "trail_occupant": (170, 170, 170),
}
INDEX = {name: i for i, name in enumerate(PALETTE)}

FRONT_OVERHANG, REAR_OVERHANG = 0.30, 0.40
"""Drawn overhangs, as fractions of vehicle 1's wheelbase (an assumption)."""
WHEEL = (28.0, 9.0)
"""Drawn wheel length and width [in]."""


class _Timeline:
    """The result's state at any time: the last recorded step row at or before it."""

    def __init__(self, result: SideImpactResult, i: int):
        self.col = result.histories(i)
        self.t = self.col["t"]
        self.events = result.events(i)

    def index(self, times):
        return np.clip(np.searchsorted(self.t, np.asarray(times) + 1e-12, side="right") - 1, 0, len(self.t) - 1)


class SideImpactScene:
    """What to draw for one scenario: shapes in each body's frame [in], the view, and the
    frame at any time (`draw`).  `view` keeps another view (the live window's)."""

    palette = PALETTE

    def __init__(self, result: SideImpactResult, i: int, settings: GifSettings, view: View | None = None):
        deck = result.deck(i)
        self.deck, self.settings = deck, settings
        self.line = _Timeline(result, i)
        self.t_end = float(self.line.t[-1])
        self.print_period = deck.print_period
        self.events = self.line.events
        self.ticker = [event_line(te, code, [NAMES[b] for b in event_codes.BODIES[code]])
                       for te, code in self.events]
        a, b, c = deck.struck_cg_to_front_axle, deck.struck_cg_to_rear_axle, deck.struck_half_width
        wheelbase = a + b
        self.front, self.rear = a + FRONT_OVERHANG * wheelbase, -(b + REAR_OVERHANG * wheelbase)
        self.half_width = c
        self.length = self.front - self.rear
        self.axles1 = (a, -b)
        e = deck.striking_cg_to_front
        front_axle2 = e - FRONT_OVERHANG * wheelbase
        self.axles2 = (front_axle2, front_axle2 - wheelbase)  # along vehicle 2's heading
        x0, y0 = deck.occupant_x, deck.occupant_y
        self.compartment = np.array([(x0 - deck.compartment_rear, y0 - deck.compartment_left),
                                     (x0 + deck.compartment_front, y0 - deck.compartment_left),
                                     (x0 + deck.compartment_front, y0 + deck.compartment_right),
                                     (x0 - deck.compartment_rear, y0 + deck.compartment_right)])
        self.anchor = np.array([x0, y0])
        self.font = font(settings.height)
        self.big = font(settings.height, big=True)
        self.header = Header(self.font, settings, self.readouts(0.0, 0), len(self.events))
        self.view = view or View(*self.bounds(), settings, self.header.top)
        self.dent_x = _dent_positions(self)

    # -- geometry -------------------------------------------------------------
    @staticmethod
    def _to_world(points: np.ndarray, x: float, y: float, yaw: float) -> np.ndarray:
        c, s = np.cos(yaw), np.sin(yaw)
        return points @ np.array([[c, s], [-s, c]]) + (x, y)

    def struck_outline(self, crush: float, dent_x: float) -> np.ndarray:
        """Vehicle 1 in its frame, counter-clockwise, the right side (y = +c) dented by
        `crush` at `dent_x`."""
        c, w = self.half_width, self.half_width
        ramp = 8.0
        right = []
        if crush > 0:
            for x, y in ((dent_x + w + ramp, c), (dent_x + w, c - crush), (dent_x - w, c - crush),
                         (dent_x - w - ramp, c)):
                right.append((min(max(x, self.rear), self.front), y))
        return np.array([(self.rear, -c), (self.front, -c), (self.front, c), *right, (self.rear, c)])

    def compartment_outline(self, outline: np.ndarray) -> np.ndarray:
        """The compartment limits in vehicle 1's frame, cut by its (dented) `outline`: a
        side crushed past the compartment's edge pushes the compartment in."""
        return np.array(clip([tuple(p) for p in outline], [tuple(p) for p in self.compartment]))

    def striking_outline(self, crush: float) -> np.ndarray:
        """Vehicle 2 in its frame (its front towards -y), the front shortened by `crush`."""
        w, e = self.half_width, self.deck.striking_cg_to_front
        front, rear = -(e - crush), self.length - e
        return np.array([(-w, front), (w, front), (w, rear), (-w, rear)])

    def wheels(self, axles, along_x: bool) -> list[np.ndarray]:
        half_l, half_w = WHEEL[0] / 2, WHEEL[1] / 2
        inset = self.half_width - half_w - 2.0
        out = []
        for axle in axles:
            for side in (-inset, inset):
                box = np.array([(-half_l, -half_w), (half_l, -half_w), (half_l, half_w), (-half_l, half_w)])
                if along_x:
                    out.append(box + (axle, side))
                else:  # vehicle 2: forward is -y
                    out.append(box[:, ::-1] + (side, -axle))
        return out

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The box [in] that holds both cars over the whole run, with a margin."""
        col = self.line.col
        pts = []
        for body, outline in ((1, self.struck_outline(0.0, 0.0)), (2, self.striking_outline(0.0))):
            c, s = np.cos(col[f"yaw_{body}"]), np.sin(col[f"yaw_{body}"])
            xs = outline[:, 0, None] * c - outline[:, 1, None] * s + col[f"x_{body}"]
            ys = outline[:, 0, None] * s + outline[:, 1, None] * c + col[f"y_{body}"]
            pts.append(np.stack([xs.ravel(), ys.ravel()]))
        pts = np.concatenate(pts, axis=1)
        return pts.min(axis=1) - 12.0, pts.max(axis=1) + 12.0

    def draw(self, surface, t: float) -> None:
        """The frame at time `t` [s] (the last recorded step at or before it) onto the 8-bit
        `surface` of `palette`."""
        ink = INDEX
        view, col = self.view, self.line.col
        r = int(self.line.index(t))
        surface.fill(ink["background"])
        grid(surface, view, ink)
        # trails of the two CGs and the occupant, through every recorded step so far
        for body, name in ((1, "trail_struck"), (2, "trail_striking"), (3, "trail_occupant")):
            pts = np.stack([col[f"x_{body}"][:r + 1], col[f"y_{body}"][:r + 1]], axis=1)
            if len(pts) > 1:
                pygame.draw.lines(surface, ink[name], False, view.screen(pts), 1)
        pose1 = (col["x_1"][r], col["y_1"][r], col["yaw_1"][r])
        pose2 = (col["x_2"][r], col["y_2"][r], col["yaw_2"][r])
        struck = self.struck_outline(col["pen_1"][r], self.dent_x[r])
        bodies = []
        for outline, pose, axles, along_x, fill, edge in (
                (struck, pose1, self.axles1, True, "struck_fill", "struck"),
                (self.striking_outline(col["pen_2"][r]), pose2, self.axles2, False, "striking_fill", "striking")):
            body = view.screen(self._to_world(outline, *pose))
            pygame.draw.polygon(surface, ink[fill], body)
            for wheel in self.wheels(axles, along_x):
                pygame.draw.polygon(surface, ink["wheel"], view.screen(self._to_world(wheel, *pose)))
            pygame.draw.polygon(surface, ink[edge], body, 2)
            bodies.append(body)
        # compartment limits (cut by the dented side), restraint and occupant
        room = self.compartment_outline(struck)
        if len(room) > 2:
            pygame.draw.polygon(surface, ink["wall"], view.screen(self._to_world(room, *pose1)), 1)
        anchor = view.screen(self._to_world(self.anchor[None], *pose1))[0]
        occupant = view.screen(np.array([col["x_3"][r], col["y_3"][r]]))[0]
        force = np.hypot(col["restraint_x"][r], col["restraint_y"][r])
        yielded = force >= 0.999 * self.deck.restraint_force_limit
        pygame.draw.line(surface, ink["yielded" if yielded else "restraint"], anchor, occupant, 2)
        radius = max(3, int(6 * view.scale))
        pygame.draw.circle(surface, ink["occupant"], occupant, radius)
        top = view.top
        label(surface, self.font, NAMES[1], PALETTE["struck"], bodies[0], top, avoid=bodies[1:])
        label(surface, self.font, NAMES[2], PALETTE["striking"], bodies[1], top, ("below", "right", "left", "above"),
              avoid=bodies[:1])
        label(surface, self.font, NAMES[3], PALETTE["occupant"],
              [(occupant[0], occupant[1] - radius), (occupant[0], occupant[1] + radius)], top,
              ("below", "above", "right", "left"), box=False)
        self._readouts(surface, t, r)

    def readouts(self, t: float, r: int) -> list[str]:
        """The header's readouts at time `t` (row `r`): time, the occupant's lateral
        acceleration in vehicle 1's frame, each car's crush and speed, the crush force."""
        col = self.line.col
        cos1, sin1 = np.cos(col["yaw_1"][r]), np.sin(col["yaw_1"][r])
        lateral = units.g_from_in_s2(col["ay_3"][r] * cos1 - col["ax_3"][r] * sin1)
        speed1 = units.mph_from_in_s(np.hypot(col["vx_1"][r], col["vy_1"][r]))
        speed2 = units.mph_from_in_s(np.hypot(col["vx_2"][r], col["vy_2"][r]))
        return [f"t = {number(t, '.3f')} s",
                f"occupant lateral {number(lateral, '6.2f')} g",
                f"crush struck {number(col['pen_1'][r], '5.2f')} in",
                f"crush striking {number(col['pen_2'][r], '5.2f')} in",
                f"speed struck {number(speed1, '5.2f')} mph",
                f"speed striking {number(speed2, '5.2f')} mph",
                f"crush force {number(col['crush_force'][r] / 1000, '6.1f')} kip"]

    def _readouts(self, surface, t: float, r: int) -> None:
        past = [k for k, (te, _) in enumerate(self.events) if te <= t + 1e-12]
        self.header.draw(surface, PALETTE, self.readouts(t, r), self.ticker[:len(past)],
                         self.view.top)
        if past and t - self.events[past[-1]][0] < 0.01:  # a new event: a large label for 10 ms
            text = self.big.render(self.events[past[-1]][1], False, PALETTE["event"])
            surface.blit(text, (self.settings.width - text.get_width() - 12, self.view.top + 8))
        scale_label(surface, self.font, self.settings)


def frames(result: SideImpactResult, i: int = 0, settings: GifSettings | None = None) -> np.ndarray:
    """All frames of scenario i as palette indices, shape (n_frames, height, width), uint8."""
    return palette_frames(SideImpactScene(result, i, settings or GifSettings()))


def _dent_positions(scene: SideImpactScene) -> np.ndarray:
    """Where vehicle 2's front is along vehicle 1's side, held once contact ends [in]."""
    col = scene.line.col
    x = scene.deck.strike_point_x + col["side_deformation"]
    touching = col["pen"] > 0
    last = np.maximum.accumulate(np.where(touching, np.arange(len(x)), 0))
    return x[last]


def gif_bytes(result: SideImpactResult, i: int = 0, settings: GifSettings | None = None) -> bytes:
    """The animation of scenario i as GIF bytes (palette frames, looping)."""
    settings = settings or GifSettings()
    return encode(frames(result, i, settings), PALETTE, settings)
