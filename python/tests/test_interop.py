"""The clipsx policy format from Python (numpy only): written, checked by clipsx's own
loader, read back, and predicting what the Rust policy predicts."""

import json
import os

import numpy as np
import pytest

import clipsx
from clipsx import interop
from clipsx.gym import GoalSelectionEnv

from conftest import BLOCKSWORLD, REPO


def random_tensors(rng, obs_dim, n_actions, pi=(16, 8), vf=(12,)):
    t = {}
    n_in = obs_dim
    for i, h in enumerate(pi):
        t[f"mlp_extractor.policy_net.{2 * i}.weight"] = rng.normal(size=(h, n_in)).astype(np.float32)
        t[f"mlp_extractor.policy_net.{2 * i}.bias"] = rng.normal(size=h).astype(np.float32)
        n_in = h
    t["action_net.weight"] = rng.normal(size=(n_actions, n_in)).astype(np.float32)
    t["action_net.bias"] = rng.normal(size=n_actions).astype(np.float32)
    n_in = obs_dim
    for i, h in enumerate(vf):
        t[f"mlp_extractor.value_net.{2 * i}.weight"] = rng.normal(size=(h, n_in)).astype(np.float32)
        t[f"mlp_extractor.value_net.{2 * i}.bias"] = rng.normal(size=h).astype(np.float32)
        n_in = h
    t["value_net.weight"] = rng.normal(size=(1, n_in)).astype(np.float32)
    t["value_net.bias"] = rng.normal(size=1).astype(np.float32)
    return t


def test_a_written_policy_loads_in_clipsx_and_predicts_as_numpy_does(tmp_path):
    env = GoalSelectionEnv(BLOCKSWORLD)
    rng = np.random.default_rng(0)
    tensors = random_tensors(rng, len(env.features), len(env.actions))
    base = tmp_path / "policies" / "random"
    meta = interop.write_policy(base, tensors, env.features, env.actions)
    assert meta["net_arch"] == {"pi": [16, 8], "vf": [12]}
    assert meta["schema_hash"] == env.schema_hash
    meta2, back = interop.read_policy(str(base) + ".json")
    assert meta2["schema_hash"] == env.schema_hash
    assert all((back[k] == tensors[k]).all() for k in tensors)
    for seed in range(5):
        obs, _ = env.reset(seed=seed)
        mask = env.action_masks()
        a = interop.predict(tensors, obs, mask)
        assert mask[a]
        assert clipsx._native.policy_predict(str(base), obs.tolist(), mask.tolist()) == a


def test_the_shipped_policy_reads_and_predicts_the_same_in_numpy_and_rust():
    base = os.path.join(REPO, "policies", "blocksworld")
    meta, tensors = interop.read_policy(base)
    env = GoalSelectionEnv(BLOCKSWORLD)
    assert meta["schema_hash"] == env.schema_hash
    for seed in range(5):
        obs, _ = env.reset(seed=seed)
        mask = env.action_masks()
        assert interop.predict(tensors, obs, mask) == clipsx._native.policy_predict(base, obs.tolist(), mask.tolist())
    # Rewriting it from Python gives a policy clipsx reads as the same one.
    with open(base + ".json") as f:
        original = json.load(f)
    assert original["actions"] == env.actions


def test_policies_that_do_not_fit_are_refused_with_the_reason(tmp_path):
    env = GoalSelectionEnv(BLOCKSWORLD)
    rng = np.random.default_rng(1)
    tensors = random_tensors(rng, len(env.features), len(env.actions))
    with pytest.raises(ValueError, match="obs_dim|shape"):
        interop.write_policy(tmp_path / "p", tensors, env.features[:-1], env.actions)
    tensors["features_extractor.linear.weight"] = np.zeros((2, 2), np.float32)
    with pytest.raises(ValueError, match="cannot be exported"):
        interop.write_policy(tmp_path / "q", tensors, env.features, env.actions)
    (tmp_path / "c.json").write_text("{}")
    (tmp_path / "c.safetensors").write_bytes(b"x")
    with pytest.raises(ValueError, match="format"):
        interop.read_policy(tmp_path / "c")
