"""wallfollow for Python: the state encoder and Q-table helpers (numpy only, no ROS, no C++).

The encoder turns a LaserScan-like scan into the 81-state index exactly as the C++ trainer's
perception does, for any beam layout; ``load_qtable`` reads the trainer's ``qtable.npy`` or
``qtable.csv``; ``greedy_command`` gives the (v, w) of a state.
"""

from .encoder import (
    ACTIONS_ANGULAR,
    ACTIONS_LINEAR,
    Observation,
    PerceptionConfig,
    StateEncoder,
    action_command,
    greedy_command,
    load_qtable,
    state_name,
    unvisited_states,
)

try:  # the C++ simulator, when the bindings are built (they are optional for the encoder)
    from ._core import Env, InputError, Map, VecEnv, evaluate, load_map, train
except ImportError:  # pragma: no cover
    pass

__all__ = [
    "ACTIONS_ANGULAR",
    "ACTIONS_LINEAR",
    "Observation",
    "PerceptionConfig",
    "StateEncoder",
    "action_command",
    "greedy_command",
    "load_qtable",
    "state_name",
    "unvisited_states",
]
