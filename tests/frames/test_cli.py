"""crash-sandbox frame, the bumper study, and Table I-1's rise time."""

import json
import math
import subprocess
import sys

import imageio.v3 as iio
import pytest

from reference import units
from reference.frames.crush import CrushCurve
from sandbox.cli import main
from tests.helpers import MINIMAL_FRAME, ROOT, read_tsv

BUMPER = ROOT / "scenarios" / "frames" / "bumper.toml"


def run(capsys, *args):
    try:
        code = main(["frame", *map(str, args)])
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def test_the_issues_minimum_schema_and_outputs(capsys, tmp_path):
    """A fixed-fixed beam loaded at mid-span: first hinges at the ends at 8 Mp / L, collapse
    at 8 Mp / L too (the three hinges form together); JSON keys, CSV curve, PNG, GIF."""
    path = tmp_path / "beam.toml"
    path.write_text(MINIMAL_FRAME)
    out = {k: tmp_path / f"b.{k}" for k in ("json", "csv", "png", "gif")}
    code, text, err = run(capsys, path, "--json", out["json"], "--csv", out["csv"], "--png", out["png"],
                          "--gif", out["gif"], "--crush", tmp_path / "b.crush.toml")
    assert code == 0 and err == "", err
    assert "collapse load factor     40" in text
    data = json.loads(out["json"].read_text())
    assert {"first_hinge_load_factor", "collapse_load_factor", "initial_stiffness", "hinges", "curve"} <= set(data)
    assert data["collapse_load_factor"] == pytest.approx(8 * 1000 / 200)
    assert {"order", "member", "end", "load_factor", "rotation_at_incipient_collapse"} <= set(data["hinges"][0])
    assert out["csv"].read_text().splitlines()[0] == "control_deflection,load_factor,force"
    assert out["png"].read_bytes()[:4] == b"\x89PNG"
    # 90 frames of loading; Pillow folds the 20 identical hold frames into the last one
    assert iio.imread(out["gif"], index=None, plugin="pillow", mode="P").shape[0] == 90
    curve = CrushCurve.from_toml((tmp_path / "b.crush.toml").read_text())
    assert curve.force[-1] == pytest.approx(40.0 * 1000)  # kip -> lb


def test_angle_option(capsys, tmp_path):
    run(capsys, BUMPER, "--quiet", "--json", tmp_path / "h.json")
    run(capsys, BUMPER, "--quiet", "--angle", "15", "--json", tmp_path / "o.json")
    head, oblique = (json.loads((tmp_path / f"{k}.json").read_text()) for k in "ho")
    assert oblique["collapse_load_factor"] != head["collapse_load_factor"]


@pytest.mark.parametrize("text, args, words", [
    (MINIMAL_FRAME.replace("j = 2\nE", "j = 7\nE", 1), [], ["member 1", "node 7 does not exist"]),
    (MINIMAL_FRAME.replace("x = 100.0", "x = 0.0"), [], ["member 1", "zero length"]),
    (MINIMAL_FRAME.replace("Mp = 1000.0", "Mp = 0.0", 1), [], ["member 1: Mp = 0.0"]),
    (MINIMAL_FRAME.replace("I = 100.0", "I = -100.0", 1), [], ["member 1: I = -100.0"]),
    (MINIMAL_FRAME.replace('fix = ["x", "y", "rz"]', 'fix = ["y"]'), [], ["mechanism before any hinge"]),
    (MINIMAL_FRAME.replace("fy = -1.0", "fy = 0.0"), [], ["no load"]),
    (MINIMAL_FRAME.replace('dof = "y"', 'dof = "w"'), [], ["control dof 'w'"]),
    (MINIMAL_FRAME, ["--angle", "east"], ["--angle 'east' is not a number"]),
    ("colour = 1\n" + MINIMAL_FRAME, [], ["unknown key 'colour'"]),
])
def test_bad_frames_one_line(capsys, tmp_path, text, args, words):
    path = tmp_path / "f.toml"
    path.write_text(text)
    code, out, err = run(capsys, path, "--json", tmp_path / "o.json", *args)
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err
    for word in words:
        assert word in err
    assert not (tmp_path / "o.json").exists()


def test_table_i_1_rise_time_is_the_quarter_period():
    """The report's rise times from its stiffnesses: (pi/2) sqrt(m/k), m = 3600 lb / g."""
    for row in read_tsv("table_i_1.tsv"):
        k = float(row["stiffness_kip_per_ft"]) * 1000 / 12  # lb/in
        rise = math.pi / 2 * math.sqrt(units.mass_from_weight(3600.0) / k)
        assert round(rise, 3) == float(row["rise_time_s"])


def test_bumper_study_script(tmp_path):
    proc = subprocess.run([sys.executable, str(ROOT / "scenarios" / "frames" / "bumper_study.py"),
                           "--out", str(tmp_path)], capture_output=True, text=True,
                          env={"PYTHONPATH": str(ROOT), "SDL_VIDEODRIVER": "dummy", "PATH": "/usr/bin:/bin"})
    assert proc.returncode == 0, proc.stderr
    assert "collapse / first hinge" in proc.stdout and "crash at 5 mph" in proc.stdout
    crash = json.loads((tmp_path / "bumper_crash.json").read_text())
    head = json.loads((tmp_path / "bumper_head-on.json").read_text())
    collapse_lb = head["crush_curve_lb_in"]["limit_lb"]
    assert sum(s["peak_force"] for s in crash["springs"]) == pytest.approx(collapse_lb, rel=1e-6)
