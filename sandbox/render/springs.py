"""Animations and plots of spring-network results (Part II).

The GIF draws the masses as blocks on a line and every spring as a zigzag
between the blocks it joins, coloured by what it is doing: elastic, yielded
(at its yield force), slack in its null band, or bottomed (a delayed spring
that has closed its band); the wall is hatched, and the time, each spring's
force and each mass's velocity are read out.  A network free of the wall is
drawn in the frame of its centre of mass.  Frames are 8-bit palette frames
written by imageio, as for the side impact.

The PNG shows, like Figs. II-7, II-10, II-12, II-14 and II-16, each mass's
displacement, velocity and acceleration against time, overlaid with the
exact solution where the network is linear, and each spring's force against
its deflection (its hysteresis, Fig. II-17).
"""

from __future__ import annotations

import numpy as np

from reference.springs.exact import linear_response
from reference.springs.runner import SpringResult
from sandbox.render.figure import figure, png_bytes
from reference.core.formats import number
from sandbox.render.gif import encode, font, frame_times, indices, palette_surface, pygame, wrap
from sandbox.render.settings import GifSettings

PALETTE: dict[str, tuple[int, int, int]] = {
    "background": (250, 250, 246),
    "text": (20, 20, 20),
    "wall": (100, 100, 100),
    "block": (52, 101, 164),
    "block_fill": (196, 214, 236),
    "elastic": (78, 154, 6),
    "yielded": (204, 0, 0),
    "slack": (170, 170, 170),
    "bottomed": (92, 53, 102),
    "axis": (210, 210, 205),
}
INDEX = {name: i for i, name in enumerate(PALETTE)}
STATES = ("elastic", "yielded", "slack", "bottomed")


def spring_states(result: SpringResult, i: int = 0) -> np.ndarray:
    """What each spring does at each row: an index into STATES, shape (R, I1)."""
    deck = result.deck(i)
    springs = sorted(deck.springs, key=lambda s: s.id)
    g = np.array([s.yield_force for s in springs])
    c = np.array([s.delay for s in springs])
    f = result.force[i]
    state = np.where(np.abs(f) >= g * (1 - 1e-12), 1, np.where(f == 0, 2, np.where(c > 0, 3, 0)))
    return state


class _Layout:
    """Where to draw: one slot per mass on the line, the wall left of mass 1."""

    def __init__(self, result: SpringResult, i: int, settings: GifSettings):
        deck = result.deck(i)
        self.n = deck.n_masses
        self.springs = sorted(deck.springs, key=lambda s: s.id)
        free = not deck.has_wall
        self.x = result.x[i] - (result.rigid_body_velocity[i] * result.t[:, None] if free else 0.0)
        self.frame = "centre-of-mass frame" if free else "ground frame"
        swing = max(np.abs(result.xrel[i]).max(initial=0.0), np.ptp(self.x, axis=0).max(initial=0.0), 1e-9)
        self.spacing = 2.5 * swing  # [deck length]: room for every spring to close
        self.wall = deck.has_wall
        width = settings.width - 80
        self.scale = width / ((self.n + self.wall) * self.spacing)
        self.x0 = 40.0
        self.line_y = settings.height * 0.55
        self.block = (0.35 * self.spacing * self.scale, 0.16 * settings.height)
        lanes: dict[tuple[int, int], int] = {}
        self.lane = []
        for s in self.springs:
            key = (min(s.i, s.j), max(s.i, s.j))
            k = lanes.get(key, 0)
            lanes[key] = k + 1
            skip = abs(s.j - s.i) > 1
            self.lane.append((-1 - k) if skip else k)

    def position(self, mass: int, row: int) -> float:
        """Screen x of a mass's centre (mass 0: the wall's face); one slot each, the wall's first."""
        slot = mass - 1 + self.wall
        if mass == 0:
            return self.x0 + self.spacing * self.scale * 0.5
        return self.x0 + (slot + 0.5) * self.spacing * self.scale + self.x[row, mass - 1] * self.scale

    def lane_y(self, lane: int) -> float:
        """Screen y of a spring: lanes 0, 1, .. across the blocks, -1, -2, .. above them."""
        h = self.block[1]
        if lane >= 0:
            return self.line_y - h * 0.3 + lane * h * 0.4
        return self.line_y - h * 0.5 + 22 * lane


def _zigzag(surface, ink, x1, x2, y, turns=8, amplitude=6, width=2):
    if x2 - x1 < 4:
        pygame.draw.line(surface, ink, (x1, y), (x2, y), width)
        return
    xs = np.linspace(x1, x2, 2 * turns + 3)
    ys = np.full_like(xs, y)
    ys[2:-2:2] += amplitude
    ys[3:-2:2] -= amplitude
    pygame.draw.lines(surface, ink, False, [(int(a), int(b)) for a, b in zip(xs, ys)], width)


def frames(result: SpringResult, i: int = 0, settings: GifSettings | None = None) -> np.ndarray:
    """All frames of network i as palette indices (n_frames, height, width)."""
    settings = settings or GifSettings()
    layout = _Layout(result, i, settings)
    states = spring_states(result, i)
    title = result.deck(i).title or "spring network"
    text_font = font(settings.height)
    surface = palette_surface(settings, PALETTE)
    times = frame_times(result.t[-1], settings)
    rows = np.clip(np.searchsorted(result.t, times + 1e-12, side="right") - 1, 0, len(result.t) - 1)
    out = np.empty((len(times), settings.height, settings.width), dtype=np.uint8)
    half_w, half_h = layout.block[0] / 2, layout.block[1] / 2
    for f, (t, r) in enumerate(zip(times, rows)):
        surface.fill(INDEX["background"])
        pygame.draw.line(surface, INDEX["axis"], (0, int(layout.line_y + half_h)),
                         (settings.width, int(layout.line_y + half_h)), 1)
        if any(0 in (s.i, s.j) for s in layout.springs):
            wx = int(layout.position(0, r))
            pygame.draw.line(surface, INDEX["wall"], (wx, int(layout.line_y - 2 * half_h)),
                             (wx, int(layout.line_y + half_h)), 3)
            for y in range(int(layout.line_y - 2 * half_h), int(layout.line_y + half_h), 8):
                pygame.draw.line(surface, INDEX["wall"], (wx, y), (wx - 8, y + 8), 1)
        for k, s in enumerate(layout.springs):
            a, b = sorted((s.i, s.j))
            xa = layout.position(a, r) + (half_w if a else 0)
            xb = layout.position(b, r) - half_w
            ink = INDEX[STATES[states[r, k]]]
            y = layout.lane_y(layout.lane[k])
            _zigzag(surface, ink, xa, xb, y, width=3 if states[r, k] == 3 else 2)
            label = text_font.render(f"{s.id}: {number(result.force[i, r, k], '.5g')}", False,
                                     PALETTE[STATES[states[r, k]]])
            below = layout.lane[k] > 0  # a second spring between the same masses: label under it
            surface.blit(label, (int((xa + xb) / 2 - label.get_width() / 2),
                                 int(y + 10 if below else y - 22)))
        for j in range(1, layout.n + 1):
            cx = layout.position(j, r)
            rect = pygame.Rect(int(cx - half_w), int(layout.line_y - half_h), int(2 * half_w), int(2 * half_h))
            pygame.draw.rect(surface, INDEX["block_fill"], rect)
            pygame.draw.rect(surface, INDEX["block"], rect, 2)
            name = text_font.render(str(j), False, PALETTE["block"])
            surface.blit(name, (int(cx - name.get_width() / 2), int(layout.line_y - name.get_height() / 2)))
            speed = text_font.render(f"v {number(result.v[i, r, j - 1], '.4g')}", False, PALETTE["text"])
            surface.blit(speed, (int(cx - speed.get_width() / 2), int(layout.line_y + half_h + 6)))
        for n, line in enumerate(wrap([f"t = {number(t, '.4f')}", title], text_font, settings.width - 16)):
            surface.blit(text_font.render(line, False, PALETTE["text"]), (8, 6 + n * text_font.get_linesize()))
        x = 8
        for word, ink in (("springs:", "text"), *((name, name) for name in STATES),
                          (f"({layout.frame})", "text")):
            rendered = text_font.render(word, False, PALETTE[ink])
            surface.blit(rendered, (x, settings.height - 22))
            x += rendered.get_width() + 10
        out[f] = indices(surface)
    return out


def gif_bytes(result: SpringResult, i: int = 0, settings: GifSettings | None = None) -> bytes:
    """The animation of network i as GIF bytes."""
    settings = settings or GifSettings()
    return encode(frames(result, i, settings), PALETTE, settings)


def springs_png(result: SpringResult, i: int = 0, title: str = "", dpi: int = 110) -> bytes:
    """Displacement, velocity and acceleration of every mass against time (exact solution
    dashed where the network is linear) and every spring's force against its deflection."""
    deck = result.deck(i)
    fig = figure(9.0, 9.0, dpi)
    axes = fig.subplots(2, 2)
    exact = None
    linear = (all(s.delay == 0 for s in deck.springs) and not any(f.time for f in deck.forces)
              and (result.summary["peak_force"][i] < [s.yield_force for s in
                                                      sorted(deck.springs, key=lambda s: s.id)]).all())
    if linear:
        t_fine = np.linspace(0, result.t[-1], 400)
        exact = (t_fine, linear_response(deck, t_fine))
    for (ax, q, label) in zip(axes.flat[:3], (result.x, result.v, result.a),
                              ("displacement", "velocity", "acceleration")):
        for j in range(q.shape[2]):
            ax.plot(result.t, q[i, :, j], lw=1.4, color=f"C{j}", label=f"mass {j + 1}")
            if exact is not None:
                k = ("displacement", "velocity", "acceleration").index(label)
                ax.plot(exact[0], exact[1][k][:, j], lw=0.9, ls="--", color="k")
        ax.set_xlabel("time")
        ax.set_ylabel(f"{label} [deck units]")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8, title="dashed: exact" if exact is not None else None,
                      title_fontsize=8)
    ax = axes[1, 1]
    for k in range(result.force.shape[2]):
        ax.plot(result.xrel[i, :, k], result.force[i, :, k], lw=1.3, color=f"C{k}",
                label=f"spring {k + 1}")
    ax.set_xlabel("deflection (tension +)")
    ax.set_ylabel("force (tension +)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.suptitle(title or deck.title or "spring network", fontsize=10)
    return png_bytes(fig)
