"""The gymnasium environment over domains/blocksworld.clp."""

import pickle

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import clipsx
from clipsx.gym import ENV_ID, GoalSelectionEnv, env_factory, make_env

from conftest import BLOCKSWORLD


def first_legal(env):
    return int(np.flatnonzero(env.action_masks())[0])


def play(env, seed, choose=first_legal):
    obs, info = env.reset(seed=seed)
    trace = [obs]
    rewards, actions = [], []
    done = False
    while not done:
        a = choose(env)
        obs, r, term, trunc, info = env.step(a)
        trace.append(obs)
        rewards.append(r)
        actions.append(a)
        done = term or trunc
    return actions, rewards, trace, info


def test_spaces_are_the_domains():
    env = GoalSelectionEnv(BLOCKSWORLD)
    assert env.observation_space.shape == (36,) and env.observation_space.dtype == np.float32
    assert env.action_space.n == 80
    assert env.actions[0] == "TowerC1#upper#A#lower#B"
    assert env.features[-1] == "time"
    assert len(env.schema_hash) == 16
    assert clipsx._native.schema_hash(env.features, env.actions) == env.schema_hash


def test_passes_gymnasiums_check_env():
    env = GoalSelectionEnv(BLOCKSWORLD, seed=0)
    check_env(env, skip_render_check=True)


def test_reset_gives_the_first_decision_with_its_mask():
    env = GoalSelectionEnv(BLOCKSWORLD)
    obs, info = env.reset(seed=4)
    mask = env.action_masks()
    assert mask.dtype == bool and mask.shape == (80,)
    assert mask.any() and not mask.all()
    assert (info["action_mask"] == mask).all()
    assert info["seed"] == 4 and info["decisions"] == 0
    assert env.observation_space.contains(obs)


def test_the_same_seed_plays_the_same_episode_and_rewards_add_up_to_the_score():
    env = GoalSelectionEnv(BLOCKSWORLD)
    a1, r1, t1, info = play(env, 7)
    a2, r2, t2, _ = play(env, 7)
    assert a1 == a2 and r1 == r2
    assert all((x == y).all() for x, y in zip(t1, t2))
    assert sum(r1) == info["score"] and info["decisions"] == len(a1)
    # Another environment instance, the same seed: the same episode.
    a3, r3, t3, _ = play(GoalSelectionEnv(BLOCKSWORLD), 7)
    assert a3 == a1 and r3 == r1
    # Different seeds start from different block configurations.
    starts = {tuple(env.reset(seed=s)[0]) for s in range(6)}
    assert len(starts) > 1


def test_the_constructor_seed_makes_unseeded_resets_reproducible():
    def episodes(env):
        out = []
        for _ in range(3):
            obs, info = env.reset()
            out.append((info["seed"], tuple(obs)))
        return out

    a = episodes(GoalSelectionEnv(BLOCKSWORLD, seed=11))
    b = episodes(GoalSelectionEnv(BLOCKSWORLD, seed=11))
    assert a == b and a[0][0] == 11
    assert len({s for s, _ in a}) == 3


def test_illegal_actions_stay_or_raise():
    env = GoalSelectionEnv(BLOCKSWORLD, illegal_reward=-1.0)
    # Seed 4 stacks D on B at the start: the towers using B or D are not legal.
    obs, _ = env.reset(seed=4)
    illegal = int(np.flatnonzero(~env.action_masks())[0])
    obs2, r, term, trunc, info = env.step(illegal)
    assert (obs2 == obs).all() and r == -1.0 and not term and info["illegal_action"]
    strict = GoalSelectionEnv(BLOCKSWORLD, illegal_action="raise")
    strict.reset(seed=4)
    with pytest.raises(ValueError, match="not legal"):
        strict.step(illegal)
    with pytest.raises(ValueError):
        GoalSelectionEnv(BLOCKSWORLD, illegal_action="ignore")


def test_stepping_after_the_end_needs_a_reset():
    env = GoalSelectionEnv(BLOCKSWORLD)
    _, _, _, info = play(env, 2)
    assert not env.action_masks().any()
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)


def test_globals_change_the_game():
    # A one-second budget ends every episode before the first tower is finished.
    env = GoalSelectionEnv(BLOCKSWORLD, globals={"BW-TIME-BUDGET": 1.0})
    _, rewards, _, info = play(env, 3)
    assert sum(rewards) == 0 and info["score"] == 0
    _, rewards, _, _ = play(GoalSelectionEnv(BLOCKSWORLD), 3)
    assert sum(rewards) > 0


def test_the_domain_can_be_given_as_text_and_bad_domains_are_refused():
    with open(BLOCKSWORLD) as f:
        text = f.read()
    a = play(GoalSelectionEnv(source=text), 5)[0]
    assert a == play(GoalSelectionEnv(BLOCKSWORLD), 5)[0]
    with pytest.raises(RuntimeError, match="not a goal-reasoning domain"):
        GoalSelectionEnv(source="(defrule r =>)")
    with pytest.raises(RuntimeError, match="did not load"):
        GoalSelectionEnv(source="(defrule")
    with pytest.raises(RuntimeError, match="cannot read"):
        GoalSelectionEnv("no/such/domain.clp")
    with pytest.raises(ValueError):
        GoalSelectionEnv()


def test_registered_with_gymnasium_and_built_from_plain_data():
    env = gym.make(ENV_ID, domain=BLOCKSWORLD)
    obs, _ = env.reset(seed=3)
    env2 = gym.make("clipsx.gym:" + ENV_ID, domain=BLOCKSWORLD)
    assert (env2.reset(seed=3)[0] == obs).all()
    assert env.unwrapped.schema_hash == GoalSelectionEnv(BLOCKSWORLD).schema_hash
    factory = pickle.loads(pickle.dumps(env_factory(BLOCKSWORLD, seed=3)))
    assert (factory().reset()[0] == obs).all()
    made = make_env({"domain": BLOCKSWORLD, "seed": 3, "illegal_action": "raise"})
    assert (made.reset()[0] == obs).all() and made.illegal_action == "raise"


def test_the_mask_can_travel_in_the_observation():
    env = make_env({"domain": BLOCKSWORLD, "mask_in_observation": True})
    obs, _ = env.reset(seed=4)
    assert env.observation_space.contains(obs)
    assert (obs["action_mask"] == env.unwrapped.action_masks()).all()
    assert obs["action_mask"].sum() == 12
    a = int(np.flatnonzero(obs["action_mask"])[0])
    obs, *_ = env.step(a)
    assert env.observation_space.contains(obs)
    assert (obs["action_mask"] == env.unwrapped.action_masks()).all()
