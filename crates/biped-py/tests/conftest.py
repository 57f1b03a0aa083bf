"""Shared fixtures: the `biped` program the results are compared with.

The tests compare the package with the `biped` command-line program of the same checkout
(crates/biped-cli). `.ci/run` builds it and sets BIPED_CLI to its path; without it the tests
look for target/release/biped (or $CARGO_TARGET_DIR/release/biped) and fail, not skip, when
there is none.
"""

from __future__ import annotations

import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]


def _find_cli() -> pathlib.Path | None:
    given = os.environ.get("BIPED_CLI")
    if given:
        return pathlib.Path(given)
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    candidate = target / "release" / "biped"
    return candidate if candidate.is_file() else None


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    path = _find_cli()
    if path is None or not path.is_file():
        pytest.fail(
            "the `biped` program is needed to compare with: build it with "
            "`cargo build --release -p biped-cli --bin biped` and set BIPED_CLI to its path "
            f"(BIPED_CLI={os.environ.get('BIPED_CLI')!r})",
            pytrace=False,
        )
    return path


@pytest.fixture(scope="session")
def run_json(cli):
    """Run `biped ARGS... --json` and return its parsed output."""

    def run(*args: str):
        out = subprocess.run(
            [str(cli), *args, "--json"],
            check=True,
            capture_output=True,
            text=True,
            cwd=REPO,
        )
        return json.loads(out.stdout)

    return run
