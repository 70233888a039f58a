"""Policy files (policy.json) as the trainer writes them, read by load_policy and TableController.

tests/python_test.sh sets WALLFOLLOW_RUN and WALLFOLLOW_TB_RUN (training folders of the report's
robot and of the TurtleBot3 Burger) and WALLFOLLOW_TB_LOGS (wallfollow-eval --log of the latter).
"""

import csv
import glob
import json
import math
import os
import shutil
import warnings
from types import SimpleNamespace

import numpy as np
import pytest

from wallfollow import StateEncoder, load_policy, parse_policy
from wallfollow.robot import ControllerParams, TableController

RUN = os.environ.get("WALLFOLLOW_RUN", "")
TB_RUN = os.environ.get("WALLFOLLOW_TB_RUN", "")
TB_LOGS = os.environ.get("WALLFOLLOW_TB_LOGS", "")
needs_runs = pytest.mark.skipif(not (RUN and TB_RUN), reason="run tests/python_test.sh")


@needs_runs
def test_the_trainers_policy_holds_its_table_and_settings():
    p = load_policy(os.path.join(TB_RUN, "policy.json"))
    assert p.robot == "turtlebot3_burger"
    np.testing.assert_array_equal(p.q, np.load(os.path.join(TB_RUN, "qtable.npy")))
    assert p.actions_linear == (0.05, 0.13, 0.22)
    assert p.perception.close_below == 0.2 and p.perception.far_above == 0.4
    assert p.target_distance == pytest.approx(0.3)
    assert p.lidar()["range_max"] == 3.5 and p.collision_distance == 0.12
    report = load_policy(os.path.join(RUN, "policy.json"))
    assert report.robot == "triton" and report.target_distance == 0.75


@needs_runs
def test_a_table_reads_the_policy_beside_it_and_a_bare_one_warns(tmp_path):
    beside = load_policy(os.path.join(TB_RUN, "qtable.npy"))
    assert beside.robot == "turtlebot3_burger" and beside.from_file
    shutil.copy(os.path.join(TB_RUN, "qtable.npy"), tmp_path / "qtable.npy")
    with pytest.warns(UserWarning, match="no settings .* report preset with robot triton"):
        bare = load_policy(str(tmp_path / "qtable.npy"))
    assert not bare.from_file and bare.actions_linear == (0.2, 0.5, 0.8)


@needs_runs
def test_a_table_that_does_not_fit_its_settings_is_refused():
    with open(os.path.join(RUN, "policy.json")) as f:
        good = json.load(f)
    cases = [
        (lambda j: j["qtable"].pop(), "qtable: expected 81 rows .* found 80 rows"),
        (lambda j: j["qtable"][5].pop(), "found row 5 with 8 values"),
        (lambda j: j["settings"].update({"actions.linear": [0.05, 0.13, 0.22]}),
         r"actions\[0\]: expected 'v0.05_w-0.785'"),
        (lambda j: j["settings"].pop("lidar.range_min"), "settings.lidar.range_min: missing"),
        (lambda j: j.update({"format": "other"}), "a wallfollow policy"),
        (lambda j: j["settings"].update({"lidar.num_beams": 1e300}),
         "settings.lidar.num_beams: expected an integer from 1 to 100000"),
        # As the C++ loader: an unknown field, a LiDAR that leaves a sector without a beam or
        # cannot reach far_above.
        (lambda j: j.update({"comment": "hi"}), "comment: not a policy field"),
        (lambda j: j["settings"].update({"lidar.num_beams": 10}), "the front_right .* sector holds none"),
        (lambda j: j["settings"].update({"lidar.range_max": 0.5}), "lidar.range_max: expected at least"),
        # True == 1 in Python; the C++ reader wants the integer 1.
        (lambda j: j.update({"version": True}), "version: expected 1, found True"),
    ]
    for edit, message in cases:
        j = json.loads(json.dumps(good))
        edit(j)
        with pytest.raises(ValueError, match=message):
            parse_policy(json.dumps(j), "p.json")
    # As the C++ loader: a key twice (json would keep the last) and deep nesting are refused.
    text = json.dumps(good)
    with pytest.raises(ValueError, match="'robot' is given again"):
        parse_policy(text.replace('"robot":', '"robot": "x", "robot":', 1), "p.json")
    with pytest.raises(ValueError, match="nested too deeply"):
        parse_policy("[" * 100000 + "]" * 100000, "p.json")
    # An escaped lone surrogate is no character (the C++ reader refuses it; json made one that
    # cannot be written as UTF-8).
    with pytest.raises(ValueError, match="lone UTF-16 surrogate"):
        parse_policy(text.replace('"triton"', '"tri\\ud800ton"', 1), "p.json")


def scan(ranges, range_min):
    return SimpleNamespace(ranges=list(ranges), angle_min=0.0, angle_increment=math.pi / 180,
                           range_min=range_min, range_max=3.5)


@needs_runs
def test_the_controller_drives_with_the_policys_bands_and_speeds():
    c = TableController(ControllerParams(qtable=os.path.join(TB_RUN, "policy.json")))
    assert c.startup_warning() is None or "carries no settings" not in c.startup_warning()
    a = np.arange(360) * math.pi / 180
    r = np.full(360, np.inf)
    s = np.sin(a)
    r[s < -1e-6] = -0.3 / s[s < -1e-6]  # a wall 0.3 m on the right: Good for the Burger
    r[r > 3.5] = np.inf
    state = StateEncoder(range_min=0.12, config=c.perception).state(r)
    assert state_of(c, r) == state
    v, w = c.command(scan(r, 0.12))
    assert v in (0.05, 0.13, 0.22) and abs(w) <= math.pi / 4 + 1e-12
    # The report's encoder would read the same wall as Close.
    assert StateEncoder().perceive(r).right_bin == 0 and c._encoder.perceive(r).right_bin == 1
    with pytest.raises(ValueError, match="contradicts the settings"):
        TableController(ControllerParams(qtable=os.path.join(TB_RUN, "policy.json")),
                        perception=StateEncoder().config)


def state_of(controller, ranges):
    controller.command(scan(ranges, 0.12))
    return controller.last_state


@needs_runs
def test_a_bare_table_file_is_warned_about_at_start_up(tmp_path):
    shutil.copy(os.path.join(RUN, "qtable.npy"), tmp_path / "qtable.npy")
    c = TableController(ControllerParams(qtable=str(tmp_path / "qtable.npy")))
    assert "carries no settings" in c.startup_warning()
    assert "report preset with robot triton" in c.startup_warning()


@pytest.mark.skipif(not (TB_LOGS and TB_RUN), reason="run tests/python_test.sh")
def test_the_policys_encoder_agrees_with_the_cpp_on_other_bands():
    p = load_policy(os.path.join(TB_RUN, "policy.json"))
    encoder = StateEncoder(range_min=p.lidar()["range_min"], config=p.perception)
    scans = 0
    for path in sorted(glob.glob(os.path.join(TB_LOGS, "*.csv"))):
        with open(path, newline="") as f:
            reader = csv.reader(f)
            header = next(reader)
            first = header.index("r0")
            for row in reader:
                o = encoder.perceive(np.array([float(v) for v in row[first:]], dtype=np.float32))
                cpp = dict(zip(header[:first], row[:first]))
                assert o.state == int(cpp["state"]), f"{path} step {cpp['step']}"
                assert o.right == float(cpp["right"]) and o.front == float(cpp["front"])
                scans += 1
    assert scans >= 200
