"""The command line: outputs, and bad input refused in one line with exit status 2."""

import csv
import json
import os
import subprocess
import sys

import pytest

from reference.side_impact import APPENDIX_A
from reference.side_impact.printout import TABLE_COLUMNS
from sandbox.cli import main
from tests.helpers import ROOT

CSV_HEADER = ("time_s,event,occupant_x_in,occupant_y_in,occupant_vx_fps,occupant_vy_fps,"
              "occupant_speed_fps,occupant_ax_g,occupant_ay_g,occupant_acc_g,struck_x_in,struck_y_in,"
              "struck_yaw_deg,struck_vx_mph,struck_vy_mph,struck_ax_g,struck_ay_g,struck_pen_in,"
              "striking_x_in,striking_y_in,striking_yaw_deg,striking_vx_mph,striking_vy_mph,"
              "striking_ax_g,striking_ay_g,striking_pen_in")
JSON_KEYS = {"occupant_peak_lateral_g", "occupant_peak_lateral_time_s", "occupant_first_peak_lateral_g",
             "occupant_peak_g", "collision_time_s", "struck_max_pen_in", "striking_max_pen_in",
             "struck_peak_decel_g", "striking_peak_decel_g", "peak_crush_force_lb", "events", "deck"}


def run_cli(capsys, *args):
    code = main(["side", *map(str, args)])
    out, err = capsys.readouterr()
    return code, out, err


def test_default_run_prints_the_tables_and_writes_csv_json(capsys, tmp_path):
    code, out, err = run_cli(capsys, "--csv", tmp_path / "a.csv", "--json", tmp_path / "a.json")
    assert code == 0 and err == ""
    assert "INPUT DATA 1300 4 8 69" in out and "STRIKING VEHICLE" in out
    with open(tmp_path / "a.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert ",".join(rows[0]) == CSV_HEADER and tuple(rows[0]) == TABLE_COLUMNS
    assert len(rows) == 1 + 23  # 21 print times + the D and OC lines
    events = [(r[0], r[1]) for r in rows[1:] if r[1]]
    assert events == [("0.078", "D"), ("0.131", "OC")]
    summary = json.loads((tmp_path / "a.json").read_text())
    assert JSON_KEYS <= summary.keys()
    assert summary["events"] == [{"time_s": 0.078, "code": "D"}, {"time_s": 0.131, "code": "OC"}]
    assert summary["collision_time_s"] == 0.078
    assert summary["deck"] == APPENDIX_A.as_dict()
    assert round(summary["struck_max_pen_in"], 1) == 17.5


def test_quiet_and_set_by_line_or_name(capsys, tmp_path):
    code, out, _ = run_cli(capsys, "--quiet", "--set", "32=4000", "--json", tmp_path / "line.json")
    assert code == 0 and out == ""
    run_cli(capsys, "--quiet", "--set", "restraint_force_limit=4000", "--json", tmp_path / "name.json")
    by_line = json.loads((tmp_path / "line.json").read_text())
    assert by_line == json.loads((tmp_path / "name.json").read_text())
    assert by_line["deck"]["restraint_force_limit"] == 4000
    assert by_line["peak_restraint_force_lb"] == pytest.approx(4000)


def test_deck_files_and_options(capsys, tmp_path):
    code, out, _ = run_cli(capsys, ROOT / "scenarios" / "CTDVF1.appendix_a", "--stop", "0.1",
                           "--print-period", "0.02", "--dt", "0.0005", "--mode", "as_documented")
    assert code == 0
    assert "    .100" in out and "    .110" not in out and "    .020" in out
    assert "MODE as_documented" in out


def test_help_lists_every_deck_name(capsys):
    with pytest.raises(SystemExit) as info:
        main(["side", "--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    for name in ("stop_time", "restraint_force_limit", "struck_crush_limit", "lb-s^2-in", "lb/deg"):
        assert name in out


BAD = {
    "negative weight": (["--set", "10=-3700"], ["struck_weight", "-3700", "lb", "[1e-06, 1e+06] lb"]),
    "zero calculation period": (["--dt", "0"], ["calc_period", "= 0 s", "(0, 0.1] s"]),
    "negative calculation period": (["--set", "calc_period=-0.001"], ["calc_period", "-0.001 s"]),
    "print period below calc period": (["--print-period", "0.0001"],
                                       ["print_period", "0.0001 s", "calc_period = 0.001"]),
    "stop time zero": (["--stop", "0"], ["stop_time", "= 0 s", "(0, 60] s"]),
    "stop time negative": (["--stop", "-0.2"], ["stop_time", "-0.2 s"]),
    "unknown key": (["--set", "speed=40"], ["unknown deck key 'speed'"]),
    "non-number": (["--set", "16=fast"], ["striking_speed", "'fast'", "not a number", "mph"]),
    "non-number option": (["--dt", "abc"], ["calc_period", "'abc'", "(0, 0.1] s"]),
    "line number outside 1-32": (["--set", "33=1"], ["deck line 33", "1-32"]),
    "line number zero": (["--set", "0=1"], ["deck line 0", "1-32"]),
    "compartment limit of the wrong sign": (["--set", "30=-4"], ["compartment_left", "-4 in", "(0, 500] in"]),
    "NaN": (["--set", "9=nan"], ["restraint_stiffness", "nan", "finite"]),
    "unstable step": (["--dt", "0.05", "--print-period", "0.05"], ["calc_period", "unstable"]),
    "malformed --set": (["--set", "32"], ["--set '32'", "KEY=VALUE"]),
    "unknown mode": (["--mode", "modern"], ["--mode", "modern"]),
}


@pytest.mark.parametrize("args, words", BAD.values(), ids=BAD.keys())
def test_bad_input_one_line_exit_2_no_output(capsys, tmp_path, args, words):
    out_csv, out_json = tmp_path / "out.csv", tmp_path / "out.json"
    try:
        code = main(["side", *args, "--csv", str(out_csv), "--json", str(out_json)])
    except SystemExit as exc:  # argparse's own errors
        code = exc.code
    out, err = capsys.readouterr()
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("crash-sandbox side: error: ")
    for word in words:
        assert word in err
    assert "Traceback" not in err and out == ""
    assert not out_csv.exists() and not out_json.exists()
    assert os.listdir(tmp_path) == []  # not even a temporary file


MALFORMED = {
    "deck.dat": ("\n".join(["0.2"] * 20) + "\n", ["20 values", "32 values"]),
    "bad.dat": (".2\n.001\n.01\nzero\n", ["line 4 (striking_yaw) = 'zero'", "one number"]),
    "bad.toml": ("stop_time = 0.2\nstruck_weight = -1\n", ["struck_weight", "-1 lb"]),
    "broken.toml": ("stop_time = \n", ["not valid TOML"]),
}


@pytest.mark.parametrize("name", MALFORMED)
def test_malformed_deck_files(capsys, tmp_path, name):
    text, words = MALFORMED[name]
    (tmp_path / name).write_text(text)
    code, out, err = run_cli(capsys, tmp_path / name, "--csv", tmp_path / "out.csv")
    assert code == 2 and err.count("\n") == 1
    for word in words:
        assert word in err
    assert not (tmp_path / "out.csv").exists()


def test_missing_deck_and_unwritable_output(capsys, tmp_path):
    code, _, err = run_cli(capsys, tmp_path / "nope.toml")
    assert code == 2 and "does not exist" in err
    code, _, err = run_cli(capsys, "--csv", tmp_path / "no" / "such" / "dir.csv")
    assert code == 2 and "does not exist" in err
    code, _, err = run_cli(capsys, "--csv", tmp_path / "same", "--json", tmp_path / "same")
    assert code == 2 and "same file" in err


def test_existing_files_of_another_kind_are_not_overwritten(capsys, tmp_path):
    deck = tmp_path / "deck.toml"
    deck.write_text("stop_time = 0.1\n")
    code, _, err = run_cli(capsys, deck, "--csv", deck)
    assert code == 2 and "input" in err
    assert deck.read_text() == "stop_time = 0.1\n"
    notes = tmp_path / "notes.csv"
    notes.write_text("my notes, not data\nsecond line\n")
    code, _, err = run_cli(capsys, "--csv", notes)
    assert code == 2 and "refusing to overwrite" in err
    assert notes.read_text() == "my notes, not data\nsecond line\n"
    picture = tmp_path / "plot.json"
    picture.write_bytes(b"\x89PNG\r\n\x1a\n....")
    code, _, err = run_cli(capsys, "--json", picture)
    assert code == 2 and "png" in err
    # output of the same kind is replaced
    ours = tmp_path / "ours.csv"
    assert run_cli(capsys, "--quiet", "--csv", ours)[0] == 0
    assert run_cli(capsys, "--quiet", "--stop", "0.1", "--csv", ours)[0] == 0
    assert ours.read_text().splitlines()[-1].startswith("0.1,")


def test_console_script_has_no_traceback(tmp_path):
    """The real process: exit status 2 and a single line on stderr."""
    proc = subprocess.run([sys.executable, "-m", "sandbox", "side", "--set", "10=-1"],
                          capture_output=True, text=True, cwd=tmp_path,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert proc.returncode == 2
    assert proc.stderr == ("crash-sandbox side: error: --set 10=-1: struck_weight (line 10) = -1 lb is out of range; "
                           "valid range [1e-06, 1e+06] lb\n")
    assert proc.stdout == ""


def test_engine_gif_png_outputs(capsys, tmp_path):
    code, out, err = run_cli(capsys, "--quiet", "--engine", "pymunk", "--stop", "0.1",
                             "--gif", tmp_path / "a.gif", "--png", tmp_path / "a.png",
                             "--csv", tmp_path / "a.csv", "--json", tmp_path / "a.json")
    assert code == 0 and err == ""
    assert (tmp_path / "a.gif").read_bytes()[:6] == b"GIF89a"
    assert (tmp_path / "a.png").read_bytes()[:4] == b"\x89PNG"
    rows = (tmp_path / "a.csv").read_text().splitlines()
    assert rows[0] == CSV_HEADER and len(rows) == 1 + 11 + 1  # print rows .000-.100 and D
    assert json.loads((tmp_path / "a.json").read_text())["method"] == "pymunk-report"


def test_walls_contact_in_csv_and_json(capsys, tmp_path):
    code, _, _ = run_cli(capsys, "--quiet", "--engine", "pymunk", "--walls", "contact",
                         "--set", "compartment_left=2", "--csv", tmp_path / "w.csv",
                         "--json", tmp_path / "w.json")
    assert code == 0
    with open(tmp_path / "w.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert "wall_impulse_lb_s" in rows[0]
    oc = [r for r in rows if r["event"] == "OC"]
    assert oc and float(oc[0]["wall_impulse_lb_s"]) > 0
    summary = json.loads((tmp_path / "w.json").read_text())
    assert summary["wall_contacts"][0]["wall"] == "left"
    assert summary["wall_contacts"][0]["time_s"] == pytest.approx(float(oc[0]["time_s"]))


ENGINE_BAD = {
    "unknown scheme": (["--engine", "pymunk", "--scheme", "euler"], ["--scheme", "euler"]),
    "engine option without engine": (["--walls", "contact"], ["--walls is an engine option"]),
    "negative restitution": (["--engine", "pymunk", "--wall-restitution", "-0.5"],
                             ["wall_restitution = -0.5", "[0, 1]"]),
    "unwritable gif path": (["--gif", "/no/such/dir/a.gif"], ["--gif", "does not exist"]),
    "zero frame rate": (["--gif", "x.gif", "--gif-fps", "0"], ["gif_fps = 0 frames/s"]),
    "bad gif size": (["--gif", "x.gif", "--gif-size", "big"], ["--gif-size 'big'", "WIDTHxHEIGHT"]),
    "gif over a csv": (["--gif", "x.csv"], []),
}


@pytest.mark.parametrize("args, words", ENGINE_BAD.values(), ids=ENGINE_BAD.keys())
def test_bad_engine_and_gif_options(capsys, tmp_path, args, words):
    if args[-1] == "x.csv":  # an existing CSV may not be replaced by a GIF
        (tmp_path / "x.csv").write_text("time_s,event\n0.0,\n")
        words = ["refusing to overwrite", "csv"]
    args = [str(tmp_path / a) if a.startswith("x.") else a for a in args]
    try:
        code = main(["side", "--quiet", *args])
    except SystemExit as exc:
        code = exc.code
    _, err = capsys.readouterr()
    assert code == 2 and err.count("\n") == 1
    for word in words:
        assert word in err
    assert not (tmp_path / "x.gif").exists()


def test_engine_table_in_a_toml_deck(capsys, tmp_path):
    """[engine] in a deck selects the engine; flags override its values."""
    code, _, _ = run_cli(capsys, "--quiet", ROOT / "scenarios" / "compartment_contact.toml",
                         "--json", tmp_path / "a.json")
    summary = json.loads((tmp_path / "a.json").read_text())
    assert code == 0 and summary["method"] == "pymunk-report" and "wall_contacts" in summary
    run_cli(capsys, "--quiet", ROOT / "scenarios" / "compartment_contact.toml", "--walls", "pass",
            "--json", tmp_path / "b.json")
    assert "wall_contacts" not in json.loads((tmp_path / "b.json").read_text())
    run_cli(capsys, "--quiet", ROOT / "scenarios" / "compartment_contact.toml", "--engine",
            "reference", "--json", tmp_path / "c.json")
    assert json.loads((tmp_path / "c.json").read_text())["method"] == "ctvdyn"
    bad = tmp_path / "bad.toml"
    bad.write_text('[engine]\nwall_restitution = 2.0\n')
    code, _, err = run_cli(capsys, bad)
    assert code == 2 and "wall_restitution = 2 is out of range; valid range [0, 1]" in err
    bad.write_text('[engine]\nbounce = 1\n')
    code, _, err = run_cli(capsys, bad)
    assert code == 2 and "[engine] bounce is unknown" in err
