"""gymnasium environments over a clipsx goal-reasoning domain that declares RL spaces.

:class:`GoalSelectionEnv` is one engine: ``reset`` plays the domain's rules up to its first
``(rl-select-goal)`` decision, ``step(action)`` answers it and plays on to the next one (or
the episode's end), through the same driver as ``clipsx run --selector rl`` and
``clipsx train``. ``action_masks()`` is the legal actions, as sb3-contrib's MaskablePPO
asks. :class:`GoalSelectionVecEnv` steps N engines in parallel in Rust (GIL released); the
stable-baselines3 adapter is :class:`clipsx.sb3.ClipsxVecEnv`.

Both are built from plain data (domain paths or rules text, seed, globals), so a factory
such as :func:`env_factory` or :func:`make_env` builds the engine inside the worker that
uses it; an engine itself is never pickled.
"""

import functools
import os

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import _native

ENV_ID = "clipsx/GoalSelection-v0"


def _files(domain):
    if domain is None:
        return []
    if isinstance(domain, (str, os.PathLike)):
        return [os.fspath(domain)]
    return [os.fspath(d) for d in domain]


def _seed32(seed):
    if seed is None:
        return None
    seed = int(seed)
    if seed < 0:
        raise ValueError(f"a seed is a non-negative int, not {seed}")
    return seed % 2**32


class _SpacesMixin:
    def _take_spaces(self, sp):
        self.features = list(sp["features"])
        self.actions = list(sp["actions"])
        self.schema_hash = sp["schema_hash"]
        self.spaces_description = sp["description"]
        self.observation_space = spaces.Box(0.0, 1.0, (len(self.features),), np.float32)
        self.action_space = spaces.Discrete(len(self.actions))


class GoalSelectionEnv(_SpacesMixin, gym.Env):
    """One domain as a gymnasium environment.

    ``domain``: a ``.clp`` path (or a list of them, loaded in order); ``source``: rules text
    loaded after them. ``seed``: the first reset's engine seed when ``reset`` gets none
    (``reset(seed=N)`` plays the episode ``clipsx run DOMAIN --seed N`` plays).
    ``globals``: defglobals set after every reset, e.g. ``{"BW-TIME-BUDGET": 8.0}``.
    ``illegal_action``: what a step with an action the mask forbids does: ``"stay"`` (the
    default, so that unmasked agents and ``check_env`` work) returns the same observation,
    ``illegal_reward`` and ``info["illegal_action"] = True`` without advancing the engine;
    ``"raise"`` raises ValueError.
    """

    metadata = {"render_modes": ["ansi"]}

    def __init__(self, domain=None, seed=None, *, source=None, globals=None,
                 illegal_action="stay", illegal_reward=0.0, render_mode=None):
        if illegal_action not in ("stay", "raise"):
            raise ValueError(f"illegal_action is 'stay' or 'raise', not {illegal_action!r}")
        if render_mode not in (None, "ansi"):
            raise ValueError(f"render_mode is None or 'ansi', not {render_mode!r}")
        self._native = _native.Stepper(_files(domain), source, dict(globals or {}))
        self._take_spaces(self._native.spaces())
        self._first_seed = _seed32(seed)
        self._started = False
        self.illegal_action = illegal_action
        self.illegal_reward = float(illegal_reward)
        self.render_mode = render_mode
        self._obs = np.zeros(len(self.features), np.float32)
        self._mask = np.zeros(len(self.actions), bool)
        self._done = True

    def _take(self, result):
        obs, mask, reward, terminated, truncated, info = result
        self._obs = np.frombuffer(obs, np.float32).copy()
        self._mask = np.frombuffer(mask, np.uint8).astype(bool)
        self._done = terminated or truncated
        info["action_mask"] = self._mask.copy()
        return self._obs.copy(), float(reward), bool(terminated), bool(truncated), info

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        engine_seed = _seed32(seed)
        if engine_seed is None and not self._started:
            engine_seed = self._first_seed
            if engine_seed is None:
                engine_seed = int(self.np_random.integers(2**32))
        self._started = True
        obs, _, _, _, info = self._take(self._native.reset(engine_seed))
        return obs, info

    def step(self, action):
        if self._done:
            raise RuntimeError("the episode is over: call reset() before step()")
        a = int(action)
        if not (0 <= a < len(self.actions)) or not self._mask[a]:
            if self.illegal_action == "raise":
                raise ValueError(f"action {a} is not legal now (see action_masks())")
            info = {"illegal_action": True, "action_mask": self._mask.copy()}
            return self._obs.copy(), self.illegal_reward, False, False, info
        return self._take(self._native.step(a))

    def action_masks(self):
        """The legal actions of the current decision (bool, shape (n_actions,))."""
        return self._mask.copy()

    def render(self):
        if self.render_mode != "ansi":
            return None
        legal = [self.actions[i] for i in np.flatnonzero(self._mask)]
        return "legal actions: " + (" ".join(legal) if legal else "(none)")

    def close(self):
        self._native = None


class GoalSelectionVecEnv(_SpacesMixin):
    """N engines of one domain stepped together in Rust, with the GIL released.

    ``reset(seed)`` plays seed ``seed + k`` in engine k; ``step(actions)`` returns
    ``(obs, rewards, terminated, truncated, infos)`` with arrays of length N; an engine
    whose episode ended is reset at once (its next seed) and its ``infos[k]`` holds
    ``terminal_observation``, ``TimeLimit.truncated`` and ``episode`` (``r``: score,
    ``l``: decisions), as stable-baselines3 expects. Actions must be legal
    (:meth:`action_masks`).
    """

    render_mode = None
    metadata = {"render_modes": []}

    def __init__(self, domain=None, num_envs=1, seed=None, *, source=None, globals=None):
        self.num_envs = int(num_envs)
        self._native = _native.Batch(self.num_envs, _files(domain), source, dict(globals or {}))
        self._take_spaces(self._native.spaces())
        self._first_seed = _seed32(seed)
        self._started = False
        self._masks = np.zeros((self.num_envs, len(self.actions)), bool)

    def _arrays(self, obs, masks):
        obs = np.frombuffer(obs, np.float32).reshape(self.num_envs, len(self.features)).copy()
        self._masks = np.frombuffer(masks, np.uint8).reshape(self.num_envs, len(self.actions)).astype(bool)
        return obs

    def reset(self, seed=None):
        engine_seed = _seed32(seed)
        if engine_seed is None and not self._started:
            engine_seed = self._first_seed
            if engine_seed is None:
                engine_seed = int(np.random.default_rng().integers(2**32))
        self._started = True
        obs, masks, seeds = self._native.reset(engine_seed)
        return self._arrays(obs, masks), [{"seed": s} for s in seeds]

    def step(self, actions):
        acts = [int(a) for a in np.asarray(actions).reshape(-1)]
        obs, masks, rewards, terminated, truncated, ended = self._native.step(acts)
        obs = self._arrays(obs, masks)
        infos = [{} for _ in range(self.num_envs)]
        terminated = np.array(terminated, bool)
        truncated = np.array(truncated, bool)
        for k, final, score, decisions in ended:
            infos[k]["terminal_observation"] = np.frombuffer(final, np.float32).copy()
            infos[k]["TimeLimit.truncated"] = bool(truncated[k] and not terminated[k])
            infos[k]["episode"] = {"r": score, "l": decisions}
        return obs, np.array(rewards, np.float32), terminated, truncated, infos

    def action_masks(self):
        """The legal actions of each engine's current decision (bool, shape (N, n_actions))."""
        return self._masks.copy()

    def close(self):
        self._native = None


class MaskInObservation(gym.ObservationWrapper):
    """The observation as ``{"observations": obs, "action_mask": mask}`` (float32 0/1 mask),
    for learners that read the mask from the observation, such as Ray RLlib's
    action-masking RLModule."""

    def __init__(self, env):
        super().__init__(env)
        n = env.action_space.n
        self.observation_space = spaces.Dict({
            "observations": env.observation_space,
            "action_mask": spaces.Box(0.0, 1.0, (n,), np.float32),
        })

    def observation(self, observation):
        mask = self.env.unwrapped.action_masks().astype(np.float32)
        return {"observations": observation, "action_mask": mask}


def env_factory(domain=None, seed=None, **options):
    """A picklable zero-argument factory of :class:`GoalSelectionEnv` (for SB3's
    ``SubprocVecEnv``, PufferLib, ...): it builds the engine where it is called."""
    return functools.partial(GoalSelectionEnv, domain, seed, **options)


def make_env(config):
    """A :class:`GoalSelectionEnv` from a plain dict (Ray RLlib's ``env_config``):
    ``{"domain": path or [paths], "source": text, "seed": n, "globals": {...}, ...}``;
    ``"mask_in_observation": True`` wraps it in :class:`MaskInObservation`. A
    ``worker_index``/``vector_index`` (RLlib adds them) offsets the seed."""
    offset = 1000 * int(getattr(config, "worker_index", 0) or 0) + int(getattr(config, "vector_index", 0) or 0)
    config = dict(config)
    seed = config.pop("seed", None)
    if seed is not None:
        seed = int(seed) + offset
    domain = config.pop("domain", None)
    wrap = config.pop("mask_in_observation", False)
    env = GoalSelectionEnv(domain, seed, **config)
    return MaskInObservation(env) if wrap else env


def register_envs():
    """Registers ``clipsx/GoalSelection-v0`` with gymnasium; importing this module does it,
    so ``gym.make("clipsx.gym:clipsx/GoalSelection-v0", domain=...)`` works without an
    import (gymnasium imports the module named before the colon)."""
    if ENV_ID not in gym.registry:
        gym.register(id=ENV_ID, entry_point="clipsx.gym:GoalSelectionEnv")


register_envs()
