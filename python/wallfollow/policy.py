"""Policy files: a Q-table together with the settings it was trained with (docs/policy.md).

``wallfollow-train`` writes ``policy.json`` beside ``qtable.npy`` and ``qtable.csv``.
``load_policy`` reads it, or a bare table (with ``policy.json`` beside it if there is one, else the
report preset's robot and a warning), and checks that the table fits its settings.
"""

from __future__ import annotations

import json
import math
import os
import warnings
from dataclasses import dataclass, fields
from typing import Dict, Optional, Tuple

import numpy as np

from .encoder import (NUM_ACTIONS, NUM_STATES, PerceptionConfig, _beams_in, _check_layout, _double_holds, _index,
                      load_qtable, read_text, state_name)

POLICY_FORMAT = "wallfollow-policy"
POLICY_VERSION = 1
POLICY_FILE = "policy.json"

# The settings of the report's robot (the Triton), which a bare table is assumed to have been
# trained with: the defaults of the C++ configuration (wallfollow-train --list-keys).
REPORT_SETTINGS: Dict[str, object] = {
    "world.robot_radius": 0.1,
    "world.control_period": 0.1,
    "env.collision_distance": 0.3,
    "lidar.num_beams": 360,
    "lidar.angle_min": 0.0,
    "lidar.angle_increment": math.pi / 180.0,
    "lidar.range_min": 0.2,
    "lidar.range_max": 10.0,
    **{f"perception.{f.name}": f.default for f in fields(PerceptionConfig)},
    "actions.linear": [0.2, 0.5, 0.8],
    "actions.angular": [-math.pi / 4, 0.0, math.pi / 4],
}


def action_name(v: float, w: float) -> str:
    """The trainer's action name, ``v0.2_w-0.785`` (C's ``v%.3g_w%+.3f``)."""
    return "v%.3g_w%+.3f" % (v, w)


@dataclass
class Policy:
    """A table and the settings it was trained with."""

    q: np.ndarray  # (81, 9) float64, [state, action]
    settings: Dict[str, object]  # the policy fields (docs/policy.md), e.g. "perception.close_below"
    robot: str = "triton"  # the matching robot profile, or "custom"
    source: str = ""  # the file it came from
    from_file: bool = True  # False: the settings were assumed (a bare table)

    @property
    def perception(self) -> PerceptionConfig:
        return PerceptionConfig(**{f.name: self.settings[f"perception.{f.name}"]
                                   for f in fields(PerceptionConfig)})

    @property
    def actions_linear(self) -> Tuple[float, float, float]:
        return tuple(float(v) for v in self.settings["actions.linear"])  # type: ignore[return-value]

    @property
    def actions_angular(self) -> Tuple[float, float, float]:
        return tuple(float(w) for w in self.settings["actions.angular"])  # type: ignore[return-value]

    @property
    def target_distance(self) -> float:
        """The wall distance to keep, m: the middle of the Good band (as the C++ evaluation)."""
        p = self.perception
        return (p.close_below + p.far_above) / 2

    @property
    def robot_radius(self) -> float:
        return float(self.settings["world.robot_radius"])

    @property
    def collision_distance(self) -> float:
        return float(self.settings["env.collision_distance"])

    @property
    def control_period(self) -> float:
        return float(self.settings["world.control_period"])

    def lidar(self) -> Dict[str, float]:
        """The LiDAR layout of training: num_beams, angle_min, angle_increment, range_min/max."""
        return {k.split(".", 1)[1]: self.settings[k] for k in self.settings if k.startswith("lidar.")}

    def command(self, action: int) -> Tuple[float, float]:
        """(v m/s, w rad/s) of action 0..8 (index 3 * iv + iw)."""
        action = _index("action", action, NUM_ACTIONS)
        return self.actions_linear[action // 3], self.actions_angular[action % 3]


def _fail(source: str, what: str) -> ValueError:
    return ValueError(f"{source}: {what}")


def _check_settings(settings: object, source: str) -> Dict[str, object]:
    if not isinstance(settings, dict):
        raise _fail(source, "settings: expected an object of configuration fields")
    unknown = [k for k in settings if k not in REPORT_SETTINGS]
    if unknown:
        raise _fail(source, f"settings.{unknown[0]}: not a policy setting (docs/policy.md)")
    for key, default in REPORT_SETTINGS.items():
        if key not in settings:
            raise _fail(source, f"settings.{key}: missing")
        v = settings[key]
        if isinstance(default, list):
            ok = isinstance(v, list) and len(v) == 3 and all(
                isinstance(x, (int, float)) and not isinstance(x, bool) and _double_holds(x) for x in v)
        else:
            ok = isinstance(v, (int, float)) and not isinstance(v, bool) and _double_holds(v)
        if not ok:
            raise _fail(source, f"settings.{key}: expected {'three numbers' if isinstance(default, list) else 'a number'}, found {v!r}")
    # Counts are JSON integers in the C++ loader's range (1e300 beams would pass as "a number";
    # 360.0 is not an integer to the C++ parser).
    for key, hi in _COUNTS.items():
        v = settings[key]
        if type(v) is not int or not 1 <= v <= hi:
            raise _fail(source, f"settings.{key}: expected an integer from 1 to {hi}, found {v!r}")
    _check_simulator_bounds(settings, source)
    # As the C++ configuration: the layout within bounds, a beam in every sector (a sector without
    # one never reads a wall), a range that reaches far_above.
    c = PerceptionConfig(**{f.name: settings[f"perception.{f.name}"] for f in fields(PerceptionConfig)})
    c.fit_min_points = int(c.fit_min_points)
    layout = (int(settings["lidar.num_beams"]), settings["lidar.angle_min"], settings["lidar.angle_increment"])
    try:
        _check_layout(*layout, settings["lidar.range_min"], c)
    except ValueError as e:
        raise _fail(source, f"settings: {e}") from None
    for name in ("front", "front_right", "right", "fit"):
        lo, hi = getattr(c, f"{name}_from"), getattr(c, f"{name}_to")
        if not _beams_in(*layout, lo, hi):
            raise _fail(source, f"settings: lidar.num_beams/angle_min/angle_increment: expected a LiDAR with a beam in "
                                f"every perception sector, but the {name} ({lo:g} to {hi:g} degrees) sector holds none")
    if not settings["lidar.range_max"] >= c.far_above:
        raise _fail(source, f"settings: lidar.range_max: expected at least perception.far_above ({c.far_above:g} m), "
                            f"got {settings['lidar.range_max']!r}")
    return dict(settings)


def _check_simulator_bounds(s: Dict[str, object], source: str) -> None:
    """What the C++ configuration refuses in the policy's fields (the schema's signs and
    src/io/config_validate.cpp, with the other fields at their defaults: world.substeps 1,
    index.clearance_margin 1 m), so that this loader refuses what the C++ one refuses."""
    def fail(key: str, what: str, value: object = None) -> ValueError:
        return _fail(source, f"settings: {key}: expected {what}, got {s[key] if value is None else value!r}")

    def within(key: str, lo: float, hi: float, what: str) -> None:
        if not lo <= s[key] <= hi:  # type: ignore[operator]
            raise fail(key, f"{lo:g} to {hi:g} {what}")

    within("world.robot_radius", 1e-3, 10, "meters")
    within("world.control_period", 1e-4, 0.5, "seconds (one Box2D step, world.substeps 1, of at most 0.5 s)")
    within("env.collision_distance", 0, 1, "meters (at most index.clearance_margin, 1 m)")
    within("lidar.range_max", 1e-3, 1000, "meters")
    for key in ("lidar.angle_increment", "perception.close_below", "perception.far_above",
                "perception.fit_max_range", "perception.aligned_within"):
        if not s[key] > 0:  # type: ignore[operator]
            raise fail(key, "a positive value")
    within("perception.aligned_within", 0, 90, "degrees")
    if not s["lidar.range_min"] < s["lidar.range_max"]:  # type: ignore[operator]
        raise fail("lidar.range_min", "less than lidar.range_max")
    if not s["perception.close_below"] <= s["perception.far_above"]:  # type: ignore[operator]
        raise fail("perception.close_below", "at most perception.far_above")
    if not s["perception.fit_min_points"] <= s["lidar.num_beams"]:  # type: ignore[operator]
        raise fail("perception.fit_min_points", "at most lidar.num_beams")
    for v in s["actions.linear"]:  # type: ignore[union-attr]
        if not 0 <= v <= 10:
            raise fail("actions.linear", "speeds from 0 to 10 m/s", v)
    for w in s["actions.angular"]:  # type: ignore[union-attr]
        if not abs(w) <= 10:
            raise fail("actions.angular", "turn rates within 10 rad/s", w)


# The policy settings that count something, with their upper bounds (as the C++ configuration).
_COUNTS = {"lidar.num_beams": 100000, "perception.fit_min_points": 100000}


def _no_lone_surrogate(text: str) -> str:
    """A JSON string as the C++ reader takes it: an escaped lone surrogate (\\uD800 without its
    pair) is no character, which json turns into one that cannot be written as UTF-8."""
    for c in text:
        if 0xD800 <= ord(c) <= 0xDFFF:
            raise ValueError(f"text without a lone UTF-16 surrogate (\\u{ord(c):04X}), found {text.encode('utf-8', 'backslashreplace').decode()!r}")
    return text


def _unique_keys(pairs):
    """A JSON object's pairs as a dict; a key given twice is refused (json keeps the last)."""
    out = {}
    for key, value in pairs:
        _no_lone_surrogate(key)
        if isinstance(value, str):
            _no_lone_surrogate(value)
        elif isinstance(value, list):
            for v in value:
                if isinstance(v, str):
                    _no_lone_surrogate(v)
        if key in out:
            raise ValueError(f"each key once in an object, but '{key}' is given again")
        out[key] = value
    return out


def parse_policy(text: str, source: str = "policy.json") -> Policy:
    """A Policy from the text of policy.json; raises ValueError naming the field on bad input."""
    try:
        root = json.loads(text, object_pairs_hook=_unique_keys)
    except ValueError as e:  # json.JSONDecodeError, or a key given twice
        raise _fail(source, f"a JSON policy file ({e})") from None
    except RecursionError:
        raise _fail(source, "a JSON policy file (nested too deeply)") from None
    if not isinstance(root, dict) or root.get("format") != POLICY_FORMAT:
        raise _fail(source, f'a wallfollow policy: an object with "format": "{POLICY_FORMAT}"')
    # type(): True == 1 in Python, and the C++ reader wants the integer.
    if type(root.get("version")) is not int or root.get("version") != POLICY_VERSION:
        raise _fail(source, f"version: expected {POLICY_VERSION}, found {root.get('version')!r}")
    for key in ("robot", "settings", "states", "actions", "qtable"):
        if key not in root:
            raise _fail(source, f"a field '{key}'")
    for key in root:
        if key not in ("format", "version", "robot", "settings", "states", "actions", "qtable"):
            raise _fail(source, f"{key}: not a policy field (expected format, version, robot, settings, states, "
                                "actions and qtable)")
    if not isinstance(root["robot"], str):
        raise _fail(source, f"robot: expected a name, found {root['robot']!r}")
    settings = _check_settings(root["settings"], source)
    policy = Policy(np.zeros((NUM_STATES, NUM_ACTIONS)), settings, root["robot"], source)
    states = [state_name(s) for s in range(NUM_STATES)]
    actions = [action_name(*policy.command(a)) for a in range(NUM_ACTIONS)]
    for name, expected, what in (("states", states, "state"), ("actions", actions, "action")):
        given = root[name]
        if not isinstance(given, list) or len(given) != len(expected):
            n = len(given) if isinstance(given, list) else "no list"
            raise _fail(source, f"{name}: expected {len(expected)} {what} names, found {n}")
        for k, (g, e) in enumerate(zip(given, expected)):
            if g != e:
                raise _fail(source, f"{name}[{k}]: expected '{e}' (the {what} order of the settings), found {g!r}")
    table = root["qtable"]
    shape_error = _fail(source, f"qtable: expected {NUM_STATES} rows (one per state) of {NUM_ACTIONS} values (one per action), found ")
    if not isinstance(table, list) or len(table) != NUM_STATES:
        raise ValueError(f"{shape_error}{len(table) if isinstance(table, list) else 'no list'} rows")
    for s, row in enumerate(table):
        if not isinstance(row, list) or len(row) != NUM_ACTIONS:
            raise ValueError(f"{shape_error}row {s} with {len(row) if isinstance(row, list) else 'no list of'} values")
        for a, v in enumerate(row):
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
                raise _fail(source, f"qtable[{s}][{a}]: expected a finite number, found {v!r}")
    policy.q = np.array(table, dtype=np.float64)
    return policy


def load_policy(path: str, warn: bool = True) -> Policy:
    """The policy in ``path``: a policy.json, or a qtable.npy/.csv with policy.json beside it
    (its settings, the given table), or a bare table: the report preset's robot is assumed, with a
    warning (``warn=False`` silences it)."""
    path = os.fspath(path)
    if path.endswith(".json"):
        return parse_policy(read_text(path), path)
    beside = os.path.join(os.path.dirname(path), POLICY_FILE)
    if os.path.isfile(beside):
        policy = parse_policy(read_text(beside), beside)
        # A CSV header must name the actions the policy drives with.
        policy.q = load_qtable(path, policy.actions_linear, policy.actions_angular)
        policy.source = path
        return policy
    q = load_qtable(path)
    if warn:
        warnings.warn(f"{path} carries no settings (no {POLICY_FILE} beside it): assuming the report "
                      "preset with robot triton (bands 0.5/1.0 m, actions 0.2-0.8 m/s); "
                      "use the policy.json that wallfollow-train wrote if it was trained otherwise",
                      stacklevel=2)
    return Policy(q, dict(REPORT_SETTINGS), "triton", path, from_file=False)


def policy_from_table(q: np.ndarray, settings: Optional[Dict[str, object]] = None,
                      robot: str = "custom") -> Policy:
    """A Policy from a table in memory (e.g. ``wallfollow.train(...)["qtable"]``) and settings
    (defaults: the report's robot)."""
    s = dict(REPORT_SETTINGS)
    s.update(settings or {})
    q = np.asarray(q, dtype=np.float64)
    if q.shape != (NUM_STATES, NUM_ACTIONS):
        raise ValueError(f"expected a ({NUM_STATES}, {NUM_ACTIONS}) table, found {q.shape}")
    return Policy(q, _check_settings(s, "settings"), robot if settings else "triton", "", from_file=False)
