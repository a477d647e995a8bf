#!/usr/bin/env python3
"""Random and greedy-policy rollouts of the training environment (the Gymnasium interface).

    python3 examples/python/env_rollouts.py [--episodes 20] [--policy DIR]

The environment is the one the shipped policy was trained in (procedural 16 x 16 x 6 maps,
density 0.2, six moving obstacles, the full observation); episodes come from its evaluation maps.
A random agent draws among the statically legal moves (the observation's action mask); the
policy acts greedily. Prints the success rate and mean return of each.
"""

import argparse

import numpy as np

import gmaponet


def run(env, act, episodes, seed):
    successes, returns, steps = 0, [], []
    env.reset(seed=seed)
    for k in range(episodes):
        obs, info = env.reset(options={"episode": k, "stream": "evaluation"})
        total, done = 0.0, False
        while not done:
            obs, reward, terminated, truncated, info = env.step(act(obs))
            total += reward
            done = terminated or truncated
        successes += info["event"] == "goal"
        returns.append(total)
        steps.append(info["steps"])
    return successes / episodes, float(np.mean(returns)), float(np.mean(steps))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--policy", default=None, help="policy folder (default: the shipped policy)")
    a = p.parse_args()

    env = gmaponet.Env(env="procedural", size=(16, 16, 6), density=0.2, moving=6, seed=a.seed)
    print(f"{env}: observation {env.observation_space['nodes'].shape} nodes, {env.action_space.n} actions")
    env.action_space.seed(a.seed)
    random_agent = lambda obs: env.action_space.sample(mask=obs["action_mask"])  # noqa: E731
    policy = gmaponet.Policy.load(a.policy)
    for name, act in (("random", random_agent), ("policy", policy.act)):
        rate, ret, steps = run(env, act, a.episodes, a.seed)
        print(f"{name:>7}: success {100 * rate:5.1f} %, mean return {ret:+.3f}, mean steps {steps:.1f}")


if __name__ == "__main__":
    main()
