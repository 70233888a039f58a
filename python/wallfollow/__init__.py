"""wallfollow for Python: the state encoder, policies and, when built, the C++ simulator.

The encoder turns a LaserScan-like scan into the 81-state index exactly as the C++ trainer's
perception does, for any beam layout; ``load_policy`` reads the trainer's ``policy.json`` (the
table with the settings it was trained with; docs/policy.md), ``load_qtable`` a bare
``qtable.npy`` or ``qtable.csv``; ``greedy_command`` gives the (v, w) of a state. With the
bindings (``pip install .``, docs/python.md) the simulator, ``robot_profile`` and the Gymnasium
environment ``WallFollow-v0`` (registered on import when gymnasium is installed) are here too.
"""

import importlib.util as _importlib_util
import os as _os

from .encoder import (
    ACTIONS_ANGULAR,
    ACTIONS_LINEAR,
    Observation,
    PerceptionConfig,
    StateEncoder,
    action_command,
    greedy_command,
    load_qtable,
    scan_layout_problem,
    state_name,
    unvisited_states,
)
from .policy import Policy, load_policy, parse_policy, policy_from_table

MAPS_DIR = _os.path.join(_os.path.dirname(__file__), "maps")


def map_path(name: str) -> str:
    """The path of a shipped map ("largemaze" or "largemaze.yaml"): installed with the package
    (wallfollow/maps), else in the checkout's maps/ folder."""
    if not isinstance(name, str):  # map_path(3) was an AttributeError
        raise TypeError(f"map_path: a shipped map's name (str), got {type(name).__name__}")
    file = name if name.endswith(".yaml") else name + ".yaml"
    for folder in (MAPS_DIR, _os.path.join(_os.path.dirname(__file__), "..", "..", "maps")):
        path = _os.path.normpath(_os.path.join(folder, file))
        if _os.path.isfile(path):
            return path
    raise FileNotFoundError(f"no shipped map {file!r} (looked in {MAPS_DIR})")


try:  # the C++ simulator, when the bindings are built (they are optional for the encoder)
    from ._core import (Env, InputError, Map, VecEnv, evaluate, load_map, resolve_config,
                        robot_profiles, train)
except ImportError:  # pragma: no cover
    pass


def robot_profile(name: str) -> dict:
    """The settings of a robot profile ("triton", "turtlebot3_burger") as Python values, e.g.
    ``robot_profile("turtlebot3_burger")["lidar.range_max"] == 3.5`` (needs the bindings)."""
    from . import _core
    import json

    profiles = _core.robot_profiles()
    if name not in profiles:
        raise ValueError(f"robot: expected one of {', '.join(profiles)}, got {name!r}")
    return {k: json.loads(v) for k, v in profiles[name]["settings"].items()}


# Gymnasium's registry learns WallFollow-v0 on import (the environment itself loads lazily).
if _importlib_util.find_spec("gymnasium") is not None and _importlib_util.find_spec(
        __name__ + "._core") is not None:
    from .gym import register as _register

    _register()

__all__ = [
    "ACTIONS_ANGULAR",
    "ACTIONS_LINEAR",
    "Observation",
    "PerceptionConfig",
    "StateEncoder",
    "action_command",
    "greedy_command",
    "load_policy",
    "load_qtable",
    "map_path",
    "parse_policy",
    "Policy",
    "policy_from_table",
    "robot_profile",
    "state_name",
    "unvisited_states",
]
