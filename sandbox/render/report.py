"""The HTML report of each program's run (`--html`): its sections, laid out by `html.page`.

Each builder takes the run's result and the pieces the command draws anyway
(the printout, the plot, the animation) and returns the page: the title and
what made the run, what that was checked against, the animation, the
summary and severity, the events, the plots, the report's tables, and every
input with its unit.  A sandbox page opens with its key results
(`key_results`) and its scale diagram (`sandbox.render.diagram`).  The
summary's keys are shown as `html.label` reads them, its numbers to
`html.DIGITS` significant figures, the run's status as `outcome` words it.
"""

from __future__ import annotations

from collections.abc import Sequence

from reference.core.result import STATUS_MESSAGES
from sandbox.render import html
from sandbox.render.html import Section


OUTCOMES = {STATUS_MESSAGES[0]: "the run reached its stop time", STATUS_MESSAGES[1]: "every vehicle came to rest"}
"""The result protocol's normal ends as a client reads them."""


def outcome(summary: dict) -> str:
    """How the run ended, in words, at its end time where the summary gives one; a run that
    failed (status < 0) says that its numbers are not to be trusted; a message the protocol
    does not know (a frame's) is shown as it is."""
    message = summary.get("message", "")
    at = f" at t = {html.number(summary['end_s'])} s" if summary.get("end_s") is not None else ""
    if summary.get("status", 0) < 0:
        return f'<p class="failed">The run failed{at}: {html.escape(message)} Its numbers are not to be trusted.</p>'
    said = f"Ended normally{at}: {OUTCOMES[message]}." if message in OUTCOMES else message
    return f'<p class="ok">{html.escape(said)}</p>'


def _scalars(summary: dict, skip: Sequence[str] = ()) -> str:
    """How the run ended, then the summary's scalar entries as a table (quantity, value),
    labelled by their keys."""
    rows = [(html.label(k), v) for k, v in summary.items()
            if k not in (*skip, "status", "message") and not isinstance(v, (dict, list))]
    return outcome(summary) + html.table(["quantity", "value"], rows, keys=1)


def _notes(metrics: dict[str, dict]) -> str:
    """The reasons an undefined metric has ('<key>_note'), each once per owner: the metrics
    it holds for are named together."""
    said: dict[tuple[str, str], list[str]] = {}
    for owner, values in metrics.items():
        for key, note in values.items():
            if key.endswith("_note"):
                said.setdefault((owner, note), []).append(html.label(key.removesuffix("_note")))
    return "".join(f'<p class="note">{html.escape(owner)}: {html.escape(", ".join(keys))}: {html.escape(note)}</p>'
                   for (owner, note), keys in said.items())


def _metrics(metrics: dict[str, dict], skip: Sequence[str] = ()) -> list[str]:
    """The keys of the metrics of every owner, in their order, less their notes and `skip`
    (whatever spelling their units have: a US run's ``crush_energy_ft_lb``, an SI run's own)."""
    return [k for k in dict.fromkeys(k for values in metrics.values() for k in values)
            if not k.endswith("_note") and k not in skip]


def _value(value):
    """A metric's value in a table: a dict of parts (delta-V's) on one line."""
    if isinstance(value, dict):
        return ", ".join(f"{k} {html.number(v)}" for k, v in value.items())
    return value


def severity_sections(severity: dict | None, note: str | None = None) -> list[Section]:
    """The severity metrics (`reference.severity.summary`) as tables: vehicles, occupants, the
    energy audit; a metric that is undefined shows '-' and its reason below."""
    if severity is None:
        return [Section("Severity", f"<p>{html.escape(note or 'not computed')}</p>")]
    names = list(severity["vehicles"])
    vehicle_keys = _metrics(severity["vehicles"], ("flail_space", "nchrp_350_limits"))
    rows = [[html.label(key)] + [_value(severity["vehicles"][n].get(key)) for n in names] for key in vehicle_keys]
    body = html.table(["metric", *names], rows, keys=1)
    limits = severity["vehicles"][names[0]].get("nchrp_350_limits") if names else None
    if limits:
        body += (f'<p class="note">NCHRP 350 limits: OIV preferred {limits["oiv_m_s"]["preferred"]:g}, maximum '
                 f'{limits["oiv_m_s"]["maximum"]:g} m/s; ORA preferred {limits["ora_g"]["preferred"]:g}, maximum '
                 f'{limits["ora_g"]["maximum"]:g} g.  Accelerations: '
                 f'{"CFC " + str(severity["cfc"]) if severity["cfc"] else "unfiltered"}.</p>')
    out = [Section("Severity: vehicles", body + _notes(severity["vehicles"]), "severity")]
    if severity["occupants"]:
        people = list(severity["occupants"])
        rows = [[html.label(k)] + [_value(severity["occupants"][p].get(k)) for p in people]
                for k in _metrics(severity["occupants"])]
        out.append(Section("Severity: occupants", html.table(["metric", *people], rows, keys=1)
                           + _notes(severity["occupants"])))
    audit = severity["energy_audit"]
    out.append(Section("Energy audit", html.table(["term", "value"], ((html.label(k), v) for k, v in audit.items()),
                                                  keys=1)
                       + '<p class="note">initial kinetic = final kinetic + crush + tangential + tires + restraint '
                         "+ residual; the residual is the integration's error (first order in dt), or an occupant's impacts "
                         "on physical compartment walls.</p>"))
    return out


def _events(events: Sequence[dict]) -> Section:
    rows = [(e["time_s"], e["code"], " / ".join(e.get("bodies", []))) for e in events]
    return Section("Events", html.table(["time [s]", "event", "bodies"], rows, sortable=True) if rows
                   else "<p>none</p>")


def side_report(result, *, title: str, printout: str, png: bytes, gif: bytes, fps: float) -> str:
    """A side impact: deck, animation, summary, severity, events, Figs. III-10/11, the tables."""
    from reference.side_impact.fields import FIELDS

    summary = result.summary_dict(0)
    deck = summary["deck"]
    inputs = html.table(["line", "name", "value", "unit", "the report's label"],
                        [(f.line, f.name, deck[f.name], f.unit, f.text) for f in FIELDS], keys=2, exact=True)
    sections = [
        Section("Validation", html.validation("side", result.mode)
                + (html.validation("side", result.method) if result.method != "ctvdyn" else "")),
        Section("Animation", html.player(gif, _times(gif, fps))),
        Section("Summary", _scalars(summary, ("deck", "events", "mode", "method"))),
        *severity_sections(summary.get("severity"), summary.get("severity_note")),
        _events(summary["events"]),
        Section("Plots", html.image(png, "decelerations and penetrations (Figs. III-10/11)")),
        Section("The report's tables", html.text(printout)),
        Section("Inputs", inputs),
    ]
    return html.page(title, f"side impact, mode {result.mode}, method {result.method}", sections)


def _times(gif: bytes, fps: float) -> list[str]:
    """'t = ... s' labels of the GIF's frames, drawn at `fps` frames per simulated second
    from t = 0."""
    import imageio.v3 as iio

    n = iio.improps(gif, index=None).shape[0]
    return [f"t = {k / fps:.4f} s" for k in range(n)]


def springs_report(result, *, title: str, printout: str, png: bytes, gif: bytes, fps: float) -> str:
    """A spring network: deck, animation, summary, output, plots."""
    summary = result.summary_dict(0)
    sections = [
        Section("Validation", html.validation("springs", result.method)),
        Section("Animation", html.player(gif, _times(gif, fps))),
        Section("Summary", _scalars(summary, ("deck", "units")) + html.data(
            {k: v for k, v in summary.items() if isinstance(v, (dict, list)) and k != "deck"})),
        Section("Plots", html.image(png, "time histories and force-deflection loops")),
        Section("Output (Fig. II-8)", html.text(printout)),
        Section("Inputs", f"<p>Units: {html.escape(summary.get('units') or 'consistent units')}</p>"
                + html.data(summary["deck"], as_given=True)),
    ]
    return html.page(title, f"masses and springs (RMN12), method {result.method}", sections)


def frame_report(result, *, printout: str, png: bytes, gif: bytes) -> str:
    """A frame's limit analysis: the frame, the hinges forming, the collapse."""
    import dataclasses

    summary = result.summary_dict(0)
    frame = dataclasses.asdict(result.frame)
    sections = [
        Section("Validation", html.validation("frame", "analyse")),
        Section("Animation", html.player(gif)),
        Section("Summary", _scalars(summary) + html.data({k: summary[k] for k in ("hinges", "events")
                                                           if k in summary})),
        Section("Plots", html.image(png, "the frame, its collapse mechanism and the curve")),
        Section("Printout", html.text(printout)),
        Section("Inputs", f"<p>Units: {html.escape(result.frame.units or 'consistent units')}</p>"
                + html.data(frame, as_given=True)),
    ]
    return html.page(result.frame.title or "frame", "limit analysis of a planar frame (Part I)", sections)


def _keyed(values: dict, stem: str) -> tuple[str, object]:
    """The key of `values` that is `stem` with its unit (``delta_v`` -> ``delta_v_mph``, or
    ``delta_v_km_h`` in an SI scene's summary), and its value."""
    key = next(k for k in values if k.startswith(stem + "_") and html.unit(k))
    return key, values[key]


def _deepest(by_face: dict) -> str:
    """A crush by face as its deepest and that face, '0' where no face is crushed."""
    face, crush = max(by_face.items(), key=lambda kv: kv[1])
    return f"{html.number(crush)} ({face})" if crush > 0 else "0"


def key_results(summary: dict) -> str:
    """What a reconstructionist reads first: how the run ended, the warnings, per vehicle its
    delta-V and PDOF (over its first collision), its largest and residual crush and their
    face, where and how it came to rest; every collision's; the occupants' peaks."""
    vehicles, severity = summary["vehicles"], summary["severity"]
    warnings = list(summary["warnings"]) + [
        f"{name} was still moving at the end of the run: its rest position is where it was then"
        for name, v in vehicles.items() if not v["at_rest"]]
    body = outcome(summary) + "".join(f'<p class="warning">Warning: {html.escape(w)}</p>' for w in warnings)
    residual = severity["energy_audit"].get("residual_fraction")
    if residual is not None:
        body += (f'<p class="note">Energy audit: {html.number(100 * residual)} % of the initial kinetic energy is not '
                 "accounted for by the laws (the integration's error, or an occupant's impacts on physical "
                 "compartment walls).</p>")
    if vehicles:
        first = next(iter(vehicles.values()))
        dv, _ = _keyed(first, "delta_v")
        unit = html.unit(dv)
        header = ["vehicle", f"delta-V [{unit}]", f"longitudinal [{unit}]", f"lateral [{unit}]", "PDOF [deg]",
                  "PDOF [o'clock]", html.label(_keyed(first, "max_crush")[0]) + " (face)",
                  html.label(_keyed(first, "residual_crush")[0]) + " (face)",
                  html.label(_keyed(first, "rest_position")[0]), html.label("rest_heading_deg"), "at rest"]
        rows = []
        for name, v in vehicles.items():
            delta_v, pdof = v[dv], severity["vehicles"][name]
            rows.append([name, delta_v["magnitude"], delta_v["longitudinal"], delta_v["lateral"], pdof.get("pdof_deg"),
                         pdof.get("pdof_clock"), _deepest(_keyed(v, "max_crush")[1]),
                         _deepest(_keyed(v, "residual_crush")[1]), _keyed(v, "rest_position")[1],
                         v["rest_heading_deg"], v["at_rest"]])
        body += ("<h3>Vehicles</h3>" + html.table(header, rows, keys=1)
                 + '<p class="note">Delta-V and PDOF over each vehicle\'s first collision (longitudinal forward, '
                   "lateral to the right, in the vehicle's frame); crush: the deepest face's.</p>")
    collisions = severity.get("collisions") or []
    if collisions:
        dv, _ = _keyed(collisions[0], "delta_v")
        force, _ = _keyed(collisions[0], "peak_force")
        rows = [[n, " / ".join(c["bodies"]), " / ".join(f or "-" for f in c["faces"]), c["kind"], c["start_s"],
                 c["end_s"], ", ".join(f"{b} {html.number(d['magnitude'])}" for b, d in c[dv].items()),
                 ", ".join(f"{b} {html.number(p)}" for b, p in c["pdof_deg"].items()), c[force]]
                for n, c in enumerate(collisions, start=1)]
        body += "<h3>Collisions</h3>" + html.table(
            ["", "bodies", "faces", "kind", "start [s]", "end [s]", html.label(dv), "PDOF [deg]", html.label(force)],
            rows, keys=1)
    occupants = summary["occupants"]
    if occupants:
        keys = list(dict.fromkeys(k for o in occupants.values() for k in o))
        body += "<h3>Occupants</h3>" + html.table(["occupant", *map(html.label, keys)],
                                                  ([name, *(o.get(k) for k in keys)] for name, o in occupants.items()),
                                                  keys=2)
    return body


def sandbox_report(result, *, printout: str, png: bytes, gif: bytes, fps: float) -> str:
    """A sandbox scene: the key results, the scale diagram, the animation, the severity, the
    vehicles, occupants and contacts, the events, the plots, the scene."""
    from reference.units import SCENE_QUANTITIES
    from sandbox.render.diagram import diagram_png

    summary = result.summary_dict(0)
    scene = result.runs[0].scene
    system = scene.units
    legend = html.table(["quantity", "unit"], [(q, SCENE_QUANTITIES[q][0 if system == "US" else 1])
                                               for q in SCENE_QUANTITIES], keys=1)
    sections = [
        Section("Key results", key_results(summary)),
        Section("Scale diagram", html.image(diagram_png(result, 0, summary), "scale diagram: initial positions, "
                                            "paths, points of impact, rest positions and damage")),
        Section("Animation", html.player(gif, _times(gif, fps))),
        *severity_sections(summary["severity"]),
        Section("Vehicles", html.data([{"name": n, **v} for n, v in summary["vehicles"].items()])),
        Section("Occupants", html.data([{"name": n, **o} for n, o in summary["occupants"].items()])
                if summary["occupants"] else "<p>none</p>"),
        Section("Contacts", html.data(summary["contacts"]) if summary["contacts"] else "<p>none</p>"),
        _events(summary["events"]),
        Section("Plots", html.image(png, "paths, accelerations and contact forces")),
        Section("Printout", html.text(printout)),
        Section("Validation", html.validation("sandbox", result.method)),
        Section("Inputs", f"<p>Units: {system}; the scene as its file reads, with the defaults filled in.</p>"
                + legend + html.data(scene.as_read, as_given=True)),
    ]
    return html.page(scene.title or "sandbox scene", "the open sandbox (Pymunk)", sections)


def sweep_report(result, *, title: str, png: bytes, summary: str, base: dict, program: str, mode: str) -> str:
    """A sweep: the response plots, the inputs and outputs of every run (sortable)."""
    names, keys = list(result.inputs), list(result.outputs)
    n = len(result)

    def rows():
        for i in range(min(n, html.MAX_ROWS)):
            status = "ok" if i not in result.invalid else "invalid: " + result.invalid[i]
            yield [i, *(float(result.inputs[k][i]) for k in names), status,
                   *(float(result.outputs[k][i]) for k in keys)]

    sections = [
        Section("Validation", html.validation(program, mode)),
        Section("Response", html.image(png, "outputs against the inputs")),
        Section("Summary", html.text(summary)),
        Section("Runs", html.table(["run", *names, "status", *map(html.label, keys)], rows(), sortable=True, total=n,
                                   titles=["", *names, "", *keys])),
        Section("Base case", html.data(base, as_given=True)),
    ]
    return html.page(title, f"sweep of {n} runs ({program})", sections)


def study_report(table, *, text: str, figures: Sequence[tuple[str, bytes]], mode: str) -> str:
    """Table III-3: the study's table against the report's, and its figures."""
    sections = [
        Section("Validation", html.validation("side", mode)),
        Section("Table III-3", html.text(text)),
        Section("Figures", "".join(f"<figure>{html.image(png, name)}<figcaption>{html.escape(name)}</figcaption>"
                                   "</figure>" for name, png in figures)),
        Section("Data", html.data(table.as_dict())),
    ]
    return html.page("Table III-3: the side-collision study", f"Sec. 5, mode {mode}", sections)

