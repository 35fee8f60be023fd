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

from sandbox.io.scripts import gallery_scene

scene, result = gallery_scene("chain", fps=20, speed=0.5, size=(480, 240))

# %%
# Above, the top view to scale (20 frames per simulated second at half speed): each
# vehicle with its crush drawn as a dent on the face that took it, the marks of sliding
# wheels, the occupants in their compartments, the time and every vehicle's speed; then
# the time histories: paths, accelerations and contact forces.

# sphinx_gallery_thumbnail_number = 2
