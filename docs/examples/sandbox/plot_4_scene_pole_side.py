"""
Sliding sideways into a pole
============================

A car sliding sideways at 20 mph (its wheels locked, as after a loss of control) strikes
a 12 in diameter pole with its left side, 10 in ahead of its CG, beside the driver.  The
side is the report's production side (4000 lb/in to 60000 lb), a total-force law acting
on the mean crush over the strips the pole reaches; each strip is crushed as deep as the
pole has pushed that point of the door in, measured from the undeformed side, and
remembers it.  The pole is rigid: the door wraps round it.

The scene file is ``scenarios/sandbox/pole_side.toml``; from the command line::

    crash-sandbox sandbox scenarios/sandbox/pole_side.toml --json pole_side.json --gif pole_side.gif --png pole_side.png
"""

from sandbox.io.scripts import gallery_scene

scene, result = gallery_scene("pole_side", fps=100, speed=0.2)

# %%
# Above, the top view to scale (100 frames per simulated second at 0.2x): each vehicle
# with its crush drawn as a dent on the face that took it, the marks of sliding wheels,
# the occupants in their compartments, the time and every vehicle's speed; then the time
# histories: paths, accelerations and contact forces.

# %%
# The door at the largest crush, to scale in the car's frame (x forward, y to its right):
# the side as built, its strips where the pole had pushed them, and the pole where it was.
# The dent's floor is the pole's far side: the crush is as deep as the pole went.
import matplotlib.pyplot as plt
import numpy as np

run = result.runs[0]
(contact,) = run.contacts
step = int(round(contact["max_crush_s"] / scene.dt))
car, pole = scene.vehicles[0], scene.barriers[0]
left = run.damage[0]["left"]
crush = left.at_step(step)  # each strip's crush then [in]
rear_end = car.length - car.cg_to_front
x = -rear_end + left.centres  # the left side runs rear to front
heading = run.record["car.heading"][step]
dx, dy = pole.center[0] - run.record["car.x"][step], pole.center[1] - run.record["car.y"][step]
px, py = np.cos(heading) * dx + np.sin(heading) * dy, -np.sin(heading) * dx + np.cos(heading) * dy
fig, ax = plt.subplots(figsize=(7.0, 3.2), dpi=80)
ax.plot([-rear_end, car.cg_to_front], [-car.width / 2] * 2, "k--", lw=1, label="the side as built")
ax.plot(x, -car.width / 2 + crush, "o-", ms=2, color="tab:blue", label="the side at the largest crush")
ax.add_patch(plt.Circle((px, py), pole.radius, color="0.4", alpha=0.6, label="the pole"))
ax.set_xlim(px - 45.0, px + 45.0)
ax.set_ylim(-car.width / 2 - 15.0, -car.width / 2 + 25.0)
ax.invert_yaxis()
ax.set_aspect("equal")
ax.set_xlabel("x, forward of the CG [in]")
ax.set_ylabel("y [in]")
ax.set_title(f"{crush.max():.1f} in deep; the pole's far side {py + pole.radius + car.width / 2:.1f} in past the door")
ax.legend(loc="lower right", fontsize=8)
fig.tight_layout()

# sphinx_gallery_thumbnail_number = 3
