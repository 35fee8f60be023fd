"""Tables computed at build time: the validation against the report, the closed forms and
the other methods, the 1969 modes, the deck's fields and a run's severity.

``.. generated-table:: NAME`` runs the code and writes the table NAME of `TABLES`.  Nothing
in these tables is typed by hand: the printed values come from the report's tables as
shipped in ``tests/data`` (``*.tsv``, read with the tests' own reader), the closed forms
and oracles from the tests' modules (``tests/...``), and the other side of every
comparison from running ``reference`` and ``sandbox`` now.  The pages that use the
directive are rebuilt on every build (`env-get-outdated`), so a change in the code shows.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Sequence

import numpy as np
from docutils import nodes
from docutils.statemachine import StringList
from sphinx.util.docutils import SphinxDirective

TABLES: dict[str, Callable[[], list[str]]] = {}
"""Name -> a function returning the table's reST (a list-table and its notes)."""


def table(name: str):
    def register(fn):
        TABLES[name] = fn
        return fn
    return register


def _cell(value) -> str:
    """A cell's reST: the text as it is (cells may hold inline markup), a bar escaped."""
    return ("" if value is None else str(value)).replace("|", "\\|")


def list_table(header: Sequence[str], rows: Sequence[Sequence], caption: str = "",
               widths: Sequence[int] | None = None, notes: Sequence[str] = ()) -> list[str]:
    """A reST list-table (header row first) and its notes as paragraphs."""
    out = [f".. list-table:: {caption}".rstrip(), "   :header-rows: 1"]
    if widths:
        out.append("   :widths: " + " ".join(str(w) for w in widths))
    out.append("")
    for row in (header, *rows):
        first, *rest = row
        out.append(f"   * - {_cell(first)}")
        out.extend(f"     - {_cell(c)}" for c in rest)
    out.append("")
    for note in notes:
        out += [note, ""]
    return out


def f(x, digits=3) -> str:
    """A number to `digits` significant digits, in plain notation where it is short."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "--"
    x = float(x)
    if x == 0:
        return "0"
    text = f"{x:.{digits}g}"
    return text.replace("e-0", "e-").replace("e+0", "e+")


def pct(x, digits=2) -> str:
    """A relative difference in per cent."""
    return f"{100 * x:+.{digits}f} %"


def rel(x) -> str:
    """A relative difference in scientific notation."""
    return f"{x:+.1e}"


# -- shared runs -------------------------------------------------------------------------
@functools.cache
def appendix_a_columns():
    from reference.side_impact import APPENDIX_A, simulate
    from reference.side_impact.printout import table_columns
    return table_columns(simulate(APPENDIX_A))


@functools.cache
def appendix_a_printed():
    """The three tables as printed, and the OCR-damaged cells {(table, time, column): row}."""
    from tests.helpers import read_tsv
    tables = {t: read_tsv(f"appendix_a_{t}.tsv") for t in ("occupant", "struck", "striking")}
    damaged = {(d["table"], d["time_s"], d["column"]): d for d in read_tsv("appendix_a_ocr.tsv")}
    return tables, damaged


# -- Part III: Appendix A, Table III-3 ---------------------------------------------------
@table("appendix-a-cells")
def _appendix_a_cells():
    from reference.core.formats import basic_fixed
    from tests.helpers import decimals
    ours = appendix_a_columns()
    tables, damaged = appendix_a_printed()
    rows, totals = [], np.zeros(4, dtype=int)
    worst_all = 0.0
    for name, printed in tables.items():
        columns = [c for c in printed[0] if c not in ("time_s", "event_as_printed")]
        cells = same = within = ocr = 0
        worst = 0.0
        for r, row in enumerate(printed):
            for column in columns:
                cell = row[column]
                fix = damaged.get((name, row["time_s"], column))
                reading = fix["reading"] if fix else cell
                value = float(ours[column][r])
                cells += 1
                same += basic_fixed(value, decimals(cell)) == cell
                ocr += fix is not None
                off = abs(value - float(reading)) / 10.0 ** -decimals(reading)
                within += off <= 1.0
                worst = max(worst, off)
        worst_all = max(worst_all, worst)
        totals += (cells, same, within, ocr)
        rows.append((name, cells, same, within, ocr, f"{worst:.2f}"))
    rows.append(("all three", *totals, f"{worst_all:.2f}"))
    return list_table(
        ("table", "printed cells", "digit for digit", "within one unit of the last digit",
         "OCR-damaged (the reading used)", "largest difference, units of the last digit"),
        rows, "Appendix A: every printed cell against ``simulate(APPENDIX_A)`` (mode ``as_run``)",
        notes=["*Digit for digit*: the run's value printed with the report's format "
               "(`reference.core.formats.basic_fixed`, as many decimals as the cell) is the "
               "printed text.  The OCR-damaged cells (``tests/data/appendix_a_ocr.tsv``, each "
               "with its reason) are compared with their reading; as printed they are off by "
               "more than one unit.  Source: ``tests/data/appendix_a_*.tsv``; the test: "
               "``tests/side_impact/test_appendix_a.py``."])


@table("appendix-a-columns")
def _appendix_a_columns():
    from tests.helpers import decimals
    ours = appendix_a_columns()
    tables, damaged = appendix_a_printed()
    rows = []
    for name, printed in tables.items():
        for column in (c for c in printed[0] if c not in ("time_s", "event_as_printed")):
            worst, unit = 0.0, None
            for r, row in enumerate(printed):
                fix = damaged.get((name, row["time_s"], column))
                cell = fix["reading"] if fix else row[column]
                unit = 10.0 ** -decimals(cell)
                worst = max(worst, abs(float(ours[column][r]) - float(cell)))
            rows.append((name, f"``{column}``", f(unit, 1), f(worst, 3), f"{worst / unit:.2f}"))
    return list_table(("table", "column", "last printed digit", "largest difference",
                       "in units of the last digit"), rows,
                      "Appendix A, column by column (23 printed times each)", widths=(12, 36, 14, 18, 20))


@table("appendix-a-events")
def _appendix_a_events():
    ours = appendix_a_columns()
    tables, damaged = appendix_a_printed()
    rows = []
    for name, printed in tables.items():
        for row in printed:
            fix = damaged.get((name, row["time_s"], "event"))
            reading = fix["reading"] if fix else row["event_as_printed"]
            if row["event_as_printed"] or fix:
                k = [f"{t:.3f}".lstrip("0") for t in ours["time_s"]].index(row["time_s"])
                rows.append((name, row["time_s"], row["event_as_printed"] or "(lost)", reading,
                             ours["event"][k]))
    return list_table(("table", "time [s]", "as printed (OCR)", "reading", "ours"), rows,
                      "Appendix A: the event lines")


@table("table-iii-3-case-i")
def _table_iii_3_case_i():
    from reference.side_impact import APPENDIX_A, DeckBatch, simulate
    from tests.helpers import read_tsv
    row = next(r for r in read_tsv("table_iii_3.tsv") if r["case"] == "I")
    stiff = (300, 600, 1200, 2400)
    s = simulate(DeckBatch.from_columns(APPENDIX_A, {"restraint_stiffness": stiff}),
                 record="summary").summary_columns()
    rows = [(f"occupant first peak, {k} lb/in [g]", row[f"occ_{k}_g"], f"{v:.2f}", f"{v - float(row[f'occ_{k}_g']):+.2f}")
            for k, v in zip(stiff, s["occupant_first_peak_lateral_g"])]
    for label, column, key, digits in (("collision time [s]", "collision_time_s", "collision_time_s", 3),
                                       ("struck penetration [in]", "struck_pen_in", "struck_max_pen_in", 2),
                                       ("struck CG deceleration [g]", "struck_decel_g", "struck_peak_decel_g", 2)):
        values = s[key]
        assert np.ptp(values) < 1e-9, key  # the cars do not depend on the restraint
        rows.append((label, row[column], f"{values[0]:.{digits}f}", f"{values[0] - float(row[column]):+.{digits}f}"))
    return list_table(("Case I (the Appendix A deck)", "printed", "ours", "difference"), rows,
                      "Table III-3, Case I: the Appendix A deck with the restraint stiffness (line 9) varied",
                      notes=["The report reads the occupant's peak off its 0.01 s print grid and prints "
                             "one decimal; the test (``tests/study/test_table_iii_3.py``) allows 0.1 g."])


@functools.cache
def _study(mode):
    from sandbox.study import table_iii_3
    return table_iii_3.study(mode)


def _printed_table_iii_3():
    from tests.helpers import read_tsv
    columns = ("occ_300_g", "occ_600_g", "occ_1200_g", "occ_2400_g", "collision_time_s", "struck_pen_in",
               "struck_decel_g")
    rows = read_tsv("table_iii_3.tsv")
    return columns, {r["case"]: [float(r[c]) for c in columns] for r in rows}, {r["case"]: r for r in rows}


@table("table-iii-3-modes")
def _table_iii_3_modes():
    from reference.side_impact import MODES
    from sandbox.study import table_iii_3
    columns, printed, _ = _printed_table_iii_3()
    idx = [table_iii_3.COLUMNS.index(c) for c in columns]
    rows = []
    for mode in MODES:
        study = _study(mode)
        misses = [(case, columns[j], (study.ours[case][i] - printed[case][j]) / printed[case][j])
                  for case in ("II", "III", "IV") for j, i in enumerate(idx)]
        rms = math.sqrt(sum(m ** 2 for *_, m in misses) / len(misses))
        case, column, worst = max(misses, key=lambda m: abs(m[2]))
        proto = study.prototype
        rows.append((f"``{mode}``", f"{proto['side'][0]:g}, {proto['side'][1]:g}",
                     f"{proto['front'][0]:g}, {proto['front'][1]:g}", len(misses), f"{100 * rms:.1f} %",
                     f"Case {case} ``{column}`` {pct(worst, 1)}"))
    return list_table(("mode", "prototype side (lb/in, lb)", "front (lb/in, lb)", "printed cells",
                       "rms relative miss", "worst cell"), rows,
                      "Table III-3, Cases II-IV: the prototype inferred per mode, and how well it fits",
                      notes=["The prototype car's curves (Fig. III-8) are lost: `sandbox.study.table_iii_3."
                             "PROTOTYPE` holds, per mode, the curves fitted to the 21 printed cells of Cases "
                             "II-IV (``crash-sandbox study table-iii-3 --infer`` fits them again).  The "
                             "misses are computed here against ``tests/data/table_iii_3.tsv``."])


@table("table-iii-3-as-run")
def _table_iii_3_as_run():
    from sandbox.study import table_iii_3
    columns, printed, raw = _printed_table_iii_3()
    study = _study("as_run")
    idx = [table_iii_3.COLUMNS.index(c) for c in columns]
    rows = []
    for case in printed:
        ours = [study.ours[case][i] for i in idx]
        rows.append((case, "printed", *[raw[case][c] for c in columns]))
        rows.append(("", "ours", *[f"{v:.3f}" if c == "collision_time_s" else f"{v:.1f}"
                                   for v, c in zip(ours, columns)]))
    return list_table(("case", "", "occ. 300 [g]", "600", "1200", "2400", "coll. time [s]", "pen. [in]",
                       "decel. [g]"), rows, "Table III-3 in mode ``as_run`` (the prototype inferred)")


# -- Part II ------------------------------------------------------------------------------
def _tests_springs():
    from tests.springs import test_problems
    return test_problems


@table("fig-ii-8")
def _fig_ii_8():
    from reference.springs import simulate
    from tests.helpers import decimals, read_tsv
    tp = _tests_springs()
    r = simulate(tp.deck("problem1"), t_stop=0.07)
    rigid = r.rigid_body_velocity[0]
    ours = {"force_1": r.force[0, :, 0], "xrel_1": r.xrel[0, :, 0], "x_1_cm_frame": r.x[0, :, 0] - rigid * r.t,
            "v_1": r.v[0, :, 0]}
    damaged = {(d["time_s"], d["column"]): d for d in read_tsv("fig_ii_8_ocr.tsv")}
    rows, checked, within = [], 0, 0
    for k, row in enumerate(read_tsv("fig_ii_8.tsv")):
        cells = [row["time_s"]]
        for column, values in ours.items():
            printed = row[column]
            digits = 0 if column == "force_1" else 2
            mine = f"{values[k]:.{digits}f}"
            if not printed:
                cells.append(f"(lost) / {mine}")
                continue
            fix = damaged.get((row["time_s"], column))
            reading = fix["reading"] if fix else printed
            checked += 1
            within += abs(values[k] - float(reading)) <= 10.0 ** -decimals(reading)
            cells.append(f"{printed} (reads {reading}) / {mine}" if fix else f"{printed} / {mine}")
        rows.append(cells)
    return list_table(("time [s]", "spring 1 force [kg]", "X-REL [m]", "X-ABS, c.m. frame [m]", "VEL [m/s]"), rows,
                      "Fig. II-8, problem 1: printed / ours (RMN12 at the deck's step)",
                      notes=[f"{within} of the {checked} surviving cells within one unit of their last digit, "
                             "the OCR-damaged ones (``tests/data/fig_ii_8_ocr.tsv``) by their reading.  "
                             f"The network is free of the wall, so X-ABS is measured in the frame moving at "
                             f"the rigid-body velocity R5 = {rigid:.2f} m/s, as RMN12 prints it."])


@table("springs-checkout")
def _springs_checkout():
    from reference.springs import simulate
    tp = _tests_springs()
    units = {"problem1": "m", "problem2": "in", "problem3": "ft"}
    rows = []
    for name, exact in tp.EXACT.items():
        d = tp.deck(name)
        errors = []
        for dt in (d.dt, d.dt / 2, d.dt / 4):
            r = simulate(d, dt=dt, record="steps")
            errors.append(float(np.abs(r.x[0] - exact(r.t)).max()))
        orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
        rows.append((name, f"{d.dt:g} s", *[f"{e:.2e} {units[name]}" for e in errors],
                     ", ".join(f"{o:.2f}" for o in orders)))
    return list_table(("checkout problem", "deck step", "max error at the step", "half", "quarter",
                       "observed order"), rows,
                      "Part II checkout problems 1-3 against their exact solutions (mass 1's displacement)",
                      notes=["Exact solutions: the closed forms derived in ``tests/springs/test_problems.py`` "
                             "(problem 1 Marquard's relative motion, 2 and 3 two-degree-of-freedom modal "
                             "superposition).  RMN12's constant-acceleration method is the velocity form of "
                             "Stormer-Verlet: second order."])


@table("springs-closed-forms")
def _springs_closed_forms():
    from reference.springs import simulate
    tp = _tests_springs()
    rows = []
    for case in ("elastic", "plastic", "bottoming"):
        expected = tp.problem4_peak_force(case) / 5.0
        d = tp.deck(f"problem4_{case}")
        at_deck = float(np.abs(simulate(d, record="steps").a[0, :, 0]).max())
        fine = float(np.abs(simulate(d, dt=0.005, record="steps").a[0, :, 0]).max())
        rows.append((f"problem 4, {case}: small mass peak deceleration", f(expected, 5),
                     f"{f(at_deck, 5)} ({pct(at_deck / expected - 1)})", f"{f(fine, 5)} ({pct(fine / expected - 1)})"))
    exact = tp.problem5_closed_form()
    s = simulate(tp.deck("problem5"), t_stop=0.25, record="summary").summary_dict()["springs"][0]
    for label, key, ours in (("problem 5: peak force", "peak_force", s["peak_force"]),
                             ("problem 5: maximum crush", "max_crush", s["max_deflection"]),
                             ("problem 5: permanent set", "set", -s["permanent_deflection"]),
                             ("problem 5: separation time [s]", "separation", s["separation_time"]),
                             ("problem 5: restitution", "restitution", s["restitution"])):
        rows.append((label, f(exact[key], 5), f"{f(ours, 5)} ({pct(ours / exact[key] - 1)})", ""))
    return list_table(("quantity (deck units)", "closed form", "ours at the deck's step", "ours at dt = 0.005"), rows,
                      "Part II demonstration problems 4 and 5 against closed forms",
                      notes=["Closed forms from ``tests/springs/test_problems.py``: problem 4 by energy "
                             "(elastic: v0 sqrt(mu k); plastic: the yield force; bottoming: the energy "
                             "balance on both springs), problem 5 the elasto-plastic impact of the two cars "
                             "(elastic to yield, plastic at G, elastic unloading).  Problem 5 runs past the "
                             "deck's 0.14 s stop: the cars part at 0.205 s."])


# -- Part I -------------------------------------------------------------------------------
@table("frames-closed-forms")
def _frames_closed_forms():
    from reference.frames import analyse
    from reference.frames.builders import Section, beam, bumper, portal
    from tests.frames.lp_oracle import static_collapse
    from tests.frames.test_frames import MP, S
    rows = []

    def row(frame, quantity, exact, ours):
        rows.append((frame, quantity, f(exact, 7), f(ours, 7), rel((ours - exact) / exact)))

    L, a = 120.0, 30.0
    b = L - a
    r = analyse(beam(L, S, load_at=a / L))
    row("fixed-fixed beam, load at L/4", "first hinge, P = Mp L^2/(a b^2)", MP * L ** 2 / (a * b ** 2),
        r.first_hinge_load_factor)
    row("", "collapse, P = 2 Mp L/(a b)", 2 * MP * L / (a * b), r.collapse_load_factor)
    r = analyse(beam(L, S, ends=("fixed", "roller")))
    row("propped cantilever, central load", "first hinge, 16 Mp/(3L)", 16 * MP / (3 * L), r.first_hinge_load_factor)
    row("", "collapse, 6 Mp/L", 6 * MP / L, r.collapse_load_factor)
    row("", "hinge rotation at collapse, Mp L/(24 EI)", MP * L / (24 * S.E * S.I), r.hinges[0].rotation)
    row("", "initial stiffness, 768 EI/(7 L^3)", 768 * S.E * S.I / (7 * L ** 3), r.initial_stiffness)
    Lp, h = 200.0, 100.0
    for H, V, label, exact in ((0.0, 1.0, "beam mechanism, V = 8 Mp/L", 8 * MP / Lp),
                               (1.0, 0.0, "sway mechanism, H = 4 Mp/h", 4 * MP / h),
                               (1.0, 1.0, "combined, H h + V L/2 = 6 Mp", 6 * MP / (h + Lp / 2))):
        row("fixed-base portal" if H == 0.0 else "", label, exact, analyse(portal(Lp, h, S, horizontal=H, vertical=V)).collapse_load_factor)
    head = bumper(64.0, 24.0, Section(29000.0, 4.59, 16.9, 403.5), Section(29000.0, 4.59, 16.9, 403.5),
                  brackets=0.7, splay=6.0, units="kip-in")
    for label, frame in (("head-on", head), ("15 deg oblique", head.rotated(15.0))):
        row(f"bumper, {label}", "collapse vs the static theorem (LP)",
            static_collapse(frame), analyse(frame).collapse_load_factor)
    return list_table(("frame", "quantity (kip, in; load factors)", "closed form / oracle", "ours", "relative difference"),
                      rows, "Part I: the limit analysis against closed forms and the static theorem",
                      notes=["Section E = 29000 ksi, A = 10 in^2, I = 100 in^4, Mp = 1000 kip-in; portal span "
                             "200 in, height 100 in.  The static theorem is solved as a linear program by "
                             "``tests/frames/lp_oracle.py`` (scipy), independently of the event-to-event "
                             "analysis."])


@table("table-i-1")
def _table_i_1():
    from reference import units
    from reference.frames import analyse
    from sandbox.io import load_frame
    from tests.helpers import ROOT, read_tsv
    rows = []
    frame = load_frame(ROOT / "scenarios" / "frames" / "bumper.toml")
    lb, inch = units.force_length_scales(frame.units)
    for row, angle in zip(read_tsv("table_i_1.tsv"), (0.0, 15.0)):
        k = float(row["stiffness_kip_per_ft"]) * 1000 / units.IN_PER_FT
        rise = math.pi / 2 * math.sqrt(units.mass_from_weight(3600.0) / k)
        result = analyse(frame.rotated(angle))
        ours_k = result.initial_stiffness * lb / inch * units.IN_PER_FT / 1000
        first = result.first_hinge_load_factor * result.load_scale * lb / 1000
        collapse = result.collapse_load_factor * result.load_scale * lb / 1000
        rows.append((row["condition"], row["rise_time_s"], f"{rise:.4f}", f"{row['stiffness_kip_per_ft']} / {ours_k:.0f}",
                     f"{row['first_hinge_kip']} / {first:.1f}", f"{row['collapse_kip']} / {collapse:.1f}",
                     f"{float(row['collapse_kip']) / float(row['first_hinge_kip']):.3f} / {collapse / first:.3f}"))
    return list_table(("load", "rise time printed [s]", "(pi/2) sqrt(m/k), m = 3600 lb / g [s]",
                       "stiffness printed / assumed bumper [kip/ft]", "first hinge [kip]", "collapse [kip]",
                       "collapse / first hinge"), rows, "Table I-1 (Mod. 2 bumper)",
                      notes=["The rise-time column is a check of the report against itself: a quarter period "
                             "of a 3600 lb car on the printed stiffness gives the printed rise times.  The "
                             "other columns are **not** a validation: the bumper's geometry (Fig. I-2) is "
                             "lost, and ``scenarios/frames/bumper.toml`` is an assumed bar-on-brackets "
                             "idealisation, shown beside the report's numbers for scale only."])


# -- closed forms of the side impact and of the sandbox ----------------------------------
@table("side-closed-form")
def _side_closed_form():
    from tests.side_impact import test_closed_form as tc
    e = tc.exact()
    steps = (1e-3, 5e-4, 2.5e-4, 1.25e-4)
    errs = [tc.errors(dt) for dt in steps]
    rows = []
    for dt, x in zip(steps, errs):
        rows.append((f"{dt * 1e3:g} ms", f"{x['f_max']:.4f} ({x['f_max'] / e['f_max']:.1e})",
                     f"{x['force']:.1f} ({x['force'] / e['force']:.1e})", f"{x['t_max'] * 1e3:.3f} ms",
                     f"{x['v_common']:.3f}"))
    order = [np.log2(errs[k]["f_max"] / errs[k + 1]["f_max"]) for k in range(len(steps) - 1)]
    return list_table(("dt", "|f_max error| [in] (relative)", "|peak force error| [lb] (relative)",
                       "|time of f_max error|", "|common velocity error| [in/s]"), rows,
                      "Side impact, central impact of two masses through the crush springs in series",
                      notes=[f"Closed form (``tests/side_impact/test_closed_form.py``): f_max = v0/w = "
                             f"{e['f_max']:.4f} in at t = pi/(2w) = {e['t_max'] * 1e3:.3f} ms, peak force "
                             f"{e['force']:.0f} lb, common velocity {e['v_common']:.2f} in/s.  Observed order "
                             f"of the f_max error: {', '.join(f'{o:.2f}' for o in order)} -- CTVDYN is first "
                             "order (its force lags one step)."])


@table("sandbox-closed-forms")
def _sandbox_closed_forms():
    from scipy import integrate, optimize
    from sandbox.world import simulate
    from tests.helpers import locked_wheels_toml
    from tests.world import test_closed_forms as tc
    rows = []
    k, omega = 4000.0, math.sqrt(4000.0 / tc.MASS)
    for dt in (1e-3, 1e-4, 1e-5):
        _, _, c = tc.wall_run(f"{{ stiffness = {k}, limit = 1e9 }}", dt=dt)
        rows.append((f"linear face into a wall, dt = {dt:g} s", "max crush v sqrt(m/k) [in]", f(tc.V30 / omega, 6),
                     f(c["max_crush_in"], 6), rel(c["max_crush_in"] * omega / tc.V30 - 1)))
    limit = 40000.0
    _, run, c = tc.wall_run(f"{{ stiffness = {k}, limit = {limit} }}", dt=1e-5)
    expected = (0.5 * tc.MASS * tc.V30 ** 2 - limit ** 2 / (2 * k)) / limit + limit / k
    rows.append(("force-limited face (40000 lb), dt = 1e-5 s", "crush from the energy balance [in]", f(expected, 6),
                 f(c["max_crush_in"], 6), rel(c["max_crush_in"] / expected - 1)))
    a, b, width = 300.0, 90.0, 70.0
    _, _, c = tc.wall_run(f"{{ A = {a}, B = {b} }}", dt=1e-5, width=width)
    residual = c["max_crush_in"] - a / b
    energy = width * (a * residual + b * residual ** 2 / 2 + a ** 2 / (2 * b))
    ke = 0.5 * tc.MASS * tc.V30 ** 2
    rows.append(("Campbell face A = 300, B = 90, 70 in wide", "CRASH3 energy of the crush [in-lb]", f(ke, 6),
                 f(energy, 6), rel(energy / ke - 1)))
    points = np.array([[0.0, 0.0], [2.0, 30000.0], [10.0, 45000.0], [20.0, 50000.0]])
    curve = "{ curve = [" + ", ".join(f"[{x}, {y}]" for x, y in points) + "] }"
    _, _, c = tc.wall_run(curve, speed=10.0, dt=1e-5)

    def area(x):
        return integrate.quad(lambda s: np.interp(s, points[:, 0], points[:, 1]), 0.0, x, points=[2.0, 10.0])[0]

    expected = optimize.brentq(lambda x: area(x) - 0.5 * tc.MASS * (10 * tc.MPH) ** 2, 0.0, 20.0)
    rows.append(("piecewise curve face, 10 mph", "crush where the curve's area is the energy [in]", f(expected, 6),
                 f(c["max_crush_in"], 6), rel(c["max_crush_in"] / expected - 1)))
    m1, m2, v1 = 3700 / tc.G, 2500 / tc.G, 40 * tc.MPH
    mu = m1 * m2 / (m1 + m2)
    result = simulate(tc.collinear_scene(1e-4))
    rec, (c,) = result.runs[0].record, result.runs[0].contacts
    common = m1 * v1 / (m1 + m2)
    peak = v1 * math.sqrt(mu / (4000 * 2000 / 6000))
    rows.append(("collinear plastic impact, dt = 1e-4 s", "peak crush v1 sqrt(mu/k) [in]", f(peak, 6),
                 f(c["max_crush_in"], 6), rel(c["max_crush_in"] / peak - 1)))
    got = (m1 * rec["bullet.vx"][-1] + m2 * rec["target.vx"][-1]) / (m1 + m2)
    rows.append(("", "common velocity m1 v1/(m1 + m2) [in/s]", f(common, 6), f(got, 6), rel(got / common - 1)))
    for mu_, speed in ((0.8, 40.0), (0.3, 25.0)):
        scene = tc.Scene.from_toml(locked_wheels_toml(mu_, speed, 5e-4, heading=20.0))
        car = simulate(scene).summary_dict()["vehicles"]["car"]
        distance = (speed * tc.MPH) ** 2 / (2 * mu_ * tc.G)
        got = math.hypot(*car["rest_position_in"])
        rows.append((f"locked wheels, mu = {mu_}, {speed:g} mph, dt = 5e-4 s", "stopping distance v^2/(2 mu g) [in]",
                     f(distance, 6), f(got, 6), rel(got / distance - 1)))
    return list_table(("scene", "quantity", "closed form", "sandbox", "difference"), rows,
                      "The open sandbox against closed forms of impact mechanics",
                      notes=["The scenes and closed forms are those of ``tests/world/test_closed_forms.py`` "
                             "(a 3700 lb car at 30 mph into a rigid wall unless stated; the collinear impact: "
                             "3700 lb at 40 mph into 2500 lb at rest, faces 4000 and 2000 lb/in in series).  The "
                             "sandbox integrates with Pymunk's semi-implicit Euler: first order in dt."])


@table("sandbox-contacts")
def _sandbox_contacts():
    from reference import units
    from sandbox.world import simulate
    from tests.world import test_contacts as tk
    from tests.world import test_nhtsa_10146 as tn
    rows = []
    k, r, v = 4000.0, 6.0, 30.0 * tk.MPH
    c_end, mean, contact, past = tk.report_pole_case(k, r, v)
    rows.append(("report face (4000 lb/in) at 30 mph into a 12 in pole (into a wall: the table above)",
                 "mean crush of the energy balance [in]", f(mean, 6),
                 f(contact["max_crush_in"], 6), rel(contact["max_crush_in"] / mean - 1)))
    rows.append(("", "pole centre past the face [in]", f(c_end, 6), f(past, 6), rel(past / c_end - 1)))
    e = 0.3
    run = simulate(tk.scene(tk.car(face=f"{{ stiffness = {k}, limit = 1e9, restitution = {e} }}") + tk.wall(105.0),
                            stop=0.4))
    rebound = -run.runs[0].record["car.vx"][-1]
    rows.append((f"the same face, e = {e}, into a wall", "rebound e v [in/s]", f(e * v, 6), f(rebound, 6),
                 rel(rebound / (e * v) - 1)))
    m, got = tn.measured_curve_case()
    for what, key, scale in (("delta-V [km/h]", "delta_v", 1.0), ("peak force [kN]", "peak", 1e-3),
                             ("time of the largest crush [ms]", "crush_t", 1e3),
                             ("largest dynamic crush [mm]", "crush", 1e3), ("force ends [ms]", "end", 1e3)):
        rows.append(("NHTSA 10146 (measured force-crush, e = {:.3f})".format(m["e"]) if key == "delta_v" else "",
                     what, f(m[key] * scale, 4), f(got[key] * scale, 4), pct(got[key] / m[key] - 1)))
    face, run, average, _ = tn.campbell_case()
    residual = run["summary"]["vehicles"]["camry"]["residual_crush_m"]["front"]  # an SI scene: m
    rows.append(("NHTSA 10146, CRASH3 A, B from its profile", "residual crush C (the profile's average) [mm]",
                 f(average * 1e3, 4), f(residual * 1e3, 4), pct(residual / average - 1, 2)))
    return list_table(("case", "quantity", "closed form / measured", "sandbox", "difference"), rows,
                      "The open sandbox's contacts against closed forms and a real crash test",
                      notes=["The cases are those of ``tests/world/test_contacts.py`` (a 3700 lb car, dt 1e-4 s) "
                             "and ``tests/world/test_nhtsa_10146.py`` (a 2018 Camry into NHTSA's load-cell barrier "
                             "at 57.09 km/h; its channels in ``tests/data/nhtsa_10146.tsv``).  The measured "
                             "crush is the crossmembers' acceleration integrated twice; the barrier's force is "
                             "some 15 % above their mass times acceleration, so the rigid car on the measured "
                             "force stops short of it.  The face unloads along one straight line that returns "
                             "e^2 of the energy; the car's force falls steeply and then tails off, so it ends "
                             "sooner."])


# -- the engine, the sandbox against the reference ---------------------------------------
@table("engine-identity")
def _engine_identity():
    from reference.side_impact import APPENDIX_A
    from reference.side_impact import simulate as side
    from reference.springs import simulate as springs
    from sandbox.io import load_spring_deck
    from tests.helpers import ROOT
    rows = []
    ref, eng = side(APPENDIX_A), side(APPENDIX_A, method="pymunk-report")
    diff = float(np.abs(eng.rows - ref.rows).max())
    rows.append(("side impact, Appendix A", f"{ref.rows.size} numbers in the print rows", f(diff),
                 "bit-identical" if np.array_equal(eng.rows, ref.rows) else "differs",
                 "identical" if eng.events() == ref.events() else "differ"))
    for name in ("problem1", "problem2", "problem3", "problem4_bottoming", "problem5"):
        d = load_spring_deck(ROOT / "scenarios" / "springs" / f"{name}.data")
        a, b = springs(d, record="steps"), springs(d, method="pymunk-report", record="steps")
        same = all(np.array_equal(getattr(a, k), getattr(b, k)) for k in ("x", "v", "a", "force"))
        diff = max(float(np.abs(getattr(a, k) - getattr(b, k)).max()) for k in ("x", "v", "a", "force"))
        rows.append((f"springs, {name}", f"{a.x.size} displacements, every step", f(diff),
                     "bit-identical" if same else "differs", ""))
    return list_table(("run", "compared", "largest difference", "result", "events"), rows,
                      "The Pymunk engine's ``report`` scheme (``method='pymunk-report'``) against the reference")


@table("pymunk-scheme")
def _pymunk_scheme():
    from reference.side_impact import APPENDIX_A, DeckBatch, simulate
    batch = DeckBatch.from_columns(APPENDIX_A, {"calc_period": [1e-5, 2e-5]})
    s = simulate(batch, print_period=1e-3, record="print").summary_columns()
    keys = ("occupant_first_peak_lateral_g", "occupant_peak_lateral_g", "collision_time_s", "struck_max_pen_in")
    converged = {k: 2 * s[k][0] - s[k][1] for k in keys}
    rows = []
    ctvdyn = simulate(APPENDIX_A).summary_columns()
    for dt in (1e-3, 5e-4, 2.5e-4, 1e-4):
        r = simulate(APPENDIX_A, dt=dt, print_period=1e-3 if dt < 1e-3 else 1e-2, method="pymunk").summary_columns()
        cells = [f"{r[k][0] - converged[k]:+.4f}" for k in keys]
        report = ("; ".join(f"{ctvdyn[k][0] - converged[k]:+.4f}" for k in keys)) if dt == 1e-3 else ""
        rows.append((f"{dt * 1e3:g} ms", *cells, report))
    return list_table(("dt", "occupant first peak [g]", "occupant peak [g]", "collision time [s]",
                       "struck penetration [in]", "the 1969 CTVDYN scheme at this dt (the same four)"), rows,
                      "Pymunk's own scheme (``method='pymunk'``): errors against the converged Appendix A",
                      notes=[f"Converged: the reference at dt = 10 and 20 us, Richardson-extrapolated (CTVDYN is "
                             f"first order): occupant first peak {converged[keys[0]]:.2f} g, peak "
                             f"{converged[keys[1]]:.2f} g, collision time {converged[keys[2]]:.4f} s, struck "
                             f"penetration {converged[keys[3]]:.3f} in.  The "
                             "collision time is flagged on the step after the maximum, so its error is of the "
                             "order of dt.  The test: ``tests/side_impact/test_engine.py``."])


@table("sandbox-vs-side")
def _sandbox_vs_side():
    from reference.side_impact import Deck
    from tests.world import test_sandbox_vs_reference as tv
    cases = {**tv.SQUARE, **tv.YAWED}
    decks = [dataclasses.replace(Deck(), **change) for change in cases.values()]
    reference = dict(zip(cases, tv.reference_figures(decks)))
    rows = []
    for name, change in cases.items():
        yaw = change.get("striking_yaw", 0.0)
        width = 78.0 if name in tv.SQUARE else 10.0
        ref = reference[name]
        for dt in tv.DTS:
            got = tv.sandbox_figures(dataclasses.replace(Deck(), **change), dt, width)
            total = ref["total"] * math.cos(math.radians(yaw))
            rows.append((name if dt == tv.DTS[0] else "", f"{dt * 1e3:g} ms", pct(got["total"] / total - 1),
                         pct(got["struck"] / ref["struck"] - 1) if not yaw else "--",
                         pct(got["occupant"] / ref["occupant"] - 1), f"{got['yaw'] - ref['yaw']:+.2f}",
                         f"{(got['t_max'] - ref['t_max']) * 1e3:+.2f}"))
    a = reference["appendix A"]
    return list_table(("deck (Appendix A unless changed)", "sandbox dt", "total crush", "struck crush",
                       "occupant first peak", "struck yaw at 0.2 s [deg]", "time of max crush [ms]"), rows,
                      "The open sandbox against the side-impact program (its deck as a scene)",
                      notes=["Reference: ``reference.side_impact.simulate`` in mode ``as_documented`` (the "
                             "report's text: the documented crush cap and the elastic-plastic restraint) at dt "
                             "= 1e-5 s; the sandbox: `sandbox.world.side_scene.side_impact_scene` of the same deck "
                             "in Pymunk.  Both sides of each row come from ``reference_figures`` and "
                             "``sandbox_figures`` of ``tests/world/test_sandbox_vs_reference.py``.  Square "
                             "impacts give the striking car a 78 in front; the yawed ones a 10 in front, and "
                             "their total crush is compared along the struck face's normal (the reference's "
                             "times cos psi20).",
                             f"Appendix A reference: total crush {a['total']:.2f} in, struck crush "
                             f"{a['struck']:.2f} in, occupant first peak {a['occupant']:.2f} g, struck yaw at "
                             f"0.2 s {a['yaw']:.2f} deg, maximum crush at {a['t_max'] * 1e3:.2f} ms."])


# -- the modes (the 1969 quirks) ---------------------------------------------------------
@table("modes")
def _modes():
    from reference.side_impact import APPENDIX_A, MODES, simulate
    rows = []
    for label, changes in (("Appendix A", {}), ("Appendix B (yields at 4000 lb)",
                                               {"restraint_force_limit": 4000.0})):
        for mode in MODES:
            r = simulate(APPENDIX_A.with_changes(changes), mode=mode)
            s = r.summary_dict()
            rows.append((label if mode == "as_run" else "", f"``{mode}``", f"{s['peak_crush_force_lb']:.0f}",
                         f"{s['struck_max_pen_in']:.2f} / {s['striking_max_pen_in']:.2f}",
                         f"{s['collision_time_s']:.3f}",
                         f"{s['occupant_first_peak_lateral_g']:.2f}", f"{s['occupant_peak_lateral_g']:.2f}",
                         ", ".join(f"{e} {t:.3f}" for t, e in r.events())))
    return list_table(("deck", "mode", "peak crush force [lb]", "crush struck / striking [in]",
                       "collision time [s]", "occupant first peak [g]", "occupant peak [g]", "events [s]"), rows,
                      "The three modes on the report's two sample decks (dt = 1 ms, the report's step)")


@table("appendix-a-printout")
def _appendix_a_printout():
    from reference.side_impact import APPENDIX_A, simulate
    from reference.side_impact.printout import report_text
    text = report_text(simulate(APPENDIX_A))
    lines = text[text.index("OCCUPANT"):].splitlines()
    end = next(k for k, line in enumerate(lines) if k > 0 and line.strip() in ("STRUCK VEHICLE", "STRUCK"))
    lines = lines[:end]
    while not lines[-1].strip().startswith("."):  # the next table's heading and blank lines
        lines.pop()
    return [".. code-block:: text", ""] + [f"   {line}" for line in lines] + [""]


# -- reference tables of inputs and results ----------------------------------------------
@table("deck-fields")
def _deck_fields():
    from reference.side_impact import APPENDIX_A
    from reference.side_impact.fields import FIELDS
    rows = [(fl.line, f"``{fl.name}``", fl.symbol, fl.unit, fl.text, f"{getattr(APPENDIX_A, fl.name):g}",
             fl.range_text().removesuffix(fl.unit).strip()) for fl in FIELDS]
    return list_table(("line", "name", "symbol", "unit", "the report's description (CTDVAR)", "Appendix A",
                       "valid range"), rows, "The 32 lines of a side-impact deck (CTDVF1)",
                      widths=(5, 28, 8, 10, 30, 10, 14))


@table("severity-appendix-a")
def _severity():
    from reference.side_impact import APPENDIX_A, simulate
    sev = simulate(APPENDIX_A, record="steps").summary_dict()["severity"]
    rows = []
    for name, v in sev["vehicles"].items():
        dv = v["delta_v_mph"]
        rows.append((name, f"{dv['magnitude']:.2f} ({dv['longitudinal']:.2f}, {dv['lateral']:.2f})",
                     f"{v['pdof_deg']:.0f} deg, {v['pdof_clock']} o'clock", f"{v['ees_mph']:.2f}",
                     f"{v['crush_energy_ft_lb']:,.0f}", f"{v['peak_accel_g']:.2f} / {v['mean_accel_g']:.2f}",
                     f"{v['pulse_duration_s']:.3f}",
                     f"{v['oiv_m_s']['longitudinal']:.2f}, {v['oiv_m_s']['lateral']:.2f}",
                     f"{v['ora_g']['longitudinal']:.2f}, {v['ora_g']['lateral']:.2f}",
                     f"{v['thiv_km_h']:.1f}", f"{v['phd_g']:.2f}", f"{v['asi']:.2f}"))
    occ = sev["occupants"]["occupant"]
    audit = sev["energy_audit"]
    return list_table(("vehicle", "delta-V mph (long., lat.)", "PDOF", "EES mph", "crush energy ft-lb",
                       "peak / mean g", "pulse s", "OIV m/s (x, y)", "ORA g (x, y)", "THIV km/h", "PHD g",
                       "ASI"), rows,
                      "Severity of Appendix A (``crash-sandbox side --json``; the 1969 program at 1 ms)",
                      notes=[f"The occupant's peak resultant: {occ['peak_resultant_g']:.1f} g at "
                             f"{occ['peak_resultant_time_s']:.3f} s; 3 ms clip: "
                             f"{'undefined -- ' + occ['clip_3ms_g_note'] if occ['clip_3ms_g'] is None else occ['clip_3ms_g']}.",
                             f"Energy audit [ft-lb]: initial {audit['initial_kinetic_ft_lb']:,.0f} = final "
                             f"{audit['final_kinetic_ft_lb']:,.0f} + crush {audit['crush_ft_lb']:,.0f} + tangential "
                             f"{audit['tangential_ft_lb']:,.0f} + tires {audit['tires_ft_lb']:,.0f} + restraint "
                             f"{audit['restraint_ft_lb']:,.0f} + residual {pct(audit['residual_fraction'])}."])


# -- the directive ---------------------------------------------------------------------
class GeneratedTable(SphinxDirective):
    """``.. generated-table:: NAME``: the table NAME of `TABLES`, computed now."""

    required_arguments = 1
    has_content = False

    def run(self):
        name = self.arguments[0]
        if name not in TABLES:
            raise self.error(f"unknown generated table {name!r}; known: {', '.join(TABLES)}")
        self.env.note_dependency(__file__)
        _generated(self.env).add(self.env.docname)
        container = nodes.container(classes=["generated-table"])
        self.state.nested_parse(StringList(TABLES[name](), source=f"<generated-table {name}>"),
                                self.content_offset, container)
        return [container]


def _generated(env) -> set[str]:
    """The documents that hold generated tables."""
    if not hasattr(env, "crash_docs_generated"):
        env.crash_docs_generated = set()
    return env.crash_docs_generated


def _always_outdated(app, env, added, changed, removed):
    """Pages with generated tables are computed anew on every build."""
    return sorted(_generated(env) - set(removed))


def _purge(app, env, docname):
    _generated(env).discard(docname)


def _merge(app, env, docnames, other):
    _generated(env).update(_generated(other) & set(docnames))


def setup(app):
    app.add_directive("generated-table", GeneratedTable)
    app.connect("env-get-outdated", _always_outdated)
    app.connect("env-purge-doc", _purge)
    app.connect("env-merge-info", _merge)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1"}
