"""Strata from Python: hierarchical behaviour planning of autonomous robots among moving people.

The package binds the C++ library (the compiled module ``strata._strata``); every call runs the
code the ``strata`` command runs, so a result equals the command's JSON for the same inputs:

- ``Scenario.load(path)``, ``kitchen()``, ``Scenario.validate()`` -- scenarios (``strata validate``);
  bad input raises ``InputError`` with ``file``, ``line``, ``column``, ``field`` and ``message``;
- ``run(scenario, seed=..., settings={...})`` -> ``Run`` (``strata run``);
- ``campaign(scenarios, seeds=..., jobs=...)`` -> dict (``strata campaign --json``);
- ``plan(scenario, start, goal, learner=..., init=..., persons=...)`` -> ``Plan`` (``strata plan``);
- ``Mdp.load(path).learn(...)`` -> dict (``strata mdp --json``), ``Scenario.leg(start, goal)`` -> ``Mdp``;
- ``Environment(mdp)`` -- ``reset()``, ``step(action) -> (state, reward, done, info)``, for your own learner;
- ``MpcProblem(...)``, ``solve(problem, solver="native")`` -> ``MpcResult``.
"""

from ._strata import (
    Environment,
    InputError,
    Mdp,
    MpcProblem,
    MpcResult,
    Plan,
    Run,
    Scenario,
    __version__,
    campaign,
    kitchen,
    learners,
    mpc_solvers,
    person_models,
    plan,
    run,
    set_log_level,
    solve,
)

# The classes read as strata.X (repr, help) wherever they are defined.
for _cls in (Environment, Mdp, MpcProblem, MpcResult, Plan, Run, Scenario):
    _cls.__module__ = __name__
del _cls

__all__ = [
    "Environment",
    "InputError",
    "Mdp",
    "MpcProblem",
    "MpcResult",
    "Plan",
    "Run",
    "Scenario",
    "__version__",
    "campaign",
    "kitchen",
    "learners",
    "mpc_solvers",
    "person_models",
    "plan",
    "run",
    "set_log_level",
    "solve",
]
