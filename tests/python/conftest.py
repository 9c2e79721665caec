"""Fixtures of the Python API's tests: the module from the build (PYTHONPATH set by ctest),
the CLI beside it (GRANRHEO_EXECUTABLE), and the smoke cell."""
import os
import pathlib
import subprocess

import pytest

import granrheo

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent


@pytest.fixture(scope="session")
def cli():
    """Runs the granrheo executable; returns its stdout (fails the test on a non-zero exit)."""
    exe = os.environ.get("GRANRHEO_EXECUTABLE", str(ROOT / "build" / "bin" / "granrheo"))

    def call(*args, cwd=None):
        done = subprocess.run([exe, *map(str, args)], cwd=cwd, capture_output=True, text=True)
        assert done.returncode == 0, f"granrheo {' '.join(map(str, args))}: {done.returncode}\n{done.stdout}\n{done.stderr}"
        return done.stdout

    return call


@pytest.fixture(scope="session")
def smoke_path():
    return HERE / "smoke.toml"


@pytest.fixture
def smoke(smoke_path):
    return granrheo.Scene.load(str(smoke_path))


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory, smoke_path):
    """One run of the smoke cell on 2 threads, from Python, shared by the tests that only read it."""
    out = tmp_path_factory.mktemp("smoke") / "python.h5"
    return granrheo.run(granrheo.Scene.load(str(smoke_path)), threads=2, output=str(out))
