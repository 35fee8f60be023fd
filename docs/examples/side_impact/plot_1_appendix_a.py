"""
Appendix A: the report's side impact
====================================

The default deck of ``crash-sandbox side``: a 3700 lb car at 40 mph strikes the right
side of a 3700 lb car at rest, 12 in ahead of its centre of gravity; the struck car's
occupant sits on a 1200 lb/in restraint.  The report prints this run as its first
output sample (Appendix A), and `reference.side_impact.simulate` reproduces every
printed cell (see :doc:`/validation`).
"""

# %%
# The run
# -------
# ``record="steps"`` keeps every 1 ms step (smooth animations, the severity
# metrics); the default keeps the report's print rows and event lines.
from pathlib import Path

from reference.side_impact import APPENDIX_A, simulate
from reference.side_impact.printout import report_text

result = simulate(APPENDIX_A, record="steps")
summary = result.summary_dict()
print("events:", result.events())
for key in ("occupant_first_peak_lateral_g", "collision_time_s", "struck_max_pen_in",
            "struck_peak_decel_g", "peak_crush_force_lb"):
    print(f"{key:32} {summary[key]:.3f}")

# %%
# The report's printout as the 1969 program printed it (``crash-sandbox side`` prints
# it too): the 32 input lines, then three tables.  The occupant's table:
text = report_text(simulate(APPENDIX_A))
print("\n".join(text[text.index("OCCUPANT"):].splitlines()[:29]))

# %%
# The animation
# -------------
# Top down and to scale: the struck car with its crushed side, the striking car with
# its front shortened by its crush, the occupant on the restraint inside the
# compartment limits, the event labels as they happen.  200 frames per simulated
# second played at 0.1x.
from sandbox.render.side import gif_bytes
from sandbox.render.settings import GifSettings

Path("appendix_a.gif").write_bytes(gif_bytes(result, settings=GifSettings(width=480, height=360, fps=200, speed=0.1)))

# %%
# The time histories
# ------------------
# In the style of the report's Figs. III-10 and III-11: the occupant's lateral
# deceleration, the cars' decelerations (struck solid, striking dashed) and their
# penetrations, with the event lines D (disengagement) and OC (the occupant passes
# a compartment limit).
from sandbox.render.plots import side_impact_png

Path("appendix_a.png").write_bytes(side_impact_png([("Appendix A", result, 0)], title="Appendix A (as_run)", dpi=80))

# sphinx_gallery_thumbnail_number = 2
