"""The planning layer from Python: MDPs, the step environment, planned legs."""

import random

import numpy as np
import pytest

import strata
from conftest import cli_json

CLIFF = "tests/data/mdp/cliff_walking.yaml"


def epsilon_greedy(q, state, actions, epsilon, rng):
    if rng.random() < epsilon:
        return rng.choice(actions)
    best = max(q[state][a] for a in actions)
    return rng.choice([a for a in actions if q[state][a] == best])


def python_sarsa(env, episodes, alpha=0.5, gamma=1.0, epsilon=0.1, decay=1.0, seed=7):
    """Tabular SARSA (Sutton & Barto, section 6.4), written against the environment only;
    epsilon is multiplied by `decay` after every episode. Returns Q, the episodes' returns
    and whether each reached the goal."""
    rng = random.Random(seed)
    q = np.zeros((env.num_states, env.num_actions))
    returns, reached = [], []
    for _ in range(episodes):
        s = env.reset()
        a = epsilon_greedy(q, s, env.available_actions(), epsilon, rng)
        total, done = 0.0, False
        while not done:
            s2, r, done, info = env.step(a)
            total += r
            if done:
                target = r if info["goal"] else r + gamma * q[s2][a]
                q[s][a] += alpha * (target - q[s][a])
                break
            a2 = epsilon_greedy(q, s2, info["available_actions"], epsilon, rng)
            q[s][a] += alpha * (r + gamma * q[s2][a2] - q[s][a])
            s, a = s2, a2
        returns.append(total)
        reached.append(info["goal"])
        epsilon *= decay
    return q, returns, reached


def greedy_rollout(env, q):
    s, done, info, total = env.reset(), False, {}, 0.0
    while not done:
        actions = env.available_actions()
        s, r, done, info = env.step(max(actions, key=lambda a: q[s][a]))
        total += r
    return info, total


def test_a_sarsa_loop_in_python_reaches_the_goal_on_the_cliff():
    mdp = strata.Mdp.load(CLIFF)
    assert (mdp.num_states, mdp.num_actions) == (38, 4)
    env = strata.Environment(mdp, seed=11, max_steps=200)
    # ε decays to about 0.005 over the 300 episodes, so that the on-policy values settle
    # on one path (with a constant ε = 0.1 and α = 0.5 they keep moving).
    q, returns, reached = python_sarsa(env, episodes=300, decay=0.99)
    # The learner's own episodes reach the goal once it has learnt...
    assert all(reached[-50:])
    # ...and far more cheaply than the first ones, which fall off the cliff at -100 a time.
    assert np.mean(returns[-50:]) > np.mean(returns[:20]) + 50
    # Its greedy policy walks to the goal: at least the 13 moves of the shortest path,
    # never into the cliff, at most the detour of SARSA's safe path (Sutton & Barto, Fig. 6.4).
    info, total = greedy_rollout(env, q)
    assert info["goal"] and not info["truncated"]
    assert info["state_name"] == "c11_0"
    assert -19 <= total <= -13
    # The built-in SARSA agrees, and the optimum is the edge path's -13.
    builtin = mdp.learn(learner="sarsa", episodes=300, gamma=1.0, epsilon_decay=0.99, max_steps=200)
    assert builtin["greedy_reaches_goal"]
    assert builtin["optimal_return"] == pytest.approx(-13.0)


def test_the_environment_follows_the_episode_rules():
    mdp = strata.Mdp.load("tests/data/mdp/slippery_corridor.yaml")
    env = mdp.environment(seed=5)
    right, jump = mdp.actions.index("right"), mdp.actions.index("jump")
    # From c0, `right` reaches c1 with p = 0.8: the draws follow δ.
    moved = 0
    n = 4000
    for _ in range(n):
        env.reset()
        s, r, done, info = env.step(right)
        assert r == -1.0 and info["step"] == 1 and not done
        moved += s == mdp.states.index("c1")
    assert abs(moved / n - 0.8) < 4 * (0.8 * 0.2 / n) ** 0.5
    # `jump` may fall into the forbidden pit: refused, the robot stays, blocked_reward.
    refused = 0
    for _ in range(400):
        env.reset()
        s, r, done, info = env.step(jump)
        if info["refused"]:
            refused += 1
            assert s == mdp.start and r == mdp.blocked_reward == -10.0
        else:
            assert s == mdp.states.index("c2") and r == -2.0
    assert 80 < refused < 160  # p = 0.3 of 400
    # An action that is not available is an error, and so is stepping a finished episode.
    c1 = mdp.states.index("c1")
    assert jump not in mdp.available_actions(c1)
    while env.reset() == mdp.start and env.step(right)[0] != c1:
        pass
    with pytest.raises(ValueError, match="not available"):
        env.step(jump)
    with pytest.raises(IndexError):
        env.step(7)
    short = mdp.environment(seed=1, max_steps=2)
    short.reset()
    short.step(right)
    *_, done, info = short.step(right)
    if not info["goal"]:
        assert done and info["truncated"]
    with pytest.raises(ValueError, match="reset"):
        short.step(right)
    # The same seed gives the same draws.
    a, b = mdp.environment(seed=9), mdp.environment(seed=9)
    runs = []
    for e in (a, b):
        states = []
        for _ in range(50):
            e.reset()
            states.append(e.step(right)[0])
        runs.append(states)
    assert runs[0] == runs[1] and len(set(runs[0])) == 2


def test_mdp_learn_equals_the_clis_mdp_json(cli):
    for learner in ("sarsa", "value-iteration"):
        expected = cli_json(cli, "mdp", CLIFF, "--learner", learner, "--episodes", "200", "--seed", "4")
        got = strata.Mdp.load(CLIFF).learn(learner=learner, episodes=200, seed=4)
        assert got == expected


def kitchen_leg():
    task = strata.kitchen().tasks[0]
    return task["from"], task["to"]


def test_plan_equals_the_clis_plan_json(cli):
    start, goal = kitchen_leg()
    expected = cli_json(cli, "plan", "kitchen", "--from", start, "--to", goal, "--episodes", "40",
                        "--persons", "tracked", "--no-experience")
    p = strata.plan(strata.kitchen(), start, goal, episodes=40, persons="tracked")
    got = p.summary
    for key in ("build_time_s", "init_time_s", "learn_time_s", "wall_time_s", "reference_time_s"):
        got.pop(key), expected.pop(key)
    expected.pop("curve_csv")
    assert got == expected
    assert p.plan == expected["plan"] and p.reached_goal == expected["plan_reached_goal"]
    assert isinstance(p.learning_curve, np.ndarray) and len(p.learning_curve) == 40
    assert p.learning_curve.tolist() == expected["learning_curve"]
    ref = p.reference
    assert ref.shape[1] == 4 and ref[0, 0] == 0.0 and np.all(np.diff(ref[:, 0]) > 0)
    assert p.notes == []  # no experience store without a path


def test_plan_with_an_experience_store_writes_then_reads_it(tmp_path):
    start, goal = kitchen_leg()
    store = tmp_path / "experience.sqlite"
    first = strata.plan(strata.kitchen(), start, goal, episodes=20, experience=store)
    assert store.exists() and first.experience == str(store)
    second = strata.plan(strata.kitchen(), start, goal, episodes=20, experience=store)
    assert second.experience_key == first.experience_key


def test_a_bad_plan_names_what_is_wrong():
    start, _ = kitchen_leg()
    with pytest.raises(strata.InputError) as caught:
        strata.plan(strata.kitchen(), start, "attic")
    assert caught.value.field == "--to" and "attic" in caught.value.message
    with pytest.raises(strata.InputError) as caught:
        strata.plan(strata.kitchen(), start, start, learner="guess")
    assert caught.value.field == "learner"


def test_a_scenario_leg_is_an_mdp_a_learner_can_step_through():
    start, goal = kitchen_leg()
    leg = strata.kitchen().leg(start, goal, persons="oracle")
    p = strata.plan(strata.kitchen(), start, goal, episodes=0, persons="oracle", init="static")
    assert (leg.num_states, leg.num_actions) == (p.states, p.actions)
    assert leg.has_penalties and leg.state_poses.shape == (leg.num_states, 3)
    env = leg.environment(seed=3)
    s = env.reset()
    assert s == leg.start
    s2, r, done, info = env.step(env.available_actions()[0])
    assert info["step"] == 1 and isinstance(r, float)
