"""
5 mph into a wall on the Part I bumper
======================================

A car into a rigid wall at 5 mph whose front face is the force-crush curve of the frame
analysis of Part I (``scenarios/sandbox/bumper.crush.toml``, written by ``crash-sandbox
frame scenarios/frames/bumper.toml --crush ...`` from the assumed bar-on-brackets
idealisation of the Mod. 2 bumper): stiff to the first hinge, then the collapse plateau.
The car stops on the plateau.

The scene file is ``scenarios/sandbox/bumper_wall.toml``; from the command line::

    crash-sandbox sandbox scenarios/sandbox/bumper_wall.toml --json bumper_wall.json --gif bumper_wall.gif --png bumper_wall.png
"""

from pathlib import Path

from sandbox.io.load import load_scene
from sandbox.render.scene import gif_bytes, scene_png
from sandbox.render.settings import GifSettings
from sandbox.world import simulate, summary_text

ROOT = next(p for p in (Path.cwd(), *Path.cwd().parents) if (p / "scenarios").is_dir())  # the checkout
scene = load_scene(ROOT / "scenarios" / "sandbox" / "bumper_wall.toml")
result = simulate(scene)
print(summary_text(result))

# %%
# The top view, to scale (1000 frames per simulated second at 0.02x): each vehicle with its crush drawn as a dent
# on the face that took it, the marks of sliding wheels, the occupants in their
# compartments, the time and every vehicle's speed.
Path("bumper_wall.gif").write_bytes(gif_bytes(result, settings=GifSettings(width=400, height=300, fps=1000, speed=0.02)))

# %%
# The time histories: paths, accelerations and contact forces.
Path("bumper_wall.png").write_bytes(scene_png(result, dpi=80))

# sphinx_gallery_thumbnail_number = 2
