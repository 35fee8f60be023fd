"""Files at the edge: decks in, results out.

Decks load from TOML (``*.toml``, fields by name) or from the report's own
data-file layout (any other name: CTDVF1, one value per line).  Results are
written atomically (a temporary file in the same folder, then a rename), and
an existing file is only replaced by output of its own kind: a CSV by a CSV,
a GIF by a GIF.  Every problem raises `InputError` or `DeckError` with a
one-line message; the command line turns either into exit status 2.
"""

from __future__ import annotations

import csv
import io
import json
import os
import tempfile
from collections.abc import Iterable
from pathlib import Path

from reference.frames.analysis import FrameResult
from reference.frames.crush import CrushCurve
from reference.frames.frame import Frame
from reference.side_impact import events
from reference.side_impact.deck import Deck, DeckError, parse_toml
from reference.side_impact.printout import TABLE_COLUMNS, table_columns
from reference.side_impact.result import SideImpactResult
from reference.springs.deck import SpringDeck
from reference.springs.runner import SpringResult

FORMAT_TAG = "crash-sandbox"
"""Key that marks a JSON file as written by this program."""


class InputError(ValueError):
    """A problem with a file or an option; the message is one line."""


def load_deck(path: str | os.PathLike) -> Deck:
    """A side-impact deck from a TOML file or a CTDVF1 data file."""
    return load_side_input(path)[0]


def load_side_input(path: str | os.PathLike) -> tuple[Deck, dict | None]:
    """A side-impact deck, and the ``[engine]`` table of a TOML deck (None if it has none).

    The table holds `sandbox.engine.EngineOptions` fields (scheme, walls,
    wall_restitution, wall_friction, occupant_radius); the deck's 32 fields
    stay flat ``name = value`` pairs.
    """
    path = Path(path)
    text = _read_text(path)
    if path.suffix.lower() != ".toml":
        return Deck.from_ctdvf1(text, source=str(path)), None
    data = parse_toml(text, str(path))
    engine = data.pop("engine", None)
    if engine is not None and not isinstance(engine, dict):
        raise DeckError(f"{path}: engine = {engine!r} must be a table [engine]")
    return Deck.from_toml_data(data, str(path)), engine


def load_spring_deck(path: str | os.PathLike) -> SpringDeck:
    """A spring network from a TOML file or a text file of RMN12 DATA statements."""
    path = Path(path)
    text = _read_text(path)
    if path.suffix.lower() == ".toml":
        return SpringDeck.from_toml(text, source=str(path))
    return SpringDeck.from_data(text, source=str(path))


def _read_text(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"deck file {path} does not exist") from None
    except IsADirectoryError:
        raise InputError(f"deck file {path} is a folder, not a file") from None
    except UnicodeDecodeError:
        raise DeckError(f"deck file {path} is not a text file") from None
    except OSError as exc:
        raise InputError(f"deck file {path} cannot be read: {exc.strerror}") from None


def load_frame(path: str | os.PathLike) -> Frame:
    """A frame from a TOML file."""
    path = Path(path)
    return Frame.from_toml(_read_text(path), source=str(path))


def frame_json(result: FrameResult) -> str:
    """A limit analysis's summary: load factors, stiffness, hinges, curve, and the crush
    characteristic in lb and in."""
    data = {FORMAT_TAG: "frame limit analysis", **result.summary_dict()}
    if result.frame.units:
        try:
            curve = CrushCurve.from_result(result)
        except ValueError:
            curve = None
        if curve is not None:
            k, g = curve.bilinear()
            data["crush_curve_lb_in"] = {"deflection": list(curve.deflection), "force": list(curve.force),
                                         "stiffness_lb_per_in": k, "limit_lb": g}
    return json.dumps(data, indent=2, allow_nan=False) + "\n"


def frame_csv(result: FrameResult) -> str:
    """The load-deflection curve: control deflection, load factor, force (the load factor
    times the resultant reference force), in the frame's units."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["control_deflection", "load_factor", "force"])
    for d, lam in result.curve:
        writer.writerow([repr(float(d)), repr(float(lam)), repr(float(lam * result.load_scale))])
    return out.getvalue()


def sniff_kind(path: Path) -> str | None:
    """What an existing file holds: csv, json, gif, png, text, other, or None if empty."""
    head = path.read_bytes()[:65536]
    if not head:
        return None
    if head.startswith(b"GIF8"):
        return "gif"
    if head.startswith(b"\x89PNG"):
        return "png"
    try:
        text = head.decode("utf-8")
    except UnicodeDecodeError:
        return "other"
    if text.lstrip().startswith("{"):
        try:
            if FORMAT_TAG in json.loads(path.read_text(encoding="utf-8")):
                return "json"
        except (json.JSONDecodeError, UnicodeDecodeError, TypeError):
            pass
        return "other"
    first = text.splitlines()[0] if text.splitlines() else ""
    if "," in first and first.replace("_", "").replace(",", "").isalnum():
        return "csv"
    return "text"


def check_outputs(outputs: Iterable[tuple[str, str | os.PathLike | None, str]],
                  inputs: Iterable[str | os.PathLike] = ()) -> None:
    """Refuse, before anything runs, outputs that could not be written or would destroy data.

    Parameters
    ----------
    outputs : iterable of (option, path or None, kind)
        For example ``("--csv", "out.csv", "csv")``; None paths are skipped.
    inputs : iterable of paths
        Files the run reads, which no output may replace.
    """
    seen: dict[Path, str] = {}
    protected = {Path(p).resolve() for p in inputs}
    for option, path, kind in outputs:
        if path is None:
            continue
        target = Path(path)
        resolved = target.resolve()
        if resolved in seen:
            raise InputError(f"{option} {target}: the same file is also given to {seen[resolved]}")
        seen[resolved] = option
        if resolved in protected:
            raise InputError(f"{option} {target}: that is an input of this run; choose another file")
        parent = resolved.parent
        if not parent.is_dir():
            raise InputError(f"{option} {target}: folder {parent} does not exist")
        if not os.access(parent, os.W_OK):
            raise InputError(f"{option} {target}: folder {parent} is not writable")
        if target.is_dir():
            raise InputError(f"{option} {target}: is a folder, not a file")
        if target.exists():
            found = sniff_kind(target)
            if found is not None and found != kind:
                raise InputError(
                    f"{option} {target}: refusing to overwrite a file that holds {found}, "
                    f"not {kind} output; choose another name or remove it"
                )


def write_atomic(path: str | os.PathLike, data: bytes | str | Iterable[str]) -> None:
    """Write `data` (bytes, text, or text in pieces, for a file too large to hold in
    memory at once) to `path` all at once: a temporary file, then an atomic rename."""
    path = Path(path)
    pieces = [data] if isinstance(data, (bytes, str)) else data
    fd, tmp = tempfile.mkstemp(dir=path.resolve().parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            for piece in pieces:
                fh.write(piece.encode("utf-8") if isinstance(piece, str) else piece)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def side_csv(result: SideImpactResult, i: int = 0) -> str:
    """Scenario i's print rows and event rows as CSV: `TABLE_COLUMNS`, unrounded, in the
    report's units; an engine run with physical walls adds ``wall_impulse_lb_s``, the
    wall contact impulse of the row's step."""
    cols = table_columns(result, i)
    names = list(TABLE_COLUMNS)
    if "wall_impulse" in result.fields:
        printed = result.codes(i) != events.STEP
        cols["wall_impulse_lb_s"] = result.column("wall_impulse", i)[printed]
        names.append("wall_impulse_lb_s")
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(names)
    for r in range(len(cols["time_s"])):
        writer.writerow([cols[name][r] if name == "event" else repr(float(cols[name][r]))
                         for name in names])
    return out.getvalue()


def springs_csv(result: SpringResult, i: int = 0) -> str:
    """Network i's rows as CSV: time_s, then x_j, v_j, a_j of every mass j and force_i,
    xrel_i of every spring i, in the deck's units (ground frame)."""
    n_masses, n_springs = result.x.shape[2], result.force.shape[2]
    names = ["time_s"] + [f"{q}_{j + 1}" for j in range(n_masses) for q in ("x", "v", "a")]
    names += [f"{q}_{s + 1}" for s in range(n_springs) for q in ("force", "xrel")]
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(names)
    for r, t in enumerate(result.t):
        row = [t]
        for j in range(n_masses):
            row += [result.x[i, r, j], result.v[i, r, j], result.a[i, r, j]]
        for s in range(n_springs):
            row += [result.force[i, r, s], result.xrel[i, r, s]]
        writer.writerow([repr(float(v)) for v in row])
    return out.getvalue()


def springs_json(result: SpringResult, i: int = 0) -> str:
    """Network i's summary (peaks, deflections, separation, restitution) and its deck as JSON."""
    deck = result.deck
    data = {FORMAT_TAG: "spring network summary", **result.summary_dict(i),
            "deck": {"title": deck.title, "units": deck.units,
                     "control": {"dt": deck.dt, "t_stop": deck.t_stop, "print_every": deck.print_every},
                     "masses": [vars(m) for m in deck.masses],
                     "springs": [{"id": s.id, "from": s.i, "to": s.j, "rate": s.rate,
                                  "yield": s.yield_force, "delay": s.delay} for s in deck.springs],
                     "forces": [{"mass": f.mass, "value": list(f.value), "time": list(f.time)}
                                for f in deck.forces]}}
    return json.dumps(data, indent=2, allow_nan=False) + "\n"


def side_json(result: SideImpactResult, i: int = 0) -> str:
    """Scenario i's summary as JSON text."""
    data = {FORMAT_TAG: "side-impact summary", **result.summary_dict(i)}
    return json.dumps(data, indent=2, allow_nan=False) + "\n"
