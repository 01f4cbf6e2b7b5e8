"""Missions and campaigns from Python equal the CLI's for the same inputs."""

import csv
import json
import math

import numpy as np
import pytest

import strata
from conftest import cli_json

SEED = 3


def wall_clock(key):
    """Keys measured on the clock, which differ between any two runs."""
    return key.endswith("_us") or key in ("wall_time_s", "cpu_time_s", "realtime_factor")


def without_wall_clock(value):
    if isinstance(value, dict):
        return {k: without_wall_clock(v) for k, v in value.items() if not wall_clock(k)}
    if isinstance(value, list):
        return [without_wall_clock(v) for v in value]
    return value


@pytest.fixture(scope="module")
def kitchen_run():
    return strata.run(strata.kitchen(), seed=SEED)


def test_the_kitchen_run_equals_the_clis_run_json(kitchen_run, cli, tmp_path):
    code, out, err = cli("run", "--seed", SEED, "--out", tmp_path, "--no-figures", "--json",
                         "--no-experience")
    assert code == 0, err
    run_json = json.loads((tmp_path / "run.json").read_text())
    r = kitchen_run
    assert without_wall_clock(r.summary) == without_wall_clock(run_json["summary"])
    # The summary's keys are attributes, with the same values.
    for key, value in run_json["summary"].items():
        if not wall_clock(key):
            assert getattr(r, key) == value, key
    assert r.deliveries_done == r.deliveries_total > 0
    assert (r.scenario, r.seed) == (run_json["scenario"], run_json["seed"])
    # The trace: every layer's record, the same as run.json's.
    trace = r.trace
    for part in ("mode_switches", "events", "deliveries", "modes"):
        assert trace[part] == run_json[part], part
    assert without_wall_clock(trace["plans"]) == without_wall_clock(run_json["plans"])
    assert len(trace["mpc_solves"]) == len(run_json["mpc_solves"]) == r.mpc_solves
    assert all(isinstance(e, dict) for e in trace["events"])

    # The trajectory: the rows of trajectory.csv (printed to 1e-6 m) at the same times.
    rows = list(csv.DictReader(open(tmp_path / "trajectory.csv")))
    by_time = {round(float(row["t"]), 3): row for row in rows}
    t = r.trajectory
    assert t.shape[1] == 4 and t.dtype == np.float64
    matched = 0
    for time_s, x, y, phi in t:
        row = by_time.get(round(float(time_s), 3))
        if row is None:
            continue
        matched += 1
        assert abs(float(row["robot_x"]) - x) < 2e-6
        assert abs(float(row["robot_y"]) - y) < 2e-6
        assert abs(float(row["robot_phi"]) - phi) < 2e-6
    assert matched >= len(t) - 1
    # The path length is the trajectory's.
    steps = np.linalg.norm(np.diff(t[:, 1:3], axis=0), axis=1)
    assert math.isclose(steps.sum(), r.distance_m, rel_tol=1e-6, abs_tol=1e-9)
    p = r.person_positions
    assert p.shape == (len(t), len(r.person_names), 2)
    assert len(r.modes) == len(t)


def test_a_setting_changes_the_run_and_a_repeated_run_is_identical(kitchen_run):
    again = strata.run(strata.kitchen(), seed=SEED)
    assert without_wall_clock(again.summary) == without_wall_clock(kitchen_run.summary)
    assert np.array_equal(again.trajectory, kitchen_run.trajectory)
    # A setting reaches the executive: a time limit shorter than the mission ends it.
    short = strata.run(strata.kitchen(), seed=SEED, settings={"executive.max_mission_s": 20.0})
    assert short.sim_time_s <= 20.0 + 1e-9 < kitchen_run.sim_time_s
    assert short.timeout and short.deliveries_done < short.deliveries_total


def test_run_writes_the_run_folder(kitchen_run, tmp_path):
    files = kitchen_run.write(tmp_path, figures=False)
    assert [p.split("/")[-1] for p in files] == ["run.json"]
    assert json.loads((tmp_path / "run.json").read_text())["seed"] == SEED


def test_a_mission_with_an_experience_store_learns_from_the_one_before(tmp_path):
    store = tmp_path / "experience.sqlite"
    short = {"executive.max_mission_s": 60}
    first = strata.run(strata.kitchen(), seed=SEED, settings=short, experience=store,
                       record_samples=False)
    assert store.exists()
    assert first.experience_tables_loaded == 0 and first.experience_observed_s > 0
    second = strata.run(strata.kitchen(), seed=SEED, settings=short, experience=store,
                        experience_read_only=True, record_samples=False)
    assert second.experience_tables_loaded > 0
    assert second.experience_situations_loaded > 0


def test_the_campaign_dict_equals_the_clis_json(cli):
    expected = cli_json(cli, "campaign", "kitchen", "--seeds", "2", "--jobs", "2",
                        "--no-experience")
    got = strata.campaign(["kitchen"], seeds=2, jobs=2)
    assert without_wall_clock(got) == without_wall_clock(expected)
    assert got["episodes"] == 2
    # One scenario as a Scenario object, one job: the same mission for the same seed.
    one = strata.campaign(strata.kitchen(), seeds=1, jobs=1)
    row = without_wall_clock(one["scenarios"][0]["per_seed"][0])
    assert row == without_wall_clock(got["scenarios"][0]["per_seed"][0]) and row["seed"] == 1


def test_a_bad_campaign_is_an_input_error():
    with pytest.raises(strata.InputError, match="person model"):
        strata.campaign("kitchen", seeds=1, person_model="teleport")
    with pytest.raises(strata.InputError):
        strata.campaign("kitchen", seeds=0)
