"""The report's constants and the one place where units are converted.

Inside every model the units are the report's: lb, in, s, rad (Part III,
Table III-1 header: "Dimensions in the computer program are lbs, inches,
seconds, and rad").  The printout and the result files convert at the edge,
with the very constants the 1969 program used (CTDVIN 270, 390, 480;
CTDVOU 760-800; CTBUF), so the printed digits are reproduced.

References
----------
.. [1] R. P. Mayor, C. M. Theiss and D. J. Schuring, "Basic Research in Automobile
   Crashworthiness -- Analytical Studies", Cornell Aeronautical Laboratory, CAL Report
   No. YB-2684-V-5, Buffalo, NY, November 1969.
"""

import math

G = 386.4
"""Gravity [in/s^2]: weights are divided by it to give masses (CTDVIN 270)."""

IN_PER_S_PER_MPH = 17.6
"""Speed conversion [in/s per mph] (CTDVIN 390-400, CTDVOU 860)."""

DEG_PER_RAD = 57.3
"""Angle conversion [deg/rad] (CTDVIN 160, 480; CTDVOU 880)."""

IN_PER_FT = 12.0
"""Length conversion [in/ft] (occupant speeds in ft/s, CTDVOU 760-770)."""


def mass_from_weight(weight_lb):
    """Mass [lb-s^2/in] of a weight [lb] (CTDVIN 270)."""
    return weight_lb / G


def in_s_from_mph(speed_mph):
    """Speed [in/s] from [mph] (CTDVIN 390)."""
    return speed_mph * IN_PER_S_PER_MPH


def mph_from_in_s(speed_in_s):
    """Speed [mph] from [in/s] (CTDVOU 860)."""
    return speed_in_s / IN_PER_S_PER_MPH


def fps_from_in_s(speed_in_s):
    """Speed [ft/s] from [in/s] (CTDVOU 760)."""
    return speed_in_s / IN_PER_FT


def g_from_in_s2(acc_in_s2):
    """Acceleration [g] from [in/s^2] (CTDVOU 790, 860)."""
    return acc_in_s2 / G


def rad_from_deg(angle_deg):
    """Angle [rad] from [deg] (CTDVIN 160)."""
    return angle_deg / DEG_PER_RAD


def deg_from_rad(angle_rad):
    """Angle [deg] from [rad] (CTDVOU 880)."""
    return angle_rad * DEG_PER_RAD


def lb_per_rad_from_lb_per_deg(stiffness_lb_deg):
    """Tire cornering stiffness [lb/rad] from [lb/deg] (CTDVIN 480)."""
    return stiffness_lb_deg * DEG_PER_RAD


M_PER_IN = 0.0254
"""Length conversion [m/in]: the international inch, exact by definition (1959).

Metrics defined in SI (the 0.6 m flail space, thresholds in m/s or km/h) are
converted with it, never with the report's rounded constants.
"""

G_STANDARD = 9.80665 / M_PER_IN
"""Standard gravity g_n = 9.80665 m/s^2 (exact, 3rd CGPM 1901) [in/s^2], 386.0886...

The unit "g" of the modern severity metrics (ASI, ORA, PHD limits).  The
report's own ``G`` = 386.4 in/s^2 is 0.08 % larger; it stays the report's
weight-to-mass constant.
"""


def in_from_m(length_m):
    """Length [in] from [m] (exact inch)."""
    return length_m / M_PER_IN


def m_s_from_in_s(speed_in_s):
    """Speed [m/s] from [in/s] (exact inch)."""
    return speed_in_s * M_PER_IN


def km_h_from_in_s(speed_in_s):
    """Speed [km/h] from [in/s] (exact inch; 3.6 km/h per m/s)."""
    return speed_in_s * M_PER_IN * 3.6


def g_standard_from_in_s2(acc_in_s2):
    """Acceleration [g_n] from [in/s^2], in standard gravity (metrics defined in SI)."""
    return acc_in_s2 / G_STANDARD


def ft_lb_from_in_lb(energy_in_lb):
    """Energy [ft-lb] from [in-lb]."""
    return energy_in_lb / IN_PER_FT


N_PER_LB = 4.4482216152605
"""Force conversion [N/lbf]: the pound-force, exact by definition (0.45359237 kg x g_n)."""
FORCE_IN_LB = {"lb": 1.0, "kip": 1000.0, "N": 1.0 / N_PER_LB, "kN": 1000.0 / N_PER_LB}
"""Forces [lb] per unit of each force unit a frame may be given in."""
LENGTH_IN_IN = {"in": 1.0, "ft": IN_PER_FT, "mm": 1 / 25.4, "m": 1 / M_PER_IN}
"""Lengths [in] per unit of each length unit a frame may be given in."""


def force_length_scales(units: str) -> tuple[float, float]:
    """(lb per force unit, in per length unit) of a ``"force-length"`` units name, e.g. "kip-in"."""
    force, sep, length = units.partition("-")
    if not sep or force not in FORCE_IN_LB or length not in LENGTH_IN_IN:
        raise ValueError(f"units = {units!r} is unknown; valid: FORCE-LENGTH with FORCE one of "
                         f"{', '.join(FORCE_IN_LB)} and LENGTH one of {', '.join(LENGTH_IN_IN)}")
    return FORCE_IN_LB[force], LENGTH_IN_IN[length]


KG_PER_MASS_UNIT = N_PER_LB / M_PER_IN
"""Mass conversion [kg per lb-s^2/in], 175.1268...: the model's mass unit in kilograms."""
KG_M2_PER_INERTIA_UNIT = N_PER_LB * M_PER_IN
"""Moment of inertia [kg-m^2 per lb-s^2-in], 0.112985..."""
IN_S_PER_KM_H = 1000.0 / 3600.0 / M_PER_IN
"""Speed [in/s per km/h], 10.936..."""

SCENE_QUANTITIES: dict[str, tuple[str, str, float, float]] = {
    # quantity: (US unit, SI unit, model units per US unit, model units per SI unit)
    "length": ("in", "m", 1.0, 1.0 / M_PER_IN),
    "mass": ("lb", "kg", 1.0 / G, 1.0 / KG_PER_MASS_UNIT),
    "inertia": ("lb-s^2-in", "kg-m^2", 1.0, 1.0 / KG_M2_PER_INERTIA_UNIT),
    "speed": ("mph", "km/h", IN_PER_S_PER_MPH, IN_S_PER_KM_H),
    "angle": ("deg", "deg", math.pi / 180.0, math.pi / 180.0),
    "yaw_rate": ("deg/s", "deg/s", math.pi / 180.0, math.pi / 180.0),
    "stiffness": ("lb/in", "N/m", 1.0, M_PER_IN / N_PER_LB),
    "force": ("lb", "N", 1.0, 1.0 / N_PER_LB),
    "force_per_width": ("lb/in", "N/m", 1.0, M_PER_IN / N_PER_LB),
    "stiffness_per_width": ("lb/in^2", "N/m^2", 1.0, M_PER_IN ** 2 / N_PER_LB),
    "cornering": ("lb/deg", "N/deg", 1.0, 1.0 / N_PER_LB),
    "damping": ("lb-s/in", "N-s/m", 1.0, M_PER_IN / N_PER_LB),
    "time": ("s", "s", 1.0, 1.0),
    "ratio": ("", "", 1.0, 1.0),
}
"""The quantities of a sandbox scene: their units in a US and an SI scene, and the factor
from each to the model's units (lb, in, s, rad; masses lb-s^2/in).  A US scene gives a
weight in lb (mass = W / 386.4, the report's CTDVIN 270), an SI scene a mass in kg.
Headings and yaw rates convert exactly (pi/180: a heading of -90 deg is a quarter turn);
a tire's cornering stiffness in lb/deg with the report's 57.3 (CTDVIN 480), as its law
does."""


def scene_factor(quantity: str, system: str) -> float:
    """Model units per unit of `quantity` in a scene of units `system` ("US" or "SI")."""
    us, si, to_us, to_si = SCENE_QUANTITIES[quantity]
    return to_us if system == "US" else to_si


def scene_unit(quantity: str, system: str) -> str:
    """The unit of `quantity` in a scene of units `system`."""
    us, si, _, _ = SCENE_QUANTITIES[quantity]
    return us if system == "US" else si


OUTPUT_SUFFIXES = {
    "US": (),
    "SI": (("_ft_lb", "_j", IN_PER_FT * N_PER_LB * M_PER_IN), ("_mph", "_km_h", IN_PER_S_PER_MPH / IN_S_PER_KM_H),
           ("_in", "_m", M_PER_IN), ("_lb", "_n", N_PER_LB)),
}
"""How an output key's unit suffix reads in each unit system, with the factor from the US
unit: the outputs are worked out in mph, in, lb and ft-lb, and an SI scene's read in km/h,
m, N and J (``delta_v_mph`` is ``delta_v_km_h``, ``max_crush_in`` is ``max_crush_m``).  The
suffixes that are the same in both (``_s``, ``_deg``, ``_g``, ``_m_s``, ``_km_h``) stay."""
NAMED = frozenset({"vehicles", "occupants", "pdof_deg"})
"""Output keys whose keys are the bodies' names, never converted (a collision's PDOF is
by body too: ``{"car_in": 30.0}`` must not read ``{"car_m": 0.762}``)."""
AS_GIVEN = frozenset({"scene"})
"""Output keys that echo the input as given (already in its units), never converted."""


def output_key(key: str, system: str) -> tuple[str, float]:
    """`key` as an output of a `system` scene spells it, and the factor to its values."""
    for us, other, factor in OUTPUT_SUFFIXES[system]:
        if key.endswith(us):
            return key[: -len(us)] + other, factor
    return key, 1.0


def in_system(data, system: str):
    """An output (dicts, lists, numbers; worked out in US units) in the units of `system`:
    each key with a unit suffix renamed (`output_key`) and every number under it scaled;
    where the summary already has the key in that system (``delta_v_km_h`` beside
    ``delta_v_mph``) the one it has is kept.  The keys under `NAMED` keys are names."""
    if system == "US" or not isinstance(data, (dict, list)):
        return data
    if isinstance(data, list):
        return [in_system(v, system) for v in data]
    out = {}
    for key, value in data.items():
        name, factor = output_key(key, system)
        if name != key:
            if name not in data:
                out[name] = _scaled(value, factor)
        elif key in AS_GIVEN:
            out[key] = value
        elif key in NAMED and isinstance(value, dict):
            out[key] = {body: in_system(v, system) for body, v in value.items()}
        else:
            out[key] = in_system(value, system)
    return out


def _scaled(value, factor: float):
    if isinstance(value, dict):
        return {k: _scaled(v, factor) for k, v in value.items()}
    if isinstance(value, list):
        return [_scaled(v, factor) for v in value]
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return value * factor
    return value


UNIT_LABELS = {"_ft_lb": "ft-lb", "_j": "J", "_mph": "mph", "_km_h": "km/h", "_in": "in", "_m": "m", "_lb": "lb",
               "_n": "N"}
"""How a printout names the unit of an output key's suffix."""


def pick(data: dict, stem: str) -> tuple[object, str]:
    """The value of the output `stem` + its unit suffix in `data` (as `in_system` spelled
    it: ``pick(v, "delta_v")`` finds ``delta_v_mph`` or ``delta_v_km_h``), and its unit."""
    for suffix, label in UNIT_LABELS.items():
        if stem + suffix in data:
            return data[stem + suffix], label
    raise KeyError(stem)
