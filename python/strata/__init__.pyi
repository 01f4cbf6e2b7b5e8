"""Type stubs of the strata package (it re-exports strata._strata)."""

from ._strata import (
    Environment,
    InputError,
    Mdp,
    MpcProblem,
    MpcResult,
    Plan,
    Run,
    Scenario,
    __version__ as __version__,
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

