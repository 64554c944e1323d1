"""lyapkit.ModelFile reads a SPEC §8 file: checked against the file's own equations."""
import math
import os

import numpy as np
import pytest

MODELS = os.path.join(os.path.dirname(__file__), "..", "..", "models")


def test_smib_file_gives_its_swing_equation_and_sep(lyapkit):
    f = lyapkit.ModelFile.load(os.path.join(MODELS, "smib.toml"), ["D=0.2"])
    p = f.parameters()
    assert f.states == ["delta", "omega"] and f.dimension == 2 and p["D"] == 0.2
    # The classical machine: SEP sin(delta_s) = Pm / Pmax (post-fault = pre-fault here).
    delta_s = f.post_fault_equilibrium[0]
    assert math.isclose(math.sin(delta_s), p["Pm"] / p["Pmax"], rel_tol=1e-10)
    x = np.array([0.3, 1.5])
    want = [x[1], (p["Pm"] - p["Pmax"] * math.sin(x[0]) - p["D"] * x[1]) / p["M"]]
    np.testing.assert_allclose(f.rhs(x, "pre-fault"), want, rtol=1e-13)


def test_bad_model_file_input_raises_error(lyapkit):
    with pytest.raises(lyapkit.Error, match="Foo"):
        lyapkit.ModelFile.load(os.path.join(MODELS, "smib.toml"), ["Foo=1"])
    f = lyapkit.ModelFile.load(os.path.join(MODELS, "smib.toml"))
    with pytest.raises(lyapkit.Error, match="stage must be"):
        f.rhs([0.0, 0.0], "during")
    with pytest.raises(lyapkit.Error, match="2 entries"):
        f.rhs([0.0, 0.0, 0.0])
