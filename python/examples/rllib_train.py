"""Training a clipsx domain with Ray RLlib (new API stack), across machines.

Every EnvRunner actor, on whichever node Ray places it, builds its own engine from the
plain-data ``env_config`` through :func:`clipsx.gym.make_env`: nothing live is pickled. The
rules travel as text in the config (``"source"``), so the nodes need the clipsx wheel but not
the repository. The action mask travels in the observation (``MaskInObservation``), which is
what RLlib's action-masking RLModule reads.

    pip install "ray[rllib]" torch ./python
    python python/examples/rllib_train.py --domain domains/blocksworld.clp --iterations 20
    # on a cluster: ray start --head (and ray start --address=... on the workers), then
    RAY_ADDRESS=auto python python/examples/rllib_train.py --runners 16

Not run by CI, nor by the author (Ray and torch are large): it follows the action-masking
example that ships with RLlib (ray/rllib/examples/rl_modules/classes/action_masking_rlm.py),
whose RLModule reads the "observations" and "action_mask" keys MaskInObservation makes.
"""

import argparse

from ray import tune
from ray.rllib.algorithms.ppo import PPOConfig
from ray.rllib.core.rl_module.rl_module import RLModuleSpec
from ray.rllib.examples.rl_modules.classes.action_masking_rlm import ActionMaskingTorchRLModule

from clipsx.gym import make_env


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--domain", default="domains/blocksworld.clp")
    ap.add_argument("--runners", type=int, default=2)
    ap.add_argument("--iterations", type=int, default=10)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()

    with open(args.domain) as f:
        source = f.read()
    # Plain data only: each runner calls make_env(env_config) itself (the seed is offset by
    # the runner's worker_index and vector_index).
    env_config = {"source": source, "seed": args.seed, "mask_in_observation": True}
    tune.register_env("clipsx-goal-selection", make_env)

    config = (
        PPOConfig()
        .environment("clipsx-goal-selection", env_config=env_config)
        .env_runners(num_env_runners=args.runners)
        .rl_module(
            rl_module_spec=RLModuleSpec(
                module_class=ActionMaskingTorchRLModule,
                model_config={"head_fcnet_hiddens": [64, 64], "head_fcnet_activation": "tanh"},
            )
        )
        .training(train_batch_size_per_learner=2048, minibatch_size=64, lr=3e-4)
    )
    algo = config.build_algo()
    for i in range(args.iterations):
        result = algo.train()
        ret = result["env_runners"].get("episode_return_mean")
        print(f"iteration {i + 1}: mean episode score {ret}")
    algo.stop()


if __name__ == "__main__":
    main()
