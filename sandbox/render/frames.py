"""Pictures of a limit analysis (Part I): the frame, its collapse mechanism, the curve.

The PNG has three panels, as Figs. I-3 to I-5 show them: the frame with its
supports and reference load; the collapse mechanism with the hinges numbered
in the order they formed; and the load-deflection curve at the control
degree of freedom.  The GIF grows the load from zero to collapse: the
deflected shape (magnified), and each hinge appearing, numbered, as it forms.
"""

from __future__ import annotations

import numpy as np

from reference.frames.analysis import FrameResult
from sandbox.render.figure import figure, png_bytes
from reference.core.formats import number
from sandbox.render.gif import encode, font, indices, pygame, wrap
from sandbox.render.settings import GifSettings

PALETTE = {
    "background": (250, 250, 246), "ghost": (205, 205, 200), "member": (32, 74, 135),
    "support": (90, 90, 90), "load": (204, 0, 0), "hinge": (245, 121, 0), "text": (20, 20, 20),
}
INDEX = {name: i for i, name in enumerate(PALETTE)}


def _geometry(result: FrameResult):
    frame = result.frame
    xy = np.array([(n.x, n.y) for n in frame.nodes])
    index = frame.node_index
    ends = np.array([(index[m.i], index[m.j]) for m in frame.members])
    return xy, ends, index


def _hinge_points(result: FrameResult, xy, index, shift=None):
    """Where each hinge is drawn: a little way from its node along its member."""
    frame = result.frame
    members = {m.id: m for m in frame.members}
    out = []
    for h in result.hinges:
        m = members[h.member]
        a, b = (index[m.i], index[m.j]) if h.end == "i" else (index[m.j], index[m.i])
        pa = xy[a] + (0 if shift is None else shift[a])
        pb = xy[b] + (0 if shift is None else shift[b])
        out.append((h, pa + 0.08 * (pb - pa)))
    return out


def frame_png(result: FrameResult, title: str = "", dpi: int = 110) -> bytes:
    """The frame, its collapse mechanism with hinges numbered by order, and the curve."""
    frame = result.frame
    xy, ends, index = _geometry(result)
    fig = figure(12.0, 4.6, dpi)
    ax_frame, ax_mech, ax_curve = fig.subplots(1, 3)
    size = np.ptp(xy, axis=0).max() or 1.0
    for ax in (ax_frame, ax_mech):
        for a, b in ends:
            ax.plot(*xy[[a, b]].T, color="0.8" if ax is ax_mech else "C0", lw=2)
        for s in frame.supports:
            p = xy[index[s.node]]
            ax.plot(*p, marker="s" if "rz" in s.fix else "^", color="0.3", ms=9)
        ax.set_aspect("equal")
        ax.axis("off")
    for p in frame.loads:
        at = xy[index[p.node]]
        f = np.array([p.fx, p.fy])
        if np.hypot(*f) > 0:
            tip = at - 0.18 * size * f / np.hypot(*f)
            ax_frame.annotate("", xy=at, xytext=tip, arrowprops={"arrowstyle": "->", "color": "C3", "lw": 2})
    for n in frame.nodes:
        ax_frame.annotate(str(n.id), xy[index[n.id]], fontsize=7, color="0.4", xytext=(3, 3),
                          textcoords="offset points")
    ax_frame.set_title(f"frame ({frame.units})" if frame.units else "frame", fontsize=9)
    if result.mechanism is not None:
        shift = 0.15 * size * result.mechanism[:, :2]
        for a, b in ends:
            ax_mech.plot(*(xy[[a, b]] + shift[[a, b]]).T, color="C0", lw=2)
        for h, at in _hinge_points(result, xy, index, shift):
            if h.active:
                ax_mech.plot(*at, "o", ms=14, mfc="white", mec="C1", mew=2)
                ax_mech.annotate(str(h.order), at, ha="center", va="center", fontsize=8, color="C1")
        ax_mech.set_title(f"collapse mechanism at load factor {result.collapse_load_factor:.4g}\n"
                          "(hinges numbered in order of formation)", fontsize=9)
    else:
        ax_mech.set_title("no collapse under this load", fontsize=9)
    d, lam = result.curve[:, 0], result.curve[:, 1]
    ax_curve.plot(np.abs(d), lam, "-o", ms=3, color="C0")
    for k, h in enumerate(result.hinges):
        row = min(k + 1, len(d) - 1)
        ax_curve.annotate(str(h.order), (abs(d[row]), lam[row]), fontsize=7, color="C1",
                          xytext=(4, -10), textcoords="offset points")
    ax_curve.set_xlabel(f"control deflection, node {frame.control[0]} {frame.control[1]}")
    ax_curve.set_ylabel("load factor")
    ax_curve.grid(alpha=0.3)
    ax_curve.set_title("load-deflection curve", fontsize=9)
    fig.suptitle(title or frame.title, fontsize=10)
    return png_bytes(fig)


LOADING_FRAMES, HOLD_FRAMES = 90, 20
"""Frames of the loading from zero to collapse, and frames held at collapse."""
FRAME_COUNT = LOADING_FRAMES + HOLD_FRAMES


def frames(result: FrameResult, settings: GifSettings | None = None, n_frames: int = LOADING_FRAMES,
           hold: int = HOLD_FRAMES) -> np.ndarray:
    """The loading from zero to collapse in `n_frames` frames, then `hold` frames at collapse."""
    settings = settings or GifSettings()
    xy, ends, index = _geometry(result)
    lam_curve = result.curve[:, 1]
    top = lam_curve[-1] if lam_curve[-1] > 0 else 1.0
    lams = np.r_[np.linspace(0, top, n_frames), np.full(hold, top)]
    disp = result.displacements[:, :, :2]
    shape = np.array([[np.interp(lam, lam_curve, disp[:, k, c]) for c in (0, 1)]
                      for lam in lams for k in range(len(xy))]).reshape(len(lams), len(xy), 2)
    size = np.ptp(xy, axis=0).max() or 1.0
    peak = np.abs(disp[-1]).max()
    magnify = 0.08 * size / peak if peak > 0 else 1.0
    lo, hi = xy.min(axis=0) - 0.2 * size, xy.max(axis=0) + 0.2 * size
    scale = min((settings.width - 20) / (hi[0] - lo[0]), (settings.height - 60) / (hi[1] - lo[1]))

    def screen(p):
        return (int(10 + (p[0] - lo[0]) * scale), int(settings.height - 10 - (p[1] - lo[1]) * scale))

    text_font = font(settings.height)
    surface = pygame.Surface((settings.width, settings.height), depth=8)
    surface.set_palette(list(PALETTE.values()))
    out = np.empty((len(lams), settings.height, settings.width), dtype=np.uint8)
    formed = [(h.load_factor, h) for h in result.hinges]
    for f, lam in enumerate(lams):
        surface.fill(INDEX["background"])
        moved = xy + magnify * shape[f]
        for a, b in ends:
            pygame.draw.line(surface, INDEX["ghost"], screen(xy[a]), screen(xy[b]), 1)
        for a, b in ends:
            pygame.draw.line(surface, INDEX["member"], screen(moved[a]), screen(moved[b]), 3)
        for s in result.frame.supports:
            x, y = screen(xy[index[s.node]])
            pygame.draw.polygon(surface, INDEX["support"], [(x, y), (x - 7, y + 11), (x + 7, y + 11)])
        for p in result.frame.loads:
            at = moved[index[p.node]]
            vec = np.array([p.fx, p.fy])
            if np.hypot(*vec) > 0:
                tail = at - 0.15 * size * vec / np.hypot(*vec)
                pygame.draw.line(surface, INDEX["load"], screen(tail), screen(at), 3)
                pygame.draw.circle(surface, INDEX["load"], screen(at), 4)
        for h, at in _hinge_points(result, xy, index, magnify * shape[f]):
            if h.load_factor <= lam + 1e-12:
                pygame.draw.circle(surface, INDEX["hinge"], screen(at), 9, 2)
                label = text_font.render(str(h.order), False, PALETTE["hinge"])
                x, y = screen(at)
                surface.blit(label, (x - label.get_width() // 2, y - label.get_height() // 2))
        n_formed = sum(1 for lam_h, _ in formed if lam_h <= lam + 1e-12)
        readouts = [f"load factor {number(lam, '.4g')} of {number(top, '.4g')}", f"hinges {n_formed}",
                    f"deflections x{number(magnify, '.3g')}"]
        for n, line in enumerate(wrap(readouts, text_font, settings.width - 16)):
            surface.blit(text_font.render(line, False, PALETTE["text"]), (8, 6 + n * text_font.get_linesize()))
        out[f] = indices(surface)
    return out


def frame_gif(result: FrameResult, settings: GifSettings | None = None) -> bytes:
    """The hinges forming one after another as the load grows, as GIF bytes."""
    settings = settings or GifSettings(fps=25.0, speed=1.0)
    return encode(frames(result, settings), PALETTE, settings)
