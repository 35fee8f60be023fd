"""Sweeps of sandbox scenes: any number of a scene varied by its dotted path.

A key names where a number sits in the scene file: ``vehicle.striking.speed``,
``vehicle.struck.crush.right.stiffness``, ``vehicle.car.tires.mu``,
``vehicle.car.position.x``, ``occupant.driver.restraint.stiffness``,
``barrier.1.radius`` (barriers by their place in the file, from 1),
``run.dt``, ``contact.friction``.  Values are in the scene's units.  Every
run's scene is validated as a file is (an overlap at t = 0 that a sampled
position makes is an invalid run, with the reason), then run in Pymunk; its
outputs are the JSON summary's numbers, flattened (`SceneStudy.keys`).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numpy as np

from reference import units
from reference.core import InputError, num
from sandbox.world.runner import run_scene, step_count
from sandbox.world.scene import Scene

LISTS = {"vehicle": "name", "occupant": "name", "barrier": None}
"""The scene's arrays of tables: their items are named by "name" (default "occupant" for
an occupant) or, for barriers, numbered from 1."""
POINT = {"x": 0, "y": 1}
ENTRIES = ("vehicle", "occupant", "barrier", "run", "contact")


def _path(scene: Scene, key: str) -> tuple:
    """The path into the scene's data of a dotted key, checked against the scene's names."""
    parts = [p.strip() for p in key.split(".")]
    if len(parts) < 2 or not all(parts) or parts[0] not in ENTRIES:
        raise InputError(f"scene key {key!r}: expected a dotted path from one of {', '.join(ENTRIES)}, "
                         "e.g. vehicle.striking.speed or occupant.driver.restraint.stiffness")
    head, rest = parts[0], parts[1:]
    if head not in LISTS:
        return (head, *rest)
    items = scene.as_read.get(head, [])
    if LISTS[head] is None:
        if not rest[0].isdigit() or not 1 <= int(rest[0]) <= len(items):
            raise InputError(f"scene key {key!r}: {head} {rest[0]!r} is not one of the scene's "
                             f"{len(items)} barriers; valid: 1 to {len(items)}")
        index = int(rest[0]) - 1
    else:
        names = [item.get("name", "occupant") for item in items]
        if rest[0] not in names:
            raise InputError(f"scene key {key!r}: the scene has no {head} {rest[0]!r}; valid: {', '.join(names)}")
        index = names.index(rest[0])
    if len(rest) < 2:
        raise InputError(f"scene key {key!r}: name a number of {head} {rest[0]!r}, e.g. {head}.{rest[0]}.weight")
    return (head, index, *rest[1:])


def _set(data: dict, path: tuple, value: float) -> None:
    """Put `value` at `path` in parsed scene data (tables made where missing)."""
    node = data
    for part in path[:-1]:
        if isinstance(node, list):
            node = node[part]
            continue
        if isinstance(node.get(part), list) and part not in LISTS:  # a point: position.x
            continue
        node = node.setdefault(part, {})
    last = path[-1]
    if isinstance(node, dict) and last in POINT and path[-2] in node and isinstance(node[path[-2]], list):
        node[path[-2]][POINT[last]] = value
    else:
        node[last] = value


@dataclass(frozen=True)
class SceneStudy:
    """A base scene whose numbers vary by dotted key (`sandbox.study.sweep.Study`)."""

    base: Scene
    serial = True

    @property
    def title(self) -> str:
        return self.base.title or self.base.source

    @property
    def steps(self) -> int:
        return step_count(self.base)

    @property
    def keys(self) -> tuple[str, ...]:
        """The outputs: per vehicle ``<name>.delta_v_mph`` (magnitude), ``.delta_v_long_mph``,
        ``.delta_v_lat_mph``, ``.peak_decel_g``, ``.max_crush_in`` (its most crushed face),
        ``.rest_x_in``, ``.rest_y_in``, ``.rest_heading_deg``; per occupant
        ``<name>.first_peak_lateral_g``, ``.peak_lateral_g``, ``.peak_g``,
        ``.max_excursion_in``; then ``contacts``, ``peak_force_lb``, ``end_s``, ``at_rest`` -- in
        an SI scene's units, spelled as its JSON (``.delta_v_km_h``, ``.max_crush_m``,
        ``peak_force_n``)."""
        out = []
        for v in self.base.vehicles:
            out += [f"{v.name}.{k}" for k in ("delta_v_mph", "delta_v_long_mph", "delta_v_lat_mph", "peak_decel_g",
                                              "max_crush_in", "rest_x_in", "rest_y_in", "rest_heading_deg")]
        for o in self.base.occupants:
            out += [f"{o.name}.{k}" for k in ("first_peak_lateral_g", "peak_lateral_g", "peak_g", "max_excursion_in")]
        return tuple(units.output_key(k, self.base.units)[0]
                     for k in (*out, "contacts", "peak_force_lb", "end_s", "at_rest"))

    def resolve(self, key: str) -> str:
        _path(self.base, key)
        return key.strip()

    def scene(self, values: dict[str, float]) -> Scene:
        """The base scene with `values` (key -> number) put in, validated."""
        data = copy.deepcopy(self.base.as_read)
        for key, value in values.items():
            _set(data, _path(self.base, key), float(value))
        return self.base.from_data(data)

    def check_bounds(self, name: str, a: float, b: float, spec: str) -> None:
        for value in (a, b):
            try:
                self.scene({name: value})
            except InputError as exc:
                raise InputError(f"{spec}: at {num(value)}: {exc}") from None

    def invalid(self, varied: dict[str, np.ndarray]) -> dict[int, str]:
        out = {}
        for i in range(len(next(iter(varied.values())))):
            try:
                self.scene({k: column[i] for k, column in varied.items()})
            except InputError as exc:
                out[i] = str(exc)
        return out

    def check_ranges(self, varied: dict[str, np.ndarray]) -> None:
        bad = self.invalid(varied)
        if bad:
            i, reason = next(iter(bad.items()))
            raise InputError(f"run {i} of {len(next(iter(varied.values())))} ({len(bad)} such runs): {reason} "
                             "(--keep-invalid runs them and reports those runs as invalid)")

    def run_values(self, varied: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        from sandbox.world.result import SandboxResult

        n = len(next(iter(varied.values())))
        out = {key: np.full(n, np.nan) for key in self.keys}
        for i in range(n):
            scene = self.scene({k: column[i] for k, column in varied.items()})
            summary = SandboxResult((run_scene(scene),)).summary_dict(system="US")
            for key, value in units.in_system(flatten(summary), self.base.units).items():
                out[key][i] = value
        return out


def flatten(summary: dict) -> dict[str, float]:
    """A sandbox run's JSON summary as the study's numbers (NaN where undefined)."""
    out = {}
    for name, v in summary["vehicles"].items():
        dv = v["delta_v_mph"]
        out.update({f"{name}.delta_v_mph": dv["magnitude"], f"{name}.delta_v_long_mph": dv["longitudinal"],
                    f"{name}.delta_v_lat_mph": dv["lateral"], f"{name}.peak_decel_g": v["peak_decel_g"],
                    f"{name}.max_crush_in": max(v["max_crush_in"].values()),
                    f"{name}.rest_x_in": v["rest_position_in"][0], f"{name}.rest_y_in": v["rest_position_in"][1],
                    f"{name}.rest_heading_deg": v["rest_heading_deg"]})
    for name, o in summary["occupants"].items():
        out.update({f"{name}.{k}": o[k] for k in ("first_peak_lateral_g", "peak_lateral_g", "peak_g",
                                                  "max_excursion_in")})
    contacts = summary["contacts"]
    out.update({"contacts": len(contacts), "peak_force_lb": max((c["peak_force_lb"] for c in contacts), default=0.0),
                "end_s": summary["end_s"],
                "at_rest": float(all(v["at_rest"] for v in summary["vehicles"].values()))})
    return {k: (math.nan if v is None else float(v)) for k, v in out.items()}
