"""What every animation shares: headless pygame, the view, the frame times, palette
frames and the GIF encoder, the text (font, numbers, wrapped header lines, the event
ticker) and the bodies' colours and labels.

Frames are drawn by pygame on 8-bit surfaces of a fixed palette and written by
imageio (Pillow) as palette frames, so nothing is quantised: text is drawn
without anti-aliasing, in the palette's own colours.  One frame at any time is a
painter's ``draw(surface, t)`` (`sandbox.render.side.SideImpactScene`,
`sandbox.render.scene.ScenePainter`); the GIF (`palette_frames`) and the live
window (`sandbox.render.live`) both draw with it.

The font is DejaVu Sans Mono, shipped in ``fonts/`` with its licence (the
Bitstream Vera licence, DejaVu's changes in the public domain): every renderer
takes it from `font`, so a clean install draws the same letters everywhere.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import imageio.v3 as iio  # noqa: E402
import pygame  # noqa: E402

from reference.core.formats import number  # noqa: E402
from sandbox.render.settings import GifSettings  # noqa: E402

FONT = Path(__file__).with_name("fonts") / "DejaVuSansMono.ttf"
"""The animations' font file (DejaVu Sans Mono 2.x; licence: ``fonts/LICENSE``)."""

BACKGROUND = (250, 250, 246)
BASE_PALETTE: dict[str, tuple[int, int, int]] = {
    "background": BACKGROUND,
    "grid": (226, 226, 220),
    "text": (20, 20, 20),
    "event": (117, 80, 123),
}
"""The colours of every frame's ground, grid, text and event ticker."""

BODY_COLOURS = tuple(tuple(int(h[i:i + 2], 16) for i in (0, 2, 4)) for h in (
    "0067A5", "BE0032", "008856", "F38400", "875692", "882D17", "A1CAF1", "2B3D26", "E68FAC", "8DB600",
    "604E97", "F6A600", "848482", "B3446C", "C2B280", "654522", "F99379", "DCD300", "E25822", "F3C300"))
"""Twenty colours of bodies, one each in the scene's order (repeating after 20): Kelly's
colours of maximum contrast (K. L. Kelly, "Twenty-two colors of maximum contrast",
Color Engineering 3(6), 1965) less white and black, the darker first.  Pairwise at
least 15 CIE76 Delta-E apart, and 31 from `BACKGROUND`."""
FILL = 0.35
"""A body's fill: this share of its colour over the background."""


def body_palette(prefix: str = "body") -> dict[str, tuple[int, int, int]]:
    """``{prefix}_{k}`` (edge and label) and ``{prefix}_{k}_fill`` of each `BODY_COLOURS`."""
    out = {}
    for k, colour in enumerate(BODY_COLOURS):
        out[f"{prefix}_{k}"] = colour
        out[f"{prefix}_{k}_fill"] = tint(colour)
    return out


def tint(colour) -> tuple[int, int, int]:
    """`colour` as a fill: `FILL` of it over the background."""
    return tuple(int(round(FILL * c + (1 - FILL) * b)) for c, b in zip(colour, BACKGROUND))


SIZES = (11, 14, 16, 20, 24, 28)
"""Text sizes [px] at which DejaVu Sans Mono, drawn without anti-aliasing, gives every
stem one width (at 12, 13, 15, 17-19, 25 and 26 px some glyphs -- a "1", a "t" -- come
out bolder than their neighbours; checked by eye)."""


def font(height: int, big: bool = False) -> pygame.font.Font:
    """The font (`FONT`) for a frame `height` px tall: the largest of `SIZES` up to a 34th
    of it (a 17th: `big`, a new event's label), at least the smallest."""
    pygame.font.init()
    want = height / (17 if big else 34)
    return pygame.font.Font(FONT, max([s for s in SIZES if s <= want], default=SIZES[0]))


def wrap(items, font: pygame.font.Font, width: int, gap: str = "   ") -> list[str]:
    """`items` in order, joined by `gap`, on as many lines as they need to fit `width` px;
    an item is split at its spaces only where it does not fit a line of its own."""
    lines: list[str] = []
    for item in items:
        if lines and font.size(lines[-1] + gap + item)[0] <= width:
            lines[-1] += gap + item
        elif font.size(item)[0] <= width:
            lines.append(item)
        else:
            lines.append("")
            for word in item.split(" "):
                if lines[-1] and font.size(lines[-1] + " " + word)[0] > width:
                    lines.append(word)
                else:
                    lines[-1] = f"{lines[-1]} {word}" if lines[-1] else word
    return lines


def event_line(t: float, code: str, bodies) -> str:
    """One line of the event ticker: the time, the event and the bodies it concerns."""
    return f"{number(t, '.3f')} s  {code}  {' / '.join(bodies)}"


TICKER = 4
"""Lines of the event ticker: the latest events."""


class Header:
    """The lines above the drawing: readouts wrapped to the frame's width, then the latest
    `TICKER` events (room for as many as the run has, up to that).  `top` [px] is
    where the drawing starts."""

    def __init__(self, font: pygame.font.Font, settings: GifSettings, readouts, n_events: int):
        self.font, self.width = font, settings.width - 16
        self.line = font.get_linesize()
        self.ticker = min(n_events, TICKER)
        self.top = 8 + (len(self.lines(readouts)) + self.ticker) * self.line

    def lines(self, readouts) -> list[str]:
        """The readouts' lines."""
        return wrap(readouts, self.font, self.width)

    def draw(self, surface, palette, readouts, events, top: int) -> None:
        """The readouts in the text colour, then the latest events (ticker lines), one a line;
        on the background where they reach below `top` (a view kept from another run)."""
        lines = self.lines(readouts)
        bottom = 4 + (len(lines) + min(len(events), self.ticker)) * self.line
        if bottom > top:
            surface.fill(palette["background"], (0, 0, surface.get_width(), bottom))
        for n, text in enumerate(lines):
            surface.blit(self.font.render(text, False, palette["text"]), (8, 4 + n * self.line))
        for n, text in enumerate(events[len(events) - self.ticker:] if self.ticker else []):
            surface.blit(self.font.render(text, False, palette["event"]), (8, 4 + (len(lines) + n) * self.line))


def label(surface, font: pygame.font.Font, text: str, colour, body, top: int,
          sides: tuple[str, ...] = ("above", "below", "right", "left"), box: bool = True, avoid=()) -> None:
    """`text` in `colour` -- on the background (`box`) or over what is drawn -- beside the
    pixels `body` (a body's outline, or its top and bottom): on the first of `sides`
    where it fits inside the drawing (below the header's `top` px) clear of the boxes
    around the pixels of each of `avoid` (the other bodies), else on the first where it
    fits, else on the first kept inside the frame; nothing where the body is outside
    the drawing."""
    pts = np.atleast_2d(np.asarray(body))
    width, height = surface.get_size()
    (x0, y0), (x1, y1) = pts.min(axis=0), pts.max(axis=0)
    if x1 < 0 or x0 >= width or y1 < top or y0 >= height:
        return
    picture = font.render(text, False, colour, BACKGROUND if box else None)
    w, h = picture.get_size()
    cx, cy = int(round((x0 + x1 - w) / 2)), int(round((y0 + y1 - h) / 2))
    at = {"above": (cx, y0 - h - 2), "below": (cx, y1 + 2), "right": (x1 + 3, cy), "left": (x0 - w - 3, cy)}
    fits = [at[side] for side in sides if 0 <= at[side][0] <= width - w and top <= at[side][1] <= height - h]
    others = [(np.min(o, axis=0), np.max(o, axis=0)) for o in (np.atleast_2d(np.asarray(o)) for o in avoid)]
    clear = [(x, y) for x, y in fits
             if not any(x < b[0] and a[0] < x + w and y < b[1] and a[1] < y + h for a, b in others)]
    x, y = (clear or fits or [at[sides[0]]])[0]
    surface.blit(picture, (min(max(x, 0), width - w), min(max(y, top), height - h)))


class View:
    """Space frame [in] to pixels, to scale: X to the right, Y down (vehicle 1's right side),
    the box `lo`..`hi` [in] centred in the frame below its first `top` px (the header)."""

    def __init__(self, lo, hi, settings: GifSettings, top: int):
        self.lo, self.hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
        self.settings, self.top = settings, top
        w, h = settings.width - 20, max(settings.height - top - 20, 1)
        self.scale = min(w / (self.hi[0] - self.lo[0]), h / (self.hi[1] - self.lo[1]))  # [px/in]
        centre = (self.lo + self.hi) / 2
        self.offset = np.array([settings.width / 2, top + 10 + h / 2]) - centre * self.scale

    def screen(self, points) -> list[tuple[int, int]]:
        """Points [in] as pixels."""
        px = np.rint(np.atleast_2d(np.asarray(points, dtype=float)) * self.scale + self.offset).astype(int)
        return [tuple(p) for p in px]

    def world(self, pixel) -> np.ndarray:
        """A pixel as a point of the space frame [in] (the inverse of `screen`, unrounded)."""
        return (np.asarray(pixel, dtype=float) - self.offset) / self.scale

    def covers(self, lo, hi) -> bool:
        """Whether the box `lo`..`hi` [in] lies inside this view's box."""
        return bool(np.all(np.asarray(lo) >= self.lo) and np.all(np.asarray(hi) <= self.hi))

    def widened(self, lo, hi) -> View:
        """The view of this box and the box `lo`..`hi` together."""
        return View(np.minimum(self.lo, lo), np.maximum(self.hi, hi), self.settings, self.top)


def frame_times(t_end: float, settings: GifSettings) -> np.ndarray:
    """Simulated time of each frame [s]: 0, 1/fps, ... up to `t_end`."""
    return np.arange(settings.frame_count(t_end)) / settings.fps


def palette_surface(settings: GifSettings, palette: dict[str, tuple[int, int, int]]):
    """An 8-bit surface of the frame's size whose colour indices are `palette`'s."""
    surface = pygame.Surface((settings.width, settings.height), depth=8)
    surface.set_palette(list(palette.values()))
    return surface


def palette_frames(painter) -> np.ndarray:
    """Every frame of an animation as palette indices, (n_frames, height, width), uint8.

    `painter` draws one frame at any time: its `settings`, `palette`, `t_end` and
    ``draw(surface, t)``; the live window (`sandbox.render.live`) draws with the same."""
    settings = painter.settings
    surface = palette_surface(settings, painter.palette)
    times = frame_times(painter.t_end, settings)
    out = np.empty((len(times), settings.height, settings.width), dtype=np.uint8)
    for f, t in enumerate(times):
        painter.draw(surface, t)
        out[f] = indices(surface)
    return out


def indices(surface) -> np.ndarray:
    """An 8-bit surface's palette indices, (height, width)."""
    w, h = surface.get_size()
    return np.frombuffer(pygame.image.tobytes(surface, "P"), dtype=np.uint8).reshape(h, w)


def grid(surface, view: View, ink: dict[str, int]) -> None:
    """Lines every 50 in of the space frame below the header, and a 50 in scale bar with
    its label."""
    step = 50.0
    w, h, top = view.settings.width, view.settings.height, view.top
    x_lo, x_hi = (np.array([0, w]) - view.offset[0]) / view.scale
    y_lo, y_hi = (np.array([top, h]) - view.offset[1]) / view.scale
    for x in np.arange(np.ceil(x_lo / step) * step, x_hi, step):
        px = int(round(x * view.scale + view.offset[0]))
        pygame.draw.line(surface, ink["grid"], (px, top), (px, h))
    for y in np.arange(np.ceil(y_lo / step) * step, y_hi, step):
        py = int(round(y * view.scale + view.offset[1]))
        pygame.draw.line(surface, ink["grid"], (0, py), (w, py))
    bar = int(round(step * view.scale))
    pygame.draw.line(surface, ink["text"], (10, h - 10), (10 + bar, h - 10), 2)


def scale_label(surface, font: pygame.font.Font, settings: GifSettings) -> None:
    """The scale bar's label (the bar is `grid`'s), drawn last, over the bodies."""
    text = font.render("50 in", False, BASE_PALETTE["text"])
    surface.blit(text, (10, settings.height - 14 - text.get_height()))


def encode(stack: np.ndarray, palette: dict[str, tuple[int, int, int]], settings: GifSettings) -> bytes:
    """Palette frames (n, height, width) as a looping GIF, without re-quantising."""
    colours = bytes(np.array(list(palette.values()), dtype=np.uint8).ravel())
    return iio.imwrite("<bytes>", stack, extension=".gif", plugin="pillow", mode="P", palette=colours,
                       duration=int(round(settings.frame_ms)), loop=0, optimize=False)
