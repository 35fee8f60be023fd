"""What a sandbox run returns: every step's record, the contacts, the events, the summary.

`SandboxResult` holds N scenes (one, or many in a sweep), each with its record
at every integration step in the model's units (`histories`), its contacts
(who hit whom, on which faces, when, how hard) and its events.  The JSON
(`summary_dict`) and the CSV (`table`, one row per print period) convert at
the edge, and `summary_text` tells a run in a few lines: the JSON's keys carry their units (``delta_v_mph``,
``max_crush_in``), the CSV's follow the scene's units (US: in, mph, lb; SI:
m, km/h, N).  Angles are exact degrees (the scene reads them so).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from reference import units
from reference.core import num
from reference.core.formats import number
from reference.core.result import STATUS_MESSAGES, RunResult
from reference.severity.records import into_frame
from reference.severity.summary import (
    EnergyRecord,
    OccupantRecord,
    VehicleRecord,
    severity,
)
from sandbox.world.scene import FACES, Scene
from sandbox.world.space import REST_SPEED, REST_YAW_RATE


@dataclass(frozen=True)
class SceneRun:
    """One scene's run: the record at every step and what happened."""

    scene: Scene
    record: dict[str, np.ndarray]
    """By name, at every step from t = 0, model units: "t", "<vehicle>.x" ... (`channels`)."""
    contacts: tuple[dict, ...]
    """Each contact: bodies, faces, times, crush (dynamic and residual), peak force, and
    "history" (`runner.HISTORY`: each step it lasted) -- `runner._contact_summary`."""
    events: tuple[tuple[float, str, tuple[str, ...]], ...]
    """(time [s], code, bodies) in time order."""
    wall_contacts: tuple[dict, ...]
    status: int
    print_every: int
    damage: tuple[dict, ...] = ()
    """Per vehicle, each face's crush by strips at the end (`space.FaceDamage`), by face name."""
    collisions: tuple[dict, ...] = ()
    """Every collision (`runner._pulses`): bodies, faces, start, largest crush and end, each
    vehicle's delta-V and PDOF, the peak force, in time order."""


VEHICLE_CHANNELS = ("x", "y", "heading", "vx", "vy", "yaw_rate", "ax", "ay", "yaw_accel", "collision_fx",
                    "collision_fy", "collision_mz", "tire_fx", "tire_fy", "tire_mz")
"""Per vehicle, ground frame: position [in], heading [rad], velocity [in/s], yaw rate
[rad/s], acceleration [in/s^2] and yaw acceleration [rad/s^2] (the step's force over the
mass), the collision force [lb] and moment [lb-in] on it, the tires'."""
OCCUPANT_CHANNELS = ("x", "y", "vx", "vy", "ax", "ay", "dx", "dy", "restraint_x", "restraint_y")
"""Per occupant: ground position, velocity and acceleration (its change of velocity over the
step, wall impulses included); its displacement from its seat and the restraint's force on
it, in its vehicle's frame."""
GLOBAL_CHANNELS = ("work.crush", "work.tangential", "work.tires", "work.restraint", "kinetic_energy")
"""Energy [lb-in]: the work done on the crush, the tangential law, the tires and the
restraints so far, and the kinetic energy of every body."""


def channels(scene: Scene) -> tuple[str, ...]:
    """The record's names for a scene, in order."""
    names = ["t"]
    names += [f"{v.name}.{c}" for v in scene.vehicles for c in VEHICLE_CHANNELS]
    names += [f"{o.name}.{c}" for o in scene.occupants for c in OCCUPANT_CHANNELS]
    return tuple(names + list(GLOBAL_CHANNELS))


def _compartment(scene: Scene, vehicle: str) -> tuple[float, float] | None:
    """(front, nearer side) of the compartment of the vehicle's first occupant [in]."""
    o = next((o for o in scene.occupants if o.vehicle == vehicle), None)
    if o is None:
        return None
    rear, front, left, right = o.compartment
    return front, min(left, right)


@dataclass(frozen=True)
class SandboxResult(RunResult):
    """The outcome of N sandbox scenes (`SceneRun` each)."""

    runs: tuple[SceneRun, ...]
    method: str = "pymunk"
    cfc: int | None = None
    """The channel frequency class the severity metrics filter the accelerations with."""
    flail: str = "standard"
    """The flail space of the occupant metrics: "standard" or "compartment"."""

    kind = "sandbox scene summary"

    @property
    def status(self) -> np.ndarray:
        return np.array([r.status for r in self.runs])

    def __len__(self) -> int:
        return len(self.runs)

    def scenario(self, i: int) -> SandboxResult:
        return SandboxResult((self.runs[i],), self.method, self.cfc, self.flail)

    @classmethod
    def concatenate(cls, parts: Sequence[SandboxResult]) -> SandboxResult:
        return cls(tuple(r for p in parts for r in p.runs), parts[0].method, parts[0].cfc, parts[0].flail)

    def histories(self, i: int = 0) -> dict[str, np.ndarray]:
        return self.runs[i].record

    def state_names(self) -> tuple[str, ...]:
        scene = self.runs[0].scene
        return tuple([f"{v.name}.{c}" for v in scene.vehicles for c in ("x", "y", "heading", "vx", "vy", "yaw_rate")]
                     + [f"{o.name}.{c}" for o in scene.occupants for c in ("x", "y", "vx", "vy")])

    def filtered(self, i: int, a: np.ndarray) -> np.ndarray:
        """A channel of scene i filtered with `cfc` (as it is without a class)."""
        if self.cfc is None:
            return a
        from reference.severity.filters import cfc_filter

        return cfc_filter(a, self.runs[i].scene.dt, self.cfc)

    # -- derived quantities ----------------------------------------------------------
    def in_vehicle_frame(self, i: int, vehicle: str, what: str) -> tuple[np.ndarray, np.ndarray]:
        """A vehicle's velocity ("v"), acceleration ("a") or collision force ("collision_f")
        in its own frame, at every step."""
        r = self.runs[i].record
        return into_frame(r[f"{vehicle}.{what}x"], r[f"{vehicle}.{what}y"], r[f"{vehicle}.heading"])

    def occupant_in_vehicle_frame(self, i: int, occupant) -> tuple[np.ndarray, np.ndarray]:
        """An occupant's acceleration in its vehicle's frame, at every step."""
        r = self.runs[i].record
        return into_frame(r[f"{occupant.name}.ax"], r[f"{occupant.name}.ay"], r[f"{occupant.vehicle}.heading"])

    def severity_records(self, i: int = 0):
        """(vehicles, occupants, energy) of scene i for `reference.severity.summary`, at
        every step: each vehicle's acceleration, yaw rate and collision force in its frame, its
        collision phase (first contact to the last step a contact pushed on it: dented cars
        may stay touching, without force, to rest), the crush history
        of each of its faces; each occupant's acceleration in its vehicle's frame; the works
        the laws did (tallied from their power at every step)."""
        run = self.runs[i]
        r = run.record
        t = r["t"]
        vehicles = []
        for v in run.scene.vehicles:
            ax, ay = self.in_vehicle_frame(i, v.name, "a")
            fx, fy = self.in_vehicle_frame(i, v.name, "collision_f")
            first = self.first_collision(i, v.name)
            window = (first["start_s"], first["end_s"] if first["end_s"] is not None else float(t[-1])) \
                if first else None
            work = sum(c["crush_work_in_lb"][c["bodies"].index(v.name)] for c in run.contacts if v.name in c["bodies"])
            vehicles.append(VehicleRecord(v.name, v.mass, t, ax, ay, r[f"{v.name}.yaw_rate"], fx, fy, window,
                                          (), *self.in_vehicle_frame(i, v.name, "v"),
                                          _compartment(run.scene, v.name), crush_work=work))
        names = [v.name for v in run.scene.vehicles]
        occupants = [OccupantRecord(o.name, t, *self.occupant_in_vehicle_frame(i, o), names.index(o.vehicle),
                                    *into_frame(r[f"{o.name}.vx"], r[f"{o.name}.vy"], r[f"{o.vehicle}.heading"]))
                     for o in run.scene.occupants]
        energy = EnergyRecord(float(r["kinetic_energy"][0]), float(r["kinetic_energy"][-1]),
                              *(float(r[f"work.{law}"][-1]) for law in ("crush", "tangential", "tires", "restraint")))
        return vehicles, occupants, energy

    def first_collision(self, i: int, vehicle: str) -> dict | None:
        """Vehicle's first collision in scene i (`SceneRun.collisions`), or None."""
        return next((c for c in self.runs[i].collisions if vehicle in c["bodies"]), None)

    def severity(self, i: int = 0) -> dict:
        """The JSON's ``severity`` of scene i (`reference.severity.summary`): each vehicle's
        metrics over its first collision, and every collision."""
        table = severity(*self.severity_records(i), cfc=self.cfc, flail=self.flail)
        table["collisions"] = [{key: c[key] for key in ("bodies", "faces", "kind", "start_s", "end_s", "delta_v_mph",
                                                          "pdof_deg", "peak_force_lb")} for c in self.runs[i].collisions]
        return table

    def vehicle_summary(self, i: int, k: int, severity: dict | None = None) -> dict:
        run = self.runs[i]
        v = run.scene.vehicles[k]
        r = run.record
        damage = {face: face_damage(run.damage[k][face], v.faces[face], face) for face in FACES}
        severity = (severity or self.severity(i))["vehicles"][v.name]
        no_collision = {"longitudinal": 0.0, "lateral": 0.0, "magnitude": 0.0}
        first = self.first_collision(i, v.name)
        return {
            "delta_v_mph": severity["delta_v_mph"] or no_collision,
            "peak_decel_g": severity["peak_accel_g"] or 0.0,
            **{key: {face: d[key] for face, d in damage.items()} for key in DAMAGE_KEYS},
            "rest_position_in": [float(r[f"{v.name}.x"][-1]), float(r[f"{v.name}.y"][-1])],
            "rest_heading_deg": float(np.degrees(r[f"{v.name}.heading"][-1])),
            "at_rest": bool(math.hypot(r[f"{v.name}.vx"][-1], r[f"{v.name}.vy"][-1]) < REST_SPEED
                            and abs(r[f"{v.name}.yaw_rate"][-1]) < REST_YAW_RATE),
            "collision_start_s": first["start_s"] if first else None,
            "collision_end_s": first["end_s"] if first else None,
        }

    def occupant_summary(self, i: int, k: int) -> dict:
        run = self.runs[i]
        o = run.scene.occupants[k]
        r = run.record
        ax, ay = self.occupant_in_vehicle_frame(i, o)
        lateral = np.abs(ay)
        grid = lateral[::run.print_every]
        peaks = np.flatnonzero((grid[1:-1] >= grid[:-2]) & (grid[1:-1] > grid[2:])) + 1
        first = float(grid[peaks[0]]) if len(peaks) else float(grid.max(initial=0.0))
        return {
            "vehicle": o.vehicle,
            "first_peak_lateral_g": float(units.g_from_in_s2(first)),
            "peak_lateral_g": float(units.g_from_in_s2(lateral.max())),
            "peak_g": float(units.g_from_in_s2(np.hypot(ax, ay).max())),
            "max_excursion_in": float(np.hypot(r[f"{o.name}.dx"], r[f"{o.name}.dy"]).max()),
        }

    def warnings(self, i: int = 0, severity: dict | None = None) -> list[str]:
        """What scene i's numbers should not be trusted for, one line each (`warnings`, every
        face that bottomed out, every occupant still ringing on its restraint)."""
        severity = severity or self.severity(i)
        return warnings(severity) + [
            f"{vehicle} {face} bottomed out at {t:.4f} s: past its crushable depth the structure is rigid "
            "and stops what hits it within a step; the accelerations then are not the structure's"
            for t, code, (vehicle, *faces) in self.runs[i].events if code == "bottomed out" for face in faces
        ] + self._ringing(i, severity)

    def _ringing(self, i: int, severity: dict) -> list[str]:
        """An occupant whose acceleration still exceeds `RINGING_G` more than `RINGING_AFTER_S`
        after its vehicle's first impact ended: an undamped restraint (the report's law,
        damping = 0) springs back and forth, and its peaks may be that, not the crash's."""
        run = self.runs[i]
        t = run.record["t"]
        out = []
        for o in run.scene.occupants:
            ends = [c["end_s"] for c in severity["collisions"]
                    if o.vehicle in c["bodies"] and c["kind"] == "impact" and c["end_s"] is not None]
            if not ends:
                continue
            late = t > min(ends) + RINGING_AFTER_S
            g = units.g_from_in_s2(np.hypot(*self.occupant_in_vehicle_frame(i, o)))
            if late.any() and g[late].max() > RINGING_G:
                k = int(np.flatnonzero(late)[np.argmax(g[late])])
                out.append(f"occupant {o.name!r} is at {g[k]:.1f} g at {t[k]:.3f} s, {t[k] - min(ends):.2f} s after "
                           f"its vehicle's impact ended: its restraint (damping = {num(o.restraint_damping)} lb-s/in) "
                           "rings, and its peaks may be that, not the crash's; give restraint.damping")
        return out

    def summary_dict(self, i: int = 0, system: str | None = None) -> dict:
        """Scene i's JSON summary, in the units of `system` (default the scene's: an SI
        scene's keys read ``delta_v_km_h``, ``max_crush_m``, ``peak_force_n``,
        ``crush_energy_j``; `reference.units.in_system`)."""
        run = self.runs[i]
        scene = run.scene
        severity = self.severity(i)
        return units.in_system({
            "title": scene.title,
            "method": self.method,
            "status": run.status,
            "message": STATUS_MESSAGES[run.status],
            "end_s": float(run.record["t"][-1]),
            "vehicles": {v.name: self.vehicle_summary(i, k, severity) for k, v in enumerate(scene.vehicles)},
            "occupants": {o.name: self.occupant_summary(i, k) for k, o in enumerate(scene.occupants)},
            "contacts": [{key: c[key] for key in ("bodies", "faces", "start_s", "max_crush_s", "max_crush_in",
                                                   "dynamic_crush_in", "residual_crush_in", "peak_force_lb", "end_s",
                                                   "bottomed_out")} for c in run.contacts],
            "events": [{"time_s": t, "code": code, "bodies": list(bodies)} for t, code, bodies in run.events],
            "wall_contacts": list(run.wall_contacts),
            "severity": severity,
            "warnings": self.warnings(i, severity),
            "units": system or scene.units,
            "scene": scene.as_read,
        }, system or scene.units)

    # -- the CSV ----------------------------------------------------------------------
    def table(self, i: int = 0) -> dict[str, np.ndarray]:
        """One row per print period: time_s, then for every body its ground position and
        heading, its velocity and acceleration in its vehicle's frame, and each contact's
        crush force, tangential force and crush -- in the scene's units.  A run that ends
        between print periods (every vehicle at rest) ends with a row of its last step."""
        run = self.runs[i]
        scene, r = run.scene, run.record
        last = len(r["t"]) - 1
        rows = np.arange(0, last + 1, run.print_every)
        if rows[-1] != last:
            rows = np.append(rows, last)
        (length, length_unit), (speed, speed_unit), (force, force_unit) = (
            (1.0 / units.scene_factor(q, scene.units), units.scene_unit(q, scene.units).replace("/", "_"))
            for q in ("length", "speed", "force"))
        g = units.g_from_in_s2(1.0)
        out = {"time_s": r["t"][rows]}
        for v in scene.vehicles:
            n = v.name
            vx, vy = self.in_vehicle_frame(i, n, "v")
            ax, ay = (self.filtered(i, a) for a in self.in_vehicle_frame(i, n, "a"))
            out.update({f"{n}_x_{length_unit}": r[f"{n}.x"][rows] * length,
                        f"{n}_y_{length_unit}": r[f"{n}.y"][rows] * length,
                        f"{n}_heading_deg": np.degrees(r[f"{n}.heading"][rows]),
                        f"{n}_vx_{speed_unit}": vx[rows] * speed, f"{n}_vy_{speed_unit}": vy[rows] * speed,
                        f"{n}_yaw_rate_deg_s": np.degrees(r[f"{n}.yaw_rate"][rows]),
                        f"{n}_ax_g": ax[rows] * g, f"{n}_ay_g": ay[rows] * g})
        for o in scene.occupants:
            n = o.name
            vx, vy = into_frame(r[f"{n}.vx"], r[f"{n}.vy"], r[f"{o.vehicle}.heading"])
            ax, ay = (self.filtered(i, a) for a in self.occupant_in_vehicle_frame(i, o))
            out.update({f"{n}_x_{length_unit}": r[f"{n}.x"][rows] * length,
                        f"{n}_y_{length_unit}": r[f"{n}.y"][rows] * length,
                        f"{n}_heading_deg": np.degrees(r[f"{o.vehicle}.heading"][rows]),
                        f"{n}_vx_{speed_unit}": vx[rows] * speed, f"{n}_vy_{speed_unit}": vy[rows] * speed,
                        f"{n}_ax_g": ax[rows] * g, f"{n}_ay_g": ay[rows] * g,
                        f"{n}_dx_{length_unit}": r[f"{n}.dx"][rows] * length,
                        f"{n}_dy_{length_unit}": r[f"{n}.dy"][rows] * length})
        steps = len(r["t"])
        for k, c in enumerate(run.contacts, start=1):
            h = c["history"]
            for name, scale, unit in (("force", force, force_unit), ("tangential", force, force_unit),
                                      ("crush", length, length_unit)):
                full = np.zeros(steps)
                full[h["step"]] = h[name]
                out[f"contact_{k}_{name}_{unit}"] = full[rows] * scale
        return out


DAMAGE_KEYS = ("max_crush_in", "residual_crush_in", "crush_profile_in", "damage_width_in", "damage_offset_in")
"""A vehicle's damage in the JSON, each by face."""
C1_FIRST = {"front": True, "right": False, "rear": False, "left": True}
"""Whether a face's C1 is at its start in the box's order (front: from the left end; right:
from the front end; rear: from the right end; left: from the rear end): as NASS and CISS
measure (the protocol as the EU's DaCoTA manual states it), C1..C6 run from the vehicle's
left to its right across the front and the rear, from rear to front along the sides."""
ENERGY_WARNING = 0.02
"""An energy audit whose residual exceeds this share of the initial kinetic energy is
reported in the run's warnings."""
RINGING_G, RINGING_AFTER_S = 5.0, 0.3
"""An occupant above 5 g more than 0.3 s after its vehicle's first impact ended is reported
as ringing on its restraint (an impact's pulse lasts about 0.1 s)."""


def face_damage(damage, face, name: str) -> dict:
    """One face's damage at the end of a run: its dynamic (largest) and residual crush [in],
    the residual crush profile C1..C6 at six equally spaced points across the damaged width
    (between the strips' centres, the strips at its ends holding to its ends),
    that width and the damage's centre from the face's centre (towards C6) [in].  The
    residual of a Campbell face is CRASH3's C, its total deformation less A/B (what stays
    of it when the energy A^2/2B of no permanent crush is given up)."""
    residual = face.residual(damage.residual)
    out = {"max_crush_in": float(damage.dynamic.max()), "residual_crush_in": float(residual.max()),
           "crush_profile_in": None, "damage_width_in": 0.0, "damage_offset_in": None}
    if damage.extent is None:
        return out
    lo, hi = damage.extent
    centres = damage.centres
    inside = (centres > lo) & (centres < hi)
    edge = 1e-9 * damage.length  # the strips at the ends of the damage, not their neighbours
    ends = residual[damage.strip_of([lo + edge, hi - edge])]
    profile = np.interp(np.linspace(lo, hi, 6), np.concatenate([[lo], centres[inside], [hi]]),
                        np.concatenate([ends[:1], residual[inside], ends[1:]]))
    offset = 0.5 * (lo + hi) - 0.5 * damage.length
    first = C1_FIRST[name]
    out.update(crush_profile_in=[float(c) for c in (profile if first else profile[::-1])],
               damage_width_in=float(hi - lo), damage_offset_in=float(offset if first else -offset))
    return out


def warnings(severity: dict) -> list[str]:
    """What a run's numbers should not be trusted for, one line each: an energy audit that
    does not close, a contact law that gave the bodies energy."""
    out = []
    audit = severity["energy_audit"]
    residual = audit.get("residual_fraction")
    if residual is not None and abs(residual) > ENERGY_WARNING:
        out.append(f"energy audit: {residual:+.1%} of the initial kinetic energy is not accounted for by the laws "
                   f"(more than {ENERGY_WARNING:.0%}): an occupant's impacts on physical compartment walls, or a step "
                   "too coarse for the scene")
    initial = audit["initial_kinetic_ft_lb"]
    for law in ("crush", "tangential", "tires"):
        done = audit[f"{law}_ft_lb"]
        if initial > 0.0 and done < -ENERGY_WARNING * initial:
            out.append(f"energy audit: the {law} law gave the bodies {-done:.0f} ft-lb ({-done / initial:.1%} of "
                       "the initial kinetic energy)")
    return out


def summary_text(result: SandboxResult, i: int = 0) -> str:
    """A scene's run in a few lines, in the scene's units: each vehicle, occupant and
    contact, and the events."""
    s = result.summary_dict(i)
    first = next(iter(s["vehicles"].values()))
    dv_unit, length = units.pick(first, "delta_v")[1], units.pick(first, "rest_position")[1]
    lines = [f"{s['title'] or 'scene'}: {s['message']} (t = {s['end_s']:.3f} s)", "",
             f"{'vehicle':>12} {'delta-V ' + dv_unit:>12} {'long.':>8} {'lat.':>8} {'peak g':>8} "
             f"{'max crush ' + length + ' (face)':>22} {'rest at':>18}"]
    digits = 2 if length == "in" else 3
    for name, v in s["vehicles"].items():
        dv = units.pick(v, "delta_v")[0]
        crush = max(units.pick(v, "max_crush")[0].items(), key=lambda kv: kv[1])
        rest = "at rest" if v["at_rest"] else "moving"
        x, y = units.pick(v, "rest_position")[0]
        lines.append(f"{name:>12} {number(dv['magnitude'], '>12.2f')} {number(dv['longitudinal'], '>8.2f')} "
                     f"{number(dv['lateral'], '>8.2f')} {number(v['peak_decel_g'], '>8.2f')} "
                     f"{number(crush[1], f'>14.{digits}f')} ({crush[0]:>5}) "
                     f"{rest:>7} ({number(x, f'.{digits - 2}f')}, {number(y, f'.{digits - 2}f')})")
    if s["occupants"]:
        lines += ["", f"{'occupant':>12} {'first lat. g':>13} {'peak lat. g':>12} {'peak g':>8} "
                      f"{'excursion ' + length:>13}"]
        for name, o in s["occupants"].items():
            lines.append(f"{name:>12} {o['first_peak_lateral_g']:>13.2f} {o['peak_lateral_g']:>12.2f} "
                         f"{o['peak_g']:>8.2f} {units.pick(o, 'max_excursion')[0]:>13.{digits}f}")
    if s["contacts"]:
        force = units.pick(s["contacts"][0], "peak_force")[1]
        lines += ["", f"{'contact':>8} {'bodies':>28} {'faces':>14} {'start s':>8} {'max crush ' + length:>13} "
                      f"{'at s':>7} {'peak force ' + force:>14} {'end s':>7}"]
        for k, c in enumerate(s["contacts"], start=1):
            end = f"{c['end_s']:.3f}" if c["end_s"] is not None else "-"
            faces = "/".join(f or "-" for f in c["faces"])
            lines.append(f"{k:>8} {' / '.join(c['bodies']):>28} {faces:>14} {c['start_s']:>8.3f} "
                         f"{units.pick(c, 'max_crush')[0]:>13.{digits}f} {c['max_crush_s']:>7.3f} "
                         f"{units.pick(c, 'peak_force')[0]:>14.0f} {end:>7}")
    lines += ["", "events: " + ", ".join(f"{e['code']} {'/'.join(e['bodies'])} {e['time_s']:.3f}"
                                        for e in s["events"]) if s["events"] else "events: none"]
    return "\n".join(lines) + "\n"
