"""The command line of the scenario scripts in `scenarios/`: run some of the named cases, or all."""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from pathlib import Path

SCENES = Path(__file__).resolve().parents[2] / "scenarios" / "sandbox"
"""The checkout's sandbox scenes (the gallery's scripts run in the checkout)."""


def run_named(description: str, names: Sequence[str], run: Callable[[str, Path], None], out: Path,
              what: str = "scenario", argv: Sequence[str] | None = None) -> None:
    """``script [NAME ...] [--out DIR]``: run(name, folder) for each NAME given (default: all)
    after making the folder; an unknown NAME is refused, naming the valid ones."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("names", nargs="*", metavar="NAME", help=f"{what}s to run, of {', '.join(names)} (default: all)")
    ap.add_argument("--out", type=Path, default=out)
    args = ap.parse_args(argv)
    unknown = [n for n in args.names if n not in names]
    if unknown:
        ap.error(f"unknown {what} {unknown[0]!r}; valid: {', '.join(names)}")
    args.out.mkdir(parents=True, exist_ok=True)
    for name in args.names or names:
        run(name, args.out)


def gallery_scene(name: str, *, fps: float, speed: float, size: tuple[int, int] = (400, 300), dpi: int = 80):
    """What every sandbox gallery script shows first: scene `name` of `SCENES` run, its
    summary printed, its animation (`fps` frames per simulated second at `speed`) and its
    time histories written as ``<name>.gif`` and ``<name>.png`` beside the script.
    Returns (scene, result) for what the script shows next."""
    from sandbox.io.load import load_scene
    from sandbox.render.scene import gif_bytes, scene_png
    from sandbox.render.settings import GifSettings
    from sandbox.world import simulate, summary_text

    scene = load_scene(SCENES / f"{name}.toml")
    result = simulate(scene)
    print(summary_text(result))
    settings = GifSettings(width=size[0], height=size[1], fps=fps, speed=speed)
    Path(f"{name}.gif").write_bytes(gif_bytes(result, settings=settings))
    Path(f"{name}.png").write_bytes(scene_png(result, dpi=dpi))
    return scene, result
