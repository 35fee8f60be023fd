"""
Appendix A as a scene
=====================

The report's Appendix A side impact in the open sandbox: a 3700 lb car struck square on
its right side, 12 in ahead of its CG, by another at 40 mph.  The report's second car is
a line along its axis; here it is a box of the struck car's width whose front face is the
report's crush law.  The report's choices are kept: tires on the struck car only (its
lumped-axle law), the occupant's restraint reaction on the car neglected (assumption 12:
``coupled = false``), the side law between the cars.  How close this comes to the
side-impact program is on :doc:`/validation`.

The scene file is ``scenarios/sandbox/appendix_a.toml``; from the command line::

    crash-sandbox sandbox scenarios/sandbox/appendix_a.toml --json appendix_a.json --gif appendix_a.gif --png appendix_a.png
"""

from sandbox.io.scripts import gallery_scene

scene, result = gallery_scene("appendix_a", fps=200, speed=0.1)

# %%
# Above, the top view to scale (200 frames per simulated second played at 0.1x): each
# vehicle with its crush drawn as a dent on the face that took it, the marks of sliding
# wheels, the occupants in their compartments, the time and every vehicle's speed; then
# the time histories: paths, accelerations and contact forces.

# sphinx_gallery_thumbnail_number = 2
