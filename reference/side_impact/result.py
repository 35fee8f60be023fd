"""The result every side-impact method returns, and the summary it carries.

`SideImpactResult` holds N scenarios: their recorded rows (print-period rows
and event lines, or every step, or none), their events, the summary peaks and
a status each (`reference.core.result.RunResult`).  The printout, the CSV and
JSON writers, plots and GIFs take it whichever method produced it.

Rows hold raw quantities in the model's units (`ROW_FIELDS`); the report's
derived columns and units are made at the edge (`printout.table_columns`).
`SUMMARY` is the one table of the summary: each key with its unit, how the
run keeps it, and its JSON name.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from reference import units
from reference.core.errors import InputError
from reference.core.result import STATUS_MESSAGES, RunResult, json_number
from reference.side_impact import events
from reference.side_impact.deck import Deck
from reference.side_impact.printout import table_columns

ROW_FIELDS: tuple[str, ...] = (
    "t",
    "x_1", "y_1", "yaw_1", "x_2", "y_2", "yaw_2", "x_3", "y_3",
    "vx_1", "vy_1", "w_1", "vx_2", "vy_2", "w_2", "vx_3", "vy_3",
    "ax_1", "ay_1", "alpha_1", "ax_2", "ay_2", "alpha_2", "ax_3", "ay_3",
    "pen", "pen_1", "pen_2", "crush_force", "side_deformation", "side_force",
    "tire_front", "tire_rear", "occupant_dx", "occupant_dy", "restraint_x", "restraint_y",
)
"""Row columns: time [s]; position [in, rad], velocity [in/s, rad/s] and
acceleration [in/s^2, rad/s^2] of bodies 1 (struck), 2 (striking), 3
(occupant) in the space frame; then what the force evaluation computed
(`model.Diagnostics`: [in] and [lb]), with pen_1, pen_2 the crush D1, D2."""
STATE_FIELDS = ROW_FIELDS[1:17]
"""The state y: positions and velocities of the three bodies."""

RECORD_MODES = ("print", "steps", "summary")
"""print: print-period rows and event lines (the report's tables); steps:
every step (code events.STEP between print lines) and the event lines;
summary: no rows, only events and peaks."""
SEVERITY_NOTE = "the severity metrics need the record at every step (record='steps'; the command line records it)"
"""Why a run recorded at its print rows has no severity table."""


@dataclass(frozen=True)
class SummaryItem:
    """One scalar of the summary."""

    key: str
    """Its JSON key and sweep column, in the output units (``occupant_peak_g``)."""
    name: str
    """Its name in the model's units (``occupant_peak``)."""
    unit: str
    """The model's unit."""
    kept: str
    """How a run keeps it: "max" (the largest value), "norm" (the largest magnitude, kept
    squared), "time" (the time of the peak before it), "first peak" (the first local
    maximum on the print grid), "event" (the time of the first event of that code)."""
    output: Callable = staticmethod(lambda x: x)
    """Model units to output units."""


_G = units.g_from_in_s2
SUMMARY: tuple[SummaryItem, ...] = (
    SummaryItem("occupant_peak_lateral_g", "occupant_peak_lateral", "in/s^2", "max", _G),
    SummaryItem("occupant_peak_lateral_time_s", "occupant_peak_lateral_time", "s", "time"),
    SummaryItem("occupant_first_peak_lateral_g", "occupant_first_peak_lateral", "in/s^2", "first peak", _G),
    SummaryItem("occupant_first_peak_lateral_time_s", "occupant_first_peak_lateral_time", "s", "time"),
    SummaryItem("occupant_peak_g", "occupant_peak", "in/s^2", "norm", _G),
    SummaryItem("occupant_peak_time_s", "occupant_peak_time", "s", "time"),
    SummaryItem("occupant_max_excursion_in", "occupant_max_excursion", "in", "norm"),
    SummaryItem("collision_time_s", "collision_time", "s", "event"),
    SummaryItem("separation_time_s", "separation_time", "s", "event"),
    SummaryItem("struck_max_pen_in", "struck_max_pen", "in", "max"),
    SummaryItem("striking_max_pen_in", "striking_max_pen", "in", "max"),
    SummaryItem("struck_peak_decel_g", "struck_peak_acc", "in/s^2", "norm", _G),
    SummaryItem("striking_peak_decel_g", "striking_peak_acc", "in/s^2", "norm", _G),
    SummaryItem("peak_crush_force_lb", "peak_crush_force", "lb", "max"),
    SummaryItem("peak_side_force_lb", "peak_side_force", "lb", "max"),
    SummaryItem("peak_restraint_force_lb", "peak_restraint_force", "lb", "norm"),
)
"""The per-scenario summary.  Peaks are over every step; the occupant's first lateral peak
is the first local maximum of |lateral acceleration| on the print grid (the figure Table
III-3 quotes); collision_time is the first D event, separation_time the first S (NaN if
none)."""
SUMMARY_KEYS = tuple(item.key for item in SUMMARY)
"""The scalar keys of the side-impact JSON summary, in order (sweeps write them too)."""
EVENT_TIMES = {"collision_time": events.D, "separation_time": events.S}


@dataclass(frozen=True)
class SideImpactResult(RunResult):
    """The outcome of N side-impact runs, from the reference solver or the engine.

    Attributes
    ----------
    decks : ndarray, shape (32, N)
        The deck values each scenario ran with (overrides applied).
    identification : tuple of float
        The decks' identification numbers (CTDVAR 880).
    mode, method, record : str
        Law set, integration method and what was recorded.
    rows : ndarray, shape (R, len(fields))
        All recorded rows, scenario after scenario, in print order.
    row_code : ndarray of int8, shape (R,)
        events.REGULAR for a print line, events.STEP for a step between print
        lines (``record="steps"``), else the event code of the line.
    offsets : ndarray, shape (N + 1,)
        Scenario i's rows are ``rows[offsets[i]:offsets[i + 1]]``.
    event_offsets, event_time, event_code : ndarray
        Scenario i's events (time [s], code) are at
        ``event_offsets[i]:event_offsets[i + 1]``, in time order.
    summary : dict of ndarray (N,)
        By each `SUMMARY` item's name, in the model's units.
    status : ndarray of int, shape (N,)
        0: reached the stop time; -1: the state became non-finite.
    fields : tuple of str
        The row columns: ROW_FIELDS, then any a method added.
    extras : tuple of dict, one per scenario
        What a method adds to each scenario's summary (the engine's wall contacts),
        JSON-ready.
    """

    decks: np.ndarray
    identification: tuple
    mode: str
    method: str
    record: str
    rows: np.ndarray
    row_code: np.ndarray
    offsets: np.ndarray
    event_offsets: np.ndarray
    event_time: np.ndarray
    event_code: np.ndarray
    summary: dict
    status: np.ndarray
    fields: tuple = ROW_FIELDS
    extras: tuple = field(default=())
    cfc: int | None = None
    """The channel frequency class the severity metrics filter the accelerations with."""
    flail: str = "standard"
    """The flail space of the occupant metrics: "standard" or "compartment"."""

    kind = "side-impact summary"

    def __post_init__(self) -> None:
        if not self.extras:
            object.__setattr__(self, "extras", ({},) * self.decks.shape[1])

    @classmethod
    def concatenate(cls, parts: Sequence[SideImpactResult]) -> SideImpactResult:
        """One result of the scenarios of `parts`, in order (same mode, method, record, filter and
        flail space)."""
        first = parts[0]
        row_base = np.cumsum([0] + [len(p.rows) for p in parts[:-1]])
        ev_base = np.cumsum([0] + [len(p.event_time) for p in parts[:-1]])
        return cls(
            decks=np.concatenate([p.decks for p in parts], axis=1),
            identification=first.identification, mode=first.mode, method=first.method,
            record=first.record,
            rows=np.concatenate([p.rows for p in parts]),
            row_code=np.concatenate([p.row_code for p in parts]),
            offsets=np.concatenate([[0]] + [p.offsets[1:] + b for p, b in zip(parts, row_base)]),
            event_offsets=np.concatenate(
                [[0]] + [p.event_offsets[1:] + b for p, b in zip(parts, ev_base)]),
            event_time=np.concatenate([p.event_time for p in parts]),
            event_code=np.concatenate([p.event_code for p in parts]),
            summary={k: np.concatenate([p.summary[k] for p in parts]) for k in first.summary},
            status=np.concatenate([p.status for p in parts]),
            fields=first.fields,
            extras=tuple(e for p in parts for e in p.extras),
            cfc=first.cfc, flail=first.flail,
        )

    def __len__(self) -> int:
        return self.decks.shape[1]

    def deck(self, i: int = 0) -> Deck:
        """Scenario i's deck."""
        return Deck.from_array(self.decks[:, i], self.identification)

    def scenario(self, i: int) -> SideImpactResult:
        """Scenario i alone, as a result of one."""
        r0, r1 = self.offsets[i], self.offsets[i + 1]
        e0, e1 = self.event_offsets[i], self.event_offsets[i + 1]
        return SideImpactResult(
            decks=self.decks[:, i:i + 1], identification=self.identification, mode=self.mode,
            method=self.method, record=self.record,
            rows=self.rows[r0:r1], row_code=self.row_code[r0:r1],
            offsets=np.array([0, r1 - r0]), event_offsets=np.array([0, e1 - e0]),
            event_time=self.event_time[e0:e1], event_code=self.event_code[e0:e1],
            summary={k: v[i:i + 1] for k, v in self.summary.items()}, status=self.status[i:i + 1],
            fields=self.fields, extras=(self.extras[i],), cfc=self.cfc, flail=self.flail,
        )

    def column(self, name: str, i: int = 0) -> np.ndarray:
        """Scenario i's recorded values of one column of `fields` (event lines included)."""
        return self.rows[self.offsets[i]:self.offsets[i + 1], self.fields.index(name)]

    def codes(self, i: int = 0) -> np.ndarray:
        """Scenario i's row codes."""
        return self.row_code[self.offsets[i]:self.offsets[i + 1]]

    def histories(self, i: int = 0) -> dict[str, np.ndarray]:
        """Scenario i's recorded rows by field (model units), the event lines left out: each
        time once, in order."""
        codes = self.codes(i)
        keep = (codes == events.STEP) | (codes == events.REGULAR)
        return {name: self.column(name, i)[keep] for name in self.fields}

    def state_names(self) -> tuple[str, ...]:
        return STATE_FIELDS

    def table(self, i: int = 0) -> dict[str, np.ndarray]:
        """Scenario i's print rows and event rows as the report's table quantities, unrounded
        (`printout.TABLE_COLUMNS`); a method with physical compartment walls adds
        ``wall_impulse_lb_s``, the wall contact impulse of the row's step."""
        cols = table_columns(self, i, self._filtered_accelerations(i) if self.cfc else None)
        if "wall_impulse" in self.fields:
            cols["wall_impulse_lb_s"] = self.column("wall_impulse", i)[self.codes(i) != events.STEP]
        return cols

    def _filtered_accelerations(self, i: int) -> dict[str, np.ndarray]:
        """The bodies' accelerations filtered with `cfc` at every step in the frame they are
        measured in (each car's; the occupant's car's), back in the space frame, on the
        printed rows."""
        from reference.severity.filters import cfc_filter

        if self.record != "steps":
            raise InputError("a CFC filter needs the record at every step (record=\"steps\"); this run kept only its "
                             "print rows")
        h = self.histories(i)
        t = h["t"]
        dt = float(t[1] - t[0])
        rows = self.column("t", i)[self.codes(i) != events.STEP]
        out = {}
        for body, frame in (("1", "yaw_1"), ("2", "yaw_2"), ("3", "yaw_1")):
            c, s = np.cos(h[frame]), np.sin(h[frame])
            ax, ay = h[f"ax_{body}"], h[f"ay_{body}"]
            fx, fy = (cfc_filter(a, dt, self.cfc) for a in (ax * c + ay * s, ay * c - ax * s))
            out[f"ax_{body}"] = np.interp(rows, t, fx * c - fy * s)
            out[f"ay_{body}"] = np.interp(rows, t, fy * c + fx * s)
        return out

    def events(self, i: int = 0) -> list[tuple[float, str]]:
        """Scenario i's events as (time [s], label) in time order."""
        e0, e1 = self.event_offsets[i], self.event_offsets[i + 1]
        return [(float(t), events.LABELS[int(c)])
                for t, c in zip(self.event_time[e0:e1], self.event_code[e0:e1])]

    def summary_columns(self) -> dict[str, np.ndarray]:
        """The scalar summary keys of the JSON file (`SUMMARY_KEYS`) in crash units, each (N,):
        accelerations in g, lengths in in, forces in lb, times in s."""
        return {item.key: item.output(self.summary[item.name]) for item in SUMMARY}

    def summary_dict(self, i: int = 0) -> dict:
        """Scenario i's summary as JSON-ready data: scalars (None for NaN), events, deck."""
        scalars = {k: json_number(v[i]) for k, v in self.summary_columns().items()}
        return {
            **scalars,
            "events": [{"time_s": t, "code": label} for t, label in self.events(i)],
            "mode": self.mode,
            "method": self.method,
            "status": int(self.status[i]),
            "message": STATUS_MESSAGES[int(self.status[i])],
            **self.extras[i],
            "severity": self.severity(i),
            **({} if self.record == "steps" else {"severity_note": SEVERITY_NOTE}),
            "deck": self.deck(i).as_dict(),
        }

    def severity(self, i: int = 0) -> dict | None:
        """The severity table of scenario i (`reference.severity.summary`), as every result
        gives it; None where the run was not recorded at every step (`SEVERITY_NOTE`)."""
        from reference.severity.summary import severity

        if self.record != "steps":
            return None
        return severity(*self.severity_records(i), cfc=self.cfc, flail=self.flail)

    def severity_records(self, i: int = 0):
        """(vehicles, occupants, energy) of scenario i (`reference.side_impact.severity`)."""
        from reference.side_impact.severity import records

        return records(self, i)
