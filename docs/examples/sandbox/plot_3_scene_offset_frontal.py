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

from sandbox.io.scripts import gallery_scene

scene, result = gallery_scene("offset_frontal", fps=50, speed=0.25)

# %%
# Above, the top view to scale (50 frames per simulated second at 0.25x): each vehicle
# with its crush drawn as a dent on the face that took it, the marks of sliding wheels,
# the occupants in their compartments, the time and every vehicle's speed; then the time
# histories: paths, accelerations and contact forces.

# sphinx_gallery_thumbnail_number = 2
