"""Property-based: random bytes, random TOML and random in-range decks, for every command,
never give a traceback, a NaN or infinity in an output, or a partial file (issue 9).

Each example runs the command line in process; any exception other than argparse's exit
fails the test with its traceback.  An exit status other than 0 must leave the output
folder empty; status 2 must come with one line on stderr.  The examples are derived from
a fixed seed (``derandomize``), so CI runs the same cases every time.
"""

import json
import math
import os
import string
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from reference.side_impact import APPENDIX_A
from reference.side_impact.deck import column_values
from reference.side_impact.fields import FIELDS
from reference.side_impact.rules import stability_limit
from sandbox.cli import main

FUZZ = settings(max_examples=int(os.environ.get("CRASH_SANDBOX_FUZZ_EXAMPLES", "50")), deadline=None,
                derandomize=True, suppress_health_check=list(HealthCheck))


def command_lines(deck: Path, out: Path) -> dict[str, list[str]]:
    """Every command that reads a deck, with every text output it has, short runs."""
    o = lambda name: str(out / name)  # noqa: E731
    return {
        "side": ["side", str(deck), "--quiet", "--csv", o("a.csv"), "--json", o("a.json")],
        "side engine": ["side", str(deck), "--quiet", "--engine", "pymunk", "--json", o("b.json")],
        "springs": ["springs", str(deck), "--quiet", "--csv", o("c.csv"), "--json", o("c.json")],
        "frame": ["frame", str(deck), "--quiet", "--csv", o("d.csv"), "--json", o("d.json"),
                  "--crush", o("d_crush.toml")],
        "sweep": ["sweep", str(deck), "--quiet", "--grid", "9=300,2400", "--csv", o("e.csv")],
        "fit side": ["fit", "side", str(deck), "--quiet", "--param", "9=300:3000", "--target",
                     "occupant_max_excursion_in=2", "--max-evaluations", "2", "--json", o("f.json")],
        "fit springs": ["fit", "springs", str(deck), "--quiet", "--param", "rate_1=10:1e4", "--target",
                        "peak_force_1=50", "--max-evaluations", "2", "--json", o("g.json")],
        "sandbox": ["sandbox", str(deck), "--quiet", "--stop", "0.05", "--csv", o("h.csv"), "--json", o("h.json")],
    }


def _reject_constant(name):
    raise AssertionError(f"{name} in a JSON output")


def check_run(args: list[str], out: Path, capsys) -> int:
    """Run one command line; assert the promises; return the exit status."""
    before = set(os.listdir(out))
    try:
        code = main(args)
    except SystemExit as exc:
        code = exc.code
    _, err = capsys.readouterr()
    assert code in (0, 1, 2), (args, code, err)
    assert "Traceback" not in err
    made = sorted(set(os.listdir(out)) - before)
    assert not [m for m in made if m.endswith(".tmp")], made
    if code == 2 or (code == 1 and args[0] != "fit"):  # a fit that did not converge writes its best
        assert made == [], (args, made, err)
    if code == 2:
        assert err.count("\n") == 1 and ": error: " in err, err
    for name in made:
        text = (out / name).read_text()
        if name.endswith(".json"):
            json.loads(text, parse_constant=_reject_constant)
        elif name.endswith(".csv"):
            cells = {c for line in text.splitlines()[1:] for c in line.split(",")}
            assert not cells & {"nan", "inf", "-inf"}, (args, name)
        (out / name).unlink()
    return code


def run_everywhere(deck_text: bytes | str, suffix: str, tmp_path: Path, capsys, commands=None) -> list[int]:
    deck = tmp_path / f"deck{suffix}"
    deck.write_bytes(deck_text if isinstance(deck_text, bytes) else deck_text.encode("utf-8", "surrogatepass"))
    out = tmp_path / "out"
    out.mkdir(exist_ok=True)
    lines = command_lines(deck, out)
    return [check_run(lines[name], out, capsys) for name in (commands or lines)]


@FUZZ
@given(data=st.binary(max_size=400), suffix=st.sampled_from([".toml", ".data", ""]))
def test_random_bytes(tmp_path_factory, capsys, data, suffix):
    run_everywhere(data, suffix, tmp_path_factory.mktemp("bytes"), capsys)


KEYS = [f.name for f in FIELDS] + [str(n) for n in range(0, 35)] + [
    "identification", "engine", "title", "units", "control", "dt", "t_stop", "print_every", "mass", "spring",
    "force", "id", "from", "to", "rate", "yield", "delay", "x0", "v0", "value", "time", "node", "member",
    "support", "load", "x", "y", "hinge", "i", "j", "E", "A", "I", "Mp", "release_i", "release_j", "fix",
    "fx", "fy", "mz", "dof", "scheme", "walls", "wall_restitution", "vehicle", "occupant", "barrier",
    "contact", "run", "weight", "length", "width", "position", "heading", "speed", "crush", "tires", "law",
    "stiffness", "limit", "kind", "start", "end", "center", "radius", "friction", "side_stiffness",
    "restraint", "compartment", "name", "stop", "curve", "front", "rear", "left", "right", "mu", "braking",
    "strips", "restitution", "crushable_depth", "per_width", "damping", "intrusion", "coupled", "yaw_rate"]
scalars = st.one_of(
    st.integers(min_value=-10 ** 30, max_value=10 ** 30), st.floats(allow_nan=True, allow_infinity=True),
    st.booleans(), st.text(alphabet=string.printable, max_size=12),
    st.sampled_from(["x", "y", "rz", "kip-in", "lb-in", "report", "pymunk", "contact", "pass"]),
    st.integers(min_value=-3, max_value=40), st.floats(min_value=-1e4, max_value=1e4))
values = st.recursive(scalars, lambda inner: st.lists(inner, max_size=4), max_leaves=8)
keys = st.one_of(st.sampled_from(KEYS), st.text(alphabet=string.ascii_letters + "_", min_size=1, max_size=8))
tables = st.dictionaries(keys, values, max_size=8)
documents = st.dictionaries(keys, st.one_of(values, tables, st.lists(tables, min_size=1, max_size=3)),
                            max_size=10)


def toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    return "[" + ", ".join(toml_value(x) for x in v) + "]"


def toml_document(doc: dict) -> str:
    """A TOML text of a document of scalars, tables and arrays of tables."""
    head, rest = [], []
    for key, value in doc.items():
        name = json.dumps(key)
        if isinstance(value, dict):
            rest.append(f"[{name}]\n" + "".join(f"{json.dumps(k)} = {toml_value(v)}\n" for k, v in value.items()))
        elif isinstance(value, list) and value and all(isinstance(x, dict) for x in value):
            for table in value:
                rest.append(f"[[{name}]]\n" + "".join(f"{json.dumps(k)} = {toml_value(v)}\n"
                                                      for k, v in table.items()))
        else:
            head.append(f"{name} = {toml_value(value)}\n")
    return "".join(head) + "".join(rest)


@FUZZ
@given(doc=documents)
def test_random_toml(tmp_path_factory, capsys, doc):
    run_everywhere(toml_document(doc), ".toml", tmp_path_factory.mktemp("toml"), capsys)


def in_range(field):
    lo, hi = field.lo, field.hi
    if lo > 0 and hi / lo > 1e3:  # wide positive ranges: log-uniform
        return st.floats(math.log10(lo) + 1e-9, math.log10(hi)).map(lambda e: 10 ** e)
    return st.floats(lo, hi, exclude_min=field.lo_open, exclude_max=field.hi_open)


TIMING = {"stop_time", "calc_period", "print_period"}
side_fields = st.fixed_dictionaries({f.name: in_range(f) for f in FIELDS if f.name not in TIMING})


@FUZZ
@given(values=side_fields, step=st.floats(0.01, 1.0), steps=st.integers(1, 100), every=st.integers(1, 20),
       seat=st.floats(-0.99, 0.99))
def test_random_side_decks_in_range(tmp_path_factory, capsys, values, step, steps, every, seat):
    """Every field anywhere in its valid range, the occupant inside the car and the step a
    fraction of the stability limit (else the deck is refused, which the other tests
    cover); at most 100 steps, so that the runs are quick."""
    values = {**values, "occupant_y": seat * values["struck_half_width"]}
    limit = float(stability_limit(column_values(APPENDIX_A, values))[0])
    dt = min(0.1, step * limit)
    text = "".join(f"{k} = {v!r}\n" for k, v in values.items())
    text += f"calc_period = {dt!r}\nstop_time = {dt * steps!r}\nprint_period = {dt * min(every, steps)!r}\n"
    run_everywhere(text, ".toml", tmp_path_factory.mktemp("side"), capsys,
                   ["side", "side engine", "sweep", "fit side"])


def log_uniform(lo, hi):
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda e: 10 ** e)


@st.composite
def spring_decks(draw):
    n_masses = draw(st.integers(1, 4))
    n_springs = draw(st.integers(1, 5))
    lines = ["[control]", f"dt = {draw(log_uniform(1e-6, 1e-1))!r}",
             "t_stop = 0", f"print_every = {draw(st.integers(1, 5))}"]
    for j in range(1, n_masses + 1):
        lines += ["[[mass]]", f"id = {j}", f"mass = {draw(log_uniform(1e-15, 1e15))!r}",
                  f"x0 = {draw(st.floats(-1e15, 1e15))!r}", f"v0 = {draw(st.floats(-1e15, 1e15))!r}"]
    for s in range(1, n_springs + 1):
        a = draw(st.integers(0, n_masses))
        b = draw(st.integers(0, n_masses).filter(lambda x: x != a))
        lines += ["[[spring]]", f"id = {s}", f"from = {a}", f"to = {b}",
                  f"rate = {draw(log_uniform(1e-6, 1e15))!r}", f"yield = {draw(log_uniform(1e-6, 1e30))!r}",
                  f"delay = {draw(st.one_of(st.just(0.0), log_uniform(1e-9, 1e15)))!r}"]
    if draw(st.booleans()):
        lines += ["[[force]]", f"mass = {draw(st.integers(1, n_masses))}",
                  f"value = {draw(st.floats(-1e30, 1e30))!r}"]
    text = "\n".join(lines) + "\n"
    steps = draw(st.integers(1, 50))
    return text, steps


@FUZZ
@given(deck=spring_decks())
def test_random_spring_decks_in_range(tmp_path_factory, capsys, deck):
    text, steps = deck
    dt = float(text.split("dt = ")[1].split("\n")[0])
    text = text.replace("t_stop = 0", f"t_stop = {dt * steps!r}")
    run_everywhere(text, ".toml", tmp_path_factory.mktemp("springs"), capsys, ["springs", "fit springs"])


SECTIONS = {"E": (1e3, 1e8), "A": (0.1, 1e3), "I": (0.1, 1e5), "Mp": (1.0, 1e7)}
"""Ranges of the member properties drawn: all sorts of sections, stiffnesses within what
the analysis resolves (the extremes are the random TOML's)."""


@st.composite
def frames(draw):
    """A chain of members from a fixed support, in any shape and with any strengths, the
    far end free or supported, loaded and controlled at a free dof."""
    n_nodes = draw(st.integers(2, 6))
    units = draw(st.sampled_from(['"kip-in"', '"N-mm"', '"lb-ft"', '""']))
    far_end = draw(st.booleans())
    pin = draw(st.integers(2, n_nodes - 1)) if far_end and n_nodes > 2 and draw(st.booleans()) else None
    lines = [f"units = {units}"]
    x = y = 0.0
    for k in range(1, n_nodes + 1):
        lines += ["[[node]]", f"id = {k}", f"x = {x!r}", f"y = {y!r}", f"hinge = {'true' if k == pin else 'false'}"]
        length, angle = draw(st.floats(1.0, 1e3)), draw(st.floats(-3.1, 3.1))
        x, y = x + length * math.cos(angle), y + length * math.sin(angle)
    for m in range(1, n_nodes):
        lines += ["[[member]]", f"id = {m}", f"i = {m}", f"j = {m + 1}",
                  *(f"{p} = {draw(log_uniform(lo, hi))!r}" for p, (lo, hi) in SECTIONS.items())]
    lines += ["[[support]]", "node = 1", 'fix = ["x", "y", "rz"]']
    if far_end:
        lines += ["[[support]]", f"node = {n_nodes}", 'fix = ["x", "y", "rz"]']
    node = draw(st.integers(2, n_nodes - 1 if far_end and n_nodes > 2 else n_nodes))
    lines += ["[[load]]", f"node = {node}", f"fx = {draw(st.floats(-1e3, 1e3))!r}",
              f"fy = {draw(st.floats(-1e3, 1e3))!r}", f"mz = {draw(st.floats(-1e3, 1e3))!r}"]
    lines += ["[control]", f"node = {node}", f'dof = "{draw(st.sampled_from(["x", "y", "rz"]))}"']
    return "\n".join(lines) + "\n"


@FUZZ
@given(frame=frames())
def test_random_frames_in_range(tmp_path_factory, capsys, frame):
    run_everywhere(frame, ".toml", tmp_path_factory.mktemp("frame"), capsys, ["frame"])


FACE_EXTRAS = st.builds(
    lambda e, d: "".join((f", restitution = {e!r}" if e is not None else "",
                          f", crushable_depth = {d!r}" if d is not None else "")),
    st.one_of(st.none(), st.floats(0, 0.99)), st.one_of(st.none(), log_uniform(0.1, 200.0)))
"""The keys every face law takes: restitution and crushable depth."""
FACE_LAWS = st.one_of(
    st.builds(lambda k, g, x: f"{{ stiffness = {k!r}, limit = {g!r}{x} }}", log_uniform(1.0, 1e9),
              log_uniform(1.0, 1e9), FACE_EXTRAS),
    st.builds(lambda a, b, x: f"{{ A = {a!r}, B = {b!r}{x} }}", log_uniform(1.0, 1e6), log_uniform(1.0, 1e6),
              FACE_EXTRAS),
    st.builds(lambda c, f, w, x: f"{{ curve = [[0, 0], [{c!r}, {f!r}], [{2 * c!r}, {2 * f!r}]], per_width = {w}{x} }}",
              log_uniform(0.01, 100.0), log_uniform(1.0, 1e8), st.sampled_from(["true", "false"]), FACE_EXTRAS))
NAMES = st.sampled_from(["car", "pole", "v0", "v1", "driver"])
"""Names of vehicles, occupants and barriers, drawn from few so that some are given twice."""
TIRE_LAWS = st.one_of(
    st.just('{ law = "none" }'),
    st.builds(lambda k, g: f'{{ law = "report", stiffness = {k!r}, limit = {g!r} }}', st.floats(0, 1e5),
              log_uniform(1.0, 1e5)),
    st.builds(lambda c, mu, b: f'{{ law = "friction_circle", cornering_stiffness = {c!r}, mu = {mu!r}, '
                               f'braking = {b!r} }}', st.floats(0, 1e4), st.floats(0.01, 3.0), st.floats(0, 1)))


@st.composite
def scenes(draw):
    """One to three vehicles anywhere, at any heading and speed, faces and tires of every
    law, maybe an occupant, a wall or a pole: a short run."""
    dt = draw(log_uniform(1e-5, 1e-2))
    lines = [f'units = "{draw(st.sampled_from(["US", "SI"]))}"', "[run]", f"dt = {dt!r}", f"print_period = {dt!r}",
             f"stop = {dt * draw(st.integers(1, 60))!r}"]
    si = "SI" in lines[0]
    scale = 0.0254 if si else 1.0
    n = draw(st.integers(1, 3))
    names = [f"v{k}" if draw(st.integers(0, 4)) else draw(NAMES) for k in range(n)]
    for k in range(n):
        length, width = draw(st.floats(20, 400)), draw(st.floats(10, 150))
        lines += ["[[vehicle]]", f'name = "{names[k]}"', f"{'mass' if si else 'weight'} = {draw(log_uniform(1.0, 1e5))!r}",
                  f"length = {length * scale!r}", f"width = {width * scale!r}",
                  f"position = [{draw(st.floats(-600, 600)) * scale!r}, {draw(st.floats(-600, 600)) * scale!r}]",
                  f"heading = {draw(st.floats(-360, 360))!r}", f"speed = {draw(st.floats(-200, 200))!r}",
                  f"yaw_rate = {draw(st.floats(-3600, 3600))!r}",
                  f"crush.front = {draw(FACE_LAWS)}", f"crush.left = {draw(FACE_LAWS)}",
                  f"crush.strips = {draw(st.integers(1, 40))}",
                  f"tires = {draw(TIRE_LAWS)}"]
    if draw(st.booleans()):
        lines += ["[[occupant]]", f'name = "{draw(NAMES)}"', f'vehicle = "{names[draw(st.integers(0, n - 1))]}"',
                  "position = [0.0, 0.0]",
                  f"restraint = {{ stiffness = {draw(log_uniform(1.0, 1e6))!r}, limit = {draw(log_uniform(1.0, 1e6))!r}, "
                  f"damping = {draw(st.floats(0, 100))!r} }}",
                  f'walls = "{draw(st.sampled_from(["pass", "contact"]))}"',
                  f"intrusion = {draw(st.sampled_from(['true', 'false']))}"]
    if draw(st.booleans()):
        lines += ["[[barrier]]", 'kind = "pole"', f'name = "{draw(NAMES)}"', f"center = [{draw(st.floats(-800, 800)) * scale!r}, 0.0]",
                  f"radius = {draw(st.floats(1, 30)) * scale!r}"]
    if draw(st.booleans()):
        lines += ["[contact]", f"friction = {draw(st.floats(0, 2))!r}"]
    return "\n".join(lines) + "\n"


@FUZZ
@given(scene=scenes())
def test_random_scenes(tmp_path_factory, capsys, scene):
    run_everywhere(scene, ".toml", tmp_path_factory.mktemp("scene"), capsys, ["sandbox"])


@pytest.mark.parametrize("name", ["side", "springs", "frame", "sandbox"])
def test_the_fuzz_harness_sees_a_good_run(tmp_path, capsys, name):
    """The harness is not vacuous: a valid deck runs (status 0) and its outputs are checked."""
    from tests.helpers import ROOT

    deck = {"side": ROOT / "scenarios" / "appendix_a.toml",
            "springs": ROOT / "scenarios" / "springs" / "problem1.toml",
            "frame": ROOT / "scenarios" / "frames" / "bumper.toml",
            "sandbox": ROOT / "scenarios" / "sandbox" / "appendix_a.toml"}[name]
    assert run_everywhere(deck.read_bytes(), ".toml", tmp_path, capsys, [name]) == [0]
