"""
40 % offset frontal, 35 mph each
================================

Two cars closing head-on at 35 mph each, their fronts overlapping by 40 % of the width
(29 in of 72).  Each front is the report's production face (4000 lb/in to 120000 lb).
The offset turns both cars away from each other; their drivers brake (0.6) and they come
to rest side by side.

The scene file is ``scenarios/sandbox/offset_frontal.toml``; from the command line::

    crash-sandbox sandbox scenarios/sandbox/offset_frontal.toml --json offset_frontal.json --gif offset_frontal.gif --png offset_frontal.png
"""

from pathlib import Path

from sandbox.io.load import load_scene
from sandbox.render.scene import gif_bytes, scene_png
from sandbox.render.settings import GifSettings
from sandbox.world import simulate, summary_text

ROOT = next(p for p in (Path.cwd(), *Path.cwd().parents) if (p / "scenarios").is_dir())  # the checkout
scene = load_scene(ROOT / "scenarios" / "sandbox" / "offset_frontal.toml")
result = simulate(scene)
print(summary_text(result))

# %%
# The top view, to scale (50 frames per simulated second at 0.25x): each vehicle with its crush drawn as a dent
# on the face that took it, the marks of sliding wheels, the occupants in their
# compartments, the time and every vehicle's speed.
Path("offset_frontal.gif").write_bytes(gif_bytes(result, settings=GifSettings(width=400, height=300, fps=50, speed=0.25)))

# %%
# The time histories: paths, accelerations and contact forces.
Path("offset_frontal.png").write_bytes(scene_png(result, dpi=80))

# sphinx_gallery_thumbnail_number = 2
