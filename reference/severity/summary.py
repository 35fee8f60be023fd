"""The severity table of a run: every metric of `reference.severity` for every vehicle and occupant.

A program hands its run over as records at the integration step
(`VehicleRecord`, `OccupantRecord`, `EnergyRecord`, model units) and gets
the JSON's ``severity``: per vehicle delta-V (mph and km/h), yaw-rate
change, PDOF, crush energy and EES, the collision pulse, OIV/ORA, THIV/PHD
and ASI; per occupant the peak resultant and the 3 ms clip; the energy
audit; the channel class.  A metric the record does not define is None with
its reason beside it (``<key>_note``).

References
----------
.. [1] Cornell Aeronautical Laboratory, "Basic Research in Automobile
   Crashworthiness -- Analytical Studies", CAL YB-2684-V-5, 1969.
.. [2] The works cited in `reference.severity`.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from reference import units
from reference.core.formats import number
from reference.severity.filters import cfc_filter
from reference.severity.occupant import (
    FLAIL_FORWARD,
    FLAIL_LATERAL,
    OIV_LIMIT_M_S,
    OIV_PREFERRED_M_S,
    ORA_LIMIT_G,
    ORA_PREFERRED_G,
    asi,
    clip_3ms,
    flail_space,
    thiv,
)
from reference.severity.pulse import (
    crush_energy,
    delta_v,
    ees,
    energy_audit,
    pdof,
    pulse_shape,
)
from reference.severity.records import MetricUndefined


@dataclass(frozen=True)
class VehicleRecord:
    """One vehicle's run at every integration step, in its own frame (x forward, y right)."""

    name: str
    mass: float
    """[lb-s^2/in]"""
    t: np.ndarray
    """Sample times, uniform step [s]."""
    ax: np.ndarray
    """Acceleration of the CG, every force included [in/s^2]."""
    ay: np.ndarray
    yaw_rate: np.ndarray
    """[rad/s]"""
    collision_fx: np.ndarray
    """The collision forces alone on the vehicle [lb]."""
    collision_fy: np.ndarray
    window: tuple[float, float] | None
    """The collision phase [s]: first contact to separation (or the end of the record);
    None if the vehicle never touched anything."""
    crush: Sequence[tuple[np.ndarray, np.ndarray]] = ()
    """(force [lb], crush [in]) histories of its faces' crush, one per contact."""
    vx: np.ndarray | None = None
    """Velocity of the CG in its own frame [in/s] (for the channels of a data set)."""
    vy: np.ndarray | None = None
    compartment: tuple[float, float] | None = None
    """Forward and lateral distance [in] from its (first) occupant to the compartment's walls
    (front, the nearer side), for the flail-space model's option."""
    crush_work: float | None = None
    """The energy its structure took up [in-lb], where the program tallies it itself (the
    sandbox, strip by strip); None: the integral of `crush`'s force over its crush."""


@dataclass(frozen=True)
class OccupantRecord:
    """One occupant's acceleration at every integration step, in its vehicle's frame."""

    name: str
    t: np.ndarray
    ax: np.ndarray
    """[in/s^2]"""
    ay: np.ndarray
    vehicle: int = 0
    """Its vehicle's place among the run's vehicles, from 0."""
    vx: np.ndarray | None = None
    """Its velocity over the ground in its vehicle's frame [in/s]."""
    vy: np.ndarray | None = None


@dataclass(frozen=True)
class EnergyRecord:
    """Kinetic energy at the start and end and the work each law took out [in-lb]."""

    initial: float
    final: float
    crush: float
    tangential: float
    tires: float
    restraint: float


@dataclass
class _Out:
    """A table being filled: a metric's value, or None and its reason."""

    data: dict = field(default_factory=dict)

    def put(self, key: str, compute: Callable[[], object]) -> None:
        try:
            self.data[key] = compute()
        except MetricUndefined as exc:
            self.data[key] = None
            self.data[f"{key}_note"] = str(exc)


def _components(x: float, y: float, to: Callable[[float], float]) -> dict:
    return {"longitudinal": float(to(x)), "lateral": float(to(y)), "magnitude": float(to(math.hypot(x, y)))}


def cfc_filtered(t: np.ndarray, a: np.ndarray, cfc: int | None) -> np.ndarray:
    """Record `a` on the uniform times `t` through the CFC `cfc` filter; as it is where None."""
    if cfc is None:
        return a
    return cfc_filter(a, float(t[1] - t[0]), cfc)


def _collision(v: VehicleRecord) -> tuple[float, float]:
    if v.window is None:
        raise MetricUndefined(f"{v.name} touched nothing: no collision phase")
    return v.window


def vehicle_severity(v: VehicleRecord, cfc: int | None = None, flail: str = "standard") -> dict:
    """The severity of one vehicle (`severity`'s ``vehicles`` entry); `flail` "standard"
    (0.6 m forward, 0.3 m lateral) or "compartment" (its occupant's compartment)."""
    out = _Out()
    out.data["flail_space"] = flail
    if flail == "compartment" and v.compartment is None:
        out.data["flail_space"] = "standard"
        out.data["flail_space_note"] = f"{v.name} carries no occupant: its flail space is the standard one"
    distances = v.compartment if out.data["flail_space"] == "compartment" else (FLAIL_FORWARD, FLAIL_LATERAL)
    cx, cy = (cfc_filtered(v.t, f / v.mass, cfc) for f in (v.collision_fx, v.collision_fy))
    ax, ay = (cfc_filtered(v.t, a, cfc) for a in (v.ax, v.ay))

    @functools.cache
    def dv():
        start, end = _collision(v)
        return delta_v(v.t, cx, cy, start, end)

    @functools.cache
    def principal():
        change = dv()
        if change.magnitude == 0.0:
            raise MetricUndefined(f"{v.name}'s collision impulse is zero: no direction of force")
        return pdof(change.longitudinal, change.lateral)

    @functools.cache
    def shape():
        start, end = _collision(v)
        return pulse_shape(v.t, np.hypot(cx, cy), start, end)

    @functools.cache
    def flail_model():
        return flail_space(v.t, ax, ay, *distances)

    @functools.cache
    def head():
        return thiv(v.t, ax, ay, v.yaw_rate, 0.0, *distances)

    def yaw_change():
        start, end = _collision(v)
        return float(np.degrees(np.interp(end, v.t, v.yaw_rate) - np.interp(start, v.t, v.yaw_rate)))

    out.put("delta_v_mph", lambda: _components(*dv()[:2], units.mph_from_in_s))
    out.put("delta_v_km_h", lambda: _components(*dv()[:2], units.km_h_from_in_s))
    out.put("yaw_rate_change_deg_s", yaw_change)
    out.put("pdof_deg", lambda: principal().angle)
    out.put("pdof_clock", lambda: principal().clock)
    energy = v.crush_work if v.crush_work is not None else sum(crush_energy(force, crush) for force, crush in v.crush)
    out.data["crush_energy_ft_lb"] = float(units.ft_lb_from_in_lb(energy))
    out.data["ees_mph"] = float(units.mph_from_in_s(ees(energy, v.mass)))
    out.put("peak_accel_g", lambda: float(units.g_from_in_s2(shape().peak)))
    out.put("mean_accel_g", lambda: float(units.g_from_in_s2(shape().mean)))
    out.put("pulse_duration_s", lambda: shape().duration)
    out.put("peak_accel_time_s", lambda: shape().time_of_peak)
    out.put("oiv_m_s", lambda: {"longitudinal": float(units.m_s_from_in_s(flail_model().oiv_x)),
                                "lateral": float(units.m_s_from_in_s(flail_model().oiv_y))})
    out.put("ora_g", lambda: {"longitudinal": float(units.g_standard_from_in_s2(flail_model().ora_x)),
                              "lateral": float(units.g_standard_from_in_s2(flail_model().ora_y))})
    out.put("occupant_impact_time_s", lambda: flail_model().impact_time)
    out.data["nchrp_350_limits"] = {"oiv_m_s": {"preferred": OIV_PREFERRED_M_S, "maximum": OIV_LIMIT_M_S},
                                    "ora_g": {"preferred": ORA_PREFERRED_G, "maximum": ORA_LIMIT_G}}
    out.put("thiv_km_h", lambda: float(units.km_h_from_in_s(head().thiv)))
    out.put("phd_g", lambda: float(units.g_standard_from_in_s2(head().phd)))
    out.put("asi", lambda: asi(v.t, ax, ay).asi)
    return out.data


def occupant_severity(o: OccupantRecord, cfc: int | None = None) -> dict:
    """The severity of one occupant (`severity`'s ``occupants`` entry)."""
    out = _Out()
    resultant = np.hypot(cfc_filtered(o.t, o.ax, cfc), cfc_filtered(o.t, o.ay, cfc))
    peak = int(np.argmax(resultant))
    out.data["peak_resultant_g"] = float(units.g_from_in_s2(resultant[peak]))
    out.data["peak_resultant_time_s"] = float(o.t[peak])

    @functools.cache
    def clip():
        return clip_3ms(o.t, resultant)

    out.put("clip_3ms_g", lambda: {"continuous": float(units.g_from_in_s2(clip().continuous)),
                                   "cumulative": float(units.g_from_in_s2(clip().cumulative))})
    out.put("clip_3ms_time_s", lambda: {"continuous_start": clip().continuous_start,
                                        "cumulative_end": clip().cumulative_end})
    return out.data


def energy_table(e: EnergyRecord) -> dict:
    """The energy audit, in ft-lb, and its residual as a fraction of the initial energy."""
    out = _Out()
    ft_lb = units.ft_lb_from_in_lb
    out.data.update({"initial_kinetic_ft_lb": float(ft_lb(e.initial)), "final_kinetic_ft_lb": float(ft_lb(e.final)),
                     "crush_ft_lb": float(ft_lb(e.crush)), "tangential_ft_lb": float(ft_lb(e.tangential)),
                     "tires_ft_lb": float(ft_lb(e.tires)), "restraint_ft_lb": float(ft_lb(e.restraint))})
    out.put("residual_fraction", lambda: energy_audit(e.initial, e.final, crush=e.crush, tangential=e.tangential,
                                                      tires=e.tires, restraint=e.restraint).fraction)
    return out.data


def severity(vehicles: Sequence[VehicleRecord], occupants: Sequence[OccupantRecord], energy: EnergyRecord, *,
             cfc: int | None = None, flail: str = "standard") -> dict:
    """The JSON's ``severity`` of a run.

    Parameters
    ----------
    vehicles, occupants, energy
        The run's records at the integration step.
    cfc : int, optional
        Filter every acceleration channel with this class (60, 180, 600, 1000) first.
    flail : str, optional
        The flail space of OIV, ORA and THIV: "standard" (0.6 m forward, 0.3 m to either
        side; NCHRP 350, EN 1317) or "compartment" (each vehicle's occupant's compartment:
        its front wall, its nearer side wall).
    """
    table = {v.name: vehicle_severity(v, cfc, flail) for v in vehicles}
    total = sum(t["crush_energy_ft_lb"] for t in table.values())
    for t in table.values():
        t["crush_energy_share"] = t["crush_energy_ft_lb"] / total if total > 0 else None
        if total <= 0:
            t["crush_energy_share_note"] = "no crush energy in the run"
    return {"vehicles": table,
            "occupants": {o.name: occupant_severity(o, cfc) for o in occupants},
            "energy_audit": energy_table(energy), "cfc": cfc}


def _cell(value, width: int = 9, fmt: str = ".2f") -> str:
    return f"{'-':>{width}}" if value is None else number(value, f">{width}{fmt}")


def severity_text(table: dict) -> str:
    """The severity table as text, in the units its keys carry (`reference.units.pick`):
    vehicles, occupants, the energy audit ('-': undefined, the reason in the JSON's
    ``<key>_note``)."""
    cfc = table["cfc"]
    first = next(iter(table["vehicles"].values()), {})
    dv_unit = units.pick(first, "delta_v")[1] if first else "mph"
    energy = units.pick(first, "crush_energy")[1] if first else "ft-lb"
    lines = ["", f"SEVERITY (accelerations {'CFC ' + str(cfc) if cfc else 'unfiltered'}; NCHRP 350 limits: "
                 f"OIV {OIV_PREFERRED_M_S:g}/{OIV_LIMIT_M_S:g} m/s, ORA {ORA_PREFERRED_G:g}/{ORA_LIMIT_G:g} g)",
             f"{'vehicle':>10} {'dV ' + dv_unit:>8} {'long':>7} {'lat':>7} {'PDOF':>6} {'clock':>5} "
             f"{'EES ' + dv_unit:>8} {'crush ' + energy:>11} {'peak g':>7} {'mean g':>7} {'pulse s':>7} "
             f"{'OIV x,y m/s':>12} {'ORA x,y g':>11} {'THIV km/h':>9} {'PHD g':>6} {'ASI':>5}"]
    for name, v in table["vehicles"].items():
        dv = units.pick(v, "delta_v")[0] or {"magnitude": None, "longitudinal": None, "lateral": None}
        oiv = v["oiv_m_s"] or {"longitudinal": None, "lateral": None}
        ora = v["ora_g"] or {"longitudinal": None, "lateral": None}
        lines.append(
            f"{name:>10} {_cell(dv['magnitude'], 8)} {_cell(dv['longitudinal'], 7)} {_cell(dv['lateral'], 7)} "
            f"{_cell(v['pdof_deg'], 6, '.0f')} {_cell(v['pdof_clock'], 5, 'd')} {_cell(units.pick(v, 'ees')[0], 8)} "
            f"{_cell(units.pick(v, 'crush_energy')[0], 11, '.0f')} {_cell(v['peak_accel_g'], 7)} "
            f"{_cell(v['mean_accel_g'], 7)} "
            f"{_cell(v['pulse_duration_s'], 7, '.3f')} {_cell(oiv['longitudinal'], 5)},{_cell(oiv['lateral'], 5)} "
            f"{_cell(ora['longitudinal'], 5)},{_cell(ora['lateral'], 5)} {_cell(v['thiv_km_h'], 9, '.1f')} "
            f"{_cell(v['phd_g'], 6)} {_cell(v['asi'], 5)}")
    if table["occupants"]:
        lines.append(f"{'occupant':>10} {'peak g':>8} {'at s':>7} {'3 ms clip g (continuous, cumulative)':>38}")
        for name, o in table["occupants"].items():
            clip = o["clip_3ms_g"] or {"continuous": None, "cumulative": None}
            lines.append(f"{name:>10} {_cell(o['peak_resultant_g'], 8)} {_cell(o['peak_resultant_time_s'], 7, '.4f')} "
                         f"{_cell(clip['continuous'], 18)} {_cell(clip['cumulative'], 19)}"
                         + ("" if o["clip_3ms_g"] else f"  ({o['clip_3ms_g_note']})"))
    e = table["energy_audit"]
    energy = units.pick(e, "initial_kinetic")[1]
    parts = [units.pick(e, k)[0] for k in ("initial_kinetic", "final_kinetic", "crush", "tangential", "tires",
                                           "restraint")]
    lines.append(f"energy [{energy}]: initial {{:.0f}} = final {{:.0f}} + crush {{:.0f}} + tangential {{:.0f}} + "
                 "tires {:.0f} + restraint {:.0f} + residual ({})".format(
                     *parts, "-" if e["residual_fraction"] is None else f"{e['residual_fraction']:+.3%} of the initial"))
    return "\n".join(lines) + "\n"
