"""One result protocol for every program: len, scenario, summary_dict, table, histories,
t and y, status / message / success, concatenate keeping each scenario's extras."""

import csv
import io
import json

import numpy as np
import pytest

from reference.core import InputError, methods
from reference.core.result import RunResult
from reference.frames import analyse
from reference.frames.builders import Section, beam
from reference.side_impact import APPENDIX_A, DeckBatch
from reference.side_impact import simulate as simulate_side
from reference.springs import Mass, NetworkSpring, SpringBatch, SpringDeck
from reference.springs import simulate as simulate_springs
from sandbox.engine import EngineOptions
from sandbox.io import csv_text, json_text
from sandbox.world import simulate as simulate_scene
from sandbox.world.side_scene import side_impact_scene

SPRING = SpringDeck(dt=0.001, t_stop=0.05, print_every=5, masses=(Mass(1, 1.0, v0=1.0),),
                    springs=(NetworkSpring(1, 0, 1, 100.0, 1e6),))


def results():
    side = simulate_side(DeckBatch.from_columns(APPENDIX_A, {"restraint_stiffness": [600.0, 1200.0]}))
    springs = simulate_springs(SpringBatch(SPRING, 2, rate=[[100.0], [400.0]]))
    frame = analyse(beam(100.0, Section(29000.0, 10.0, 100.0, 1000.0), units="kip-in"))
    scene = side_impact_scene(APPENDIX_A)
    sandbox = simulate_scene([scene, scene.with_run(dt=0.001)], t_stop=0.1)
    return {"side": side, "springs": springs, "frame": frame, "sandbox": sandbox}


@pytest.mark.parametrize("name", ["side", "springs", "frame", "sandbox"])
def test_every_result_answers_the_protocol(name):
    result = results()[name]
    assert isinstance(result, RunResult)
    n = len(result)
    assert n == (1 if name == "frame" else 2)
    one = result.scenario(n - 1)
    assert len(one) == 1 and one.success and one.status.tolist() == [0]
    assert ("Collapse found" if name == "frame" else "reached its stop time") in one.message
    t, y = one.t, one.y
    assert y.shape == (len(one.state_names()), len(t))
    h = one.histories(0)
    for k, state in enumerate(one.state_names()):
        np.testing.assert_array_equal(y[k], h[state])
    summary = one.summary_dict(0)
    json.loads(json.dumps(summary, allow_nan=False))  # JSON-ready, no NaN
    data = json.loads(json_text(one))
    assert data["crash-sandbox"] == one.kind and data["status"] == 0
    rows = list(csv.reader(io.StringIO(csv_text(one))))
    assert rows[0] == list(one.table(0)) and len(rows) == 1 + len(next(iter(one.table(0).values())))


def test_t_and_y_belong_to_one_scenario():
    side = results()["side"]
    with pytest.raises(ValueError, match="scenario"):
        side.t  # noqa: B018
    assert side.scenario(1).t[-1] == pytest.approx(0.2)


def test_scenario_i_of_a_batch_is_its_single_run():
    side = results()["side"]
    alone = simulate_side(APPENDIX_A.with_changes({"restraint_stiffness": 1200.0}))
    np.testing.assert_array_equal(side.scenario(1).rows, alone.rows)
    assert side.scenario(1).summary_dict() == alone.summary_dict()
    springs = results()["springs"]
    assert springs.scenario(1).deck(0).springs[0].rate == 400.0
    np.testing.assert_array_equal(springs.scenario(1).x, simulate_springs(
        SpringDeck(dt=0.001, t_stop=0.05, print_every=5, masses=SPRING.masses,
                   springs=(NetworkSpring(1, 0, 1, 400.0, 1e6),))).x)


def test_each_scenario_keeps_its_own_extras():
    """The engine's wall contacts are per scenario: a batch of two compartments, the second
    too wide to be reached, gives contacts to the first only -- through scenario(i),
    summary_dict(i) and concatenate."""
    batch = DeckBatch.from_columns(APPENDIX_A, {"compartment_left": [2.0, 100.0]})
    both = simulate_side(batch, method="pymunk-report", options=EngineOptions(walls="contact"))
    assert len(both.extras) == 2
    assert len(both.extras[0]["wall_contacts"]) >= 1 and both.extras[1]["wall_contacts"] == []
    assert both.summary_dict(1)["wall_contacts"] == [] and both.scenario(0).extras[0]["wall_contacts"]
    joined = type(both).concatenate([both.scenario(1), both.scenario(0)])
    assert joined.extras[0]["wall_contacts"] == [] and joined.extras[1]["wall_contacts"]


@pytest.mark.parametrize("name", ["side", "sandbox"])
def test_scenario_and_concatenate_keep_the_filter_and_flail_space(name):
    """A result the command line set to CFC 180 and the compartment's flail space stays so
    when it is split into scenarios and joined again."""
    import dataclasses

    result = dataclasses.replace(results()[name], cfc=180, flail="compartment")
    one = result.scenario(1)
    joined = type(result).concatenate([result.scenario(1), result.scenario(0)])
    assert (one.cfc, one.flail) == (joined.cfc, joined.flail) == (180, "compartment")


def test_methods_by_name():
    assert set(methods.methods("side_impact")) == {"ctvdyn", "pymunk-report", "pymunk"}
    assert set(methods.methods("springs")) == {"rmn12", "pymunk-report", "pymunk"}
    for name in ("pymunk-report", "pymunk"):
        assert simulate_springs(SPRING, method=name).method == name
        assert simulate_side(APPENDIX_A, t_stop=0.05, method=name).method == name
    with pytest.raises(InputError, match="method = 'rk4' is unknown for the side impact; valid: ctvdyn"):
        simulate_side(APPENDIX_A, method="rk4")
    with pytest.raises(InputError, match="options are for the engine methods"):
        simulate_side(APPENDIX_A, options=EngineOptions())
    with pytest.raises(InputError, match="a spring network takes the defaults"):
        simulate_springs(SPRING, method="pymunk", options=EngineOptions(walls="contact"))


def test_the_same_time_controls_everywhere():
    side = simulate_side(APPENDIX_A, dt=0.0005, t_stop=0.05, print_period=0.005)
    springs = simulate_springs(SPRING, dt=0.0005, t_stop=0.05, print_period=0.005)
    for r in (side, springs):
        np.testing.assert_allclose(r.t, np.arange(11) * 0.005, atol=1e-12)
    with pytest.raises(InputError, match="print_period = 0.0015 is not a whole number of steps"):
        simulate_springs(SPRING, print_period=0.0015)
