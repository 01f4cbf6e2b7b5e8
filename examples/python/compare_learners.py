#!/usr/bin/env python3
"""Learning curves of Strata's learners and of one written in Python, with matplotlib.

Left: the cliff-walking MDP (tests/data/mdp/cliff_walking.yaml; Sutton & Barto, Example 6.6):
every built-in learner through Mdp.learn, and tabular SARSA written here against
strata.Environment, the same episodes the built-in learners see. Right: one leg of the
built-in kitchen planned on its abstraction Sigma (strata.plan), each learner from a zero
Q-table and SARSA from the static solution (the paper's Fig. 4). Mean total reward per
episode over the seeds (a running mean over 5 episodes).

    PYTHONPATH=<prefix>/lib/python3/dist-packages python3 examples/python/compare_learners.py \\
        --episodes 200 --seeds 5 --out compare_learners.png
"""

import argparse
import pathlib
import random

import matplotlib

matplotlib.use("Agg")  # a file, never a window
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import strata  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[2]
TD_LEARNERS = ("sarsa", "q-learning", "expected-sarsa")


def python_sarsa(env, episodes, seed, alpha=0.5, gamma=1.0, epsilon=0.1):
    """Tabular SARSA (Sutton & Barto, section 6.4) on the step environment."""
    rng = random.Random(seed)
    q = np.zeros((env.num_states, env.num_actions))

    def choose(s, actions):
        if rng.random() < epsilon:
            return rng.choice(actions)
        best = max(q[s][a] for a in actions)
        return rng.choice([a for a in actions if q[s][a] == best])

    returns = []
    for _ in range(episodes):
        s = env.reset()
        a = choose(s, env.available_actions())
        total, done = 0.0, False
        while not done:
            s2, r, done, info = env.step(a)
            total += r
            if done:
                q[s][a] += alpha * ((r if info["goal"] else r + gamma * q[s2][a]) - q[s][a])
                break
            a2 = choose(s2, info["available_actions"])
            q[s][a] += alpha * (r + gamma * q[s2][a2] - q[s][a])
            s, a = s2, a2
        returns.append(total)
    return returns


SMOOTH = 5  # episodes in the running mean drawn (a single episode's return is noisy)


def mean_curve(curves):
    """The mean over the seeds, as a running mean over SMOOTH episodes."""
    n = min(len(c) for c in curves)
    mean = np.mean([np.asarray(c[:n], dtype=float) for c in curves], axis=0)
    width = min(SMOOTH, n)
    return np.convolve(mean, np.ones(width) / width, mode="valid") if width > 1 else mean


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--mdp", default=str(REPO / "tests/data/mdp/cliff_walking.yaml"))
    parser.add_argument("--episodes", type=int, default=200, help="episodes per learner and seed")
    parser.add_argument("--seeds", type=int, default=5, help="seeds 1..N, averaged")
    parser.add_argument("--max-steps", type=int, default=200, help="steps per episode (the MDP)")
    parser.add_argument("--no-leg", action="store_true", help="leave out the kitchen leg")
    parser.add_argument("--out", default="compare_learners.png")
    args = parser.parse_args()
    seeds = range(1, args.seeds + 1)

    mdp = strata.Mdp.load(args.mdp)
    panels = 1 if args.no_leg else 2
    fig, axes = plt.subplots(1, panels, figsize=(6.5 * panels, 4.5), squeeze=False)
    ax = axes[0][0]
    optimal = None
    for learner in TD_LEARNERS:
        runs = [mdp.learn(learner=learner, episodes=args.episodes, gamma=1.0, seed=s,
                          max_steps=args.max_steps) for s in seeds]
        optimal = runs[0]["optimal_return"]
        ax.plot(mean_curve([r["returns"] for r in runs]), label=f"{learner} (built in)")
    env = strata.Environment(mdp, max_steps=args.max_steps)
    ax.plot(mean_curve([python_sarsa(env, args.episodes, s) for s in seeds]),
            label="SARSA in Python (Environment)", linestyle="--", color="black")
    ax.axhline(optimal, color="grey", linewidth=0.8, label=f"optimal return {optimal:g}")
    ax.set_ylim(max(ax.get_ylim()[0], -300), 0)
    ax.set(title=f"{pathlib.Path(args.mdp).name}: mean of {args.seeds} seeds",
           xlabel="episode", ylabel="total reward")
    ax.legend(fontsize=8)

    if not args.no_leg:
        kitchen = strata.kitchen()
        task = kitchen.tasks[0]
        ax = axes[0][1]
        for learner, init in [(name, "zero") for name in TD_LEARNERS] + [("sarsa", "static")]:
            plans = [strata.plan(kitchen, task["from"], task["to"], learner=learner, init=init,
                                 persons="oracle", seed=s, episodes=args.episodes) for s in seeds]
            ax.plot(mean_curve([p.learning_curve for p in plans]), label=f"{learner} from {init}")
        ax.axhline(plans[0].optimal_return, color="grey", linewidth=0.8, label="optimal return")
        ax.set(title=f"kitchen {task['from']} -> {task['to']} on Sigma ({plans[0].states} states)",
               xlabel="episode", ylabel="total reward")
        ax.legend(fontsize=8)

    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
