"""`crash-sandbox sandbox`: its outputs and keys, the scene's units, and every bad scene
refused in one line with exit status 2 and nothing written."""

import csv
import io
import json
import re

import imageio.v3 as iio
import pytest

from reference import units
from sandbox.world import Scene, simulate
from tests.cli.test_bad_input import cli, refused
from tests.helpers import ROOT

SCENES = sorted(p for p in (ROOT / "scenarios" / "sandbox").glob("*.toml") if not p.name.endswith(".crush.toml"))
CAR = """
[[vehicle]]
name = "a"
weight = 3000
length = 190
width = 78
position = [0.0, 0.0]
speed = 20
"""
OTHER = """
[[vehicle]]
name = "b"
weight = 3000
length = 190
width = 78
position = [300.0, 0.0]
"""


def test_every_scene_writes_every_output(capsys, tmp_path):
    for scene in SCENES:
        out = {kind: tmp_path / f"{scene.stem}.{kind}" for kind in ("csv", "json", "gif", "png")}
        code, _, err = cli(capsys, "sandbox", scene, "--csv", out["csv"], "--json", out["json"],
                                "--gif", out["gif"], "--png", out["png"], "--gif-size", "160x120",
                                "--gif-fps", "20", "--gif-speed", "1")
        assert code == 0, err
        summary = json.loads(out["json"].read_text())
        assert summary["crash-sandbox"] == "sandbox scene summary"
        assert set(summary) >= {"vehicles", "occupants", "contacts", "events", "status", "message", "scene"}
        for vehicle in summary["vehicles"].values():
            assert set(vehicle) >= {"delta_v_mph", "peak_decel_g", "max_crush_in", "residual_crush_in",
                                    "crush_profile_in", "damage_width_in", "damage_offset_in", "rest_position_in",
                                    "rest_heading_deg", "collision_start_s", "collision_end_s"}
            assert set(vehicle["delta_v_mph"]) == {"longitudinal", "lateral", "magnitude"}
            for key in ("max_crush_in", "residual_crush_in", "crush_profile_in", "damage_width_in"):
                assert set(vehicle[key]) == {"front", "rear", "left", "right"}
            for profile in vehicle["crush_profile_in"].values():
                assert profile is None or len(profile) == 6
        for occupant in summary["occupants"].values():
            assert set(occupant) >= {"first_peak_lateral_g", "peak_lateral_g", "peak_g", "max_excursion_in"}
        assert summary["contacts"], f"{scene.name}: nothing collided"
        for contact in summary["contacts"]:
            assert set(contact) == {"bodies", "faces", "start_s", "max_crush_s", "max_crush_in", "dynamic_crush_in",
                                    "residual_crush_in", "peak_force_lb", "end_s", "bottomed_out"}
        assert summary["severity"]["collisions"], f"{scene.name}: no collision"
        for collision in summary["severity"]["collisions"]:
            assert set(collision) == {"bodies", "faces", "kind", "start_s", "end_s", "delta_v_mph", "pdof_deg",
                                      "peak_force_lb"}
            assert collision["kind"] in ("impact", "push")
        assert summary["severity"]["collisions"][0]["kind"] == "impact"
        assert {e["code"] for e in summary["events"]} >= {"contact", "max crush"}
        rows = list(csv.DictReader(io.StringIO(out["csv"].read_text())))
        names = [v["name"] for v in summary["scene"]["vehicle"]]
        for name in names:
            assert {f"{name}_x_in", f"{name}_y_in", f"{name}_heading_deg"} <= set(rows[0])
        assert float(rows[1]["time_s"]) - float(rows[0]["time_s"]) == pytest.approx(
            summary["scene"]["run"]["print_period"])
        assert iio.improps(out["gif"]).shape[1:3] == (120, 160)
        assert iio.improps(out["png"]).shape[0] > 100


def test_the_json_is_strict_json_and_stdout_works(capsys):
    code, out, err = cli(capsys, "sandbox", SCENES[0], "--quiet", "--json", "-")
    assert code == 0, err
    json.loads(out, parse_constant=lambda name: pytest.fail(f"{name} is not JSON"))


def si_and_us(dt=5e-4):
    """One crash written in US and in SI units, as scenes."""
    return tuple(Scene.from_toml(text) for text in si_and_us_text(dt))


def si_and_us_text(dt=5e-4):
    """One crash written in US and in SI units."""
    lb, inch, mph = 1 / units.G / (1 / units.KG_PER_MASS_UNIT), units.M_PER_IN, 1 / units.IN_S_PER_KM_H
    us = f"""
units = "US"
[run]
dt = {dt}
stop = 0.6
[[vehicle]]
name = "a"
weight = 3000
yaw_inertia = 30000
length = 190
width = 78
position = [0.0, 0.0]
speed = 30
heading = 10
crush.front = {{ stiffness = 3000, limit = 80000 }}
tires = {{ law = "friction_circle", cornering_stiffness = 250, mu = 0.7, braking = 0.5 }}
[[barrier]]
kind = "pole"
center = [150.0, 20.0]
radius = 6
"""
    n_per_lb = units.N_PER_LB
    si = f"""
units = "SI"
[run]
dt = {dt}
stop = 0.6
[[vehicle]]
name = "a"
mass = {3000 * lb}
yaw_inertia = {30000 * units.KG_M2_PER_INERTIA_UNIT}
length = {190 * inch}
width = {78 * inch}
position = [0.0, 0.0]
speed = {30 * units.IN_PER_S_PER_MPH * mph}
heading = 10
crush.front = {{ stiffness = {3000 * n_per_lb / inch}, limit = {80000 * n_per_lb} }}
tires = {{ law = "friction_circle", cornering_stiffness = {250 * n_per_lb}, mu = 0.7, braking = 0.5 }}
[[barrier]]
kind = "pole"
center = [{150 * inch}, {20 * inch}]
radius = {6 * inch}
"""
    return us, si


def test_an_si_scene_is_the_same_crash():
    """The same crash in SI: the same run, but for the rounding of the inputs' conversion
    (1e-16) grown through the pole impact's contact to about 1e-6."""
    us, si = si_and_us()
    a, b = simulate(us), simulate(si)
    for key in ("a.x", "a.y", "a.heading", "a.vx"):
        assert a.runs[0].record[key][-1] == pytest.approx(b.runs[0].record[key][-1], rel=1e-5)
    table = b.table()
    assert "a_x_m" in table and "a_vx_km_h" in table
    assert table["a_x_m"][-1] == pytest.approx(b.runs[0].record["a.x"][-1] * units.M_PER_IN, rel=1e-9)


SI_OF_US = {"mph": ("km_h", 1.609344), "in": ("m", 0.0254), "lb": ("n", 4.4482216152605),
            "ft_lb": ("j", 4.4482216152605 * 0.3048)}
"""Each US output unit's SI spelling and factor (exact: NIST SP 811)."""


def test_an_si_scene_outputs_in_si(capsys, tmp_path):
    """The JSON, the printout and a sweep's columns of an SI scene are in km/h, m, N and J,
    its keys spelled so, and each number is the US twin's times the exact factor (the runs
    agree to about 1e-6); they were in mph, in and lb whatever the scene's units."""
    us, si = si_and_us_text()
    a, b = (simulate(Scene.from_toml(text)).summary_dict() for text in (us, si))
    assert (a["units"], b["units"]) == ("US", "SI")
    for unit, path in (("in", ("vehicles", "a", "max_crush_{}", "front")),
                       ("mph", ("vehicles", "a", "delta_v_{}", "magnitude")),
                       ("in", ("vehicles", "a", "rest_position_{}", 0)), ("lb", ("contacts", 0, "peak_force_{}")),
                       ("ft_lb", ("severity", "energy_audit", "initial_kinetic_{}")),
                       ("ft_lb", ("severity", "energy_audit", "crush_{}")),
                       ("ft_lb", ("severity", "vehicles", "a", "crush_energy_{}")),
                       ("mph", ("severity", "vehicles", "a", "ees_{}"))):
        si_unit, factor = SI_OF_US[unit]
        us_value, si_value = a, b
        for step in path:
            us_value = us_value[step.format(unit) if isinstance(step, str) else step]
            si_value = si_value[step.format(si_unit) if isinstance(step, str) else step]
        assert si_value == pytest.approx(us_value * factor, rel=1e-5), path
    outputs = json.dumps({k: v for k, v in b.items() if k != "scene"})
    assert not re.search(r'_(mph|in|lb|ft_lb)"', outputs)
    scene = tmp_path / "si.toml"
    scene.write_text(si)
    code, out, _ = cli(capsys, "sandbox", scene)
    assert code == 0 and "delta-V km/h" in out and "max crush m" in out and "energy [J]" in out
    assert "mph" not in out and "ft-lb" not in out
    code, out, _ = cli(capsys, "sweep", scene, "--grid", "vehicle.a.speed=40,50", "--quiet", "--csv", "-")
    header = out.splitlines()[0].split(",")
    assert code == 0 and {"a.delta_v_km_h", "a.max_crush_m", "a.rest_x_m", "peak_force_n"} <= set(header)


def test_a_per_width_curve_reads_its_si_units():
    """A curve given per unit width in an SI scene is in N/m of width (0.0254 / 4.4482216152605
    lb/in each), as Campbell's A is -- not in N, as a total-force curve is."""
    body = ("[[vehicle]]\nname = 'a'\n{mass}\nlength = {length}\nwidth = {width}\nposition = [0.0, 0.0]\n"
            "crush.front = {{ curve = [[0, 0], [{crush}, {force}]], per_width = true }}\n")
    us = Scene.from_toml(body.format(mass="weight = 3000", length=190, width=78, crush=10, force=900))
    si = Scene.from_toml("units = 'SI'\n" + body.format(mass="mass = 1360", length=4.8, width=2.0, crush=0.254,
                                                         force=900 / (0.0254 / 4.4482216152605)))
    (_, a), (_, b) = (scene.vehicles[0].faces["front"].values["curve"] for scene in (us, si))
    assert b == pytest.approx(a, rel=1e-12)

ROOM = "compartment = { rear = 6, front = 18, left = 10, right = 10 }\n"
"""A compartment that fits in CAR around its CG."""

BAD = {
    "unknown top key": ("x = 1\n" + CAR, ["unknown key 'x'", "valid:"]),
    "unknown vehicle key": (CAR + "colour = 'red'\n", ["vehicle 'a'", "unknown key 'colour'"]),
    "speed a string": (CAR.replace("speed = 20", "speed = 'fast'"), ["speed", "mph", "valid range"]),
    "no mass": (CAR.replace("weight = 3000", "weight = 0"), ["weight = 0 lb", "valid range"]),
    "negative length": (CAR.replace("length = 190", "length = -190"), ["length", "in", "valid range"]),
    "huge speed": (CAR.replace("speed = 20", "speed = 1e400"), ["speed"]),
    "no vehicle": ("title = 'empty'\n", ["vehicle"]),
    "a restitution next to 0": (CAR + "crush.front = { stiffness = 4000, limit = 1e6, restitution = 1e-308 }\n",
                                 ["restitution = 1e-308 is out of range", "0 (plastic) or [0.001, 1)"]),
    "10,000 vehicles": (CAR * 10_000, ["10000 [[vehicle]] tables", "at most 100"]),
    "101 poles": (CAR + "[[barrier]]\nkind = 'pole'\ncenter = [500.0, 0.0]\nradius = 6\n" * 101,
                  ["101 [[barrier]] tables", "at most 100"]),
    "same names": (CAR + CAR.replace("[0.0, 0.0]", "[500.0, 0.0]"), ["'a'", "twice"]),
    "an occupant named as a vehicle": (CAR + "[[occupant]]\nname = 'a'\nvehicle = 'a'\nposition = [0.0, 0.0]\n"
                                              + ROOM, ["[[occupant]]", "name 'a' is given twice", "a vehicle has it"]),
    "a pole named as an occupant": (
        CAR + "[[occupant]]\nname = 'p'\nvehicle = 'a'\nposition = [0.0, 0.0]\n" + ROOM +
              "[[barrier]]\nkind = 'pole'\nname = 'p'\ncenter = [500.0, 0.0]\nradius = 6\n",
        ["[[barrier]]", "name 'p' is given twice", "an occupant has it"]),
    "a barrier's name not a name": (CAR + "[[barrier]]\nkind = 'pole'\nname = 'pole 1'\ncenter = [500.0, 0.0]\n"
                                          "radius = 6\n", ["[[barrier]] 1", "name = 'pole 1' is not a name"]),
    "overlap at t = 0": (CAR + OTHER.replace("[300.0, 0.0]", "[100.0, 0.0]"), ["'a' and 'b' overlap"]),
    "occupant outside its compartment": (
        CAR + "[[occupant]]\nvehicle = 'a'\nposition = [150.0, 0.0]\n", ["outside vehicle 'a'"]),
    "occupant's compartment negative": (
        CAR + "[[occupant]]\nvehicle = 'a'\nposition = [0.0, 0.0]\n"
              "compartment = { rear = -5, front = 10, left = 10, right = 10 }\n", ["rear = -5 in"]),
    "occupant in no vehicle": (CAR + "[[occupant]]\nvehicle = 'z'\nposition = [0.0, 0.0]\n", ["vehicle = 'z'"]),
    "pole inside the car": (CAR + "[[barrier]]\nkind = 'pole'\ncenter = [10.0, 0.0]\nradius = 6\n",
                            ["overlaps barrier 1"]),
    "wall of no length": (CAR + "[[barrier]]\nkind = 'wall'\nstart = [400.0, 0.0]\nend = [400.0, 0.0]\n",
                          ["barrier"]),
    "unknown tire law": (CAR + "tires.law = 'magic'\n", ["law = 'magic'", "valid: report, friction_circle, none"]),
    "curve not rising": (CAR + "crush.front = { curve = [[0, 0], [5, 1000], [3, 2000]] }\n", ["crush.front"]),
    "crush face unknown": (CAR + "crush.roof = { stiffness = 1, limit = 2 }\n", ["unknown key 'roof'"]),
    "print period not whole steps": ("[run]\ndt = 0.001\nprint_period = 0.0015\n" + CAR, ["print_period", "dt"]),
    "a run too long": ("[run]\ndt = 1e-6\nstop = 600\n" + CAR, ["steps", "dt >="]),
    "side law and friction": (CAR + OTHER + "[contact]\nfriction = 0.3\nside_stiffness = 6000\n", ["[contact]"]),
    "units unknown": ("units = 'imperial'\n" + CAR, ["units = 'imperial'", "US, SI"]),
    "a mass in a US scene": ("units = 'US'\n" + CAR.replace("weight", "mass"), ["unknown key 'mass'"]),
    "not TOML": ("[[vehicle]\n", ["TOML"]),
}


@pytest.mark.parametrize("case", BAD)
def test_a_bad_scene_is_refused_and_nothing_is_written(capsys, tmp_path, case):
    text, words = BAD[case]
    scene = tmp_path / "scene.toml"
    scene.write_text(text)
    kept = tmp_path / "kept.json"
    kept.write_text("precious")
    err = refused(capsys, "sandbox", scene, "--quiet", "--json", kept, "--csv", tmp_path / "out.csv", words=words)
    assert str(scene) in err or "dt" in err
    assert kept.read_text() == "precious"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kept.json", "scene.toml"]


@pytest.mark.parametrize("args,words", [
    (["--dt", "0"], ["dt", "s"]),
    (["--dt", "nan"], ["dt"]),
    (["--dt", "x"], ["--dt 'x'", "valid range (0, 0.01] s"]),  # the range the scene checks
    (["--stop", "x"], ["--stop 'x'", "valid range (0, 600] s"]),
    (["--stop", "-1"], ["stop"]),
    (["--print-period", "0.0007"], ["print_period"]),
    (["--gif", "x.gif", "--gif-size", "10x10000000"], ["gif_width = 10 px", "[160, 4096]"]),
    (["--gif", "x.gif", "--gif-size", "4000x4000", "--gif-fps", "1000", "--gif-speed", "0.001"], ["frames", "MiB", "gif_fps <="]),
])
def test_bad_run_options_are_refused(capsys, tmp_path, monkeypatch, args, words):
    monkeypatch.chdir(tmp_path)
    refused(capsys, "sandbox", SCENES[0], "--quiet", "--json", tmp_path / "x.json", *args, words=words)
    assert not list(tmp_path.iterdir())


def test_a_scene_that_is_not_a_file_is_refused(capsys, tmp_path):
    refused(capsys, "sandbox", tmp_path, words=["folder"])
    refused(capsys, "sandbox", tmp_path / "missing.toml", words=["does not exist"])


@pytest.mark.parametrize("key,value", [("heading", 360), ("heading", -360), ("yaw_rate", 3600), ("yaw_rate", -3600),
                                       ("speed", 200), ("speed", -200)])
def test_the_ends_of_a_stated_range_are_valid(key, value):
    """A range says [-360, 360] deg: 360 itself reads (angles convert exactly, pi/180)."""
    Scene.from_toml("[run]\nstop = 0.01\n" + CAR.replace("speed = 20", f"{key} = {value}"))


def test_a_barrier_is_known_by_its_name(capsys, tmp_path):
    """A named pole is its contact's body and its events' (unnamed, it is "barrier k")."""
    scene = tmp_path / "scene.toml"
    scene.write_text(CAR + "[[barrier]]\nkind = 'pole'\nname = 'post'\ncenter = [150.0, 0.0]\nradius = 6\n"
                           "[[barrier]]\nkind = 'pole'\ncenter = [150.0, 300.0]\nradius = 6\n")
    out = tmp_path / "o.json"
    assert cli(capsys, "sandbox", scene, "--quiet", "--json", out)[0] == 0
    summary = json.loads(out.read_text())
    assert [c["bodies"] for c in summary["contacts"]] == [["a", "post"]]
    assert [e["bodies"] for e in summary["events"] if e["code"] == "contact"] == [["a", "post"]]


@pytest.mark.parametrize("arrays, words", [
    ("deflection = [0, 1, 0.5]\nforce = [0, 10, 20]", ["point 3: deflection = 0.5 in does not increase",
                                                       "point 2: 1 in"]),
    ("deflection = [0, 1, nan]\nforce = [0, 10, 20]", ["point 3: deflection = nan is not a number"]),
    ("deflection = [0, 1, 2]\nforce = [0, 10, -5]", ["point 3: force = -5 lb is negative", ">= 0 lb"]),
    ("deflection = [0, 1, 'x']\nforce = [0, 10, 5]", ["point 3: deflection = 'x' is not a number"]),
    ("deflection = [0, 1, 2]\nforce = [0, 10, inf]", ["point 3: force = inf is not finite"]),
    ("force = [0, 10, 5]", ["the arrays deflection and force"]),
    ("deflection = [0, 1]\nforce = [0, 10, 5]", ["2 and 3 given"])])
def test_a_bad_crush_curve_file_is_named_with_its_point(capsys, tmp_path, arrays, words):
    """The message names the scene, the vehicle, the face, the file, the point and its value
    (it said only "a crush curve's deflections must increase and its forces be >= 0", a NaN
    included; a missing array was a KeyError traceback)."""
    (tmp_path / "c.toml").write_text(f'[crush]\nunits = "lb-in"\n{arrays}\n')
    scene = tmp_path / "s.toml"
    scene.write_text(CAR + "crush.front = { curve = 'c.toml' }\n")
    refused(capsys, "sandbox", scene, "--quiet", words=[str(scene), "vehicle 'a' crush.front", "c.toml", *words])


def test_the_printout_writes_no_negative_zero(capsys, tmp_path):
    """A front into a side turned 90 deg: the struck car's longitudinal delta-V and the cars'
    rest y round to zero from -1e-17 (the turn's round-off): 0.00, never -0.00."""
    scene = tmp_path / "s.toml"
    scene.write_text("[run]\nstop = 0.3\n" + CAR.replace("speed = 20", "speed = 30") + OTHER.replace(
        "position = [300.0, 0.0]", "position = [200.0, 0.0]\nheading = 90"))
    code, out, _ = cli(capsys, "sandbox", scene)
    assert code == 0 and "0.00" in out
    assert not re.search(r"-0\.0+(?![0-9])", out), out


def test_body_names_are_not_units_in_an_si_summary():
    """A body named like a unit suffix keeps its name, and its numbers, wherever a summary
    is keyed by body (a collision's PDOF and delta-V, the vehicles)."""
    summary = {"vehicles": {"car_in": {"max_crush_in": {"front": 10.0}}},
               "collisions": [{"pdof_deg": {"car_in": 30.0}, "delta_v_mph": {"car_in": {"magnitude": 10.0}}}]}
    si = units.in_system(summary, "SI")
    assert si["vehicles"]["car_in"]["max_crush_m"]["front"] == pytest.approx(0.254)
    assert si["collisions"][0]["pdof_deg"] == {"car_in": 30.0}
    assert si["collisions"][0]["delta_v_km_h"]["car_in"]["magnitude"] == pytest.approx(16.09344)
