"""The report's constants and the one place where units are converted.

Inside every model the units are the report's: lb, in, s, rad (Part III,
Table III-1 header: "Dimensions in the computer program are lbs, inches,
seconds, and rad").  The printout and the result files convert at the edge,
with the very constants the 1969 program used (CTDVIN 270, 390, 480;
CTDVOU 760-800; CTBUF), so the printed digits are reproduced.
"""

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


FORCE_IN_LB = {"lb": 1.0, "kip": 1000.0, "N": 0.22480894387, "kN": 224.80894387}
"""Forces [lb] per unit of each force unit a frame may be given in."""
LENGTH_IN_IN = {"in": 1.0, "ft": 12.0, "mm": 1 / 25.4, "m": 1 / 0.0254}
"""Lengths [in] per unit of each length unit a frame may be given in."""


def force_length_scales(units: str) -> tuple[float, float]:
    """(lb per force unit, in per length unit) of a ``"force-length"`` units name, e.g. "kip-in"."""
    force, sep, length = units.partition("-")
    if not sep or force not in FORCE_IN_LB or length not in LENGTH_IN_IN:
        raise ValueError(f"units = {units!r} is unknown; valid: FORCE-LENGTH with FORCE one of "
                         f"{', '.join(FORCE_IN_LB)} and LENGTH one of {', '.join(LENGTH_IN_IN)}")
    return FORCE_IN_LB[force], LENGTH_IN_IN[length]
