"""The vector environment: N engines stepped together, auto-reset, SB3's VecEnv protocol."""

import importlib.util

import numpy as np
import pytest

from clipsx.gym import GoalSelectionEnv, GoalSelectionVecEnv

from conftest import BLOCKSWORLD


def first_legal(masks):
    return [int(np.flatnonzero(m)[0]) for m in masks]


def test_engine_k_plays_what_a_single_env_plays_with_seed_plus_k():
    n = 3
    venv = GoalSelectionVecEnv(BLOCKSWORLD, num_envs=n)
    obs, infos = venv.reset(seed=20)
    assert obs.shape == (n, 36) and obs.dtype == np.float32
    singles = [GoalSelectionEnv(BLOCKSWORLD) for _ in range(n)]
    for k, s in enumerate(singles):
        o, info = s.reset(seed=20 + k)
        # Seed 22's episode ends before its first decision: both replay the next seed.
        assert info["seed"] == infos[k]["seed"] == (20 + k if k < 2 else info["seed"])
        assert (o == obs[k]).all()
        assert (s.action_masks() == venv.action_masks()[k]).all()
    # Step all: each row is what the single env answers, until a single env's episode ends.
    for _ in range(5):
        actions = first_legal(venv.action_masks())
        obs, rewards, term, trunc, infos = venv.step(actions)
        for k, s in enumerate(singles):
            if s._done:
                continue
            o, r, t, tr, _ = s.step(actions[k])
            assert r == rewards[k] and t == term[k] and tr == trunc[k]
            final = infos[k].get("terminal_observation", obs[k])
            assert (o == final).all()


def test_finished_engines_reset_at_once_and_report_the_episode():
    venv = GoalSelectionVecEnv(BLOCKSWORLD, num_envs=3, seed=1)
    venv.reset()
    ended = 0
    scores = []
    for _ in range(10):
        obs, rewards, term, trunc, infos = venv.step(first_legal(venv.action_masks()))
        for k in range(3):
            if term[k] or trunc[k]:
                ended += 1
                info = infos[k]
                assert info["terminal_observation"].shape == (36,)
                assert info["TimeLimit.truncated"] is False
                scores.append(info["episode"]["r"])
                # The row is the new episode's first decision: it has legal actions.
                assert venv.action_masks()[k].any()
            else:
                assert infos[k] == {}
    assert ended >= 3 and all(s >= 0 for s in scores)


def test_illegal_or_missing_actions_are_refused_without_stepping():
    venv = GoalSelectionVecEnv(BLOCKSWORLD, num_envs=2)
    venv.reset(seed=3)
    masks = venv.action_masks()
    bad = [int(np.flatnonzero(masks[0])[0]), int(np.flatnonzero(~masks[1])[0])]
    with pytest.raises(ValueError, match="environment 1"):
        venv.step(bad)
    with pytest.raises(ValueError, match="1 actions for 2"):
        venv.step([0])
    # Nothing moved: the legal actions still work.
    venv.step(first_legal(masks))
    with pytest.raises(ValueError):
        GoalSelectionVecEnv(BLOCKSWORLD, num_envs=0)


def test_seeded_vector_runs_are_reproducible():
    def run():
        venv = GoalSelectionVecEnv(BLOCKSWORLD, num_envs=2, seed=5)
        out = [venv.reset()[0]]
        for _ in range(5):
            obs, r, *_ = venv.step(first_legal(venv.action_masks()))
            out.append(obs.copy())
            out.append(r.copy())
        return out

    a, b = run(), run()
    assert all((x == y).all() for x, y in zip(a, b))


@pytest.mark.skipif(importlib.util.find_spec("stable_baselines3") is None, reason="stable-baselines3 is not installed")
def test_the_sb3_adapter_speaks_vecenv():
    from clipsx.sb3 import ClipsxVecEnv

    venv = ClipsxVecEnv(BLOCKSWORLD, num_envs=2)
    venv.seed(3)
    obs = venv.reset()
    assert obs.shape == (2, 36)
    masks = np.stack(venv.env_method("action_masks"))
    assert masks.shape == (2, 80) and masks.any(axis=1).all()
    venv.step_async(np.array(first_legal(masks)))
    obs, rewards, dones, infos = venv.step_wait()
    assert rewards.shape == (2,) and dones.dtype == bool
    from sb3_contrib.common.maskable.utils import get_action_masks, is_masking_supported

    assert is_masking_supported(venv)
    assert (get_action_masks(venv) == venv.action_masks()).all()
