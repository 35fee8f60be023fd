"""Sweeps of sandbox scenes by dotted key, in process and on Dask, checked against the
closed form of a braking stop."""

import csv
import io
import math

import numpy as np
import pytest

from reference import units
from sandbox.study import sweep
from sandbox.study.scenes import SceneStudy
from sandbox.world import Scene
from tests.cli.test_bad_input import cli, refused
from tests.helpers import locked_wheels_toml

BRAKING = locked_wheels_toml(0.8, 40, 0.001)


def stopping_distance(speed_mph, mu):
    return (speed_mph * units.IN_PER_S_PER_MPH) ** 2 / (2 * mu * units.G)


@pytest.fixture()
def braking_file(tmp_path):
    path = tmp_path / "braking.toml"
    path.write_text(BRAKING)
    return path


def test_a_grid_over_mu_and_speed_stops_where_the_closed_form_says():
    study = SceneStudy(Scene.from_toml(BRAKING))
    axes = [sweep.parse_grid("vehicle.car.tires.mu=0.3,0.8", study), sweep.parse_grid("vehicle.car.speed=20:40:10", study)]
    varied = sweep.grid_runs(axes)
    result = sweep.run(study, varied)
    assert not result.invalid
    expected = stopping_distance(varied["vehicle.car.speed"], varied["vehicle.car.tires.mu"])
    np.testing.assert_allclose(result.outputs["car.rest_x_in"], expected, rtol=3e-3)
    assert (result.outputs["at_rest"] == 1).all()


def test_the_cli_sweeps_a_scene_and_dask_gives_the_same_rows(capsys, braking_file):
    pytest.importorskip("dask.distributed")
    tables = []
    for extra in ([], ["--scheduler", "local:2"]):
        code, out, err = cli(capsys, "sweep", braking_file, "--sample", "vehicle.car.speed=uniform(20,40)", "-n", "6",
                             "--set", "vehicle.car.tires.mu=0.5", "--quiet", "--csv", "-", *extra)
        assert code == 0, err
        tables.append(out)
    assert tables[0] == tables[1]
    rows = list(csv.DictReader(io.StringIO(tables[0])))
    assert len(rows) == 6 and all(r["status"] == "ok" for r in rows)
    for r in rows:
        assert float(r["car.rest_x_in"]) == pytest.approx(stopping_distance(float(r["vehicle.car.speed"]), 0.5),
                                                          rel=3e-3)


def test_a_sampled_overlap_is_an_invalid_run_with_its_reason(capsys, tmp_path):
    path = tmp_path / "two.toml"
    path.write_text(BRAKING + """
[[vehicle]]
name = "other"
weight = 3000
length = 180
width = 70
position = [400.0, 0.0]
""")
    refused(capsys, "sweep", path, "--grid", "vehicle.other.position.x=100,400", "--quiet",
            words=["run 0 of 2", "overlap at t = 0", "--keep-invalid"])
    code, out, err = cli(capsys, "sweep", path, "--grid", "vehicle.other.position.x=100,400", "--keep-invalid",
                         "--quiet", "--csv", "-")
    assert code == 0, err
    rows = list(csv.DictReader(io.StringIO(out)))
    assert rows[0]["status"].startswith("invalid:") and "overlap" in rows[0]["status"]
    assert rows[1]["status"] == "ok" and math.isfinite(float(rows[1]["car.rest_x_in"]))


@pytest.mark.parametrize("args,words", [
    (["--grid", "vehicle.nobody.speed=1,2"], ["no vehicle 'nobody'", "valid: car"]),
    (["--grid", "vehicle.car=1,2"], ["name a number"]),
    (["--grid", "wheels.car.speed=1,2"], ["dotted path", "vehicle"]),
    (["--grid", "barrier.3.radius=1,2"], ["barrier", "valid: 1 to 0"]),
    (["--sample", "vehicle.car.speed=uniform(30,500)", "-n", "3"], ["speed = 500 mph", "[-200, 200]"]),
    (["--sample", "vehicle.car.sped=uniform(30,50)", "-n", "3"], ["unknown key 'sped'"]),
    (["--grid", "vehicle.car.speed=1,2", "--mode", "as_run"], ["--mode", "scene"]),
    (["--grid", "vehicle.car.speed=1,2", "--set", "vehicle.car.speed"], ["--set", "KEY=VALUE"]),
    (["--grid", "vehicle.car.speed=1,2", "--plot", "nothing"], ["--plot 'nothing'", "car.delta_v_mph"]),
])
def test_bad_scene_sweeps_are_refused(capsys, braking_file, args, words):
    refused(capsys, "sweep", braking_file, "--quiet", *args, words=words)


def test_a_scene_sweep_too_long_is_refused_with_its_estimate(capsys, braking_file, monkeypatch):
    """The estimate times the second run: with a limit below one run's time any sweep of more
    than two runs is refused in one line, before the rest run and before anything is written;
    --yes runs it whole, and the estimate's runs are kept in the result (rows 1 and 2)."""
    monkeypatch.setattr(sweep, "MAX_SWEEP_SECONDS", 1e-6)
    out = braking_file.parent / "s.csv"
    args = ("sweep", braking_file, "--grid", "vehicle.car.speed=20:40:5", "--quiet", "--csv", out)
    refused(capsys, *args, words=["the sweep's 5 runs take about", "s a run", "1 worker", "--yes"])
    assert not out.exists()
    assert cli(capsys, *args, "--yes")[0] == 0
    rows = list(csv.DictReader(out.open()))
    assert [float(r["car.rest_x_in"]) for r in rows] == pytest.approx(
        [stopping_distance(v, 0.8) for v in (20, 25, 30, 35, 40)], rel=3e-3)
    study = SceneStudy(Scene.from_toml(BRAKING))
    with pytest.raises(sweep.DeckError, match="3 runs take about"):
        sweep.run(study, sweep.grid_runs([sweep.parse_grid("vehicle.car.speed=20:30:5", study)]), limit_s=1e-6)
    assert len(sweep.run(study, sweep.grid_runs([sweep.parse_grid("vehicle.car.speed=20,30", study)]),
                         limit_s=1e-6)) == 2  # two runs: nothing to estimate


def test_the_sweep_plot_labels_outputs_with_their_units(monkeypatch):
    """An output's axis reads as the HTML report labels it, unit included ("car: rest x
    [in]"), not as its key."""
    from sandbox.render import study as render

    study = SceneStudy(Scene.from_toml(BRAKING))
    result = sweep.run(study, sweep.grid_runs([sweep.parse_grid("vehicle.car.speed=20,30", study)]))
    monkeypatch.setattr(render, "png_bytes", lambda fig: fig)
    fig = render.sweep_png(result, ["car.rest_x_in"])
    assert fig.axes[0].get_ylabel() == "car: rest x [in]"
