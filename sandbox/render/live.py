"""The live window of ``crash-sandbox play``: a run played back, paused, stepped, scrubbed,
and -- for a sandbox scene -- edited at t = 0 and run again.

The whole run is made first (a side impact recorded at every step, or a scene to
its end); playback only draws.  Each frame is drawn at the playback time by the
painter the GIFs use (`sandbox.render.side.SideImpactScene.draw`,
`sandbox.render.scene.ScenePainter.draw`) onto an 8-bit palette surface of the
frame's size, copied onto the window's canvas, and the time bar is drawn
below it: the played part, the events as ticks, the state (playing or paused,
the speed, the time), and the last message or the one-line error.

`Player` holds the state (time, paused, speed, the result and its painter,
the scene, the selected vehicle) and has one method that handles one pygame
event (`Player.handle`), one that moves the time on (`Player.advance`) and
one that draws (`Player.draw`), so that tests drive it without an event
loop; `Window` is the loop around it in a real window.

Keys: space plays or pauses (at the end it plays from 0 again); left and
right step one print period back or forward (and pause); r goes back to
t = 0; s saves the window as a PNG (a new name in the save folder:
``<name>.t0.120s.png``, then ``-2``, ``-3`` ... -- never over a file); q,
Escape or closing the window quits.  The mouse on the time bar scrubs.

Editing a scene (paused at t = 0): the left button drags a vehicle (its
position changes by the dragged distance over the view's scale, in the
scene's units); the wheel turns the vehicle under the pointer, or the one
last clicked, by `TURN_DEG` a notch (up: towards +Y, clockwise on screen).
Every change is a new `Scene.from_data` of the changed `as_read`: a scene
that became invalid (overlapping cars ...) shows its one-line error and
the previous scene stays.  The frame at t = 0 shows the edited scene at
once (a run of one step); the whole run is made again when playback leaves
t = 0.  The view stays while editing (drags keep their scale) and widens,
never shrinks, when a new run needs more room.  w writes the edited scene
as TOML (`sandbox.io.writers.scene_toml`) to the write path, refusing an
existing file unless this session wrote it.
"""

from __future__ import annotations

import copy
import math
import os
from pathlib import Path

import numpy as np

from reference.core import InputError
from sandbox.io.safety import Output, check_outputs, write_atomic
from reference.core.formats import number
from sandbox.render.gif import font, palette_surface, pygame
from sandbox.render.side import SideImpactScene
from sandbox.render.settings import GifSettings

BAR = 36
"""Pixels below the frame for the time bar and the status line."""
MARGIN = 10
"""Pixels from the window's sides to the ends of the time bar."""
TURN_DEG = 5.0
"""Heading change of one wheel notch [deg]."""
FPS = 60
"""The most frames the window draws per second."""
INK = {"bar": (232, 232, 226), "track": (200, 200, 194), "played": (52, 101, 164), "event": (117, 80, 123),
       "text": (20, 20, 20), "error": (204, 0, 0), "selected": (245, 121, 0)}


class Player:
    """A run in playback, and the scene being edited.

    Parameters
    ----------
    source : Scene or Deck
        A sandbox scene (editable) or a side-impact deck.
    size : (int, int)
        The window [px]: the frame is `size` less `BAR` pixels high.
    speed : float
        Simulated seconds per second of playback.
    name : str
        The run's name for saved files (a file's stem).
    save_dir : path
        Where s writes its PNG files.
    write : path, optional
        Where w writes the edited scene (default ``<name>.edited.toml`` in `save_dir`).
    paused : bool
        Start paused at t = 0.
    run : callable
        ``run(source, stop=None)``: the whole run of a scene or deck (to `stop` [s] if
        given), as `sandbox.cli.play.run_source`; the window plays results, it steps no
        physics.
    """

    def __init__(self, source, *, run, size=(640, 480), speed: float = 1.0, name: str = "run",
                 save_dir: str | os.PathLike = ".", write: str | os.PathLike | None = None,
                 paused: bool = False):
        from sandbox.world.scene import Scene

        self.scene = source if isinstance(source, Scene) else None
        self.deck = None if self.scene else source
        self.run = run
        self.size = (int(size[0]), int(size[1]))
        self.settings = GifSettings(width=self.size[0], height=self.size[1] - BAR)
        self.speed = float(speed)
        self.name = name
        self.save_dir = Path(save_dir)
        self.write_path = Path(write) if write is not None else self.save_dir / f"{name}.edited.toml"
        self.written: set[Path] = set()
        self.t = 0.0
        self.paused = bool(paused)
        self.selected: int | None = None
        self.error = ""
        self.message = ""
        self.stale = False
        """The frame shows an edited scene at t = 0 whose whole run is still to be made."""
        self.pointer = (0, 0)
        self._drag = None
        self._scrubbing = False
        self.painter = self._painter(self._simulate(), None)
        self.frame = palette_surface(self.settings, self.painter.palette)
        self.canvas = pygame.Surface(self.size)
        self.font = font(self.settings.height)

    # -- the run --------------------------------------------------------------------
    def _simulate(self, stop: float | None = None):
        """The whole run of the scene or deck (of the scene to `stop` if given)."""
        result = self.run(self.scene if self.scene is not None else self.deck, stop)
        if not result.success:
            self.message = f"the run stopped early: {result.message}"
        return result

    def _painter(self, result, view):
        if self.scene is not None:
            from sandbox.render.scene import ScenePainter

            return ScenePainter(result, 0, self.settings, view)
        return SideImpactScene(result, 0, self.settings, view)

    @property
    def view(self):
        """The view of the frame: `sandbox.render.gif.View` (scale [px/in], offset)."""
        return self.painter.view

    @property
    def t_end(self) -> float:
        return self.painter.t_end

    @property
    def print_period(self) -> float:
        return self.painter.print_period

    def rerun(self) -> None:
        """The whole run of the edited scene, in a view that holds it."""
        from sandbox.render.scene import bounds

        result = self._simulate()
        lo, hi = bounds(result, 0)
        view = self.view if self.view.covers(lo, hi) else self.view.widened(lo, hi)
        self.painter = self._painter(result, view)
        self.stale = False

    def _ready(self) -> None:
        """Make the whole run of an edited scene before the time leaves 0."""
        if self.stale:
            self.rerun()

    # -- time -----------------------------------------------------------------------
    def advance(self, seconds: float) -> None:
        """Playback moves on by `seconds` of wall time (times the speed), pausing at the end."""
        if self.paused:
            return
        self.t = min(self.t + seconds * self.speed, self.t_end)
        if self.t >= self.t_end:
            self.paused = True

    def toggle(self) -> None:
        """Space: pause, or play (from 0 again at the end)."""
        if not self.paused:
            self.paused = True
            return
        self._ready()
        if self.t >= self.t_end:
            self.t = 0.0
        self.paused = False

    def step(self, n: int) -> None:
        """One print period forward (n = 1) or back (n = -1), onto the print grid, paused."""
        self._ready()
        period = self.print_period
        k = math.floor(self.t / period + 1e-9) + 1 if n > 0 else math.ceil(self.t / period - 1e-9) - 1
        self.t = min(max(k * period, 0.0), self.t_end)
        self.paused = True

    def restart(self) -> None:
        """r: back to t = 0 (playing or paused as before)."""
        self.t = 0.0

    @property
    def bar(self) -> tuple[int, int, int, int]:
        """The time bar's pixels: left x (t = 0), right x (the end), top y, bottom y."""
        return MARGIN, self.size[0] - MARGIN, self.settings.height, self.size[1]

    def scrub(self, x: float) -> None:
        """The time at pixel column `x` of the time bar."""
        x0, x1, _, _ = self.bar
        self.t = float(np.clip((x - x0) / (x1 - x0), 0.0, 1.0)) * self.t_end

    # -- editing --------------------------------------------------------------------
    @property
    def editable(self) -> bool:
        """A scene, paused at t = 0."""
        return self.scene is not None and self.paused and self.t == 0.0

    def vehicle_at(self, pixel) -> int | None:
        """The scene's vehicle whose box at t = 0 holds `pixel` (the last drawn, on top, first)."""
        if self.scene is None:
            return None
        point = self.view.world(pixel)
        for k in reversed(range(len(self.scene.vehicles))):
            v = self.scene.vehicles[k]
            c, s = math.cos(v.heading), math.sin(v.heading)
            dx, dy = point[0] - v.position[0], point[1] - v.position[1]
            x, y = c * dx + s * dy, -s * dx + c * dy
            if v.cg_to_front - v.length <= x <= v.cg_to_front and abs(y) <= v.width / 2:
                return k
        return None

    def edit(self, k: int, **changes) -> bool:
        """Vehicle k's keys of the scene's `as_read` changed: the new scene, or (False) its
        one-line error with the previous scene kept."""
        data = copy.deepcopy(self.scene.as_read)
        data["vehicle"][k].update(changes)
        try:
            scene = self.scene.from_data(data)
        except InputError as exc:
            self.error = str(exc).removeprefix(f"{self.scene.source}: ")  # the file is the one playing
            return False
        self.scene, self.error, self.stale = scene, "", True
        self.painter = self._painter(self._simulate(stop=scene.dt), self.view)
        return True

    def _not_editable(self) -> str:
        if self.scene is None:
            return "a side-impact deck's cars cannot be moved; play a scene (a TOML file of [[vehicle]] tables)"
        return "pause at t = 0 (space, then r) to move a vehicle"

    def press(self, pixel) -> None:
        """The left button down: scrub on the time bar; pick (and start dragging) a vehicle."""
        if pixel[1] >= self.bar[2]:
            self._ready()
            self._scrubbing, self.paused = True, True
            self.scrub(pixel[0])
            return
        if not self.editable:
            self.message = self._not_editable()
            return
        self.selected = self.vehicle_at(pixel)
        if self.selected is not None:
            position = self.scene.as_read["vehicle"][self.selected]["position"]
            self._drag = (self.selected, tuple(pixel), tuple(float(p) for p in position))

    def motion(self, pixel) -> None:
        """The pointer moved: scrub, or drag the vehicle by the distance moved since the press."""
        self.pointer = tuple(pixel)
        if self._scrubbing:
            self.scrub(pixel[0])
        elif self._drag is not None:
            from reference.units import scene_factor

            k, start, position = self._drag
            moved = (np.asarray(pixel, dtype=float) - start) / self.view.scale  # [in]
            per_unit = scene_factor("length", self.scene.units)  # [in] per scene unit
            self.edit(k, position=[position[0] + float(moved[0]) / per_unit, position[1] + float(moved[1]) / per_unit])

    def release(self, pixel) -> None:
        self.motion(pixel)
        self._drag, self._scrubbing = None, False

    def turn(self, notches: int) -> None:
        """The wheel: turn the vehicle under the pointer (else the selected one) by
        `notches` times `TURN_DEG`, the heading kept in [-180, 180) deg."""
        if not self.editable:
            self.message = self._not_editable()
            return
        k = self.vehicle_at(self.pointer)
        k = self.selected if k is None else k
        if k is None:
            self.message = "click a vehicle (or point at it) to turn it with the wheel"
            return
        self.selected = k
        heading = float(self.scene.as_read["vehicle"][k].get("heading", 0.0))
        self.edit(k, heading=(heading + TURN_DEG * notches + 180.0) % 360.0 - 180.0)

    # -- files ----------------------------------------------------------------------
    def save_png(self) -> Path | None:
        """s: the window as drawn now, as a PNG under a new name in the save folder."""
        import imageio.v3 as iio

        stem = f"{self.name}.t{self.t:.3f}s"
        path, n = self.save_dir / f"{stem}.png", 2
        while path.exists() or path.is_symlink():
            path, n = self.save_dir / f"{stem}-{n}.png", n + 1
        pixels = pygame.surfarray.array3d(self.draw()).transpose(1, 0, 2)
        try:
            (target,) = check_outputs([Output("s (save)", path, "png")])
            write_atomic(target.path, iio.imwrite("<bytes>", pixels, extension=".png"), mode=target.mode)
        except (InputError, OSError) as exc:
            self.error = f"s: {exc}"
            return None
        self.message, self.error = f"saved {path}", ""
        return path

    def write_scene(self) -> Path | None:
        """w: the edited scene as TOML, never over a file this session did not write."""
        from sandbox.io.writers import scene_toml

        if self.scene is None:
            self.message = "w writes an edited scene; a side-impact deck is not edited here"
            return None
        path = self.write_path
        real = Path(os.path.realpath(path))
        if (path.exists() or path.is_symlink()) and real not in self.written:
            self.error = f"w: {path} exists and this session did not write it; refusing to overwrite it " \
                         "(give --write FILE)"
            return None
        try:
            (target,) = check_outputs([Output("w (--write)", path, "scene")], inputs=[self.scene.source])
            write_atomic(target.path, scene_toml(self.scene, real.parent), mode=target.mode)
        except (InputError, OSError) as exc:
            self.error = f"w: {exc}"
            return None
        self.written.add(real)
        self.message, self.error = f"wrote {path}", ""
        return path

    # -- events and drawing -----------------------------------------------------------
    def handle(self, event) -> bool:
        """One pygame event; False when it asks to quit."""
        if event.type == pygame.QUIT:
            return False
        if event.type == pygame.KEYDOWN:
            if event.key in (pygame.K_q, pygame.K_ESCAPE):
                return False
            action = {pygame.K_SPACE: self.toggle, pygame.K_RIGHT: lambda: self.step(1),
                      pygame.K_LEFT: lambda: self.step(-1), pygame.K_r: self.restart,
                      pygame.K_s: self.save_png, pygame.K_w: self.write_scene}.get(event.key)
            if action is not None:
                action()
        elif event.type == pygame.MOUSEBUTTONDOWN and event.button == 1:
            self.press(event.pos)
        elif event.type == pygame.MOUSEMOTION:
            self.motion(event.pos)
        elif event.type == pygame.MOUSEBUTTONUP and event.button == 1:
            self.release(event.pos)
        elif event.type == pygame.MOUSEWHEEL and event.y:
            self.turn(int(event.y))
        return True

    def draw(self):
        """The window's canvas at the playback time: the frame, the selected vehicle while
        editing, the time bar."""
        self.painter.draw(self.frame, self.t)
        self.canvas.blit(self.frame, (0, 0))
        if self.editable and self.selected is not None:
            v = self.scene.vehicles[self.selected]
            pygame.draw.polygon(self.canvas, INK["selected"], self.view.screen(v.ground_outline()), 1)
        self._draw_bar()
        return self.canvas

    def _draw_bar(self) -> None:
        x0, x1, y0, y1 = self.bar
        canvas, t_end = self.canvas, self.t_end
        canvas.fill(INK["bar"], (0, y0, self.size[0], y1 - y0))
        at = x0 + (x1 - x0) * (self.t / t_end if t_end > 0 else 0.0)
        canvas.fill(INK["track"], (x0, y0 + 5, x1 - x0, 6))
        canvas.fill(INK["played"], (x0, y0 + 5, round(at - x0), 6))
        for te, _ in self.painter.events:
            x = round(x0 + (x1 - x0) * te / t_end) if t_end > 0 else x0
            pygame.draw.line(canvas, INK["event"], (x, y0 + 2), (x, y0 + 13))
        pygame.draw.line(canvas, INK["text"], (round(at), y0 + 1), (round(at), y0 + 15), 2)
        state = "paused" if self.paused else "playing"
        text = (f"{state}  x{self.speed:g}  t = {number(self.t, '.3f')} / {number(t_end, '.3f')} s  "
                f"(step {self.print_period:g} s)"
                + ("  edited" if self.stale else ""))
        line, colour = (self.error, INK["error"]) if self.error else (f"{text}   {self.message}".rstrip(), INK["text"])
        while line and self.font.size(line)[0] > self.size[0] - 2 * MARGIN:
            line = line[:-2] + "…"
        canvas.blit(self.font.render(line, True, colour), (x0, y0 + 17))

    def caption(self) -> str:
        return f"crash-sandbox play: {self.name}  t = {number(self.t, '.3f')} s" + ("  (paused)" if self.paused else "")


class Window:
    """The player in a pygame window: `tick` handles the waiting events, moves the time on,
    draws and shows one frame; `run` ticks until the player quits."""

    def __init__(self, player: Player, fps: int = FPS):
        pygame.display.init()
        self.screen = pygame.display.set_mode(player.size)
        self.player, self.fps = player, fps
        self.clock = pygame.time.Clock()
        self.frames = 0
        self._caption = ""

    def tick(self, seconds: float | None = None) -> bool:
        """One frame; `seconds` of playback instead of the wall time since the last frame.
        False when the player quits."""
        for event in pygame.event.get():
            if not self.player.handle(event):
                return False
        elapsed = self.clock.tick(self.fps) / 1000.0
        self.player.advance(elapsed if seconds is None else seconds)
        self.screen.blit(self.player.draw(), (0, 0))
        caption = self.player.caption()
        if caption != self._caption:
            pygame.display.set_caption(caption)
            self._caption = caption
        pygame.display.flip()
        self.frames += 1
        return True

    def run(self, frames: int | None = None) -> int:
        """Tick until the player quits (or after `frames` frames); the frames shown."""
        while (frames is None or self.frames < frames) and self.tick():
            pass
        return self.frames

    def close(self) -> None:
        pygame.display.quit()
