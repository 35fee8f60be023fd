"""One self-contained HTML page for a run: a colleague opens it from an e-mail, offline.

Everything is inlined -- the animation's frames as PNG data, the plots, the
styles and the few lines of script -- and the page's Content-Security-Policy
forbids loading anything else, so it makes no network request.  A page is
built from sections (`Section`): the program's pieces say what they hold,
this module only lays them out:

- `player`: the run's animation as a frame player (play/pause, a time
  slider, step buttons), from the GIF the program draws anyway;
- `image`: a PNG plot; `text`: a preformatted printout (the report's tables);
- `table`: rows under a header, sortable by clicking a column;
- `data`: nested inputs or outputs (dicts and lists) as nested tables;
- `validation`: what the program and mode that made the run were checked
  against, from `VALIDATION`.
"""

from __future__ import annotations

import base64
import html
import io
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from datetime import datetime, timezone

VALIDATION = {
    ("side", "as_run"): (
        "The 1969 program as it ran (CTDVIN, CTVDYN, CTFORC, CT0CC; CTDVIN 600 read left to right). "
        "Every printed cell of the report's Appendix A tables is reproduced within one unit of its "
        "last printed digit, its event lines at their printed times (tests/side_impact/test_appendix_a.py); "
        "Table III-3 with the prototype re-inferred from it: RMS deviation 2.82 % over Cases II-IV "
        "(tests/study)."),
    ("side", "as_run_relational"): (
        "The 1969 program with CTDVIN 600 read as a relational test: Table III-3 RMS deviation 13.6 % "
        "over Cases II-IV; kept as the listing's other reading (tests/study)."),
    ("side", "as_documented"): (
        "The report's text (Sec. 3): the crush law of the two faces in series capped at the lower "
        "limit, the elastic-perfectly-plastic restraint. Table III-3 RMS deviation 9.77 %; the open "
        "sandbox's Appendix A scene agrees with it to 0.1 % in crush and occupant peak "
        "(tests/world/test_sandbox_vs_reference.py)."),
    ("side", "pymunk-report"): (
        "The Pymunk engine carrying CTVDYN's arithmetic in its hooks: bit for bit the numpy reference "
        "(tests/side_impact/test_engine.py)."),
    ("side", "pymunk"): (
        "Pymunk's semi-implicit Euler: converges to the reference at first order; at 1 ms the occupant "
        "peak is within 0.3 g of the converged value (tests/side_impact/test_engine.py)."),
    ("springs", "rmn12"): (
        "RMN12 in numpy: the report's five sample problems (Part II) and exact solutions of linear "
        "chains (tests/springs); a 30-mass chain equals OpenSees' to 2.4e-15."),
    ("springs", "pymunk-report"): "RMN12 inside Pymunk's hooks: bit for bit the numpy reference (tests/springs).",
    ("springs", "pymunk"): "Pymunk's own stepping of the network: converges to the reference (tests/springs).",
    ("frame", "analyse"): (
        "Event-to-event limit analysis (Part I): collapse loads against a linear program of the "
        "plastic collapse (tests/frames/lp_oracle.py) and closed forms of beams and portals."),
    ("sandbox", "pymunk"): (
        "The open sandbox in Pymunk: the Appendix A scene within 0.1 % of the side-impact program "
        "(as documented) in crush and occupant peak at 1 ms; closed forms of wall, collinear and braking "
        "impacts; momentum conserved without tires (tests/world)."),
}
"""(program, mode or method) -> what it was checked against."""
CSP = "default-src 'none'; img-src data:; style-src 'unsafe-inline'; script-src 'unsafe-inline'"
MAX_FRAMES = 300
"""Frames a player holds at most: a longer animation is shown every n-th frame."""
MAX_ROWS = 5000
"""Rows of a table shown at most (a sweep of millions of runs shows its first rows)."""
STYLE = """
body{font:14px/1.45 system-ui,sans-serif;margin:2em auto;max-width:1100px;padding:0 1em;color:#222;
overflow-wrap:break-word}
h1{font-size:1.5em;margin-bottom:.2em}h2{font-size:1.15em;border-bottom:1px solid #ccc;margin-top:1.6em}
.meta{color:#666}.scroll{overflow-x:auto;max-width:100%}table{border-collapse:collapse;margin:.4em 0}
td,th{border:1px solid #ddd;padding:2px 6px;text-align:right;vertical-align:top}
th{background:#f3f3f3}th.sort{cursor:pointer}td.k,th.k{text-align:left}
pre{background:#f8f8f8;padding:.6em;overflow-x:auto;font-size:12px}img.plot{max-width:100%;height:auto}
.player{max-width:100%}.player img{max-width:100%;height:auto}
.player button{font-size:14px;margin-right:.3em}.player input{width:60%;vertical-align:middle}
.note{color:#666;font-size:.9em}.ok{color:#256;font-weight:600}
.warning{background:#fff4e5;border-left:4px solid #c60;padding:.3em .6em;margin:.4em 0}
.failed{background:#fde8e8;border-left:4px solid #c00;padding:.3em .6em;margin:.4em 0;font-weight:600}
"""
SCRIPT = """
for (const p of document.querySelectorAll('.player')) {
  const frames = JSON.parse(p.querySelector('script[type="application/json"]').textContent);
  const img = p.querySelector('img'), bar = p.querySelector('input'), label = p.querySelector('.time');
  const delay = Number(p.dataset.delay); let k = 0, timer = null;
  function show(i) { k = (i + frames.src.length) % frames.src.length; img.src = frames.src[k];
    bar.value = k; p.dataset.frame = k; label.textContent = frames.label[k]; }
  function play() { if (timer) return; timer = setInterval(() => show(k + 1), delay);
    p.querySelector('.play').textContent = 'pause'; p.dataset.playing = '1'; }
  function pause() { clearInterval(timer); timer = null; p.querySelector('.play').textContent = 'play';
    p.dataset.playing = '0'; }
  bar.max = frames.src.length - 1;
  p.querySelector('.play').onclick = () => timer ? pause() : play();
  p.querySelector('.back').onclick = () => { pause(); show(k - 1); };
  p.querySelector('.next').onclick = () => { pause(); show(k + 1); };
  bar.oninput = () => { pause(); show(Number(bar.value)); };
  show(0);
}
for (const t of document.querySelectorAll('table.sortable')) {
  t.querySelectorAll('th').forEach((th, col) => { th.classList.add('sort'); th.onclick = () => {
    const body = t.tBodies[0], rows = Array.from(body.rows), up = th.dataset.dir !== 'up';
    const key = r => { const v = r.cells[col].textContent, x = parseFloat(v); return isNaN(x) ? v : x; };
    rows.sort((a, b) => { const x = key(a), y = key(b); return (x > y ? 1 : x < y ? -1 : 0) * (up ? 1 : -1); });
    th.dataset.dir = up ? 'up' : 'down'; rows.forEach(r => body.appendChild(r)); }; });
}
"""


@dataclass(frozen=True)
class Section:
    """A titled part of the page; `body` is HTML."""

    title: str
    body: str
    id: str = ""


UNITS = (("ft_lb", "ft·lb"), ("lb_per_in", "lb/in"), ("m_s2", "m/s²"), ("deg_s", "deg/s"), ("km_h", "km/h"),
         ("m_s", "m/s"), ("mph", "mph"), ("in", "in"), ("ft", "ft"), ("mm", "mm"), ("m", "m"), ("kn", "kN"),
         ("n", "N"), ("kj", "kJ"), ("j", "J"), ("kg", "kg"), ("lb", "lb"), ("deg", "deg"), ("g", "g"), ("s", "s"))
"""A key's unit suffix and how the unit is written, the longest spellings first: a key says
its unit at its end (``delta_v_mph``, ``max_crush_in``, ``delta_v_km_h``, ``max_crush_mm``)
and is shown in that unit, unconverted."""
WORDS = {"delta v": "delta-V", "pdof": "PDOF", "oiv": "OIV", "ora": "ORA", "thiv": "THIV", "phd": "PHD",
         "asi": "ASI", "ees": "EES", "cfc": "CFC", "nchrp": "NCHRP", "cg": "CG", "3ms": "3 ms", "pen": "penetration",
         "decel": "deceleration", "accel": "acceleration", "long": "longitudinal", "lat": "lateral", "dof": "DOF",
         "rms": "RMS", "ii": "II", "iii": "III", "iv": "IV"}
"""Abbreviations of the keys, as a reader spells them."""
LABELS = {"crush_curve_lb_in": "crush curve [lb, in]", "max_crush_s": "time of max crush [s]",
          "clip_3ms_g": "3 ms clip [g]", "clip_3ms_time_s": "3 ms clip time [s]", "message": "outcome"}
"""Keys that read otherwise (an end that is not one unit, a time named by its event)."""
FEW = 8
"""A list of at most this many like dicts is laid out a column each, more a row each."""
DIGITS = 4
"""Significant figures of a number on the page (the JSON and the CSV keep them all)."""


def escape(value) -> str:
    return html.escape(str(value), quote=True)


def label(key: str) -> str:
    """A JSON key as a reader reads it: words, abbreviations spelled out or capitalised, the
    unit its suffix says in brackets -- ``delta_v_mph`` "delta-V [mph]", ``crush_energy_ft_lb``
    "crush energy [ft·lb]", ``peak_force_kn`` "peak force [kN]"; a sweep's output of a body,
    ``struck.delta_v_long_mph``, "struck: delta-V longitudinal [mph]"."""
    key = str(key)
    if key in LABELS:
        return LABELS[key]
    owner, dot, key = key.rpartition(".")
    if dot:
        return f"{owner}: {label(key)}"
    suffix, shown = _suffix(key)
    words = " ".join(WORDS.get(w, w) for w in key.removesuffix("_" + suffix if suffix else "").split("_"))
    for phrase, spelled in WORDS.items():
        if " " in phrase:
            words = f" {words} ".replace(f" {phrase} ", f" {spelled} ").strip()
    return f"{words} [{shown}]" if shown else words


def unit(key: str) -> str:
    """The unit a key's suffix says, as it is written (``max_crush_mm`` "mm"), or ''."""
    return _suffix(key)[1]


def _suffix(key: str) -> tuple[str, str]:
    """(the unit's suffix, the unit) of a key, ('', '') where it ends in none."""
    return next(((suffix, shown) for suffix, shown in UNITS if key.endswith("_" + suffix)
                 and len(key) > len(suffix) + 1), ("", ""))


def number(value, exact: bool = False) -> str:
    """A value as the page shows it: a float to `DIGITS` significant figures (no exponent
    between 1e-4 and 1e9; `exact`: every digit, as an input was given), None and NaN (not
    defined) as '-', booleans as yes/no, anything else as text."""
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        if math.isnan(value):
            return "-"
        if exact or math.isinf(value):
            return repr(value).removesuffix(".0")
        if value == 0.0:
            return "0"
        rounded = float(f"{value:.{DIGITS - 1}e}")
        power = math.floor(math.log10(abs(rounded)))
        if not -4 <= power < 9:
            return f"{rounded:.{DIGITS - 1}e}"
        shown = f"{rounded:.{max(DIGITS - 1 - power, 0)}f}"
        return shown.rstrip("0").rstrip(".") if "." in shown else shown
    return escape(value)


def image(png: bytes, alt: str) -> str:
    """A PNG, inlined."""
    return f'<img class="plot" alt="{escape(alt)}" src="data:image/png;base64,{base64.b64encode(png).decode()}">'


def text(printout: str) -> str:
    """A printout, as it prints."""
    return f"<pre>{escape(printout)}</pre>"


def scroll(body: str) -> str:
    """`body` in a box as wide as the page that scrolls sideways when `body` is wider."""
    return f'<div class="scroll">{body}</div>'


def table(header: Sequence[str], rows: Iterable[Sequence], *, sortable: bool = False, keys: int = 0,
          total: int | None = None, titles: Sequence[str] | None = None, exact: bool = False) -> str:
    """Rows under a header, in a scrolling box; the first `keys` columns are labels (left-aligned);
    `titles`, a header's tooltip each (the key a label stands for); `exact`: the numbers with
    every digit (inputs)."""
    rows = list(rows)
    shown = rows[:MAX_ROWS]
    cls = ' class="sortable"' if sortable else ""
    titles = titles or [""] * len(header)
    head = "".join(f'<th{" class=k" if c < keys else ""}{_title(t)}>{escape(h)}</th>'
                   for c, (h, t) in enumerate(zip(header, titles)))
    head = f"<thead><tr>{head}</tr></thead>" if head else ""
    body = "".join("<tr>" + "".join(f'<td{" class=k" if c < keys else ""}>{_cell(v, exact)}</td>'
                                    for c, v in enumerate(row)) + "</tr>" for row in shown)
    note = ""
    count = total if total is not None else len(rows)
    if count > len(shown):
        note = f'<p class="note">The first {len(shown)} of {count} rows; the CSV has them all.</p>'
    return scroll(f"<table{cls}>{head}<tbody>{body}</tbody></table>") + note


def _title(tip: str) -> str:
    return f' title="{escape(tip)}"' if tip else ""


def _cell(value, exact: bool = False) -> str:
    """A table's cell: a number or text, or nested data as `data` lays it out."""
    return data(value, as_given=exact) if isinstance(value, (Mapping, list, tuple)) else number(value, exact)


def data(value, *, as_given: bool = False) -> str:
    """Nested dicts and lists as nested tables: a dict as rows (key, value), its keys as
    `label` reads them, the numbers to `DIGITS` (`as_given`: as an input file gives them, its
    keys' spellings and every digit); a few like dicts (a
    scene's vehicles) as one table of a column each, their nested dicts as rows under their
    key ("tires: mu"), headed by their names where they have one; many as one table of a row
    each; a list of lists as rows; a list of numbers on one line."""
    name = str if as_given else label
    if isinstance(value, Mapping):
        if not value:
            return "-"
        return scroll("<table>" + "".join(f'<tr><th class="k">{escape(name(k))}</th>'
                                          f'<td class="k">{data(v, as_given=as_given)}</td></tr>'
                                          for k, v in value.items()) + "</table>")
    if isinstance(value, (list, tuple)):
        if value and all(isinstance(v, Mapping) for v in value):
            flat = [_flat(v) for v in value]
            columns = list(dict.fromkeys(k for v in flat for k in v))
            shown = [": ".join(name(k) for k in c) for c in columns]
            if len(value) <= FEW:
                named = all("name" in v for v in value)
                heads = [str(v["name"]) if named else f"#{k + 1}" for k, v in enumerate(value)]
                rows = ([s, *(v.get(c) for v in flat)] for s, c in zip(shown, columns)
                        if not (named and c == ("name",)))
                return table(["", *heads], rows, keys=1, exact=as_given)
            return table(shown, ([v.get(c) for c in columns] for v in flat), exact=as_given)
        if value and all(isinstance(v, (list, tuple)) for v in value):
            return table([], value, exact=as_given)
        return ", ".join(_cell(v, as_given) for v in value) or "-"
    return number(value, as_given)


def _flat(value: Mapping, above: tuple[str, ...] = ()) -> dict[tuple[str, ...], object]:
    """A dict's entries by their path of keys, nested dicts opened."""
    out = {}
    for k, v in value.items():
        if isinstance(v, Mapping) and v:
            out.update(_flat(v, (*above, k)))
        else:
            out[(*above, k)] = v
    return out


def player(gif: bytes, labels: Sequence[str] | None = None, delay_ms: float | None = None) -> str:
    """The frames of a GIF as a player: play/pause, slider, step buttons, a time label each."""
    import imageio.v3 as iio

    stack = iio.imread(gif, index=None)
    if delay_ms is None:
        delay_ms = float(iio.immeta(gif, index=0).get("duration", 40))
    every = -(-len(stack) // MAX_FRAMES)
    labels = list(labels)[::every] if labels is not None else None
    stack, delay_ms = stack[::every], delay_ms * every
    sources = []
    for frame in stack:
        buffer = io.BytesIO()
        iio.imwrite(buffer, frame[..., :3], extension=".png", optimize=True)
        sources.append("data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode())
    labels = list(labels) if labels is not None else [f"frame {k + 1} of {len(sources)}" for k in range(len(sources))]
    labels = (labels + [labels[-1]] * len(sources))[:len(sources)]
    frames = json.dumps({"src": sources, "label": labels}).replace("</", "<\\/")
    height, width = stack.shape[1:3]
    return (f'<div class="player" data-frame="0" data-playing="0" data-delay="{max(delay_ms, 20):g}">'
            f'<img width="{width}" height="{height}" alt="animation"><br>'
            '<button class="back" title="one frame back">&#9664;</button><button class="play">play</button>'
            '<button class="next" title="one frame on">&#9654;</button> <input type="range" min="0" value="0"> '
            f'<span class="time"></span><script type="application/json">{frames}</script></div>')


def validation(program: str, mode: str) -> str:
    """What `program` in `mode` (or method) was checked against."""
    said = VALIDATION.get((program, mode))
    if said:
        return f"<p>{escape(said)}</p>"
    return f"<p>No validation is recorded for {escape(program)} / {escape(mode)}.</p>"


def page(title: str, subtitle: str, sections: Sequence[Section]) -> str:
    """The whole page: title, subtitle, a table of contents, the sections, styles, script."""
    from sandbox import __version__

    made = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    toc = " &middot; ".join(f'<a href="#{escape(s.id or _slug(s.title))}">{escape(s.title)}</a>' for s in sections)
    body = "".join(f'<section id="{escape(s.id or _slug(s.title))}"><h2>{escape(s.title)}</h2>{s.body}</section>'
                   for s in sections)
    return (f'<!doctype html><html lang="en"><head><meta name="generator" content="crash-sandbox">'
            f'<meta charset="utf-8"><meta http-equiv="Content-Security-Policy" content="{CSP}">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{escape(title)}</title><style>{STYLE}</style></head><body>"
            f'<h1>{escape(title)}</h1><p class="meta">{escape(subtitle)} &middot; crash-sandbox {escape(__version__)} '
            f"&middot; {made}</p><nav>{toc}</nav>{body}<script>{SCRIPT}</script></body></html>\n")


def _slug(title: str) -> str:
    return "".join(c if c.isalnum() else "-" for c in title.lower()).strip("-")
