"""Running a learned table on a robot: the logic of the ROS nodes, without ROS.

``TableController`` takes LaserScan-like messages and gives the (v, w) command to publish. The
ROS 1 and ROS 2 nodes in ros/ only subscribe, publish at the control period and pass parameters.
It runs a policy (policy.py): the table with the perception bands, sectors and actions it was
trained with, read from ``policy.json`` (or from the one beside ``qtable.npy``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import List, Optional, Tuple

import numpy as np

from .encoder import (
    NUM_ACTIONS,
    NUM_STATES,
    PerceptionConfig,
    StateEncoder,
    state_name,
    unvisited_states,
)
from .policy import POLICY_FILE, Policy, load_policy, policy_from_table

FALLBACKS = ("nearest", "stop", "table")


@dataclass
class ControllerParams:
    """The node parameters (ROS parameter names in brackets)."""

    qtable: str = "qtable.npy"  # [~qtable] path of policy.json, or of qtable.npy / qtable.csv
    speed_scale: float = 1.0  # [~speed_scale] multiplies v and w (e.g. 0.5 for a first run)
    safety_stop: float = 0.25  # [~safety_stop] m; a front return nearer than this stops the robot
    safety_half_angle: float = 30.0  # [~safety_half_angle] degrees either side of straight ahead
    fallback: str = "nearest"  # [~fallback] for never-visited states: nearest, stop or table
    control_period: float = 0.1  # [~control_period] s between published commands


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
        if params.fallback not in FALLBACKS:
            raise ValueError(f"fallback: expected one of {', '.join(FALLBACKS)}, got {params.fallback!r}")
        self.params = params
        self.settings_warning: Optional[str] = None
        if policy is None and q is not None:
            settings = None
            if perception is not None:
                settings = {f"perception.{k}": v for k, v in vars(perception).items()}
            policy = policy_from_table(q, settings)
        elif policy is None:
            policy = load_policy(params.qtable, warn=False)
            if not policy.from_file:
                self.settings_warning = (
                    f"{params.qtable} carries no settings (no {POLICY_FILE} beside it): assuming "
                    "the report preset with robot triton (bands 0.5/1.0 m, actions 0.2-0.8 m/s)")
        if perception is not None and (q is None or policy.from_file) and perception != policy.perception:
            raise ValueError(f"perception: {perception} contradicts the settings the table was trained "
                             f"with ({policy.source or 'the policy'}: {policy.perception})")
        self.policy = policy
        self.q = policy.q
        if self.q.shape != (NUM_STATES, NUM_ACTIONS):
            raise ValueError(f"expected a (81, 9) table, found {self.q.shape}")
        self.perception = policy.perception
        self.unvisited = unvisited_states(self.q)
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

    def _encoder_for(self, msg) -> StateEncoder:
        layout = (len(msg.ranges), float(msg.angle_min), float(msg.angle_increment), float(msg.range_min))
        if layout != self._layout:
            self._encoder = StateEncoder(*layout, config=self.perception)
            self._layout = layout
        return self._encoder

    def _front_blocked(self, msg) -> bool:
        ranges = np.asarray(msg.ranges, dtype=np.float64)
        angles = msg.angle_min + np.arange(len(ranges)) * msg.angle_increment
        ahead = np.abs(np.remainder(angles + math.pi, 2 * math.pi) - math.pi) <= math.radians(
            self.params.safety_half_angle)
        valid = np.isfinite(ranges) & (ranges >= msg.range_min)
        return bool(np.any(ahead & valid & (ranges < self.params.safety_stop)))

    def command(self, msg) -> Tuple[float, float]:
        """(v m/s, w rad/s) for one LaserScan-like message."""
        state = self._encoder_for(msg).state(msg.ranges)
        self.last_state = state
        if self._front_blocked(msg):
            return 0.0, 0.0
        row = state
        if state in self._nearest:
            if self.params.fallback == "stop":
                return 0.0, 0.0
            if self.params.fallback == "nearest" and self._nearest[state] is not None:
                row = self._nearest[state]
        v, w = self.policy.command(int(np.argmax(self.q[row])))
        return v * self.params.speed_scale, w * self.params.speed_scale
