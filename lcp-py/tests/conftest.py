"""Shared fixtures: the repository's paths and the Rust command line
(`lcrpim lcp FILE --json`), which the tests compare the bindings with."""

import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
SICONOS_DIR = REPO / "lcp" / "tests" / "data" / "siconos"


@pytest.fixture(scope="session")
def lcrpim_bin():
    """The `lcrpim` binary: $LCRPIM_BIN, or built here by cargo (a no-op
    when it is up to date; CI has just built it)."""
    given = os.environ.get("LCRPIM_BIN")
    if given:
        path = pathlib.Path(given)
        assert path.is_file(), f"LCRPIM_BIN={given} is not a file"
        return path
    subprocess.run(
        ["cargo", "build", "--release", "--quiet", "--bin", "lcrpim"],
        cwd=REPO,
        check=True,
    )
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    path = target / "release" / "lcrpim"
    assert path.is_file(), f"cargo built no {path}"
    return path


@pytest.fixture(scope="session")
def rust_json(lcrpim_bin):
    """rust_json(path, *args) -> the JSON object of `lcrpim lcp path --json`."""

    def run(path, *args):
        p = subprocess.run(
            [str(lcrpim_bin), "lcp", str(path), "--json", *args],
            capture_output=True,
            text=True,
        )
        # Exit 0 solved, 1 not solved (still one JSON object); 2 bad input.
        assert p.returncode in (0, 1), f"{path}: exit {p.returncode}: {p.stderr}"
        return json.loads(p.stdout)

    return run
