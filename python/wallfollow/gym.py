"""The C++ environment as the Gymnasium environment ``WallFollow-v0`` (needs gymnasium).

    import gymnasium, wallfollow      # importing wallfollow registers WallFollow-v0
    env = gymnasium.make("WallFollow-v0")                       # the shipped largemaze, default preset
    env = gymnasium.make("WallFollow-v0", map_path="lab.yaml", robot="turtlebot3_burger")
"""

from __future__ import annotations

from typing import Optional

import gymnasium
import numpy as np
from gymnasium import spaces

from . import _core


class WallFollowEnv(gymnasium.Env):
    """wallfollow._core.Env with Gymnasium spaces: 9 discrete actions; the scan (float32 ranges,
    +inf for no return) or, with observation="state", the 81-state index. ``map_path`` defaults to
    the shipped maps/largemaze.yaml (installed with the package), ``preset`` to the default
    recipe, ``robot`` to the preset's (the Triton)."""

    metadata = {"render_modes": []}

    def __init__(self, map_path: Optional[str] = None, settings=None, preset: str = "default",
                 observation: str = "ranges", robot: str = ""):
        from . import map_path as shipped_map

        path = map_path if map_path is not None else shipped_map("largemaze")
        self._env = _core.Env(_core.load_map(path), settings or {}, preset, 0, observation, robot)
        self.action_space = spaces.Discrete(9)
        if observation == "state":
            self.observation_space = spaces.Discrete(81)
        else:
            self.observation_space = spaces.Box(0.0, np.inf, shape=(self._env.num_beams,),
                                                dtype=np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if seed is None and not hasattr(self, "_seeded"):
            seed = 0
        self._seeded = True
        return self._env.reset(seed)

    def step(self, action):
        return self._env.step(int(action))


def register() -> None:
    """Registers WallFollow-v0 (idempotent; ``import wallfollow`` calls it)."""
    if "WallFollow-v0" not in gymnasium.registry:
        gymnasium.register(id="WallFollow-v0", entry_point="wallfollow.gym:WallFollowEnv")
