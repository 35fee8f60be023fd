"""``crash-sandbox play``: the live window under a virtual X display (Xvfb), driven by posted
pygame events, read back from the window; one run of the command line that quits on its
own; the edited scene's TOML; bad input."""

import functools
import math
import os
import shutil
import subprocess
import sys
import time

import imageio.v3 as iio
import numpy as np
import pytest

from reference.side_impact import APPENDIX_A
from sandbox.cli import main
from sandbox.io.load import load_scene
from sandbox.io.safety import ordinary_mode
from sandbox.io.writers import scene_toml, toml_text
from sandbox.world.scene import Scene
from tests.helpers import ROOT

SCENES = ROOT / "scenarios" / "sandbox"
T_BONE = SCENES / "t_bone.toml"


@pytest.fixture(scope="module")
def xvfb():
    """A virtual X display of our own (Xvfb :N); its name, e.g. ":93"."""
    server = shutil.which("Xvfb")
    if server is None:
        pytest.skip("Xvfb is not installed (apt-get install xvfb): the live window needs an X display")
    number = next((n for n in range(93, 140) if not os.path.exists(f"/tmp/.X{n}-lock")
                   and not os.path.exists(f"/tmp/.X11-unix/X{n}")), None)
    if number is None:
        pytest.skip("no free X display number in :93-:139")
    proc = subprocess.Popen([server, f":{number}", "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 15
    while not os.path.exists(f"/tmp/.X11-unix/X{number}"):
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            pytest.skip(f"Xvfb :{number} did not start")
        time.sleep(0.05)
    yield f":{number}"
    proc.terminate()
    proc.wait(10)


@pytest.fixture
def display(xvfb):
    """pygame's display on the virtual X display (not the dummy driver the other tests use)."""
    from sandbox.render.live import pygame

    saved = {k: os.environ.get(k) for k in ("DISPLAY", "SDL_VIDEODRIVER")}
    pygame.display.quit()
    os.environ["DISPLAY"] = xvfb
    os.environ.pop("SDL_VIDEODRIVER", None)
    yield pygame
    pygame.display.quit()
    for k, v in saved.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v


def window(source, **kwargs):
    from sandbox.cli.play import run_source
    from sandbox.render import live

    side = None if isinstance(source, Scene) else {}
    w = live.Window(live.Player(source, run=functools.partial(run_source, side=side), **kwargs))
    w.tick(0.0)
    return w


def press(pygame, w, *events, seconds=0.0):
    """Post the events, then one frame of the window."""
    for kind, attrs in events:
        pygame.event.post(pygame.event.Event(kind, **attrs))
    assert w.tick(seconds)


def key(pygame, k):
    return pygame.KEYDOWN, {"key": k, "mod": 0, "unicode": "", "scancode": 0}


def mouse(pygame, kind, pos, button=1):
    attrs = {"pos": tuple(int(p) for p in pos), "button": button}
    if kind == pygame.MOUSEMOTION:
        attrs = {"pos": attrs["pos"], "rel": (0, 0), "buttons": (1, 0, 0)}
    return kind, attrs


def shown(pygame):
    """The window's pixels, (height, width, 3)."""
    return pygame.surfarray.array3d(pygame.display.get_surface()).transpose(1, 0, 2)


def centroid(image, rgb):
    ys, xs = np.nonzero((image == rgb).all(axis=-1))
    return np.array([xs.mean(), ys.mean()]), len(xs)


# -- the window, in process ---------------------------------------------------------------
def test_the_window_shows_the_crash_and_space_plays_and_pauses(display):
    pygame = display
    w = window(APPENDIX_A, paused=True)
    assert pygame.display.get_driver() == "x11"
    assert pygame.display.get_surface().get_size() == (640, 480)
    first = shown(pygame)
    assert len(np.unique(first.reshape(-1, 3), axis=0)) > 8  # not blank: cars, text, grid, the bar
    np.testing.assert_array_equal(first, pygame.surfarray.array3d(w.player.canvas).transpose(1, 0, 2))
    press(pygame, w, key(pygame, pygame.K_SPACE), seconds=0.05)
    assert not w.player.paused and w.player.t == pytest.approx(0.05)  # speed 1: real time
    press(pygame, w, seconds=0.05)
    assert w.player.t == pytest.approx(0.10)
    later = shown(pygame)
    assert (later != first).any(axis=-1).sum() > 1000  # the cars moved
    press(pygame, w, key(pygame, pygame.K_SPACE), seconds=0.05)
    assert w.player.paused and w.player.t == pytest.approx(0.10)
    press(pygame, w, seconds=0.05)
    top = w.player.bar[2]
    np.testing.assert_array_equal(shown(pygame)[:top], later[:top])  # paused: the same frame (the bar says so)


def test_a_slowed_run_stops_at_the_end(display):
    pygame = display
    w = window(APPENDIX_A, speed=0.05)
    press(pygame, w, seconds=1.0)
    assert w.player.t == pytest.approx(0.05)  # 1 s of playback at 0.05x
    press(pygame, w, seconds=10.0)
    assert w.player.t == 0.2 and w.player.paused  # Appendix A stops at 0.2 s (deck line 1)


def test_arrows_step_one_print_period(display):
    pygame = display
    w = window(APPENDIX_A, paused=True)
    press(pygame, w, *[key(pygame, pygame.K_RIGHT)] * 7)
    assert w.player.t == 7 * 0.01  # Appendix A prints every 0.01 s (deck line 3)
    press(pygame, w, *[key(pygame, pygame.K_LEFT)] * 3)
    assert w.player.t == 4 * 0.01
    press(pygame, w, *[key(pygame, pygame.K_LEFT)] * 9)
    assert w.player.t == 0.0
    press(pygame, w, *[key(pygame, pygame.K_RIGHT)] * 30)
    assert w.player.t == 0.2  # the stop time, no further


def test_an_arrow_from_between_print_rows_goes_to_the_next_row(display):
    pygame = display
    w = window(APPENDIX_A)
    press(pygame, w, seconds=0.034)
    press(pygame, w, key(pygame, pygame.K_RIGHT))
    assert w.player.paused and w.player.t == 4 * 0.01
    w.player.t = 0.034
    press(pygame, w, key(pygame, pygame.K_LEFT))
    assert w.player.t == 3 * 0.01


def test_the_time_bar_scrubs_and_r_restarts(display):
    pygame = display
    w = window(APPENDIX_A)
    x0, x1, y0, y1 = w.player.bar
    assert (x0, x1, y1) == (10, 630, 480)
    y = (y0 + y1) // 2
    press(pygame, w, mouse(pygame, pygame.MOUSEBUTTONDOWN, (x0 + 155, y)))  # a quarter of 620 px
    assert w.player.paused and w.player.t == pytest.approx(0.25 * 0.2)
    press(pygame, w, mouse(pygame, pygame.MOUSEMOTION, (x0 + 465, y)))
    assert w.player.t == pytest.approx(0.75 * 0.2)
    press(pygame, w, mouse(pygame, pygame.MOUSEBUTTONUP, (x1 + 50, y)))  # past the end: the end
    assert w.player.t == 0.2
    press(pygame, w, mouse(pygame, pygame.MOUSEMOTION, (x0, y)))  # the button is up: no scrubbing
    assert w.player.t == 0.2
    press(pygame, w, key(pygame, pygame.K_r))
    assert w.player.t == 0.0


def test_s_saves_the_window_as_a_new_png(display, tmp_path):
    pygame = display
    w = window(APPENDIX_A, paused=True, save_dir=tmp_path, name="appendix_a")
    press(pygame, w, *[key(pygame, pygame.K_RIGHT)] * 5)
    press(pygame, w, key(pygame, pygame.K_s))
    first = tmp_path / "appendix_a.t0.050s.png"
    image = iio.imread(first)
    assert image.shape == (480, 640, 3)  # the window's size
    assert os.stat(first).st_mode & 0o777 == ordinary_mode()
    before = first.read_bytes()
    press(pygame, w, key(pygame, pygame.K_s))
    assert (tmp_path / "appendix_a.t0.050s-2.png").exists()  # a new name, the first untouched
    assert first.read_bytes() == before
    assert not list(tmp_path.glob(".*.tmp"))


def test_the_saved_png_is_the_frame_on_screen(display, tmp_path):
    pygame = display
    w = window(load_scene(T_BONE), paused=True, save_dir=tmp_path, name="t_bone")
    press(pygame, w, *[key(pygame, pygame.K_RIGHT)] * 20)
    on_screen = shown(pygame)
    path = w.player.save_png()
    # the PNG holds the frame as shown, less the status line's "saved ..." drawn after it
    np.testing.assert_array_equal(iio.imread(path)[:w.player.bar[2]], on_screen[:w.player.bar[2]])


def test_a_vehicle_dragged_at_t0_moves_by_the_distance_over_the_scale(display, tmp_path):
    pygame = display
    w = window(load_scene(T_BONE), paused=True, save_dir=tmp_path, write=tmp_path / "edited.toml")
    player = w.player
    scale = player.view.scale  # [px/in]
    from sandbox.render.scene import PALETTE

    fill = np.array(PALETTE["vehicle_1_fill"])  # the second vehicle's fill (the striking car)
    before, area = centroid(shown(pygame), fill)
    start = np.array(player.view.screen((40.0, 128.0))[0])  # the striking car's CG in the file
    end = start + (30, 24)
    press(pygame, w, mouse(pygame, pygame.MOUSEBUTTONDOWN, start), mouse(pygame, pygame.MOUSEMOTION, start + (10, 5)),
          mouse(pygame, pygame.MOUSEMOTION, end), mouse(pygame, pygame.MOUSEBUTTONUP, end))
    assert player.selected == 1 and player.error == ""
    moved = player.scene.as_read["vehicle"][1]["position"]
    assert moved == pytest.approx([40.0 + 30 / scale, 128.0 + 24 / scale], abs=1e-9)  # US scene: inches
    assert player.scene.vehicle("striking").position == pytest.approx(tuple(moved), abs=1e-9)
    after, area_after = centroid(shown(pygame), fill)
    assert after - before == pytest.approx([30, 24], abs=1.0)  # drawn where it was dropped
    assert abs(area_after - area) < 0.03 * area
    # the wheel turns it (pointing at it): up +5 deg a notch, the heading kept in [-180, 180)
    press(pygame, w, mouse(pygame, pygame.MOUSEMOTION, end), (pygame.MOUSEWHEEL, {"x": 0, "y": 1}))
    assert player.scene.as_read["vehicle"][1]["heading"] == -85.0
    press(pygame, w, (pygame.MOUSEWHEEL, {"x": 0, "y": -3}))
    assert player.scene.vehicle("striking").heading == pytest.approx(math.radians(-100.0))
    # playing runs the edited scene again, from the moved pose
    press(pygame, w, key(pygame, pygame.K_SPACE), seconds=0.1)
    assert not player.stale and player.t == pytest.approx(0.1)
    record = player.painter.record
    assert (record["striking.x"][0], record["striking.y"][0]) == pytest.approx(tuple(moved), abs=1e-9)
    assert record["striking.heading"][0] == pytest.approx(math.radians(-100.0))
    # w writes it: read back, the moved position and the turned heading
    press(pygame, w, key(pygame, pygame.K_w))
    path = tmp_path / "edited.toml"
    back = Scene.from_toml(path.read_text(), source=str(path), folder=tmp_path)
    assert back.vehicle("striking").position == pytest.approx(tuple(moved), abs=1e-12)
    assert back.vehicle("striking").heading == pytest.approx(math.radians(-100.0))
    assert back == player.scene
    assert os.stat(path).st_mode & 0o777 == ordinary_mode()
    press(pygame, w, key(pygame, pygame.K_w))  # its own file: written again
    assert player.error == "" and player.message == f"wrote {path}"


def test_an_edit_that_makes_the_scene_invalid_keeps_the_previous_one(display):
    pygame = display
    w = window(load_scene(T_BONE), paused=True)
    player = w.player
    start = np.array(player.view.screen((40.0, 128.0))[0])
    into = np.array(player.view.screen((40.0, 60.0))[0])  # the striking car's front deep in the struck car
    press(pygame, w, mouse(pygame, pygame.MOUSEBUTTONDOWN, start), mouse(pygame, pygame.MOUSEMOTION, into),
          mouse(pygame, pygame.MOUSEBUTTONUP, into))
    assert "overlap at t = 0" in player.error and "\n" not in player.error
    assert player.scene.vehicle("striking").position == (40.0, 128.0)
    assert not player.stale
    frame = shown(pygame)
    assert ((frame[player.bar[2]:] == (204, 0, 0)).all(axis=-1)).sum() > 20  # the error, in red, in the bar


def test_an_si_scene_moves_in_metres(display, tmp_path):
    pygame = display
    path = tmp_path / "si.toml"
    path.write_text('units = "SI"\n[[vehicle]]\nname = "car"\nmass = 1500\nlength = 4.5\nwidth = 1.8\n'
                    'position = [0.0, 0.0]\nspeed = 20.0\n[run]\nstop = 0.5\n')
    w = window(load_scene(path), paused=True)
    scale = w.player.view.scale  # [px/in]
    start = np.array(w.player.view.screen((0.0, 0.0))[0])
    press(pygame, w, mouse(pygame, pygame.MOUSEBUTTONDOWN, start), mouse(pygame, pygame.MOUSEBUTTONUP, start + (-40, 16)))
    assert w.player.scene.as_read["vehicle"][0]["position"] == pytest.approx(
        [-40 / scale * 0.0254, 16 / scale * 0.0254], abs=1e-12)  # 1 in = 0.0254 m


def test_nothing_moves_unless_paused_at_t0(display):
    pygame = display
    w = window(load_scene(T_BONE), paused=True)
    player = w.player
    press(pygame, w, key(pygame, pygame.K_RIGHT))
    start = np.array(player.view.screen((40.0, 128.0))[0])
    press(pygame, w, mouse(pygame, pygame.MOUSEBUTTONDOWN, start), mouse(pygame, pygame.MOUSEMOTION, start + (40, 40)),
          mouse(pygame, pygame.MOUSEBUTTONUP, start + (40, 40)), (pygame.MOUSEWHEEL, {"x": 0, "y": 2}))
    assert player.scene.vehicle("striking").position == (40.0, 128.0) and "pause at t = 0" in player.message
    w = window(APPENDIX_A, paused=True)
    press(pygame, w, mouse(pygame, pygame.MOUSEBUTTONDOWN, (320, 200)), key(pygame, pygame.K_w))
    assert "deck" in w.player.message


def test_w_refuses_a_file_it_did_not_write(display, tmp_path):
    pygame = display
    target = tmp_path / "mine.toml"
    target.write_text("# someone's notes\n")
    w = window(load_scene(T_BONE), paused=True, write=target)
    press(pygame, w, key(pygame, pygame.K_w))
    assert "refusing to overwrite" in w.player.error
    assert target.read_text() == "# someone's notes\n"


def test_q_escape_and_closing_quit(display):
    pygame = display
    for event in (key(pygame, pygame.K_q), key(pygame, pygame.K_ESCAPE), (pygame.QUIT, {})):
        w = window(APPENDIX_A)
        pygame.event.post(pygame.event.Event(event[0], **event[1]))
        assert w.tick() is False


# -- the command line, in a process of its own ------------------------------------------
def test_the_command_opens_a_window_and_quits_after_n_frames(xvfb, tmp_path):
    env = {**os.environ, "DISPLAY": xvfb, "PYTHONPATH": str(ROOT)}
    env.pop("SDL_VIDEODRIVER", None)
    done = subprocess.run([sys.executable, "-m", "sandbox.cli", "play", str(T_BONE), "--speed", "0.5",
                           "--exit-after", "30"], env=env, cwd=tmp_path, capture_output=True, text=True, check=False,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    assert "30 frames in" in done.stdout and "x11" in done.stdout
    assert list(tmp_path.iterdir()) == []  # nothing written unasked


def test_no_display_is_one_line():
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "SDL_VIDEODRIVER")}
    done = subprocess.run([sys.executable, "-m", "sandbox.cli", "play", "--exit-after", "1"],
                          env={**env, "PYTHONPATH": str(ROOT)}, capture_output=True, text=True, timeout=60, check=False)
    assert done.returncode == 1
    assert done.stderr.count("\n") == 1 and "cannot open a window" in done.stderr


def test_help_does_not_import_pygame():
    code = ("import sys; from sandbox.cli import build_parser; build_parser(); build_parser('play'); "
            "print(sorted(m for m in ('pygame', 'matplotlib', 'pymunk') if m in sys.modules))")
    done = subprocess.run([sys.executable, "-c", code], env={**os.environ, "PYTHONPATH": str(ROOT)},
                          capture_output=True, text=True, timeout=60, check=False)
    assert done.stdout.strip() == "[]", done.stderr


@pytest.mark.parametrize("args, words", [
    (["--speed", "0"], ["--speed = 0 s/s", "out of range", "(0, 100] s/s"]),
    (["--speed", "-1"], ["--speed = -1 s/s", "(0, 100]"]),
    (["--speed", "nan"], ["--speed nan", "not a finite number", "(0, 100]"]),
    (["--speed", "1e9"], ["--speed = 1e+09 s/s", "(0, 100]"]),
    (["--speed", "fast"], ["--speed 'fast'", "not a number"]),
    (["--size", "100x480"], ["--size width = 100 px", "[160, 4096] px"]),
    (["--size", "640by480"], ["--size '640by480'", "WIDTHxHEIGHT"]),
    (["--exit-after", "0"], ["--exit-after = 0 frames", "[1, 1e+07] frames"]),
    (["--exit-after", "2.5"], ["--exit-after 2.5", "whole number"]),
    (["no_such_scene.toml"], ["no_such_scene.toml does not exist"]),
    (["no_such_deck"], ["deck file no_such_deck does not exist"]),
    (["--write", "x.toml"], ["--write x.toml", "only a scene", "Appendix A"]),
    ([str(T_BONE), "--write", str(T_BONE)], ["that is an input of this run"]),
])
def test_bad_input_is_one_line_and_exit_2(args, words, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["play", *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("crash-sandbox play: error: ")
    for word in words:
        assert word in err
    assert list(tmp_path.iterdir()) == []


def test_an_existing_write_file_is_refused_before_the_window(capsys, tmp_path):
    target = tmp_path / "edited.toml"
    target.write_text(scene_toml(load_scene(T_BONE)))
    assert main(["play", str(T_BONE), "--write", str(target)]) == 2
    assert "the file exists" in capsys.readouterr().err


def test_bad_speed_in_a_process_exits_2():
    done = subprocess.run([sys.executable, "-m", "sandbox.cli", "play", "--speed", "0"],
                          env={**os.environ, "PYTHONPATH": str(ROOT)}, capture_output=True, text=True, timeout=60, check=False)
    assert done.returncode == 2 and done.stderr.count("\n") == 1 and done.stdout == ""


# -- the scene's TOML ---------------------------------------------------------------------
@pytest.mark.parametrize("path", sorted(p for p in SCENES.glob("*.toml") if not p.name.endswith(".crush.toml")),
                         ids=lambda p: p.stem)
def test_every_scene_written_as_toml_reads_back_the_same(path, tmp_path):
    scene = load_scene(path)
    text = scene_toml(scene, tmp_path)  # read from another folder: a crush-curve file named from there
    assert text.startswith("# crash-sandbox scene")
    back = Scene.from_toml(text, source="back", folder=tmp_path)
    assert back == scene
    assert Scene.from_toml(scene_toml(scene, path.parent), folder=path.parent).as_read == scene.as_read


def test_toml_text_writes_what_tomllib_reads():
    import tomllib

    data = {"title": 'a "quoted" \\ title \x7f \x01 é', "n": 3, "x": -0.1, "big": 1e300, "flag": False,
            "odd key": [1, 2.5], "t": {"inner": {"deep": [[0, 0], [1, 2]]}, "empty": {}},
            "rows": [{"a": 1}, {"a": 2, "b": {"c": "d"}}], "none": []}
    assert tomllib.loads(toml_text(data, header="first\nsecond")) == data
    assert toml_text({"a": 1}, header="first\nsecond").startswith("# first\n# second\na = 1\n")
