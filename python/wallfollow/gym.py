"""Gymnasium registration of the C++ environment as ``WallFollow-v0`` (needs gymnasium).

    import gymnasium, wallfollow.gym
    wallfollow.gym.register()
    env = gymnasium.make("WallFollow-v0", map_path="maps/largemaze.yaml")
"""

from __future__ import annotations

import gymnasium
import numpy as np
from gymnasium import spaces

from . import _core


class WallFollowEnv(gymnasium.Env):
    """wallfollow._core.Env with Gymnasium spaces: 9 discrete actions; the scan (float32 ranges,
    +inf for no return) or, with observation="state", the 81-state index."""

    metadata = {"render_modes": []}

    def __init__(self, map_path: str = "maps/largemaze.yaml", settings=None, preset: str = "report",
                 observation: str = "ranges"):
        self._env = _core.Env(_core.load_map(map_path), settings or {}, preset, 0, observation)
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
    """Registers WallFollow-v0 (idempotent)."""
    if "WallFollow-v0" not in gymnasium.registry:
        gymnasium.register(id="WallFollow-v0", entry_point="wallfollow.gym:WallFollowEnv")
