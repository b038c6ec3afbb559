"""The Python examples run and say what they should (examples/python/)."""

import pathlib
import subprocess
import sys

import pytest

from conftest import ROOT

EXAMPLES = ROOT / "examples" / "python"


def run(name: str, *args: str, cwd: pathlib.Path = ROOT) -> str:
    p = subprocess.run([sys.executable, str(EXAMPLES / name), *args], capture_output=True, text=True, cwd=cwd)
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_the_spec_in_a_script_is_analysed_without_a_rebuild():
    out = run("spec_in_a_script.py")
    assert "forced_pendulum" in out and "orbit:" in out and "branch in A" in out


def test_the_floquet_figure_is_drawn(tmp_path):
    pytest.importorskip("matplotlib")
    png = tmp_path / "fig7.png"
    out = run("floquet_moduli.py", "--out", str(png))
    assert png.stat().st_size > 10_000
    # The window of the turning gait is bounded by its fold (LP) and its flip (PD).
    assert "LP at Omega" in out and "PD at Omega" in out
