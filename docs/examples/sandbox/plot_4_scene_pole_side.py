"""
Sliding sideways into a pole
============================

A car sliding sideways at 20 mph (its wheels locked, as after a loss of control) strikes
a 12 in diameter pole with its left side, 10 in ahead of its CG, beside the driver.  The
side is the report's production side (4000 lb/in to 60000 lb); the pole is rigid.  The
crush is the overlap's area over its chord on the door: the mean depth across the
pole's footprint.

The scene file is ``scenarios/sandbox/pole_side.toml``; from the command line::

    crash-sandbox sandbox scenarios/sandbox/pole_side.toml --json pole_side.json --gif pole_side.gif --png pole_side.png
"""

from pathlib import Path

from sandbox.io.load import load_scene
from sandbox.render.scene import gif_bytes, scene_png
from sandbox.render.settings import GifSettings
from sandbox.world import simulate, summary_text

ROOT = next(p for p in (Path.cwd(), *Path.cwd().parents) if (p / "scenarios").is_dir())  # the checkout
scene = load_scene(ROOT / "scenarios" / "sandbox" / "pole_side.toml")
result = simulate(scene)
print(summary_text(result))

# %%
# The top view, to scale (100 frames per simulated second at 0.2x): each vehicle with its crush drawn as a dent
# on the face that took it, the marks of sliding wheels, the occupants in their
# compartments, the time and every vehicle's speed.
Path("pole_side.gif").write_bytes(gif_bytes(result, settings=GifSettings(width=400, height=300, fps=100, speed=0.2)))

# %%
# The time histories: paths, accelerations and contact forces.
Path("pole_side.png").write_bytes(scene_png(result, dpi=80))

# sphinx_gallery_thumbnail_number = 2
