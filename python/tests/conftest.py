"""Shared fixtures of the Python tests (run by CTest: python/CMakeLists.txt)."""

import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("STRATA_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


@pytest.fixture(autouse=True)
def in_source_dir(monkeypatch):
    """Paths read as in the docs and in the expected messages (tests/data/...)."""
    monkeypatch.chdir(SOURCE_DIR)


@pytest.fixture
def cli():
    """Runs the strata binary and returns (exit code, stdout, stderr)."""
    binary = os.environ.get("STRATA_BINARY")
    if not binary:
        pytest.skip("STRATA_BINARY is not set (CTest sets it)")

    def call(*args, cwd=SOURCE_DIR):
        p = subprocess.run([binary, *map(str, args)], cwd=cwd, capture_output=True, text=True)
        return p.returncode, p.stdout, p.stderr

    return call


def cli_json(cli, *args):
    code, out, err = cli(*args, "--json")
    assert code == 0, err
    return json.loads(out)
