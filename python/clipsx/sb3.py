"""A stable-baselines3 ``VecEnv`` over :class:`clipsx.gym.GoalSelectionVecEnv`: N engines
stepped in parallel in Rust, usable by SB3 and sb3-contrib's MaskablePPO::

    from sb3_contrib import MaskablePPO
    from clipsx.sb3 import ClipsxVecEnv
    venv = ClipsxVecEnv("domains/blocksworld.clp", num_envs=8, seed=0)
    MaskablePPO("MlpPolicy", venv).learn(10_000)

Importing this module needs stable-baselines3; the rest of clipsx does not.
"""

import numpy as np

try:
    from stable_baselines3.common.vec_env import VecEnv
except ImportError as e:  # pragma: no cover - depends on the installation
    raise ImportError(
        "clipsx.sb3 needs stable-baselines3 (pip install sb3-contrib); "
        "clipsx.gym.GoalSelectionVecEnv works without it"
    ) from e

from .gym import GoalSelectionVecEnv


class ClipsxVecEnv(VecEnv):
    """SB3's VecEnv protocol over N clipsx engines. ``env_method("action_masks")`` (what
    sb3-contrib calls) answers from the masks of the last step, without a round trip."""

    def __init__(self, domain=None, num_envs=1, seed=None, **options):
        self.venv = GoalSelectionVecEnv(domain, num_envs, seed, **options)
        self._actions = None
        super().__init__(self.venv.num_envs, self.venv.observation_space, self.venv.action_space)

    def reset(self):
        seed = self._seeds[0] if getattr(self, "_seeds", None) and self._seeds[0] is not None else None
        obs, infos = self.venv.reset(seed)
        self.reset_infos = infos
        if hasattr(self, "_reset_seeds"):
            self._reset_seeds()
        return obs

    def step_async(self, actions):
        self._actions = actions

    def step_wait(self):
        obs, rewards, terminated, truncated, infos = self.venv.step(self._actions)
        for k, info in enumerate(infos):
            if "terminal_observation" in info:
                info["TimeLimit.truncated"] = bool(truncated[k] and not terminated[k])
        return obs, rewards, terminated | truncated, infos

    def action_masks(self):
        return self.venv.action_masks()

    def close(self):
        self.venv.close()

    def _indices(self, indices):
        if indices is None:
            return list(range(self.num_envs))
        if isinstance(indices, int):
            return [indices]
        return list(indices)

    def get_attr(self, attr_name, indices=None):
        value = getattr(self.venv, attr_name)
        return [value for _ in self._indices(indices)]

    def set_attr(self, attr_name, value, indices=None):
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        idx = self._indices(indices)
        if method_name == "action_masks":
            masks = self.venv.action_masks()
            return [masks[i] for i in idx]
        result = getattr(self.venv, method_name)(*method_args, **method_kwargs)
        return [result for _ in idx]

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False for _ in self._indices(indices)]

    def get_images(self):
        return [None for _ in range(self.num_envs)]
