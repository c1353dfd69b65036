"""Steps per second: clipsx's Rust vector env against SB3's SubprocVecEnv (and DummyVecEnv)
over the single gymnasium env, with masked random actions as MaskablePPO's rollouts take
them (the masks are asked for at every step: env_method("action_masks")).

    python python/examples/bench_vec.py --domain domains/blocksworld.clp --envs 1 2 4 --steps 400

Each figure is the best of --repeat runs (a shared machine's load only slows runs down).
Without stable-baselines3 it compares against a Python loop over N single envs.
"""

import argparse
import time

import numpy as np

from clipsx.gym import GoalSelectionEnv, GoalSelectionVecEnv, env_factory


def choose(rng, masks):
    return [int(rng.choice(np.flatnonzero(m))) for m in masks]


def bench_native(domain, n, steps, rng):
    venv = GoalSelectionVecEnv(domain, num_envs=n, seed=0)
    venv.reset()
    t = time.perf_counter()
    for _ in range(steps // n):
        venv.step(choose(rng, venv.action_masks()))
    return (steps // n) * n / (time.perf_counter() - t)


def bench_sb3(cls, domain, n, steps, rng):
    venv = cls([env_factory(domain, seed=k) for k in range(n)])
    venv.reset()
    t = time.perf_counter()
    for _ in range(steps // n):
        masks = np.stack(venv.env_method("action_masks"))
        venv.step(np.array(choose(rng, masks)))
    rate = (steps // n) * n / (time.perf_counter() - t)
    venv.close()
    return rate


def bench_loop(domain, n, steps, rng):
    envs = [GoalSelectionEnv(domain, seed=k) for k in range(n)]
    for e in envs:
        e.reset()
    t = time.perf_counter()
    for _ in range(steps // n):
        for e in envs:
            _, _, term, trunc, _ = e.step(choose(rng, [e.action_masks()])[0])
            if term or trunc:
                e.reset()
    return (steps // n) * n / (time.perf_counter() - t)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--domain", default="domains/blocksworld.clp")
    ap.add_argument("--envs", type=int, nargs="+", default=[1, 2, 4, 8])
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    try:
        from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv
    except ImportError:
        DummyVecEnv = SubprocVecEnv = None
    print(f"{'envs':>4} {'clipsx vec':>12} {'SubprocVecEnv':>14} {'DummyVecEnv':>12} {'python loop':>12}  (steps/s)")
    nan = float("nan")
    for n in args.envs:
        best = {"native": 0.0, "sub": 0.0, "dummy": 0.0, "loop": 0.0}
        for r in range(args.repeat):
            # The methods take turns, so a change of the machine's load hits them alike.
            rng = np.random.default_rng(r)
            best["native"] = max(best["native"], bench_native(args.domain, n, args.steps, rng))
            if SubprocVecEnv is not None:
                best["sub"] = max(best["sub"], bench_sb3(SubprocVecEnv, args.domain, n, args.steps, rng))
                best["dummy"] = max(best["dummy"], bench_sb3(DummyVecEnv, args.domain, n, args.steps, rng))
            best["loop"] = max(best["loop"], bench_loop(args.domain, n, args.steps, rng))
        native, loop = best["native"], best["loop"]
        sub, dummy = (best["sub"], best["dummy"]) if SubprocVecEnv is not None else (nan, nan)
        print(f"{n:>4} {native:>12.0f} {sub:>14.0f} {dummy:>12.0f} {loop:>12.0f}", flush=True)


if __name__ == "__main__":
    main()
