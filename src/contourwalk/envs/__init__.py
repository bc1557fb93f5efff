"""Gymnasium environments of contourwalk (the ``gym`` extra: ``pip install -e '.[gym]'``).

    import gymnasium as gym
    import contourwalk.envs  # registers contourwalk/Paper-v0 and contourwalk/Ground-v0

    env = gym.make("contourwalk/Paper-v0")                          # scenarios/paper.yaml, support: held
    env = gym.make("contourwalk/Ground-v0", scenario="my.yaml")     # any scenario, on the ground (contact)

The environment, its observation, action, reward and episode end: :class:`WalkingEnv`, docs/gym.md.
"""

from __future__ import annotations

try:
    import gymnasium
except ImportError as exc:  # pragma: no cover - the extra is not installed
    raise ImportError("contourwalk.envs needs Gymnasium: pip install -e '.[gym]' (or pip install gymnasium)") from exc

from .walking import ACTION_TYPES, OBSERVATION_NAMES, REWARD_WEIGHTS, WalkingEnv

__all__ = ["ACTION_TYPES", "ENV_IDS", "OBSERVATION_NAMES", "REWARD_WEIGHTS", "WalkingEnv"]

# id -> the scenario and support it starts from (scenario= and support= override them)
ENV_IDS = {"contourwalk/Paper-v0": {"scenario": "paper", "support": "held"},
           "contourwalk/Ground-v0": {"scenario": "ground", "support": "contact"}}

for _id, _kwargs in ENV_IDS.items():
    if _id not in gymnasium.registry:
        gymnasium.register(_id, entry_point="contourwalk.envs.walking:WalkingEnv", kwargs=dict(_kwargs))
