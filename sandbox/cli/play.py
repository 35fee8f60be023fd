"""``crash-sandbox play``: a crash in a window, in real time or slowed, paused, stepped,
scrubbed; a scene's vehicles moved and turned at t = 0 and run again."""

from __future__ import annotations

import argparse
import functools
import os
import sys
import time
from pathlib import Path

from reference.core import Field
from sandbox.cli.common import EXIT_OK, EXIT_RUN_FAILED, check_steps, number, size
from sandbox.io.safety import InputError, Output, check_outputs

DESCRIPTION = """\
Play a crash in a window: a side-impact deck (TOML or CTDVF1; no file:
Appendix A) or a sandbox scene (a TOML file with [[vehicle]] tables).  The
whole run is made first, then played back at --speed simulated seconds per
second (1: real time; 0.05: twenty times slower).

keys:  space  play / pause (at the end: play from 0 again)
       left / right  one print period back / forward
       r  back to t = 0       s  save the window as a PNG (a new file)
       w  write the edited scene as TOML (--write)
       q, Escape  quit
mouse: the time bar at the bottom scrubs.  A scene, paused at t = 0: drag a
       vehicle with the left button, turn it with the wheel (5 deg a notch);
       it runs again when it plays.  An edit that makes the scene invalid
       (overlapping cars ...) shows the error and keeps the previous scene.

The window needs a display (DISPLAY; headless: xvfb-run crash-sandbox play ...).
"""
PARSER = {"description": DESCRIPTION, "formatter_class": argparse.RawDescriptionHelpFormatter}

SPEED = Field(None, "s/s", "playback speed", "", 0.0, 100.0, name="--speed")
"""Simulated seconds per second of playback."""
SIZE = tuple(Field(None, "px", f"window {what}", "", 160, 4096, lo_open=False, name=f"--size {what}")
             for what in ("width", "height"))
EXIT_AFTER = Field(None, "frames", "frames before quitting", "", 1, 1e7, lo_open=False, name="--exit-after")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("input", nargs="?", metavar="DECK_OR_SCENE",
                   help="side-impact deck (TOML or CTDVF1) or scene (TOML); default Appendix A")
    p.add_argument("--speed", metavar="X", default="1",
                   help="playback speed, simulated seconds per second, (0, 100] (default 1: real time)")
    p.add_argument("--size", metavar="WxH", default="640x480",
                   help="window size [px], 160x160 to 4096x4096 (default 640x480)")
    p.add_argument("--paused", action="store_true", help="start paused at t = 0 (to edit a scene)")
    p.add_argument("--write", metavar="FILE",
                   help="where w writes the edited scene (default <scene>.edited.toml in the current folder)")
    p.add_argument("--exit-after", metavar="N",
                   help="quit after N frames and print the frame rate (for tests and timing)")


def load(args):
    """(the deck or scene, its name, the side impact's simulate keywords) of the command line."""
    from sandbox.io.load import is_scene, load_scene, load_side_input

    scene = args.input is not None and is_scene(args.input)
    if args.write is not None and not scene:
        raise InputError(f"--write {args.write}: only a scene is edited and written; "
                         f"{args.input or 'Appendix A'} is a side-impact deck")
    if args.input is None:
        from reference.side_impact import APPENDIX_A

        return APPENDIX_A, "appendix_a", {}
    name = Path(args.input).stem
    if scene:
        return load_scene(args.input), name, None
    from sandbox.cli.side import ENGINE_OPTIONS, method_and_options

    deck, table = load_side_input(args.input)
    flags = argparse.Namespace(method=None, engine=None, scheme=None, **dict.fromkeys(ENGINE_OPTIONS))
    method, options = method_and_options(flags, table)
    return deck, name, {"method": method, "options": options}


def run(args) -> int:
    speed = SPEED.check(number(args.speed, "--speed", "s/s", "(0, 100]"))
    width, height = (spec.check(value) for spec, value in zip(SIZE, size(args.size, "--size")))
    exit_after = None
    if args.exit_after is not None:
        exit_after = EXIT_AFTER.check(number(args.exit_after, "--exit-after", "frames", "[1, 1e+07]"))
        if not exit_after.is_integer():
            raise InputError(f"--exit-after {args.exit_after} is not a whole number of frames; valid range "
                             f"{EXIT_AFTER.range_text()}")
    source, name, side = load(args)
    if args.write is not None:
        check_outputs([Output("--write", args.write, "scene")], inputs=[args.input])
        if os.path.lexists(args.write):
            raise InputError(f"--write {args.write}: the file exists; play writes only a new file (or the one "
                             "it wrote itself); choose another name or remove it")
    if side is None:
        from sandbox.world.runner import step_count

        check_steps(step_count(source), dt=source.dt, stop=source.stop, names=("dt", "stop"))
    else:
        from reference.side_impact.runner import step_counts

        check_steps(int(step_counts(source.as_array())[0][0]), dt=source.calc_period, stop=source.stop_time,
                    names=("calc_period", "stop_time"))
    driver = os.environ.get("SDL_VIDEODRIVER")  # the renderers default it to "dummy" (off-screen)
    if driver is None and sys.platform.startswith("linux") and not (
            os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return no_window("no display: DISPLAY and WAYLAND_DISPLAY are not set")
    from sandbox.render import live

    if driver is None:
        os.environ.pop("SDL_VIDEODRIVER", None)
    player = live.Player(source, run=functools.partial(run_source, side=side), size=(width, height), speed=speed,
                         name=name, write=args.write, paused=args.paused)
    try:
        window = live.Window(player)
    except live.pygame.error as exc:
        return no_window(str(exc))
    if driver is None and live.pygame.display.get_driver() in ("offscreen", "dummy"):
        window.close()
        return no_window(f"SDL found only its {live.pygame.display.get_driver()} driver")
    start = time.perf_counter()
    try:
        frames = window.run(None if exit_after is None else int(exit_after))
        shown_by = live.pygame.display.get_driver()
    finally:
        window.close()
    if exit_after is not None:
        seconds = time.perf_counter() - start
        sys.stdout.write(f"crash-sandbox play: {frames} frames in {seconds:.2f} s "
                         f"({frames / seconds:.1f} frames/s, {shown_by}), t = {player.t:.3f} s\n")
    return EXIT_OK


def no_window(reason: str) -> int:
    sys.stderr.write(f"crash-sandbox play: error: cannot open a window ({reason}); set DISPLAY, or run "
                     "under xvfb-run (SDL_VIDEODRIVER=dummy plays it unseen)\n")
    return EXIT_RUN_FAILED


def run_source(source, stop: float | None = None, *, side: dict | None = None):
    """The whole run the live window plays: a scene's (to `stop` [s] if given), or a
    deck's with the side program's keywords `side` (mode, method, options)."""
    if side is None:
        from sandbox.world import simulate

        return simulate(source if stop is None else source.with_run(stop=stop))
    from reference.side_impact import simulate

    return simulate(source, record="steps", **side)
