"""Shared fixtures: the command-line binary to compare with, and the shipped models."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _binary() -> pathlib.Path:
    if "SLEIGH_BIN" in os.environ:
        return pathlib.Path(os.environ["SLEIGH_BIN"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return target / "release" / "sleigh"


BIN = _binary()


def cli(*args: str) -> subprocess.CompletedProcess:
    """Runs the `sleigh` binary built by cargo (target/release/sleigh or $SLEIGH_BIN)."""
    if not BIN.exists():
        pytest.fail(f"{BIN} is missing: run `cargo build --release` first (or set SLEIGH_BIN)")
    return subprocess.run([str(BIN), *args], capture_output=True, text=True, cwd=ROOT)


def cli_json(*args: str) -> dict:
    """The JSON a command prints (with --json), failing the test on a non-zero exit."""
    p = cli(*args, "--json")
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def csv_state(values) -> str:
    """A state as the command line takes it: repr of each float reads back to the same bits."""
    return ",".join(repr(float(v)) for v in values)


# The turning gait of the two-link sleigh at A = 1, Omega = 21 (docs/model.md).
TURNING_GUESS = [23.0852, 20.3774, 2.6547, 1.8896]
