"""Running a learned table on a robot: the logic of the ROS nodes, without ROS.

``TableController`` takes LaserScan-like messages and gives the (v, w) command to publish. The
ROS 1 and ROS 2 nodes in ros/ only subscribe, publish at the control period and pass parameters.
It runs a policy (policy.py): the table with the perception bands, sectors and actions it was
trained with, read from ``policy.json`` (or from the one beside ``qtable.npy``).
"""

from __future__ import annotations

import json
import math
import os
import re
from dataclasses import dataclass, replace
from typing import List, Optional, Tuple

import numpy as np

from .encoder import (
    NUM_ACTIONS,
    NUM_STATES,
    PerceptionConfig,
    StateEncoder,
    scan_layout_problem,
    state_name,
    unvisited_states,
)
from .policy import POLICY_FILE, Policy, load_policy, policy_from_table

FALLBACKS = ("nearest", "stop", "table")


def _bounded(name: str, value, lo: float, hi: float, unit: str) -> float:
    """A parameter that is a finite number in [lo, hi] (a NaN speed_scale published NaN commands,
    a NaN safety_half_angle or min_valid_fraction switched their checks off)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name}: expected a number, got {value!r}")
    v = float(value)
    if not (math.isfinite(v) and lo <= v <= hi):
        raise ValueError(f"{name}: expected {lo:g} to {hi:g} {unit}, got {value!r}")
    return v



def _flag(name: str, value) -> bool:
    """A yes/no parameter: true/false (or 0/1, as a launch file's value="1" arrives). bool() took
    any text as true: lockstep:=off from a launch file switched lock-step on."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)) and value in (0, 1):
        return bool(value)
    raise ValueError(f"{name}: expected true or false, got {value!r}")


def _text(name: str, value, empty_ok: bool = False) -> str:
    """A parameter that is text (a name, a path or a topic), not a number or a list."""
    if not isinstance(value, str) or (not empty_ok and not value.strip()):
        kind = "a string" if empty_ok else "a non-empty string"
        raise ValueError(f"{name}: expected {kind}, got {value!r}")
    return value


# A legal ROS graph name, as rosgraph.names.is_legal_name (without importing ROS).
_ROS_NAME = re.compile(r"[~/A-Za-z][\w/]*")


def topic_name(name: str, value) -> str:
    """A topic parameter: a legal ROS name, not a number, a list, empty or with a space (rospy
    raised on it once the node had started: a traceback, the node dead)."""
    if not isinstance(value, str) or not _ROS_NAME.fullmatch(value) or "//" in value:
        raise ValueError(f"{name}: expected a topic name (a letter, / or ~ first, then letters, "
                         f"digits, _ and /), got {value!r}")
    return value


SIM_AXES = ("x", "y", "theta")


@dataclass
class SimParams:
    """The ROS 1 simulator node's parameters (wallfollow_sim, docs/ros.md), each checked where it
    is read: a wrong type, NaN, a negative time or an output that cannot be written is one line
    naming the parameter before the simulation starts, not a traceback (or a run that never ends,
    max_sim_time NaN) after it."""

    map: str = ""  # [~map] wallfollow or ROS map_server YAML
    preset: str = "report"  # [~preset]
    settings: str = ""  # [~settings] "key=value key=value ..." as wallfollow-train's --set
    robot: str = ""  # [~robot] a robot profile over the preset, "" for none
    task: Optional[str] = None  # [~task] a task of the map; None: its first
    model_name: str = "triton_lidar"  # [~model_name]
    real_time_factor: float = 1.0  # [~real_time_factor] sim time per wall second; 0: unpaced
    lockstep: bool = False  # [~lockstep] wait after each scan for a command
    lockstep_timeout: float = 1.0  # [~lockstep_timeout] s, the longest wait for a command
    wait_for_nodes: float = 0.0  # [~wait_for_nodes] s to wait for subscribers (10 with lockstep)
    max_sim_time: float = 0.0  # [~max_sim_time] s of sim time; 0: no limit
    quit_when_done: bool = False  # [~quit_when_done] at the goal, a collision or max_sim_time
    result_file: str = ""  # [~result_file] JSON of the run, "" for none
    odom_frame: str = "odom"  # [~odom_frame]
    base_frame: str = "base_link"  # [~base_frame]
    scan_frame: str = "base_scan"  # [~scan_frame]
    pose2d_linear: str = "y"  # [~pose2d_linear] the Pose2D axis carrying the forward speed
    pose2d_angular: str = "theta"  # [~pose2d_angular] the Pose2D axis carrying the turn rate
    scan_topic: str = "/scan"  # [~scan_topic]
    odom_topic: str = "/odom"  # [~odom_topic]
    cmd_vel_topic: str = "/cmd_vel"  # [~cmd_vel_topic]
    pose2d_topic: str = "/triton_lidar/vel_cmd"  # [~pose2d_topic]


def read_sim_params(get) -> SimParams:
    """SimParams from get(name, default) (rospy.get_param, names with "~"); ValueError names the
    parameter. ~map is required; ~result_file's folder must exist and be writable."""
    d = SimParams()
    if get("~map", None) is None:
        raise ValueError("~map: expected the map's YAML file (the parameter is not set)")
    values = {}
    for name in ("map", "preset", "model_name", "odom_frame", "base_frame", "scan_frame"):
        values[name] = _text("~" + name, get("~" + name, getattr(d, name)))
    for name in ("scan_topic", "odom_topic", "cmd_vel_topic", "pose2d_topic"):
        values[name] = topic_name("~" + name, get("~" + name, getattr(d, name)))
    for name in ("settings", "robot", "result_file"):
        values[name] = _text("~" + name, get("~" + name, getattr(d, name)), empty_ok=True)
    task = get("~task", None)
    values["task"] = None if task is None else _text("~task", task)
    for name in ("lockstep", "quit_when_done"):
        values[name] = _flag("~" + name, get("~" + name, getattr(d, name)))
    # Bounded so that every wait is one time.sleep or Condition.wait can take.
    values["real_time_factor"] = _bounded("~real_time_factor", get("~real_time_factor", 1.0), 0.0,
                                          1e6, "(0: unpaced)")
    values["lockstep_timeout"] = _bounded("~lockstep_timeout", get("~lockstep_timeout", 1.0),
                                          1e-3, 3600.0, "s")
    values["wait_for_nodes"] = _bounded(
        "~wait_for_nodes", get("~wait_for_nodes", 10.0 if values["lockstep"] else 0.0), 0.0,
        3600.0, "s")
    values["max_sim_time"] = _bounded("~max_sim_time", get("~max_sim_time", 0.0), 0.0, 1e9,
                                      "s (0: no limit)")
    for name in ("pose2d_linear", "pose2d_angular"):
        axis = get("~" + name, getattr(d, name))
        if axis not in SIM_AXES:
            raise ValueError(f"~{name}: expected one of x, y, theta, got {axis!r}")
        values[name] = axis
    path = values["result_file"]
    if path:
        folder = os.path.dirname(os.path.abspath(path))
        if os.path.isdir(path):
            raise ValueError(f"~result_file: expected a file's path, but {path} is a folder")
        if not os.path.isdir(folder) or not os.access(folder, os.W_OK | os.X_OK):
            raise ValueError(f"~result_file: {path}: expected a file in a folder that exists and "
                             "may be written")
    return SimParams(**values)

@dataclass
class ControllerParams:
    """The node parameters (ROS parameter names in brackets)."""

    qtable: str = "qtable.npy"  # [~qtable] path of policy.json, or of qtable.npy / qtable.csv
    speed_scale: float = 1.0  # [~speed_scale] multiplies v and w (e.g. 0.5 for a first run)
    safety_stop: Optional[float] = None  # [~safety_stop] m; a front return nearer than this stops
    # the robot; None: the policy's env.collision_distance (what training counts as a collision)
    safety_half_angle: float = 30.0  # [~safety_half_angle] degrees either side of straight ahead
    fallback: str = "nearest"  # [~fallback] for never-visited states: nearest, stop or table
    control_period: Optional[float] = None  # [~control_period] s between published commands;
    # None: the policy's world.control_period
    min_valid_fraction: float = 0.5  # [~min_valid_fraction] of each sector's beams that must read
    # a return (>= range_min) or +inf (nothing in range); fewer (NaN, 0, below range_min) stop the robot
    scan_timeout: float = 0.0  # [~scan_timeout] s without a scan before stopping; 0: from the scan rate


def _unvisited_from_summary(qtable_path: str) -> Optional[List[int]]:
    """The trainer's list of never-visited states (summary.json beside the table), if there is one.

    A table trained with ``fallback: nearest`` has those rows filled with a neighbour's values, so
    its zero rows do not tell which states were never visited.
    """
    path = os.path.join(os.path.dirname(os.path.abspath(qtable_path)), "summary.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        names = json.load(f).get("unvisited_states")
    if names is None:
        return None
    by_name = {state_name(s): s for s in range(NUM_STATES)}
    try:
        return sorted(by_name[n] for n in names)
    except KeyError as e:
        raise ValueError(f"{path}: unvisited_states: unknown state {e.args[0]!r}") from None


def untrusted_reason(msg, encoder: StateEncoder, min_valid_fraction: float) -> Optional[str]:
    """Why a scan cannot be trusted to drive by, or None.

    A reading is trustworthy when it is a return at or beyond range_min or +inf (nothing within
    range, REP 117); NaN, zero and readings below range_min are not. A scan with no beams, or whose
    front, front-right or right sector has fewer trustworthy readings than ``min_valid_fraction`` of
    its beams (all NaN, all zero, a blinded sensor...), is not trusted.
    """
    ranges = np.asarray(msg.ranges, dtype=np.float32)
    if ranges.size == 0:
        return "no beams"
    trusted = (ranges >= encoder.range_min) | (ranges == np.inf)
    if not np.any(trusted):
        return "no valid reading (all NaN or below range_min)"
    for name in ("front", "front_right", "right"):
        beams = getattr(encoder, name)
        if not beams:
            return f"no beam in the {name} sector"
        ok = sum(1 for i in beams if i >= 0 and trusted[i])
        if ok < min_valid_fraction * len(beams):
            return f"{ok} of {len(beams)} {name} beams valid"
    return None


class ScanWatchdog:
    """Whether the latest scan is fresh enough to drive by.

    The timeout is ``scan_timeout`` when set, else 2.5 scan periods (the message's scan_time when
    the driver fills it, else the interval between the last two scans), and never less than two
    control periods: a 2 Hz LiDAR is not stale at 0.3 s. Before the period is known, 1 s.
    """

    def __init__(self, control_period: float, scan_timeout: float = 0.0, same_clock: bool = False) -> None:
        """`same_clock`: the scans' header stamps are of the node's clock whatever their distance
        (sim time, where the node's /clock may lag behind its scans by many steps at a high
        real-time factor)."""
        self.control_period = control_period
        self.scan_timeout = scan_timeout
        self.same_clock = same_clock
        self.stamp: Optional[float] = None
        self.period: Optional[float] = None

    def on_scan(self, now: float, msg=None) -> float:
        """Notes a scan that arrived at `now` (the node's clock); returns the time it is dated.

        A header stamp within a second of `now` is of the same clock (sim time, or a driver on this
        machine) and dates the scan when later than `now`: a node whose /clock lags behind its scans
        does not see them as older than they are. Farther stamps (another machine's clock) are not
        used, unless the watchdog was made with `same_clock`.
        """
        header = getattr(msg, "header", None)
        stamp = header.stamp.to_sec() if header is not None and hasattr(header.stamp, "to_sec") else 0.0
        if stamp > 0 and (self.same_clock or abs(stamp - now) < 1.0):
            now = max(now, stamp)
        scan_time = float(getattr(msg, "scan_time", 0.0) or 0.0)
        if scan_time > 0:
            self.period = scan_time
        elif self.stamp is not None and now > self.stamp:
            self.period = now - self.stamp
        self.stamp = now
        return now

    def timeout(self) -> float:
        if self.scan_timeout > 0:
            return self.scan_timeout
        if self.period is None:
            return max(1.0, 2 * self.control_period)
        return max(2.5 * self.period, 2 * self.control_period)

    def fresh(self, now: float) -> bool:
        return self.stamp is not None and now - self.stamp < self.timeout()


def _bin_distance(a: int, b: int) -> int:
    d = 0
    for _ in range(4):
        d += abs(a % 3 - b % 3)
        a //= 3
        b //= 3
    return d


class TableController:
    """Scan in, command out: the greedy policy of a wallfollow Q-table."""

    def __init__(self, params: ControllerParams, q: Optional[np.ndarray] = None,
                 perception: Optional[PerceptionConfig] = None,
                 policy: Optional[Policy] = None) -> None:
        """The policy comes from ``policy``, else from the table ``q`` (with ``perception``, else
        the report's settings), else from the file ``params.qtable``. A ``perception`` that
        contradicts the policy's own is refused (ValueError)."""
        if not isinstance(params.fallback, str) or params.fallback not in FALLBACKS:
            raise ValueError(f"fallback: expected one of {', '.join(FALLBACKS)}, got {params.fallback!r}")
        params = replace(
            params,
            speed_scale=_bounded("speed_scale", params.speed_scale, 0, 10, "(a factor on v and w)"),
            safety_half_angle=_bounded("safety_half_angle", params.safety_half_angle, 0, 180, "degrees"),
            min_valid_fraction=_bounded("min_valid_fraction", params.min_valid_fraction, 0, 1, "(a fraction)"),
            scan_timeout=_bounded("scan_timeout", params.scan_timeout, 0, 3600, "s (0: from the scan rate)"))
        if params.safety_stop is not None:
            params = replace(params, safety_stop=_bounded("safety_stop", params.safety_stop, 0, 100, "m"))
        if params.control_period is not None:
            params = replace(params, control_period=_bounded("control_period", params.control_period, 1e-4, 10, "s"))
        self.params = params
        self.settings_warning: Optional[str] = None
        if policy is None and q is not None:
            settings = None
            if perception is not None:
                settings = {f"perception.{k}": v for k, v in vars(perception).items()}
            policy = policy_from_table(q, settings)
        elif policy is None:
            # A ROS parameter may be any YAML value (qtable: 3): a path or a refusal, never a traceback.
            if not isinstance(params.qtable, str) or not params.qtable.strip():
                raise ValueError(f"qtable: expected the path of policy.json, qtable.npy or qtable.csv, "
                                 f"got {params.qtable!r}")
            policy = load_policy(params.qtable, warn=False)
            if not policy.from_file:
                self.settings_warning = (
                    f"{params.qtable} carries no settings (no {POLICY_FILE} beside it): assuming "
                    "the report preset with robot triton (bands 0.5/1.0 m, actions 0.2-0.8 m/s)")
        if perception is not None and (q is None or policy.from_file) and perception != policy.perception:
            raise ValueError(f"perception: {perception} contradicts the settings the table was trained "
                             f"with ({policy.source or 'the policy'}: {policy.perception})")
        self.policy = policy
        # Unset parameters come from the policy: its collision distance stops the robot (0.3 m on
        # the Triton, 0.12 m on a TurtleBot3 Burger), its control period paces the commands.
        self.params = params = replace(
            params,
            safety_stop=policy.collision_distance if params.safety_stop is None else float(params.safety_stop),
            control_period=policy.control_period if params.control_period is None else float(params.control_period))
        if not params.safety_stop >= 0:
            raise ValueError(f"safety_stop: expected a non-negative distance in meters, got {params.safety_stop!r}")
        if not params.control_period > 0:
            raise ValueError(f"control_period: expected a positive time in seconds, got {params.control_period!r}")
        self.q = policy.q
        if self.q.shape != (NUM_STATES, NUM_ACTIONS):
            raise ValueError(f"expected a (81, 9) table, found {self.q.shape}")
        self.perception = policy.perception
        lidar = policy.lidar()
        # Scans are read at the training LiDAR's beam directions: a scan with a beam in each (float32
        # angles, -pi..pi, clockwise, 720 beams) gives the trainer's readings bit for bit.
        self.trained_layout: Tuple[int, float, float] = (int(lidar.get("num_beams", 360)),
                                                         float(lidar.get("angle_min", 0.0)),
                                                         float(lidar.get("angle_increment", math.pi / 180.0)))
        self.trained_range_max = float(lidar.get("range_max", math.inf))
        self._layout_problem: Optional[str] = None
        listed = _unvisited_from_summary(policy.source or params.qtable) if q is None else None
        self.unvisited = unvisited_states(self.q) if listed is None else listed
        self.stop_reason: Optional[str] = None
        self._encoder: Optional[StateEncoder] = None
        self._layout = None
        self.last_state: Optional[int] = None
        visited = [s for s in range(NUM_STATES) if s not in self.unvisited]
        self._nearest = {}
        for s in self.unvisited:
            best = min(visited, key=lambda t: (_bin_distance(s, t), t)) if visited else None
            self._nearest[s] = best

    def startup_warning(self) -> Optional[str]:
        """The warning to log at start-up: a table without its settings, rows it never learned."""
        parts = [self.settings_warning] if self.settings_warning else []
        if self.unvisited:
            names = ", ".join(state_name(s) for s in self.unvisited)
            parts.append(f"{len(self.unvisited)} of 81 states were never visited in training "
                         f"(fallback: {self.params.fallback}): {names}")
        return "; ".join(parts) or None

    def _encoder_for(self, msg) -> Optional[StateEncoder]:
        # Readings beyond the scan's range_max, or the trained LiDAR's, are no return: the trained
        # LiDAR saw nothing there either.
        range_max = min(float(getattr(msg, "range_max", math.inf)), self.trained_range_max)
        layout = (len(msg.ranges), float(msg.angle_min), float(msg.angle_increment), float(msg.range_min),
                  range_max)
        if layout != self._layout:
            # A layout the encoder cannot read (angle_increment 0 or NaN, 10^6 beams, range_min NaN)
            # stops the robot with the reason, as one that does not cover the sectors does.
            try:
                self._encoder = StateEncoder(*layout[:4], config=self.perception, trained_layout=self.trained_layout,
                                             range_max=range_max)
                self._layout_problem = scan_layout_problem(*layout, self.perception, self.trained_layout)
            except (ValueError, ZeroDivisionError, OverflowError) as e:
                self._encoder, self._layout_problem = None, str(e)
            self._layout = layout
        return self._encoder

    def _front_blocked(self, msg, encoder: StateEncoder) -> bool:
        ranges = np.asarray(msg.ranges, dtype=np.float64)
        angles = msg.angle_min + np.arange(len(ranges)) * msg.angle_increment
        ahead = np.abs(np.remainder(angles + math.pi, 2 * math.pi) - math.pi) <= math.radians(
            self.params.safety_half_angle)
        valid = np.isfinite(ranges) & (ranges >= msg.range_min) & (ranges <= encoder.range_max)
        # -inf: a return too close to measure (REP 117).
        near = (valid & (ranges < self.params.safety_stop)) | (ranges == -np.inf)
        return bool(np.any(ahead & near))

    def command(self, msg) -> Tuple[float, float]:
        """(v m/s, w rad/s) for one LaserScan-like message; (0, 0) for a scan that cannot be trusted
        (``stop_reason`` then says why) or with something close ahead."""
        if len(msg.ranges) == 0:  # no layout to build an encoder for
            self.stop_reason, self.last_state = "no beams", None
            return 0.0, 0.0
        encoder = self._encoder_for(msg)
        if self._layout_problem is not None:
            self.stop_reason, self.last_state = "the scan's layout: " + self._layout_problem, None
            return 0.0, 0.0
        self.stop_reason = untrusted_reason(msg, encoder, self.params.min_valid_fraction)
        if self.stop_reason is not None:
            self.last_state = None
            return 0.0, 0.0
        state = encoder.state(msg.ranges)
        self.last_state = state
        if self._front_blocked(msg, encoder):
            self.stop_reason = "obstacle ahead"
            return 0.0, 0.0
        row = state
        if state in self._nearest:
            if self.params.fallback == "stop":
                return 0.0, 0.0
            if self.params.fallback == "nearest" and self._nearest[state] is not None:
                row = self._nearest[state]
        v, w = self.policy.command(int(np.argmax(self.q[row])))
        return v * self.params.speed_scale, w * self.params.speed_scale
