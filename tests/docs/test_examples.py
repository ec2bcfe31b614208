"""The example scripts under ``examples/`` run and do what they say."""

from __future__ import annotations

import re
import subprocess
import sys

import numpy as np
import pytest
from shared_inputs import EXAMPLES

import rodbench

TRACED = EXAMPLES / "traced_rod"

pytestmark = pytest.mark.skipif(not TRACED.is_dir(), reason="needs the repository's examples/")


@pytest.fixture(scope="module")
def make_trace():
    sys.path.insert(0, str(TRACED))
    try:
        import make_trace

        yield make_trace
    finally:
        sys.path.remove(str(TRACED))
        sys.modules.pop("make_trace", None)


def test_the_traced_polyline_is_what_make_trace_writes(make_trace):
    committed = np.loadtxt(TRACED / "traced.csv", delimiter=",", skiprows=1) / 1000.0
    np.testing.assert_allclose(committed, make_trace.traced_points(), rtol=0, atol=1e-7)
    spacing = np.hypot(*np.diff(committed, axis=0).T)
    assert committed.shape == (400, 2) and spacing.max() > 5 * spacing.min()  # irregular


def test_design_traced_designs_the_rod_it_was_traced_from(make_trace, tmp_path):
    done = subprocess.run([sys.executable, str(TRACED / "design_traced.py"), str(tmp_path)],
                          capture_output=True, text=True, check=False, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    error = float(re.search(r"error (\S+) \(eq\. 7\)", done.stdout).group(1))
    assert error < 2 * make_trace.TRACE_ERROR / make_trace.LENGTH  # within the tracing error
    assert "400 traced points -> 81 nodes" in done.stdout
    assert (tmp_path / "traced_design.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    natural = rodbench.read_shape_csv(tmp_path / "traced_natural.csv") / 1000.0
    truth = rodbench.turning_to_xy(make_trace.natural_turning(),
                                   dl=make_trace.LENGTH / (make_trace.N_NODES - 1))
    assert np.abs(natural - truth).max() < 1e-3 * make_trace.LENGTH
