"""
T-bone at 30 mph: the struck car spins out
==========================================

A car runs a red light at 30 mph into the side of another crossing at 15 mph, 40 in
ahead of the struck car's CG.  Friction-circle tires (mu 0.8): the striking driver has
locked the wheels, the struck car's driver brakes lightly (0.3).  The impact spins the
struck car out; the striking car's side slaps into it (a secondary impact, with its own
crush memory); both slide to rest.

The scene file is ``scenarios/sandbox/t_bone.toml``; from the command line::

    crash-sandbox sandbox scenarios/sandbox/t_bone.toml --json t_bone.json --gif t_bone.gif --png t_bone.png
"""

from pathlib import Path

from sandbox.io.load import load_scene
from sandbox.render.scene import gif_bytes, scene_png
from sandbox.render.settings import GifSettings
from sandbox.world import simulate, summary_text

ROOT = next(p for p in (Path.cwd(), *Path.cwd().parents) if (p / "scenarios").is_dir())  # the checkout
scene = load_scene(ROOT / "scenarios" / "sandbox" / "t_bone.toml")
result = simulate(scene)
print(summary_text(result))

# %%
# The top view, to scale (20 frames per simulated second at half speed): each vehicle with its crush drawn as a dent
# on the face that took it, the marks of sliding wheels, the occupants in their
# compartments, the time and every vehicle's speed.
Path("t_bone.gif").write_bytes(gif_bytes(result, settings=GifSettings(width=400, height=300, fps=20, speed=0.5)))

# %%
# The time histories: paths, accelerations and contact forces.
Path("t_bone.png").write_bytes(scene_png(result, dpi=80))

# sphinx_gallery_thumbnail_number = 2
