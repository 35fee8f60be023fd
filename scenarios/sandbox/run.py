"""The open sandbox's scenes: a CSV, JSON, plot and animation each, and what happened.

    python scenarios/sandbox/run.py                  # every scene, into out/sandbox/
    python scenarios/sandbox/run.py t_bone --out DIR

Each scene writes NAME.csv (one row per print period), NAME.json (the
summary: delta-V, crush, rest, occupants, contacts, events), NAME.png (paths,
accelerations, contact forces) and NAME.gif (top view, to scale: dents on
the faces that took them, tire marks of sliding wheels, occupants).  An
impact is animated in slow motion, a run-out to rest faster (`PLAYBACK`).
"""

from __future__ import annotations

from pathlib import Path

from sandbox.io import check_outputs, csv_text, json_text, write_atomic
from sandbox.io.load import load_scene
from sandbox.io.scripts import run_named
from sandbox.render.scene import gif_bytes, scene_png
from sandbox.render.settings import GifSettings
from sandbox.world import simulate, summary_text

HERE = Path(__file__).parent
SCENES = ("appendix_a", "t_bone", "offset_frontal", "pole_side", "chain", "bumper_wall")
PLAYBACK = {"appendix_a": GifSettings(fps=200, speed=0.1), "bumper_wall": GifSettings(fps=1000, speed=0.02)}
"""Frames per simulated second and playback speed; other scenes (run-outs of seconds): 40
frames per second at half speed."""
RUN_OUT = GifSettings(fps=40, speed=0.5)


def run_scene(name: str, out: Path) -> None:
    scene = load_scene(HERE / f"{name}.toml")
    paths = {kind: out / f"{name}.{kind}" for kind in ("csv", "json", "png", "gif")}
    check_outputs([(kind, path, kind) for kind, path in paths.items()])
    result = simulate(scene)
    write_atomic(paths["csv"], csv_text(result))
    write_atomic(paths["json"], json_text(result))
    write_atomic(paths["png"], scene_png(result))
    write_atomic(paths["gif"], gif_bytes(result, settings=PLAYBACK.get(name, RUN_OUT)))
    print(f"{name}: {summary_text(result)}")


def main(argv=None) -> None:
    run_named(__doc__.splitlines()[0], SCENES, run_scene, Path("out") / "sandbox", "scene", argv)


if __name__ == "__main__":
    main()
