"""The ROS nodes' logic with fake LaserScan messages (ROS is not needed)."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from wallfollow import StateEncoder, state_name
from wallfollow.robot import ControllerParams, TableController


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
