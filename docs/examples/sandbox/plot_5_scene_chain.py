"""
Three-car chain collision
=========================

A car at 40 mph runs into the back of a stopped car, which is pushed into a third
stopped car.  All collinear; the stopped cars' drivers hold their brakes (0.5), the
striking driver brakes too late (rolling free).  The fronts and rears crush on the
report's production faces.

The scene file is ``scenarios/sandbox/chain.toml``; from the command line::

    crash-sandbox sandbox scenarios/sandbox/chain.toml --json chain.json --gif chain.gif --png chain.png
"""

from pathlib import Path

from sandbox.io.load import load_scene
from sandbox.render.scene import gif_bytes, scene_png
from sandbox.render.settings import GifSettings
from sandbox.world import simulate, summary_text

ROOT = next(p for p in (Path.cwd(), *Path.cwd().parents) if (p / "scenarios").is_dir())  # the checkout
scene = load_scene(ROOT / "scenarios" / "sandbox" / "chain.toml")
result = simulate(scene)
print(summary_text(result))

# %%
# The top view, to scale (20 frames per simulated second at half speed): each vehicle with its crush drawn as a dent
# on the face that took it, the marks of sliding wheels, the occupants in their
# compartments, the time and every vehicle's speed.
Path("chain.gif").write_bytes(gif_bytes(result, settings=GifSettings(width=480, height=240, fps=20, speed=0.5)))

# %%
# The time histories: paths, accelerations and contact forces.
Path("chain.png").write_bytes(scene_png(result, dpi=80))

# sphinx_gallery_thumbnail_number = 2
