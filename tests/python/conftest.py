"""Shared helpers of the Python binding tests: run the CLI (LYAPKIT_BIN, set by ctest) and
compare its --json object with a binding result."""
import json
import math
import os
import subprocess

import numpy as np
import pytest

# SPEC §7 promises the bindings equal the CLI's JSON on the same inputs to this tolerance;
# both run the same library code, so any difference beyond rounding of printed JSON is a bug.
BINDING_TOLERANCE = 1e-12
# Wall-clock fields differ between any two runs.
TIMING_FIELDS = {"seconds", "trm_seconds"}


def cli(*args, expect_ok=True):
    """Runs build/bin/lyapkit with args; returns the completed process."""
    run = subprocess.run([os.environ["LYAPKIT_BIN"], *args], capture_output=True, text=True,
                         timeout=300)
    if expect_ok:
        assert run.returncode == 0, run.stderr
    return run


def cli_json(*args):
    return json.loads(cli(*args, "--json").stdout)


def assert_same(want, got, where="result"):
    """want: a CLI JSON value; got: the binding's value (NumPy arrays, tuples allowed)."""
    if isinstance(got, np.ndarray):
        got = got.tolist()
    if isinstance(want, dict):
        assert isinstance(got, dict), where
        for key, value in want.items():
            if key in TIMING_FIELDS:
                continue
            assert key in got, f"{where}: binding lacks '{key}'"
            assert_same(value, got[key], f"{where}.{key}")
    elif isinstance(want, list):
        got = list(got)
        assert len(want) == len(got), f"{where}: length {len(got)}, CLI {len(want)}"
        for k, (a, b) in enumerate(zip(want, got)):
            assert_same(a, b, f"{where}[{k}]")
    elif isinstance(want, bool) or want is None or isinstance(want, str):
        assert want == got, f"{where}: {got!r}, CLI {want!r}"
    else:
        assert math.isclose(want, got, rel_tol=BINDING_TOLERANCE, abs_tol=BINDING_TOLERANCE), \
            f"{where}: {got!r}, CLI {want!r}"


@pytest.fixture(scope="session")
def lyapkit():
    import lyapkit as module
    return module
