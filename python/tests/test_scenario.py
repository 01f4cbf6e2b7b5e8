"""Scenarios and errors: strata.Scenario, strata.kitchen, strata.InputError."""

import pathlib

import pytest

import strata

BAD = pathlib.Path("tests/data/bad")


def expected_message(path):
    header = path.read_text(encoding="utf-8", errors="replace").splitlines()[0]
    assert header.startswith("# expect: "), path
    return header[len("# expect: ") :]


def bad_files(prefix=None):
    files = sorted(p.name for p in (pathlib.Path(__file__).parents[2] / BAD).glob("*.yaml"))
    if prefix is None:
        return [f for f in files if not f.startswith(("map_", "mdp_"))]
    return [f for f in files if f.startswith(prefix)]


def test_the_kitchen_and_its_file_load_and_validate():
    k = strata.kitchen()
    assert k.name == "kitchen" and k.source == "<builtin kitchen>"
    assert len(k.persons) == 2 and k.tasks
    assert {t["from"] for t in k.tasks} <= set(k.places)
    s = strata.Scenario.load("scenarios/kitchen.yaml")
    assert s.source == "scenarios/kitchen.yaml"
    summary = s.validate()
    assert summary.startswith(s.name) or s.name in summary
    assert "max_mission_s" in summary


def test_a_path_object_loads_too():
    assert strata.Scenario.load(pathlib.Path("scenarios/corridor.yaml")).name


@pytest.mark.parametrize("name", bad_files())
def test_every_bad_scenario_raises_the_clis_message_with_its_location(name):
    path = BAD / name
    expected = expected_message(path)
    with pytest.raises(strata.InputError) as caught:
        strata.Scenario.load(path).validate()
    e = caught.value
    assert str(e) == expected
    assert isinstance(e, ValueError)
    # The parts of `file:line:column: field: message` (the CLI's line, tests/cli_test.cc).
    # The file is the scenario's, or one it names (a map, a track file).
    assert e.file
    prefix = e.file
    if e.line:
        prefix += f":{e.line}"
        if e.column:
            prefix += f":{e.column}"
    assert expected.startswith(prefix + ": ")
    assert expected.endswith(e.message)
    if e.field:
        assert f": {e.field}: " in expected


@pytest.mark.parametrize("name", bad_files("mdp_"))
def test_every_bad_mdp_raises_with_its_location(name):
    path = BAD / name
    expected = expected_message(path)
    with pytest.raises(strata.InputError) as caught:
        strata.Mdp.load(path).learn(learner="value-iteration")
    assert str(caught.value) == expected
    assert caught.value.file == str(path)


def test_a_location_is_reported_as_line_and_column():
    with pytest.raises(strata.InputError) as caught:
        strata.Scenario.load("tests/data/bad/unknown_key.yaml")
    e = caught.value
    assert (e.file, e.line, e.column, e.field) == ("tests/data/bad/unknown_key.yaml", 15, 3, "robot.radiu")
    assert "did you mean 'radius'" in e.message


def test_a_bad_setting_names_the_key():
    with pytest.raises(strata.InputError) as caught:
        strata.run(strata.kitchen(), settings={"planning.alfa": 0.5})
    assert "planning.alfa" in str(caught.value)


def test_a_missing_file_is_an_input_error():
    with pytest.raises(strata.InputError) as caught:
        strata.Scenario.load("no/such/scenario.yaml")
    assert caught.value.file == "no/such/scenario.yaml"
