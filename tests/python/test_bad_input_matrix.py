"""The bad-input matrix (bad_input_cases.py), each case in its own process: a crash or a hang
fails that case, and every case must have exactly its expected outcome."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from bad_input_cases import CASES, matches

RUNNER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bad_input_cases.py")
CASE_SECONDS = 60


@pytest.fixture(scope="module")
def outcomes():
    """Every case's outcome. One runner imports the module once and forks a process per case."""
    proc = subprocess.run([sys.executable, RUNNER, "--all", str(CASE_SECONDS)], capture_output=True, text=True,
                          timeout=CASE_SECONDS * 10)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_the_matrix_is_large():
    assert len(CASES) >= 200
    assert len({c[0] for c in CASES}) == len(CASES), "case ids must be unique"


@pytest.mark.parametrize("case_id, code, expected", CASES, ids=[c[0] for c in CASES])
def test_bad_input_has_its_outcome(outcomes, case_id, code, expected):
    outcome = outcomes[case_id]
    assert outcome["kind"] in ("error", "returned"), f"{code}: {outcome['kind']}: {outcome['message']}"
    ok, explanation = matches(expected, outcome)
    assert ok, f"{code}: expected {expected}, {explanation}"
