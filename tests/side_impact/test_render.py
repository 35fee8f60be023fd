"""Off-screen GIF animations and the report-style plots, read back and checked."""

import io

import imageio.v3 as iio
import numpy as np
import pytest

from reference.side_impact import APPENDIX_A, DeckError, simulate
from sandbox.render.side import INDEX, frames, gif_bytes
from sandbox.render.plots import side_impact_png
from sandbox.render.settings import GifSettings

SHORT = APPENDIX_A.with_changes({"stop_time": 0.1})
SETTINGS = GifSettings(width=320, height=240, fps=200, speed=0.25)  # 21 frames of 20 ms


@pytest.fixture(scope="module")
def gif():
    data = gif_bytes(simulate(SHORT, record="steps"), 0, SETTINGS)
    return data, iio.imread(data, index=None, extension=".gif", plugin="pillow", mode="P")


def test_gif_frames_duration_and_size(gif):
    data, stack = gif
    assert data[:6] == b"GIF89a"
    assert stack.shape == (21, 240, 320)  # t = 0, 5 ms, ... 100 ms
    meta = iio.immeta(data, index=0, extension=".gif", plugin="pillow")
    assert meta["duration"] == 20 and meta["loop"] == 0


def test_gif_frames_are_the_palette_frames_drawn(gif):
    """Written as palette frames: read back index for index, nothing re-quantised."""
    _, stack = gif
    np.testing.assert_array_equal(stack, frames(simulate(SHORT, record="steps"), 0, SETTINGS))


def _centroid(frame, ink):
    ys, xs = np.nonzero(frame == INDEX[ink])
    return np.array([xs.mean(), ys.mean()]), len(xs)


def test_the_cars_and_the_occupant_move(gif):
    _, stack = gif
    first, last = stack[0], stack[-1]
    for ink in ("striking_fill", "struck_fill", "occupant"):
        assert _centroid(first, ink)[1] > 0 and _centroid(last, ink)[1] > 0, ink
    # the striking car drives up the screen (-Y) into the struck car, which is pushed up too
    assert _centroid(last, "striking_fill")[0][1] < _centroid(first, "striking_fill")[0][1] - 5
    assert _centroid(last, "struck_fill")[0][1] < _centroid(first, "struck_fill")[0][1] - 1
    # the dent: the struck car's filled area shrinks by the crush
    assert _centroid(last, "struck_fill")[1] < _centroid(first, "struck_fill")[1]
    assert (first != last).sum() > 1000


def test_event_label_appears_when_it_happens(gif):
    _, stack = gif
    ink = INDEX["event"]
    has_label = [(f == ink).any() for f in stack]
    # D happens at .078 s: frames up to 75 ms have no label, from 80 ms on they do
    assert not any(has_label[:16]) and all(has_label[16:])


def test_gif_is_deterministic_and_engine_results_animate_alike():
    ref = gif_bytes(simulate(SHORT, record="steps"), 0, SETTINGS)
    assert ref == gif_bytes(simulate(SHORT, record="steps"), 0, SETTINGS)
    assert ref == gif_bytes(simulate(SHORT, method="pymunk-report", record="steps"), 0, SETTINGS)


@pytest.mark.parametrize("kwargs, words", [
    ({"fps": 0}, ["gif_fps = 0 frames/s", "(0, 100000]"]),
    ({"width": 50}, ["gif_width = 50 px", "[160, 4096] px"]),
    ({"speed": -1}, ["gif_speed = -1"]),
    ({"fps": 500, "speed": 1}, ["gif frame duration", "2 ms", "[20, 655350] ms"]),
])
def test_bad_gif_settings(kwargs, words):
    with pytest.raises(DeckError) as info:
        GifSettings(**kwargs)
    for word in words:
        assert word in str(info.value)


def test_plot_is_a_png_with_the_curves():
    r = simulate(APPENDIX_A, record="steps")
    png = side_impact_png([("1200 lb/in", r, 0)], title="Appendix A")
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    image = iio.imread(io.BytesIO(png), extension=".png")
    assert image.shape[0] > 600 and image.shape[1] > 600
    # the first curve colour (matplotlib C0, #1f77b4) is drawn
    assert (np.abs(image[..., :3].astype(int) - (31, 119, 180)).sum(axis=-1) < 30).sum() > 200
