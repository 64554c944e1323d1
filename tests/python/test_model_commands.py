"""zubov, cct, codegen and certify with model=ModelFile equal `lyapkit COMMAND --model FILE`'s JSON; the
clearing state and fate of a model's fault scenario against an integration in this test."""
import math
import os
import tempfile

import numpy as np
import pytest

from conftest import assert_same, cli, cli_json
from test_errors import assert_cli_message

SMIB = os.path.join(os.path.dirname(__file__), "..", "..", "models", "smib.toml")
# RK4 at this step on the smib swing equation: error far below the comparison tolerance.
RK4_STEP = 1e-4
RK4_TOLERANCE = 1e-8


@pytest.fixture(scope="module")
def smib(lyapkit):
    return lyapkit.ModelFile.load(SMIB, ["D=0.2"])


def test_zubov_model_equals_the_cli(lyapkit, smib):
    r = lyapkit.zubov(model=smib, degree=6, phi=[1, 0, 0.1])
    want = cli_json("zubov", "--model", SMIB, "--set", "D=0.2", "--degree", "6", "--phi",
                    "1,0,0.1")
    assert_same(want, r.to_dict())
    # A 2-state model's coverage is of its exact domain (TRM area), so no sample is drawn; and
    # V is a callable of y = x - sep.
    # (the reference's region_area is the sampled level's region; the certified one is smaller)
    assert math.isclose(want["sampled"]["coverage"],
                        want["reference"]["region_area"] / want["reference"]["area"],
                        rel_tol=1e-12)
    assert want["certified"] and want["coverage"] <= want["sampled"]["coverage"]
    assert r.reference_points.shape == (0, 2) and r.reference_settled.size == 0
    y = np.array([[0.2, -1.0], [-0.1, 0.5]])
    value = sum(c * y[:, 0] ** a[0] * y[:, 1] ** a[1] for a, c in want["coefficients"])
    np.testing.assert_allclose(r.V(y), value, rtol=1e-12)
    # The one Polynomial class: a 2-state V is also V(y1, y2), and its coefficient table holds
    # the CLI's terms as rows (exponents..., value).
    assert r.V.dimension == 2 and r.V.degree == 6
    np.testing.assert_allclose(r.V(y[:, 0], y[:, 1]), value, rtol=1e-12)
    table = r.V.coefficients
    assert table.shape == (len(want["coefficients"]), 3)
    assert table[:, :2].astype(int).tolist() == [a for a, _ in want["coefficients"]]
    np.testing.assert_allclose(table[:, 2], [c for _, c in want["coefficients"]],
                               rtol=1e-12, atol=1e-12)
    # gradient against central differences of V itself
    h = 1e-6
    for point in y:
        want_gradient = [(r.V(point + h * e) - r.V(point - h * e)) / (2 * h) for e in np.eye(2)]
        np.testing.assert_allclose(r.V.gradient(point), want_gradient, rtol=1e-6, atol=1e-8)
        assert r.V.gradient(*point) == tuple(r.V.gradient(point))


def test_cct_model_equals_the_cli(lyapkit, smib):
    assert_same(cli_json("cct", "--model", SMIB, "--set", "D=0.2"),
                lyapkit.cct(model=smib).to_dict())


def test_codegen_model_writes_the_clis_header(lyapkit, smib):
    with tempfile.TemporaryDirectory() as tmp:
        cli_file, py_file = os.path.join(tmp, "cli.h"), os.path.join(tmp, "py.h")
        cli("codegen", "--method", "zubov", "--model", SMIB, "--set", "D=0.2", "--degree", "6",
            "--lang", "c", "--name", "smib_v", "--out", cli_file)
        text = lyapkit.codegen(model=smib, degree=6, lang="c", name="smib_v", out=py_file)
        with open(cli_file) as f:
            want = f.read()
        with open(py_file) as f:
            assert f.read() == want
        assert text == want


def test_certify_model_equals_the_cli(lyapkit, smib):
    want = cli_json("certify", "--model", SMIB, "--set", "D=0.2", "--method", "zubov",
                    "--degree", "6", "--no-search")
    r = lyapkit.certify(model=smib, degree=6, search=False)
    assert_same(want, r.to_dict())
    # At its default level, (1 - backoff) of the ray-checked one, the region is proved.
    assert r.certified and r.level < r.c_verified
    assert r.states == ["delta", "omega"] and r.V([0.0, 0.0]) == 0.0


def test_clearing_state_and_fate_against_an_integration(lyapkit, smib):
    p = smib.parameters("fault")

    def fault_on(x):  # the file's swing equation with the [fault] stage's Pmax
        return np.array([x[1], (p["Pm"] - p["Pmax"] * math.sin(x[0]) - p["D"] * x[1]) / p["M"]])

    t_c = 0.3
    x = np.array(smib.pre_fault_equilibrium, dtype=float)
    for _ in range(round(t_c / RK4_STEP)):  # smib has no [jump]: states continuous
        k1 = fault_on(x)
        k2 = fault_on(x + RK4_STEP / 2 * k1)
        k3 = fault_on(x + RK4_STEP / 2 * k2)
        k4 = fault_on(x + RK4_STEP * k3)
        x = x + RK4_STEP / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    np.testing.assert_allclose(smib.clearing_state(t_c), x, rtol=0, atol=RK4_TOLERANCE)
    # The fate brackets the CLI's CCT.
    stable, unstable = cli_json("cct", "--model", SMIB, "--set", "D=0.2")["bracket"]
    assert smib.stable_after_clearing(stable)
    assert not smib.stable_after_clearing(unstable)


# field: where the binding names its argument and the CLI its flag (test_errors.assert_cli_message).
@pytest.mark.parametrize("call, args, field", [
    (lambda m, f: m.zubov(model=f, degree=50), ["zubov", "--degree", "50"], None),
    (lambda m, f: m.zubov(model=f, phi=[1, 0]), ["zubov", "--phi", "1,0"], None),
    (lambda m, f: m.codegen(model=f, precision="half"),
     ["codegen", "--method", "zubov", "--precision", "half", "--out", "x.h"], "precision"),
    (lambda m, f: m.cct(model=f, tolerance=1.0), ["cct", "--tolerance", "1"], None),
    (lambda m, f: m.certify(model=f, method="atrm"), ["certify", "--method", "atrm"], None),
    (lambda m, f: m.certify(model=f, level=0.0), ["certify", "--level", "0"], None),
])
def test_bad_model_argument_raises_the_clis_message(lyapkit, smib, call, args, field):
    with pytest.raises(lyapkit.Error) as error:
        call(lyapkit, smib)
    assert_cli_message(error, *args, "--model", SMIB, "--set", "D=0.2", field=field)


@pytest.mark.parametrize("call, field", [
    (lambda m, f: m.zubov(model=f, rf=1), "rf"),
    (lambda m, f: m.zubov(model=f, rays=100), "rays"),
    (lambda m, f: m.cct(model=f, params=m.Params()), "params"),
    (lambda m, f: m.codegen(model=f, scheme="horner"), "scheme"),
    (lambda m, f: m.certify(model=f, v0=[1, 0, 1]), "v0"),
])
def test_gfl_options_with_a_model_file_are_refused(lyapkit, smib, call, field):
    # As the CLI refuses --rf, --rays, --config and --scheme with --model.
    with pytest.raises(lyapkit.Error, match=f"{field} is an option of the built-in GFL model, "
                                            "not of model smib"):
        call(lyapkit, smib)
