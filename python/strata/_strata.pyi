"""Type stubs of strata._strata (python/src/*.cc)."""

import os
from typing import Any, Iterable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, os.PathLike[str]]
Settings = Optional[Union[Mapping[str, Union[bool, int, float, str]], Sequence[str]]]
FloatArray = npt.NDArray[np.float64]
ArrayLike = npt.ArrayLike

class InputError(ValueError):
    """Bad input; str(e) is `file:line:column: field: message`."""

    file: str
    line: int
    column: int
    field: str
    message: str

class Scenario:
    name: str
    source: str
    seed: int
    duration_s: float
    warnings: list[str]
    unused: list[str]
    @property
    def places(self) -> list[str]: ...
    @property
    def persons(self) -> list[str]: ...
    @property
    def tasks(self) -> list[dict[str, str]]: ...
    @staticmethod
    def load(path: PathLike) -> Scenario: ...
    def validate(self) -> str: ...
    def summary(self) -> str: ...
    def leg(
        self,
        start: str,
        goal: str,
        *,
        persons: str = "none",
        seed: Optional[int] = None,
        settings: Settings = None,
    ) -> Mdp: ...

def kitchen() -> Scenario: ...

class Run:
    """The summary of `strata run --json` as attributes; all keys in `summary`."""

    deliveries_done: int
    deliveries_total: int
    deliveries_unreachable: int
    sim_time_s: float
    wall_time_s: float
    cpu_time_s: float
    distance_m: float
    mode_switches: int
    replans: int
    collisions_static: int
    collisions_person: int
    min_person_clearance_m: Optional[float]
    contacts_robot_on_person: int
    contacts_person_on_robot: int
    timeout: bool
    time_to_complete_s: Optional[float]
    intimate_intrusion_s: float
    personal_intrusion_s: float
    freezing_s: float
    mpc_median_us: float
    mpc_p99_us: float
    mpc_solves: int
    infeasible_solves: int
    kb_hits: int
    kb_lookups: int
    success: bool
    final_mode: str
    @property
    def summary(self) -> dict[str, Any]: ...
    @property
    def scenario(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def trajectory(self) -> FloatArray:
        """(ticks, 4): t s, x m, y m, phi rad."""
    @property
    def person_positions(self) -> FloatArray:
        """(ticks, persons, 2)."""
    @property
    def person_names(self) -> list[str]: ...
    @property
    def modes(self) -> list[str]: ...
    @property
    def trace(self) -> dict[str, Any]: ...
    def json(self) -> dict[str, Any]: ...
    def write(self, folder: PathLike, figures: bool = True) -> list[str]: ...
    def __getattr__(self, name: str) -> Any: ...

def run(
    scenario: Scenario,
    *,
    seed: Optional[int] = None,
    settings: Settings = None,
    experience: Optional[PathLike] = None,
    experience_read_only: bool = False,
    record_samples: bool = True,
) -> Run: ...
def campaign(
    scenarios: Union[None, PathLike, Scenario, Iterable[Union[PathLike, Scenario]]] = None,
    *,
    seeds: int = 10,
    jobs: int = 0,
    first_seed: int = 1,
    settings: Settings = None,
    person_model: str = "",
    shard: str = "",
    out: Optional[PathLike] = None,
) -> dict[str, Any]: ...
def person_models() -> list[str]: ...

class Mdp:
    num_states: int
    num_actions: int
    num_transitions: int
    states: list[str]
    actions: list[str]
    start: int
    goals: list[int]
    blocked_reward: float
    max_steps: int
    source: str
    has_penalties: bool
    @property
    def state_poses(self) -> FloatArray: ...
    @staticmethod
    def load(path: PathLike) -> Mdp: ...
    def learn(
        self,
        *,
        learner: str = "sarsa",
        episodes: int = 500,
        alpha: float = 0.5,
        gamma: float = 0.99,
        epsilon: float = 0.1,
        epsilon_decay: float = 1.0,
        max_steps: Optional[int] = None,
        seed: int = 1,
    ) -> dict[str, Any]: ...
    def environment(self, *, seed: int = 1, max_steps: Optional[int] = None) -> Environment: ...
    def available_actions(self, state: int) -> list[int]: ...
    def successors(self, state: int, action: int) -> list[Tuple[int, float, float]]: ...
    def is_goal(self, state: int) -> bool: ...

class Environment:
    state: int
    steps: int
    max_steps: int
    num_states: int
    num_actions: int
    mdp: Mdp
    def __init__(self, mdp: Mdp, *, seed: int = 1, max_steps: Optional[int] = None) -> None: ...
    def reset(self, seed: Optional[int] = None) -> int: ...
    def step(self, action: int) -> Tuple[int, float, bool, dict[str, Any]]: ...
    def available_actions(self, state: Optional[int] = None) -> list[int]: ...

class Plan:
    """The keys of `strata plan --json` as attributes; all in `summary`."""

    plan: list[str]
    plan_reached_goal: bool
    states: int
    actions: int
    episodes: int
    episodes_to_converge: Optional[int]
    greedy_return: Optional[float]
    optimal_return: float
    static_optimal_return: float
    learner: str
    init: str
    learning_curve: FloatArray
    greedy_curve: FloatArray
    @property
    def summary(self) -> dict[str, Any]: ...
    @property
    def reached_goal(self) -> bool: ...
    @property
    def reference(self) -> FloatArray:
        """(n, 4): t s, x m, y m, phi rad."""
    @property
    def notes(self) -> list[str]: ...
    def __getattr__(self, name: str) -> Any: ...

def plan(
    scenario: Scenario,
    start: str,
    goal: str,
    *,
    learner: str = "",
    init: str = "",
    persons: str = "tracked",
    seed: Optional[int] = None,
    episodes: Optional[int] = None,
    settings: Settings = None,
    experience: Optional[PathLike] = None,
    experience_read_only: bool = False,
) -> Plan: ...
def learners() -> list[str]: ...

class MpcProblem:
    horizon: int
    dt_s: float
    num_persons: int
    num_constraints: int
    @property
    def x0(self) -> FloatArray: ...
    @property
    def reference(self) -> FloatArray: ...
    def __init__(
        self,
        *,
        scenario: Optional[Scenario] = None,
        x0: ArrayLike,
        reference: Optional[ArrayLike] = None,
        persons: Optional[Iterable[Tuple[float, ArrayLike]]] = None,
        goal: Optional[Tuple[ArrayLike, float]] = None,
        z0: str = "z1",
        previous_input: Optional[ArrayLike] = None,
        static_map: bool = True,
        settings: Settings = None,
    ) -> None: ...
    def validate(self) -> str: ...

class MpcResult:
    status: str
    ok: bool
    cost: float
    iterations: int
    max_violation: float
    solve_time_us: float
    used_fallback: bool
    message: str
    @property
    def inputs(self) -> FloatArray: ...
    @property
    def states(self) -> FloatArray: ...
    @property
    def cause(self) -> dict[str, Any]: ...

def solve(
    problem: MpcProblem, solver: str = "native", warm_start: Optional[ArrayLike] = None
) -> MpcResult: ...
def mpc_solvers() -> list[str]: ...
def set_log_level(level: str) -> None: ...
