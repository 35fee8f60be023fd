"""Trust under any input (issue 9): output paths, crashes and silent errors, messages.

Every case is built here; each asserts the one-line refusal (exit status 2, the
parameter and what is valid named), that nothing was written and that no
existing file was harmed -- or, where the input is fine, that the output is
right.
"""

import json
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sandbox.cli import main
from tests.helpers import MINIMAL_FRAME, ROOT

BUMPER = ROOT / "scenarios" / "frames" / "bumper.toml"
SCENES = ROOT / "scenarios" / "sandbox"
PROBLEM_1 = ROOT / "scenarios" / "springs" / "problem1.toml"


def cli(capsys, *args):
    """Run the command line in process: (exit status, stdout, stderr)."""
    try:
        code = main([str(a) for a in args])
    except SystemExit as exc:  # argparse's own errors
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def refused(capsys, *args, words=()):
    """Assert a one-line refusal with exit status 2 naming `words`; returns stderr."""
    code, out, err = cli(capsys, *args)
    assert code == 2, err
    assert err.count("\n") == 1 and "error: " in err and "Traceback" not in err, err
    for word in words:
        assert word in err, (word, err)
    return err


def files(folder: Path) -> list[str]:
    return sorted(os.listdir(folder))


# -- 2. output paths ------------------------------------------------------------------
@pytest.mark.parametrize("device", ["/dev/full", "/dev/zero", "/dev/null"])
def test_a_device_is_refused_without_reading_it(capsys, device):
    if not os.path.exists(device):
        pytest.skip(f"{device} does not exist here")
    before = os.stat(device)
    start = time.perf_counter()
    refused(capsys, "side", "--quiet", "--json", device, words=[device, "a character device", "regular file"])
    assert time.perf_counter() - start < 5  # nothing was read until memory ran out
    after = os.stat(device)
    assert stat.S_ISCHR(after.st_mode) and after.st_ino == before.st_ino  # not replaced


def test_a_fifo_is_refused_and_does_not_hang(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    done = subprocess.run([sys.executable, "-m", "sandbox.cli", "side", "--quiet", "--csv", str(fifo)],
                          capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert done.returncode == 2 and "FIFO" in done.stderr and done.stderr.count("\n") == 1
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)


def test_text_outputs_go_to_standard_output():
    done = subprocess.run(f"{sys.executable} -m sandbox.cli side --csv - | cat", shell=True,
                          capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].startswith("time_s,event,") and len(lines) == 24  # the CSV alone, no printout
    done = subprocess.run([sys.executable, "-m", "sandbox.cli", "side", "--json", "-"],
                          capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert json.loads(done.stdout)["collision_time_s"] == 0.078


def test_binary_outputs_do_not_go_to_standard_output(capsys):
    refused(capsys, "side", "--png", "-", words=["--png -", "PNG", "standard output"])
    refused(capsys, "side", "--csv", "-", "--json", "-", words=["standard output is also given to --csv"])


def test_a_sparse_huge_file_is_told_from_its_first_bytes(capsys, tmp_path):
    big = tmp_path / "big.json"
    with open(big, "wb") as fh:
        fh.truncate(8 * 2 ** 30)  # 8 GiB of holes
    start = time.perf_counter()
    refused(capsys, "side", "--quiet", "--json", big, words=["refusing to overwrite"])
    assert time.perf_counter() - start < 5
    assert big.stat().st_size == 8 * 2 ** 30


def test_a_symlink_is_followed_and_kept(capsys, tmp_path):
    real_dir = tmp_path / "real"
    real_dir.mkdir()
    target = real_dir / "run.csv"
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    code, _, err = cli(capsys, "side", "--quiet", "--csv", link)
    assert code == 0, err
    assert link.is_symlink() and target.read_text().startswith("time_s,")
    assert files(real_dir) == ["run.csv"] and files(tmp_path) == ["link.csv", "real"]


def test_a_symlink_into_another_file_system(capsys, tmp_path):
    other = Path("/dev/shm")
    if not other.is_dir() or os.stat(other).st_dev == os.stat(tmp_path).st_dev or not os.access(other, os.W_OK):
        pytest.skip("no writable second file system (/dev/shm) here")
    target = other / f"crash-sandbox-test-{os.getpid()}.json"
    link = tmp_path / "out.json"
    link.symlink_to(target)
    try:
        code, _, err = cli(capsys, "side", "--quiet", "--json", link)
        assert code == 0, err  # no EXDEV: the temporary file is made beside the target
        assert json.loads(target.read_text())["collision_time_s"] == 0.078 and link.is_symlink()
    finally:
        target.unlink(missing_ok=True)


def test_new_files_get_the_ordinary_mode_and_replaced_files_keep_theirs(capsys, tmp_path):
    old = os.umask(0o022)
    try:
        cli(capsys, "side", "--quiet", "--csv", tmp_path / "new.csv")
        assert stat.S_IMODE((tmp_path / "new.csv").stat().st_mode) == 0o644
        os.chmod(tmp_path / "new.csv", 0o640)
        cli(capsys, "side", "--quiet", "--csv", tmp_path / "new.csv")
        assert stat.S_IMODE((tmp_path / "new.csv").stat().st_mode) == 0o640
    finally:
        os.umask(old)


def test_a_read_only_file_is_not_replaced(capsys, tmp_path):
    path = tmp_path / "kept.csv"
    cli(capsys, "side", "--quiet", "--csv", path)
    os.chmod(path, 0o444)
    before = path.read_bytes()
    refused(capsys, "side", "--quiet", "--set", "16=30", "--csv", path, words=["read-only"])
    assert path.read_bytes() == before


@pytest.mark.parametrize("folder", ["/proc", "/sys"])
@pytest.mark.parametrize("command, option", [(("sandbox", SCENES / "appendix_a.toml"), "--gif"),
                                             (("side", "--quiet"), "--mme"),
                                             (("study", "table-iii-3"), "--figures")])
def test_a_folder_where_no_file_can_be_made_is_refused_before_the_run(capsys, tmp_path, folder, command, option):
    """Permissions alone pass there for root; the check makes a file to find out.  Nothing
    else asked for is written either."""
    if not os.path.isdir(folder):
        pytest.skip(f"{folder} does not exist here")
    refused(capsys, *command, "--json", tmp_path / "o.json", option, f"{folder}/x",
            words=[option, f"folder {folder} is not writable"])
    assert files(tmp_path) == []


LOCKED_OUTPUTS = [(("side", "--quiet"), "--csv", "sub/o.csv"), (("side", "--quiet"), "--mme", "sub"),
                  (("study", "table-iii-3", "--quiet"), "--figures", "sub"),
                  (("sandbox", SCENES / "appendix_a.toml", "--quiet"), "--gif", "sub/x.gif")]


def _lock(monkeypatch, folder: Path) -> None:
    """Look at `folder` as a normal user does when its search permission is off: any path
    inside it cannot be examined (EACCES).  Root passes permissions, so the test plays the
    kernel's part for root; `test_a_folder_the_user_may_not_search` below does it for real."""
    import errno

    def guarded(real):
        def call(path, *args, **kwargs):
            if isinstance(path, (str, os.PathLike)) and os.fspath(path).startswith(f"{folder}{os.sep}"):
                raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), os.fspath(path))
            return real(path, *args, **kwargs)
        return call

    for name in ("stat", "lstat", "open", "mkdir", "scandir"):
        monkeypatch.setattr(os, name, guarded(getattr(os, name)))


@pytest.mark.parametrize("command, option, inside", LOCKED_OUTPUTS)
def test_an_output_under_a_folder_that_cannot_be_searched(capsys, tmp_path, monkeypatch, command, option,
                                                          inside):
    """One line naming the option, no traceback, nothing written (a PermissionError traceback
    came out of the checks themselves)."""
    locked = tmp_path / "locked"
    locked.mkdir()
    _lock(monkeypatch, locked)
    refused(capsys, *command, "--json", tmp_path / "o.json", option, locked / inside,
            words=[option, "cannot be examined (Permission denied)"])
    monkeypatch.undo()
    assert files(tmp_path) == ["locked"] and files(locked) == []


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0,
                    reason="root may search any folder; the test above plays a normal user for root")
@pytest.mark.parametrize("command, option, inside", LOCKED_OUTPUTS)
def test_a_folder_the_user_may_not_search(capsys, tmp_path, command, option, inside):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0)
    try:
        refused(capsys, *command, option, locked / inside, words=[option, "Permission denied"])
    finally:
        locked.chmod(0o755)
    assert files(locked) == []


def test_a_write_that_fails_midway_is_one_line_and_leaves_the_file(capsys, tmp_path, monkeypatch):
    """A disk that fills while writing: exit 2, one line, the earlier file as it was."""
    import errno

    from sandbox.io import safety

    path = tmp_path / "kept.csv"
    cli(capsys, "side", "--quiet", "--csv", path)
    before = path.read_bytes()
    real_replace = os.replace

    def full_disk(src, dst):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(safety.os, "replace", full_disk)
    refused(capsys, "side", "--quiet", "--set", "16=30", "--csv", path,
            words=["--csv", "cannot be written", "No space left on device"])
    monkeypatch.setattr(safety.os, "replace", real_replace)
    assert path.read_bytes() == before
    assert files(tmp_path) == ["kept.csv"]


def test_only_the_formats_this_program_writes_are_replaced(capsys, tmp_path):
    script = tmp_path / "run.py"
    script.write_text("print('my work')\n")
    refused(capsys, "frame", BUMPER, "--quiet", "--crush", script, words=["--crush", "refusing to overwrite"])
    assert script.read_text() == "print('my work')\n"
    crush = tmp_path / "bumper.toml"
    assert cli(capsys, "frame", BUMPER, "--quiet", "--crush", crush)[0] == 0
    assert cli(capsys, "frame", BUMPER, "--quiet", "--angle", "15", "--crush", crush)[0] == 0  # its own kind
    other = tmp_path / "notes.csv"
    other.write_text("name,comment\nA,my own table\n")
    refused(capsys, "side", "--quiet", "--csv", other, words=["refusing to overwrite"])


@pytest.mark.parametrize("args", [
    ("sweep", SCENES / "pole_side.toml", "--grid", "vehicle.car.speed=20,25"),
    ("sandbox", "{scene}", "--stop", "0.01")])
def test_every_table_this_program_writes_can_be_rewritten(capsys, tmp_path, args):
    """A scene sweep's columns are dotted keys, a sandbox CSV's carry names with '-': the
    kind check refused both as "content crash-sandbox did not write"."""
    scene = tmp_path / "s.toml"
    scene.write_text(SCENE_CAR.replace('"car"', '"car-1"'))
    out = tmp_path / "o.csv"
    for _ in range(2):
        code, _, err = cli(capsys, *(str(a).format(scene=scene) for a in args), "--quiet", "--csv", out)
        assert code == 0, err


def test_study_checks_everything_before_making_the_figures_folder(capsys, tmp_path):
    figures = tmp_path / "figs"
    refused(capsys, "study", "table-iii-3", "--quiet", "--figures", figures, "--csv",
            tmp_path / "missing" / "dir" / "t.csv", words=["does not exist"])
    assert not figures.exists() and files(tmp_path) == []


def test_study_and_fit_json_can_be_rewritten(capsys, tmp_path):
    for args in (["study", "table-iii-3"], ["fit", "side", "--param", "9=300:3000", "--target",
                                            "occupant_max_excursion_in=2.5", "--max-evaluations", "5"]):
        path = tmp_path / f"{args[0]}.json"
        for _ in range(2):
            code, _, err = cli(capsys, *args, "--quiet", "--json", path)
            assert code in (0, 1) and err == "", err
        assert json.loads(path.read_text())["crash-sandbox"]


# -- 3. crashes and silent errors -----------------------------------------------------
SPRINGS_MINIMAL = """title = "t"
[control]
dt = 0.001
t_stop = 0.01
[[mass]]
id = 1
mass = 1.0
{mass_extra}
{springs}
"""
ONE_SPRING = "[[spring]]\nid = 1\nfrom = 0\nto = 1\nrate = 100.0\nyield = 1e6\n"


@pytest.mark.parametrize("engine", ["reference", "pymunk"])
def test_springs_without_springs_is_refused(capsys, tmp_path, engine):
    deck = tmp_path / "d.toml"
    deck.write_text(SPRINGS_MINIMAL.format(mass_extra="", springs=""))
    refused(capsys, "springs", deck, "--engine", engine, "--csv", tmp_path / "o.csv",
            words=["at least one spring"])
    assert files(tmp_path) == ["d.toml"]


@pytest.mark.parametrize("extra, words", [("x0 = 1e308", ["x0 = 1e+308", "[-1e+15, 1e+15]"]),
                                          ("v0 = -1e308", ["v0 = -1e+308", "[-1e+15, 1e+15]"])])
def test_springs_huge_states_are_refused(capsys, tmp_path, extra, words):
    deck = tmp_path / "d.toml"
    deck.write_text(SPRINGS_MINIMAL.format(mass_extra=extra, springs=ONE_SPRING))
    refused(capsys, "springs", deck, "--csv", tmp_path / "o.csv", "--json", tmp_path / "o.json", words=words)
    assert files(tmp_path) == ["d.toml"]


BAD_FRAMES = {
    "id as a list": (("id = 2\nx = 100.0", "id = [2]\nx = 100.0"), ["id = [2]", "not an integer"]),
    "load node as a list": (("[[load]]\nnode = 2", "[[load]]\nnode = [2]"), ["node = [2]", "not an integer"]),
    "unknown units": (('units = "kip-in"', 'units = "furlong-fortnight"'), ["furlong-fortnight", "FORCE-LENGTH"]),
    "load only on a support": (("[[load]]\nnode = 2", "[[load]]\nnode = 1"), ["every load acts on a dof that a support fixes"]),
    "control dof on a support": (("[control]\nnode = 2", "[control]\nnode = 3"), ["control dof y of node 3 is fixed"]),
    "E and A at 1e308": (("E = 29000.0\nA = 10.0\nI = 100.0\nMp = 1000.0\n[[member]]\nid = 2",
                          "E = 1e308\nA = 1e308\nI = 100.0\nMp = 1000.0\n[[member]]\nid = 2"),
                         ["member 1: E = 1e+308 kip/in^2", "(0, 1e+15] kip/in^2"]),
    "E of zero, in its own unit": (("E = 29000.0\nA = 10.0\nI = 100.0\nMp = 1000.0\n[[member]]\nid = 2",
                                    "E = 0.0\nA = 10.0\nI = 100.0\nMp = 1000.0\n[[member]]\nid = 2"),
                                   ["member 1: E = 0.0 kip/in^2 is out of range"]),
    "hinge as a string": (("id = 2\nx = 100.0\ny = 0.0", 'id = 2\nx = 100.0\ny = 0.0\nhinge = "no"'),
                          ["hinge = 'no'", "boolean", "true or false"]),
    "release as a string": (("Mp = 1000.0\n[[member]]\nid = 2", 'Mp = 1000.0\nrelease_i = "false"\n[[member]]\nid = 2'),
                            ["release_i = 'false'", "boolean"]),
    "two unconnected nodes at one point": (("[[member]]\nid = 2\ni = 2", "[[node]]\nid = 4\nx = 100.0\ny = 0.0\n"
                                            "[[member]]\nid = 2\ni = 4"), ["nodes 2 and 4 are both at (100, 0)"]),
}


@pytest.mark.parametrize("replace, words", BAD_FRAMES.values(), ids=BAD_FRAMES.keys())
def test_bad_frames_are_refused_before_anything_is_written(capsys, tmp_path, replace, words):
    old, new = replace
    assert old in MINIMAL_FRAME
    path = tmp_path / "frame.toml"
    path.write_text(MINIMAL_FRAME.replace(old, new, 1))
    refused(capsys, "frame", path, "--json", tmp_path / "o.json", "--csv", tmp_path / "o.csv",
            "--crush", tmp_path / "o_crush.toml", words=words)
    assert files(tmp_path) == ["frame.toml"]


def test_a_frame_without_units_writes_no_crush_curve(capsys, tmp_path):
    path = tmp_path / "frame.toml"
    path.write_text(MINIMAL_FRAME.replace('units = "kip-in"\n', ""))
    refused(capsys, "frame", path, "--json", tmp_path / "o.json", "--crush", tmp_path / "c.toml",
            words=["--crush", "units"])
    assert files(tmp_path) == ["frame.toml"]
    code, out, _ = cli(capsys, "frame", path, "--json", tmp_path / "o.json")
    assert code == 0 and "crush_curve_lb_in" not in json.loads((tmp_path / "o.json").read_text())


def test_a_load_across_the_control_dof_is_said_so(capsys, tmp_path):
    code, out, err = cli(capsys, "frame", BUMPER, "--angle", "90", "--json", tmp_path / "o.json")
    assert code == 0 and err == ""
    assert "initial stiffness        none: the control dof y of node 5 does not move" in out
    data = json.loads((tmp_path / "o.json").read_text())
    assert data["initial_stiffness"] is None and "does not move" in data["initial_stiffness_note"]
    refused(capsys, "frame", BUMPER, "--angle", "90", "--crush", tmp_path / "c.toml", words=["no crush curve"])


@pytest.mark.parametrize("args, words", [
    (["--seed", "-1", "--sample", "9=uniform(300,4800)", "-n", "10"], ["--seed -1", ">= 0"]),
    (["--sample", "9=uniform(300,4800)", "-n", "1000000000000"], ["1e+12 runs", "at most 1e+07 runs"]),
    (["--grid", "9=1:1e12:1"], ["1e+12 values", "at most 1e+07"]),
    (["--grid", "9=1:1000:1", "--grid", "20=1:1000:1", "--grid", "22=1:1000:1"],
     ["1000 (restraint_stiffness) x 1000 (struck_crush_stiffness) x 1000", "1e+09 runs"]),
])
def test_sweeps_count_their_runs_first(capsys, tmp_path, args, words):
    start = time.perf_counter()
    refused(capsys, "sweep", *args, "--csv", tmp_path / "s.csv", words=words)
    assert time.perf_counter() - start < 10 and files(tmp_path) == []


def test_a_gif_too_large_is_refused_before_anything_runs(capsys, tmp_path):
    refused(capsys, "side", "--csv", tmp_path / "a.csv", "--gif", tmp_path / "a.gif", "--gif-size", "4096x4096",
            "--gif-fps", "100000", "--gif-speed", "0.0005", words=["20001 frames", "313 GiB", "gif_fps <= 315"])
    assert files(tmp_path) == []


@pytest.mark.parametrize("command, args, words", [
    ("side", ["--stop", "60", "--dt", "1e-7"], ["calc_period = 1e-07 s", "6e+08 steps", "at most 1e+06"]),
    ("springs", [PROBLEM_1, "--dt", "1e-9", "--stop", "1000"], ["dt = 1e-09", "1e+12 steps", "at most 1e+06"]),
])
def test_runs_too_long_are_refused(capsys, tmp_path, command, args, words):
    start = time.perf_counter()
    refused(capsys, command, *args, "--csv", tmp_path / "o.csv", words=words)
    assert time.perf_counter() - start < 10 and files(tmp_path) == []


def test_a_print_period_must_be_a_multiple_of_the_step(capsys):
    refused(capsys, "side", "--print-period", "0.0015",
            words=["print_period (line 3) = 0.0015 s", "calc_period = 0.001 s", "multiples of calc_period"])
    code, out, _ = cli(capsys, "side", "--print-period", "0.002", "--stop", "0.01")
    assert code == 0 and "    .008" in out


def _cfc_step(cfc: int) -> str:
    """The largest sampling interval of a CFC filter as the message prints it: the design
    frequency 2.0775 CFC below the Nyquist frequency (SAE J211-1, Appendix C)."""
    return f"{1 / (2 * 2.0775 * cfc):.6g} s"


@pytest.mark.parametrize("args, words", [
    (("sandbox", SCENES / "t_bone.toml", "--cfc", "600"), ["--cfc 600", _cfc_step(600), "[run] dt = 0.0005 s",
                                                           "allows: 60, 180"]),
    (("sandbox", SCENES / "t_bone.toml", "--cfc", "60", "--dt", "0.005"), ["--cfc 60", _cfc_step(60),
                                                                          "--dt = 0.005 s", "no class fits"]),
    (("side", "--cfc", "1000"), ["--cfc 1000", _cfc_step(1000), "calc_period = 0.001 s", "allows: 60, 180"]),
    (("side", "--cfc", "600", "--dt", "0.0005"), ["--cfc 600", "--dt = 0.0005 s", "allows: 60, 180"])])
def test_a_cfc_class_the_step_cannot_carry_is_refused_before_the_run(capsys, tmp_path, args, words):
    """A ValueError traceback came out of the filter after the run."""
    refused(capsys, *args, "--quiet", "--json", tmp_path / "o.json", words=words)
    assert files(tmp_path) == []


def test_a_record_too_short_to_filter_is_said_so(capsys, tmp_path):
    """A parked car is at rest at the first step: two samples, which no filter takes."""
    scene = tmp_path / "parked.toml"
    scene.write_text('[[vehicle]]\nname = "car"\nweight = 3700\nlength = 190\nwidth = 70\n'
                     "position = [0.0, 0.0]\n")
    refused(capsys, "sandbox", scene, "--cfc", "60", "--json", tmp_path / "o.json",
            words=["--cfc 60", "2 samples", "at least 4", "without --cfc"])
    assert files(tmp_path) == ["parked.toml"]
    assert cli(capsys, "sandbox", scene, "--quiet", "--json", tmp_path / "o.json")[0] == 0


@pytest.mark.parametrize("args, words", [
    (("sandbox", SCENES / "t_bone.toml", "--dt", "0"), ["--dt: dt = 0 s is out of range"]),
    (("sandbox", SCENES / "t_bone.toml", "--dt", "0.01"), ["--dt: dt = 0.01 s cannot resolve the stiffest contact"]),
    (("sandbox", SCENES / "t_bone.toml", "--stop", "1e9"), ["--stop: stop = 1e+09 s is out of range"]),
    (("sandbox", SCENES / "t_bone.toml", "--print-period", "0.00033"), ["--print-period: print_period = 0.00033 s"]),
    (("side", "--dt", "0"), ["--dt 0: calc_period (line 2) = 0 s is out of range"]),
    (("side", "--set", "9=abc"), ["--set 9=abc: restraint_stiffness (line 9) = 'abc' is not a number"]),
    (("sweep", "--set", "10=-1", "--grid", "9=300,600"), ["--set 10=-1: struck_weight (line 10) = -1 lb"])])
def test_a_command_line_setting_is_blamed_on_its_flag(capsys, args, words):
    """`--dt 0` was reported as `t_bone.toml: [run]: dt = 0 s`."""
    err = refused(capsys, *args, "--quiet", words=words)
    assert "t_bone.toml" not in err


def test_a_toml_string_is_not_a_number(capsys, tmp_path):
    deck = tmp_path / "deck.toml"
    deck.write_text('restraint_stiffness = "600"\n')
    refused(capsys, "side", deck, words=["restraint_stiffness (line 9) = '600'", "not a TOML number"])


def test_fit_inputs(capsys, tmp_path):
    history = tmp_path / "h.csv"
    history.write_bytes(b"time_s,occupant_ay_g\n0,\xff\xfe\n")
    refused(capsys, "fit", "side", "--param", "9=100:5000", "--history", f"{history}:occupant_ay_g",
            words=["not a UTF-8 text file"])
    refused(capsys, "fit", "side", "--param", "9=1e-3:1e12", "--target", "struck_max_pen_in=17",
            words=["restraint_stiffness (line 9)", "lb/in", "valid range [1e-05, 1e+07] lb/in"])
    refused(capsys, "fit", "side", "--param", "9=-1:5", "--target", "struck_max_pen_in=17",
            words=["restraint_stiffness (line 9)", "lo must be > 0", "[1e-05, 1e+07] lb/in"])
    for value in ("inf", "nan"):
        refused(capsys, "fit", "side", "--param", "9=100:5000", "--target", f"occupant_peak_g={value}",
                words=["finite number"])


def test_fit_json_has_null_for_an_undetermined_error(capsys, tmp_path):
    path = tmp_path / "fit.json"
    code, _, err = cli(capsys, "fit", "side", "--quiet", "--param", "restraint_stiffness=100:5000:800",
                       "--param", "restraint_force_limit=1e5:1e7:1e6", "--target",
                       "occupant_max_excursion_in=2.5", "--json", path)
    text = path.read_text()
    assert "Infinity" not in text and "NaN" not in text
    limit = json.loads(text)["parameters"]["restraint_force_limit"]
    assert limit["std_error"] is None and "not determined" in limit["std_error_note"]


@pytest.mark.parametrize("args, words", [
    (["--set", "2=0.0005", "--set", "calc_period=0.002"], ["--set 2=0.0005 and --set calc_period=0.002",
                                                          "calc_period"]),
    (["--stop", "0.1", "--set", "1=0.3"], ["--set 1=0.3 and --stop 0.1 both set stop_time"]),
])
def test_conflicting_settings_are_refused(capsys, args, words):
    refused(capsys, "side", *args, words=words)


def test_interrupt_gives_one_line_and_leaves_nothing(tmp_path):
    out = tmp_path / "run.csv"
    proc = subprocess.Popen([sys.executable, "-m", "sandbox.cli", "side", "--quiet", "--stop", "2", "--dt",
                             "1e-5", "--csv", str(out)], stderr=subprocess.PIPE, text=True, cwd=ROOT,
                            start_new_session=True)
    time.sleep(3)
    os.killpg(proc.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole process group
    err = proc.communicate(timeout=60)[1]
    assert proc.returncode == 130
    assert err.splitlines()[-1] == "crash-sandbox side: interrupted; nothing was written"
    assert "Traceback" not in err and files(tmp_path) == []


def _wait_for_a_worker(pid: int, timeout: float = 60.0) -> None:
    """Until the process `pid` has a Dask worker process (multiprocessing's spawn_main)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        children = subprocess.run(["pgrep", "-f", "-P", str(pid), "spawn_main"], capture_output=True, text=True)
        if children.stdout.strip():
            return
        time.sleep(0.2)
    raise AssertionError(f"no Dask worker started in {timeout} s")


def test_interrupt_of_a_dask_sweep(tmp_path):
    pytest.importorskip("dask.distributed")
    out = tmp_path / "sweep.csv"
    proc = subprocess.Popen([sys.executable, "-m", "sandbox.cli", "sweep", "--quiet", "--sample",
                             "9=uniform(300,4800)", "-n", "3000000", "--scheduler", "local:1", "--csv", str(out)],
                            stderr=subprocess.PIPE, text=True, cwd=ROOT, start_new_session=True)
    _wait_for_a_worker(proc.pid)
    time.sleep(4)  # the worker registers: Ctrl-C is ignored while the local cluster starts
    os.killpg(proc.pid, signal.SIGINT)
    err = proc.communicate(timeout=120)[1]
    assert proc.returncode == 130
    assert err == "crash-sandbox sweep: interrupted; nothing was written\n"
    assert files(tmp_path) == []


# -- messages -----------------------------------------------------------------------
def test_a_short_data_statement_is_named(capsys, tmp_path):
    deck = tmp_path / "p3.data"
    deck.write_text((ROOT / "scenarios" / "springs" / "problem3.data").read_text()
                    .replace("1500 DATA 1, 2.0, 0, 0", "1500 DATA 1, 2.0, 0"))
    refused(capsys, "springs", deck, words=["line 3", "mass 1 has 3 values; it needs 4 (J, M(J), X(J), V(J))"])


def test_a_5000_digit_value_is_shown_as_given(capsys, tmp_path):
    err = refused(capsys, "side", "--set", "9=" + "1" * 5000, words=["restraint_stiffness (line 9) = '1111",
                                                                     "5002 characters", "too large"])
    assert len(err) < 300
    deck = tmp_path / "d.toml"
    deck.write_text("restraint_stiffness = " + "9" * 5000 + "\n")
    refused(capsys, "side", deck, words=["d.toml", "too large to read"])
    deck.write_text("restraint_stiffness = " + "9" * 400 + "\n")
    refused(capsys, "side", deck, words=["400 characters", "too large for a number"])


LONG = "a" * 100_000


@pytest.mark.parametrize("part, args", [
    ("scene", ("sandbox", "{file}")), ("deck", ("side", "--set", LONG + "=3")), ("argument", ("study", LONG)),
    ("frame", ("frame", "{file}")), ("springs", ("springs", "{file}"))])
def test_a_long_value_is_shortened_in_the_message(capsys, tmp_path, part, args):
    """A 100,000-character name or key is named by its start and its length, once: the
    message stays one short line (it was 100,167 characters, the name echoed twice)."""
    file = tmp_path / "in.toml"
    file.write_text({"scene": f'[[vehicle]]\nname = "{LONG}"\nweight = 3000\nlength = 190\nwidth = 70\n'
                              "position = [0.0, 0.0]\n",
                     "frame": f"{LONG} = 1\n" + MINIMAL_FRAME,
                     "springs": f'title = "t"\n{LONG} = 1\n'}.get(part, ""))
    err = refused(capsys, *(a.format(file=file) for a in args), words=["100"])
    assert len(err) < 400 and "aaaa" in err, err


SCENE_CAR = '[[vehicle]]\nname = "car"\nweight = 3000\nlength = 190\nwidth = 70\nposition = [0.0, 0.0]\n'


@pytest.mark.parametrize("command, body", [("sandbox", SCENE_CAR), ("frame", MINIMAL_FRAME),
                                           ("springs", "".join(line for line in PROBLEM_1.read_text().splitlines(True)
                                                                       if not line.startswith("title")))])
def test_a_title_is_one_line_of_at_most_200_characters(capsys, tmp_path, command, body):
    """A 1,000,000-character title made --png run for minutes; 200 characters are kept."""
    file = tmp_path / "in.toml"
    for title, words in (("t" * 1_000_000, ["title = 'ttt", "1000000 characters", "at most 200"]),
                         ("first\\nsecond", ["2 line(s)", "one line"])):
        file.write_text(f'title = "{title}"\n' + body)
        refused(capsys, command, file, "--quiet", "--json", tmp_path / "o.json", words=words)
    file.write_text(f'title = "{"t" * 200}"\n' + body)
    assert cli(capsys, command, file, "--quiet", "--json", tmp_path / "o.json")[0] == 0
    assert f'"{"t" * 200}"' in (tmp_path / "o.json").read_text()


@pytest.mark.parametrize("command", [("side",), ("springs",), ("frame",), ("sandbox",), ("sweep", "--grid", "9=300"),
                                     ("fit", "side", "--param", "9=300:3000", "--target",
                                      "occupant_max_excursion_in=2")])
@pytest.mark.parametrize("text", ["", "# only a comment\n\n"])
def test_an_empty_input_is_refused_by_every_program(capsys, tmp_path, command, text):
    """An empty deck file ran Appendix A without a word."""
    deck = tmp_path / "empty.toml"
    deck.write_text(text)
    place = 2 if command[0] == "fit" else 1
    refused(capsys, *command[:place], deck, *command[place:], "--quiet", words=["empty.toml", "holds no key"])


def test_a_subcommand_error_names_the_subcommand(capsys):
    refused(capsys, "study", "table-iii-3", "--cases", "I", words=["crash-sandbox study: error:",
                                                                  "unrecognized arguments: --cases I"])


def test_a_title_in_another_script_warns_in_one_line(capsys, tmp_path):
    deck = tmp_path / "cjk.toml"
    deck.write_text(SPRINGS_MINIMAL.replace('title = "t"', 'title = "碰撞测试网络"')
                    .format(mass_extra="v0 = 1.0", springs=ONE_SPRING))
    code, _, err = cli(capsys, "springs", deck, "--quiet", "--png", tmp_path / "p.png")
    assert code == 0 and (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"
    assert err == "crash-sandbox springs: warning: the plot's font lacks 6 of its characters (they show as boxes)\n"
