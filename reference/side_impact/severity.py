"""A side-impact run as severity records (`reference.severity.summary`), from its step record.

The run's histories are in the space frame; each vehicle's are turned into
its own (x forward, y right): the struck car's x is its yaw psi1 from X, the
striking car's its yaw psi2 less 90 deg (it heads along -Y at psi2 = 0).  The collision forces on the struck car are
its mass times its acceleration less its tires' (CTFORC 850-860: the axles
push along its y axis); on the striking car, which has no tires, all of its
acceleration.  The restraint's reaction on the car is left out, as the
report leaves it (assumption 12).  The energy audit's works:

- crush: the work of the crush force over the total penetration (per car,
  over its own crush: CTFORC 230-340's D1, D2);
- tangential: the work done against the side force over the side
  deformation (CTFORC 490-560);
- tires: the power of the axle forces on the struck car's lateral velocity
  at each axle (CTFORC 700-710);
- restraint: the power of the restraint force on the occupant.

References
----------
.. [1] Cornell Aeronautical Laboratory, "Basic Research in Automobile
   Crashworthiness -- Analytical Studies", CAL YB-2684-V-5, 1969, Part III,
   Sec. 3 and Appendix A.
"""

from __future__ import annotations

import numpy as np

from reference import units
from reference.severity.pulse import crush_energy
from reference.severity.records import into_frame
from reference.severity.summary import EnergyRecord, OccupantRecord, VehicleRecord


def records(result, i: int = 0):
    """(vehicles, occupants, energy) of scenario i of a `SideImpactResult` recorded at every
    step; ValueError for a print-period record."""
    if result.record != "steps":
        raise ValueError("the severity metrics need the record at every step (record='steps')")
    h = result.histories(i)
    deck = result.deck(i)
    t = h["t"]
    m1, m2, m3 = (units.mass_from_weight(w) for w in (deck.struck_weight, deck.striking_weight,
                                                      deck.occupant_weight))
    i1, i2 = deck.struck_yaw_inertia, deck.striking_yaw_inertia
    yaw1 = h["yaw_1"]
    yaw2 = h["yaw_2"] - np.pi / 2  # the striking car heads along -Y at psi2 = 0 (CTDVIN 350-420)
    tires = h["tire_front"] + h["tire_rear"]  # along the struck car's y axis (CTFORC 820-860)
    touched = np.flatnonzero(h["pen"] > 0.0)
    force = np.abs(h["crush_force"]) + np.abs(h["side_force"])
    pushed = np.flatnonzero(force > 1e-9 * force.max(initial=0.0))
    window = (float(t[touched[0]]), float(t[pushed[-1]])) if len(touched) and len(pushed) else None
    ax1, ay1 = into_frame(h["ax_1"], h["ay_1"], yaw1)
    ax2, ay2 = into_frame(h["ax_2"], h["ay_2"], yaw2)
    struck = VehicleRecord("struck", m1, t, ax1, ay1, h["w_1"], m1 * ax1, m1 * ay1 - tires, window,
                           ((h["crush_force"], h["pen_1"]),), *into_frame(h["vx_1"], h["vy_1"], yaw1),
                           (deck.compartment_front, min(deck.compartment_left, deck.compartment_right)))
    striking = VehicleRecord("striking", m2, t, ax2, ay2, h["w_2"], m2 * ax2, m2 * ay2, window,
                             ((h["crush_force"], h["pen_2"]),), *into_frame(h["vx_2"], h["vy_2"], yaw2))
    ox, oy = into_frame(h["ax_3"], h["ay_3"], yaw1)
    occupant = OccupantRecord("occupant", t, ox, oy, 0, *into_frame(h["vx_3"], h["vy_3"], yaw1))
    kinetic = 0.5 * (m1 * (h["vx_1"] ** 2 + h["vy_1"] ** 2) + m2 * (h["vx_2"] ** 2 + h["vy_2"] ** 2)
                     + m3 * (h["vx_3"] ** 2 + h["vy_3"] ** 2) + i1 * h["w_1"] ** 2 + i2 * h["w_2"] ** 2)
    c, s = np.cos(yaw1), np.sin(yaw1)
    lateral = h["vy_1"] * c - h["vx_1"] * s
    tire_power = (h["tire_front"] * (lateral + deck.struck_cg_to_front_axle * h["w_1"])
                  + h["tire_rear"] * (lateral - deck.struck_cg_to_rear_axle * h["w_1"]))
    bx, by = h["restraint_x"], h["restraint_y"]
    restraint_power = (bx * c - by * s) * h["vx_3"] + (by * c + bx * s) * h["vy_3"]
    energy = EnergyRecord(
        initial=float(kinetic[0]), final=float(kinetic[-1]),
        crush=crush_energy(h["crush_force"], h["pen"]),
        tangential=-crush_energy(h["side_force"], h["side_deformation"]),
        tires=-float(np.trapezoid(tire_power, t)), restraint=-float(np.trapezoid(restraint_power, t)))
    return (struck, striking), (occupant,), energy
