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

from sandbox.io.scripts import gallery_scene

scene, result = gallery_scene("t_bone", fps=20, speed=0.5)

# %%
# Above, the top view to scale (20 frames per simulated second at half speed): each
# vehicle with its crush drawn as a dent on the face that took it, the marks of sliding
# wheels, the occupants in their compartments, the time and every vehicle's speed; then
# the time histories: paths, accelerations and contact forces.

# sphinx_gallery_thumbnail_number = 2
