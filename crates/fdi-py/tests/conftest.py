"""Shared fixtures: the repository, the ``fdi`` command-line binary the Python API is checked
against, and a baseline the binary built from ``fixtures/examples/healthy``."""

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
EXAMPLES = REPO / "fixtures" / "examples"
FIVE_DOF = REPO / "fixtures" / "models" / "five-dof.toml"
#: The faulty sets of fixtures/examples and how `cargo xtask examples` made them.
FAULTY_SETS = ["structural", "sensor-2-damaged", "actuator-2-dead"]


def _build_cli() -> Path:
    """Builds the `fdi` binary of the main workspace (a no-op after `cargo test`) and returns
    its path."""
    subprocess.run(
        ["cargo", "build", "--quiet", "-p", "fdi-cli"], cwd=REPO, check=True
    )
    meta = subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--no-deps"],
        cwd=REPO,
        check=True,
        capture_output=True,
        text=True,
    )
    return Path(json.loads(meta.stdout)["target_directory"]) / "debug" / "fdi"


@pytest.fixture(scope="session")
def cli_binary() -> Path:
    """The `fdi` binary: `$FDI_CLI` if set, else built with cargo."""
    given = os.environ.get("FDI_CLI")
    path = Path(given) if given else _build_cli()
    assert path.is_file(), f"no fdi binary at {path}"
    return path


@pytest.fixture(scope="session")
def cli(cli_binary):
    """Runs `fdi ARGS...` in the repository; returns the completed process."""

    def run(*args, check=True):
        done = subprocess.run(
            [str(cli_binary), *map(str, args)],
            cwd=REPO,
            capture_output=True,
            text=True,
        )
        if check and done.returncode != 0:
            raise AssertionError(f"fdi {' '.join(map(str, args))}: {done.stderr}")
        return done

    return run


@pytest.fixture(scope="session")
def cli_baseline(cli, tmp_path_factory) -> Path:
    """A baseline file `fdi baseline` wrote from fixtures/examples/healthy."""
    path = tmp_path_factory.mktemp("cli") / "baseline.json"
    cli("baseline", "--healthy", EXAMPLES / "healthy", "--json", path, "--quiet")
    return path
