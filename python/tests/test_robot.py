"""The ROS nodes' logic with fake LaserScan messages (ROS is not needed)."""

import json
import math
import os
import subprocess
import sys
from types import SimpleNamespace

import numpy as np
import pytest

from wallfollow import StateEncoder, state_name
from wallfollow.robot import (ControllerParams, ScanWatchdog, TableController, read_sim_params,
                              topic_name)


def scan(ranges, angle_min=0.0, inc=math.pi / 180, range_min=0.2):
    return SimpleNamespace(ranges=list(ranges), angle_min=angle_min, angle_increment=inc,
                           range_min=range_min, range_max=10.0)


def wall_right(d=0.75, n=360, angle_min=0.0, inc=math.pi / 180):
    a = angle_min + np.arange(n) * inc
    s = np.sin(a)
    r = np.full(n, np.inf)
    r[s < -1e-6] = -d / s[s < -1e-6]
    r[r > 10] = np.inf
    return r


def table_for(state, action):
    q = np.zeros((81, 9))
    q[state, action] = 1.0
    return q


def test_follows_the_table_and_scales_speed():
    r = wall_right()
    state = StateEncoder().state(r)
    assert state_name(state) == "Far/Good/Good/aligned"
    c = TableController(ControllerParams(speed_scale=0.5), q=table_for(state, 7))
    assert c.command(scan(r)) == pytest.approx((0.4, 0.0))


def test_safety_stop_when_something_is_close_ahead():
    r = wall_right()
    r[0] = 0.22  # straight ahead, nearer than safety_stop 0.25
    c = TableController(ControllerParams(), q=table_for(StateEncoder().state(wall_right()), 7))
    assert c.command(scan(r)) == (0.0, 0.0)
    r[0] = 0.0  # a zero reading is no return (REP 117), not an obstacle
    assert c.command(scan(r)) != (0.0, 0.0)


# The TurtleBot3 Burger's settings (src/io/robot_profile.cpp) as its policy.json carries them.
TB3 = {"world.robot_radius": 0.105, "env.collision_distance": 0.12, "lidar.range_min": 0.12,
       "lidar.range_max": 3.5, "perception.close_below": 0.2, "perception.far_above": 0.4,
       "perception.fit_max_range": 1.2, "actions.linear": [0.05, 0.13, 0.22]}


def test_the_safety_stop_and_control_period_come_from_the_policy(tmp_path):
    from wallfollow.policy import policy_from_table
    r = wall_right(0.3)  # Good for the Burger's 0.2-0.4 m band
    r[0] = 0.2  # straight ahead, nearer than the Triton's 0.3 m, not the Burger's 0.12 m
    q = np.zeros((81, 9))
    q[:, 7] = 1.0  # full speed ahead everywhere
    tb3 = TableController(ControllerParams(), policy=policy_from_table(q, TB3, "turtlebot3_burger"))
    assert tb3.params.safety_stop == 0.12 and tb3.params.control_period == 0.1
    assert tb3.command(scan(r, range_min=0.12)) == pytest.approx((0.22, 0.0))
    r[0] = 0.11
    assert tb3.command(scan(r, range_min=0.1)) == (0.0, 0.0) and tb3.stop_reason == "obstacle ahead"
    # Explicit parameters override the policy's values.
    told = TableController(ControllerParams(safety_stop=0.25, control_period=0.05),
                           policy=policy_from_table(q, dict(TB3, **{"world.control_period": 0.2})))
    assert told.params.safety_stop == 0.25 and told.params.control_period == 0.05
    r[0] = 0.2
    assert told.command(scan(r, range_min=0.12)) == (0.0, 0.0)
    # The Triton's (a bare table: the report's robot) stops at its collision distance, 0.3 m.
    triton = TableController(ControllerParams(), q=q)
    assert triton.params.safety_stop == 0.3
    assert triton.command(scan(r)) == (0.0, 0.0)
    with pytest.raises(ValueError, match="safety_stop"):
        TableController(ControllerParams(safety_stop=-1.0), q=q)


def test_unvisited_states_use_the_fallback_and_are_warned_about():
    visited = StateEncoder().state(wall_right(0.75))
    q = table_for(visited, 8)
    near_state_scan = wall_right(0.45)  # right sector Close: a state the table never saw
    nearest = TableController(ControllerParams(fallback="nearest"), q=q)
    assert "80 of 81 states" in nearest.startup_warning()
    assert nearest.command(scan(near_state_scan)) == pytest.approx((0.8, math.pi / 4))
    stop = TableController(ControllerParams(fallback="stop"), q=q)
    assert stop.command(scan(near_state_scan)) == (0.0, 0.0)
    as_is = TableController(ControllerParams(fallback="table"), q=q)
    assert as_is.command(scan(near_state_scan)) == pytest.approx((0.2, -math.pi / 4))  # action 0
    with pytest.raises(ValueError):
        TableController(ControllerParams(fallback="guess"), q=q)


def test_a_ros_driver_layout_gives_the_same_command():
    q = table_for(StateEncoder().state(wall_right()), 4)
    c = TableController(ControllerParams(), q=q)
    ours = c.command(scan(wall_right()))
    ros = c.command(scan(wall_right(n=720, angle_min=-math.pi, inc=math.pi / 360),
                         angle_min=-math.pi, inc=math.pi / 360))
    assert ours == ros == pytest.approx((0.5, 0.0))


def test_scans_that_cannot_be_trusted_stop_the_robot():
    q = table_for(StateEncoder().state(wall_right()), 8)  # full speed
    c = TableController(ControllerParams(), q=q)
    assert c.command(scan(wall_right())) == pytest.approx((0.8, math.pi / 4))
    assert c.stop_reason is None
    n = 360
    untrusted = {
        "no beams": [],
        "all zero": np.zeros(n),
        "all NaN": np.full(n, np.nan),
        "all below range_min": np.full(n, 0.1),
        "front blinded": np.where(np.arange(n) < 16, np.nan, wall_right()),
        "right sector zeros": np.where((np.arange(n) >= 255) & (np.arange(n) <= 285), 0.0, wall_right()),
    }
    for name, r in untrusted.items():
        assert c.command(scan(r)) == (0.0, 0.0), name
        assert c.stop_reason is not None, name
    # A few invalid beams (dropout) and no return at all (+inf, open space) are driven by.
    r = wall_right()
    r[::20] = np.nan
    assert c.command(scan(r)) != (0.0, 0.0) and c.stop_reason is None
    assert c.command(scan(np.full(n, np.inf))) != (0.0, 0.0)


def test_a_scan_layout_the_encoder_cannot_read_stops_the_robot_and_it_drives_on_after():
    r = wall_right()
    c = TableController(ControllerParams(fallback="table"), q=table_for(StateEncoder().state(r), 7))
    assert c.command(scan(r)) != (0.0, 0.0)
    hostile = [scan(r, inc=0.0), scan(r, inc=float("nan")), scan(r, angle_min=1e10),
               scan(r, range_min=float("nan")), scan(r, range_min=-1.0), scan(r, inc=1e-7),
               scan([1.0] * 200000, inc=2 * math.pi / 200000), scan(r, angle_min=float("nan"))]
    for msg in hostile:
        assert c.command(msg) == (0.0, 0.0)
        assert c.stop_reason.startswith("the scan's layout: "), c.stop_reason
    assert c.command(scan(r)) != (0.0, 0.0)


def test_parameters_out_of_their_range_are_refused_with_their_name():
    for name, value in [("speed_scale", float("nan")), ("speed_scale", -1.0), ("speed_scale", 1e9),
                        ("speed_scale", "0.5"), ("safety_half_angle", float("nan")),
                        ("safety_half_angle", 400.0), ("min_valid_fraction", float("nan")),
                        ("min_valid_fraction", 2.0), ("scan_timeout", float("inf")), ("scan_timeout", -1.0),
                        ("control_period", 1e-12), ("control_period", float("inf")),
                        ("safety_stop", float("inf")), ("fallback", 5)]:
        with pytest.raises(ValueError, match=name):
            TableController(ControllerParams(**{name: value}), q=table_for(0, 0))


def test_a_qtable_parameter_that_is_not_a_path_is_refused_with_its_name():
    # A ROS parameter may be any YAML value (_qtable:=3): a ValueError the nodes turn into one line
    # and exit 2, never a TypeError traceback.
    for value in (3, None, "", "  ", ["a.npy"], True):
        with pytest.raises(ValueError, match="qtable"):
            TableController(ControllerParams(qtable=value))


def test_the_sim_nodes_parameters_are_checked_with_their_name(tmp_path):
    # wallfollow_sim took float() and bool() of any parameter: lockstep:=off from a launch file
    # (the text "off") switched lock-step on, max_sim_time NaN never ended a run, and a result_file
    # in a missing folder was a traceback after the whole run (sixth hostile pass).
    def get(**given):
        given.setdefault("map", "m.yaml")
        return lambda name, default=None: given.get(name[1:], default)

    p = read_sim_params(get(real_time_factor=0, lockstep=1, result_file=str(tmp_path / "r.json")))
    assert (p.real_time_factor, p.lockstep, p.wait_for_nodes, p.task) == (0.0, True, 10.0, None)
    bad = [("real_time_factor", v) for v in ("abc", float("nan"), -1, True, "1.0", [1], 1e308)]
    bad += [("lockstep_timeout", 0), ("max_sim_time", float("inf")), ("wait_for_nodes", -1)]
    bad += [("lockstep", v) for v in ("off", "no", "false", 2, None)]
    bad += [("quit_when_done", "no"), ("task", 5), ("model_name", ["a"]), ("scan_topic", ""),
            ("map", 3), ("settings", [1, 2]), ("pose2d_linear", 1)]
    # A topic rospy refuses was its traceback once the node had started (seventh pass).
    bad += [("odom_topic", v) for v in ("bad topic", "/a//b", "1scan", 3, ["/scan"])]
    bad += [("result_file", v) for v in (5, str(tmp_path), str(tmp_path / "no" / "r.json"))]
    for name, value in bad:
        with pytest.raises(ValueError, match="^~" + name + ": "):
            read_sim_params(get(**{name: value}))
    with pytest.raises(ValueError, match="^~map: "):
        read_sim_params(lambda name, default=None: default)
    assert read_sim_params(get(scan_topic="~scan", odom_topic="robot_1/odom")).odom_topic == "robot_1/odom"
    # The table node (wallfollow_node) checks its topics with the same rule.
    assert topic_name("~scan_topic", "/scan") == "/scan"
    with pytest.raises(ValueError, match="^~cmd_vel_topic: expected a topic name"):
        topic_name("~cmd_vel_topic", 3)


def test_float32_messages_read_the_sector_bounds():
    # A wall seen only on the beam at -15 degrees (the front sector's first beam) is Close.
    r = np.full(360, np.inf)
    r[345] = 0.3
    msg = scan(r, angle_min=float(np.float32(0.0)), inc=float(np.float32(math.pi / 180)))
    c = TableController(ControllerParams(safety_stop=0.0), q=np.ones((81, 9)))
    c.command(msg)
    assert state_name(c.last_state).startswith("Close/")


def test_the_stale_scan_timeout_follows_the_scan_rate():
    w = ScanWatchdog(control_period=0.1)
    assert not w.fresh(0.0)
    w.on_scan(10.0)
    assert w.fresh(10.5) and not w.fresh(11.1)  # period unknown yet: 1 s
    w.on_scan(10.5)  # a 2 Hz LiDAR
    assert w.fresh(11.5) and not w.fresh(11.8)  # 2.5 periods
    fast = ScanWatchdog(control_period=0.1)
    fast.on_scan(0.0, scan([]))
    fast.on_scan(0.025, scan([]))  # 40 Hz: never less than two control periods
    assert fast.fresh(0.2) and not fast.fresh(0.3)
    told = ScanWatchdog(control_period=0.1)
    told.on_scan(0.0, SimpleNamespace(scan_time=0.4))  # the driver fills scan_time
    assert told.fresh(0.9) and not told.fresh(1.1)
    fixed = ScanWatchdog(control_period=0.1, scan_timeout=0.3)
    fixed.on_scan(0.0)
    assert fixed.fresh(0.29) and not fixed.fresh(0.31)


def test_the_warning_lists_the_trainers_unvisited_states(tmp_path):
    # With fallback nearest the trainer fills unvisited rows: only summary.json says which they are.
    q = np.ones((81, 9))
    q[5] = 0.0
    np.save(tmp_path / "qtable.npy", q)
    alone = TableController(ControllerParams(qtable=str(tmp_path / "qtable.npy")))
    assert alone.unvisited == [5]
    (tmp_path / "summary.json").write_text(
        json.dumps({"unvisited_states": [state_name(3), state_name(70)]}))
    c = TableController(ControllerParams(qtable=str(tmp_path / "qtable.npy")))
    assert c.unvisited == [3, 70]
    w = c.startup_warning()
    assert "2 of 81 states" in w and state_name(3) in w and state_name(70) in w
    assert state_name(5) not in w


def test_a_scan_is_dated_by_its_stamp_when_the_clock_lags():
    stamp = SimpleNamespace(to_sec=lambda: 17.0)
    w = ScanWatchdog(control_period=0.1)
    assert w.on_scan(16.8, SimpleNamespace(header=SimpleNamespace(stamp=stamp), scan_time=0.1)) == 17.0
    assert w.fresh(17.2)
    far = ScanWatchdog(control_period=0.1)  # another machine's clock, minutes off: not used
    assert far.on_scan(200.0, SimpleNamespace(header=SimpleNamespace(stamp=stamp), scan_time=0.1)) == 200.0
    sim = ScanWatchdog(control_period=0.1, same_clock=True)  # sim time: /clock 2 s behind the scans
    assert sim.on_scan(15.0, SimpleNamespace(header=SimpleNamespace(stamp=stamp), scan_time=0.1)) == 17.0


def test_a_serialised_sensor_msgs_laserscan_gives_the_trainers_state():
    # Through genpy's serialisation, as a real driver's message arrives (skipped without ROS 1).
    import io

    msg_mod = pytest.importorskip("sensor_msgs.msg")
    out = msg_mod.LaserScan()
    out.angle_min, out.angle_increment = 0.0, math.pi / 180
    out.angle_max, out.range_min, out.range_max = 359 * math.pi / 180, 0.2, 10.0
    r = wall_right(0.75)
    r[345] = 0.45  # only the front sector's first beam (-15 degrees) sees this
    out.ranges = [float(v) for v in r]
    buf = io.BytesIO()
    out.serialize(buf)
    got = msg_mod.LaserScan()
    got.deserialize(buf.getvalue())
    assert got.angle_increment != math.pi / 180 and got.angle_increment == float(np.float32(math.pi / 180))
    q = np.zeros((81, 9))
    q[:, 4] = 1.0
    c = TableController(ControllerParams(safety_stop=0.0), q=q)
    c.command(got)
    assert c.last_state == StateEncoder().state(np.asarray(r, dtype=np.float32))
    assert state_name(c.last_state).startswith("Close/")


ROS1_SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir,
                            "ros", "wallfollow_ros1", "scripts")


@pytest.mark.parametrize("node", ["wallfollow_node", "wallfollow_sim"])
def test_a_ros1_node_without_rospy_says_in_one_line_what_to_do(node):
    # -S leaves out site-packages and Debian's dist-packages, where rospy lives.
    script = os.path.join(ROS1_SCRIPTS, node)
    if not os.path.exists(script):
        pytest.skip("the ROS 1 scripts are not beside these tests")
    run = subprocess.run([sys.executable, "-S", script], capture_output=True, text=True,
                         timeout=60, check=False)
    assert run.returncode == 1
    lines = run.stderr.splitlines()
    assert len(lines) == 1, run.stderr
    assert lines[0].startswith(f"{node}: no Python module 'rospy': "), lines[0]
    assert lines[0].endswith("(docs/ros.md)"), lines[0]
