"""The sb3-contrib round trip: MaskablePPO trains on the clipsx vector env, the model is
exported to the clipsx policy format, and `clipsx run --selector rl --policy` then picks the
same goals as the model's deterministic predictions; the policy loads back into MaskablePPO.

Skipped unless torch and sb3-contrib are importable and the clipsx binary is found
($CLIPSX_BIN, else target/release or target/debug of the repository).
"""

import os
import re
import subprocess

import numpy as np
import pytest

torch = pytest.importorskip("torch")
sb3_contrib = pytest.importorskip("sb3_contrib")

from clipsx import interop  # noqa: E402
from clipsx.gym import GoalSelectionEnv  # noqa: E402
from clipsx.sb3 import ClipsxVecEnv  # noqa: E402

from conftest import BLOCKSWORLD, REPO  # noqa: E402

STEPS = int(os.environ.get("CLIPSX_ROUNDTRIP_STEPS", "4096"))
SELECTED = re.compile(r"^\[goal\] t=\S+ SELECTED \S+ \((.*)\)")


def clipsx_binary():
    candidates = [os.environ.get("CLIPSX_BIN")] + [
        os.path.join(REPO, "target", p, "clipsx") for p in ("release", "debug")
    ]
    for c in candidates:
        if c and os.path.exists(c):
            return c
    pytest.skip("no clipsx binary (set CLIPSX_BIN or cargo build)")


def clipsx_run_actions(binary, policy, seed):
    out = subprocess.run(
        [binary, "run", BLOCKSWORLD, "--selector", "rl", "--policy", policy, "--seed", str(seed)],
        capture_output=True, text=True, check=True,
    ).stdout
    return ["#".join(m.group(1).split()) for m in map(SELECTED.match, out.splitlines()) if m]


def model_actions(model, env, seed):
    """The seed the episode was played with (an episode that ends before its first decision
    is replayed with the next seed) and the model's deterministic actions in it."""
    obs, info = env.reset(seed=seed)
    actions, done = [], False
    while not done:
        a, _ = model.predict(obs, action_masks=env.action_masks(), deterministic=True)
        actions.append(env.actions[int(a)])
        obs, _, term, trunc, _ = env.step(int(a))
        done = term or trunc
    return info["seed"], actions


def test_maskable_ppo_model_exported_runs_in_clipsx_with_the_same_actions(tmp_path):
    binary = clipsx_binary()
    venv = ClipsxVecEnv(BLOCKSWORLD, num_envs=4)
    venv.seed(0)
    model = sb3_contrib.MaskablePPO("MlpPolicy", venv, n_steps=256, batch_size=64, seed=0, device="cpu")
    model.learn(STEPS)
    base = str(tmp_path / "policies" / "sb3-blocksworld")
    meta = interop.export_sb3(model, base, venv, training={"domain": "blocksworld"})
    assert meta["net_arch"] == {"pi": [64, 64], "vf": [64, 64]}
    env = GoalSelectionEnv(BLOCKSWORLD)
    compared = 0
    for seed in range(12):
        played, expected = model_actions(model, env, seed)
        assert clipsx_run_actions(binary, base, played) == expected, f"seed {seed} (played {played})"
        compared += len(expected)
    assert compared >= 12
    # Back into MaskablePPO: the same deterministic choices and values.
    back = interop.load_sb3(base, env)
    for seed in range(5):
        obs, _ = env.reset(seed=seed)
        m = env.action_masks()
        a1, _ = model.predict(obs, action_masks=m, deterministic=True)
        a2, _ = back.predict(obs, action_masks=m, deterministic=True)
        assert int(a1) == int(a2)
        t = torch.as_tensor(obs[None])
        assert np.allclose(model.policy.predict_values(t).detach(), back.policy.predict_values(t).detach(), atol=1e-6)
