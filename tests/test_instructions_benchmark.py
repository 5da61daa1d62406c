"""benchmarks/instructions.py: the work it has valgrind count runs on today's code.

The counts themselves need valgrind (not part of the test environment); what is tested
here is that every piece of work the script counts still runs, once, as the script's
child process runs it."""

import sys
from pathlib import Path

import pytest

sys.path.append(str(Path(__file__).resolve().parents[1] / "benchmarks"))  # after the packages

import instructions  # noqa: E402


@pytest.mark.parametrize("name", list(instructions.WORK))
def test_the_counted_work_runs(name, monkeypatch):
    monkeypatch.setattr(instructions, "REPEAT", 2)
    instructions.child(name, 1)


def test_the_approximations_of_the_same_pairs():
    steps = instructions.approximations(instructions.ROOT)
    assert list(steps) == list(instructions.TOLERANCES)
    assert 3 < steps["1e-4"] < steps["1e-6"] < steps["1e-10"] < 12
