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

from sandbox.io.scripts import gallery_scene

scene, result = gallery_scene("bumper_wall", fps=1000, speed=0.02)

# %%
# Above, the top view to scale (1000 frames per simulated second at 0.02x): each vehicle
# with its crush drawn as a dent on the face that took it, the marks of sliding wheels,
# the occupants in their compartments, the time and every vehicle's speed; then the time
# histories: paths, accelerations and contact forces.

# sphinx_gallery_thumbnail_number = 2
