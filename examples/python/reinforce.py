#!/usr/bin/env python3
"""A minimal REINFORCE learner in plain NumPy on the environment: how to plug one's own learner in.

    python3 examples/python/reinforce.py [--episodes 300] [--env paper-2d]

A linear softmax policy over the flattened observation (window cells and global features),
masked to the statically legal moves, trained with the Monte-Carlo policy gradient and a running
baseline (Williams 1992). On paper-2d it learns to reach the goal within a few hundred episodes;
it prints the success rate over windows of episodes. Any other learner (a PyTorch network, say)
takes its place the same way: observations in, an action index out, rewards back.
"""

import argparse

import numpy as np

import gmaponet


def features(obs):
    return np.concatenate([obs["nodes"].ravel(), obs["global"], [1.0]]).astype(np.float64)


def policy_probs(theta, x, mask):
    logits = theta @ x
    if mask.any():  # only the statically legal moves (all of them when none is)
        logits = np.where(mask > 0, logits, -np.inf)
    logits -= logits.max()
    p = np.exp(logits)
    return p / p.sum()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=300)
    ap.add_argument("--env", default="paper-2d")
    ap.add_argument("--lr", type=float, default=0.05)
    ap.add_argument("--gamma", type=float, default=0.99)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--report-every", type=int, default=50)
    a = ap.parse_args()

    env = gmaponet.Env(env=a.env, seed=a.seed)
    rng = np.random.default_rng(a.seed)
    obs, _ = env.reset(seed=a.seed)
    theta = np.zeros((env.action_space.n, features(obs).size))
    baseline, window = 0.0, []
    for episode in range(1, a.episodes + 1):
        obs, _ = env.reset()
        xs, acts, probs, rewards, done = [], [], [], [], False
        while not done:
            x = features(obs)
            p = policy_probs(theta, x, obs["action_mask"])
            act = int(rng.choice(len(p), p=p))
            xs.append(x)
            acts.append(act)
            probs.append(p)
            obs, reward, terminated, truncated, info = env.step(act)
            rewards.append(reward)
            done = terminated or truncated
        returns = np.zeros(len(rewards))
        g = 0.0
        for t in reversed(range(len(rewards))):
            g = rewards[t] + a.gamma * g
            returns[t] = g
        baseline = 0.9 * baseline + 0.1 * returns[0]
        for x, act, p, ret in zip(xs, acts, probs, returns):
            grad = -np.outer(p, x)  # d log pi(act | x) / d theta for a linear softmax
            grad[act] += x
            theta += a.lr * (ret - baseline) * grad / len(xs)
        window.append(info["event"] == "goal")
        if episode % a.report_every == 0:
            print(f"episodes {episode - len(window) + 1:4d}-{episode:4d}: success {100 * np.mean(window):5.1f} %, "
                  f"last return {sum(rewards):+.3f}")
            window = []


if __name__ == "__main__":
    main()
