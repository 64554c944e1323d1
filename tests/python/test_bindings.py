"""The bindings against the CLI's --json on the same inputs (SPEC §7), to 1e-12."""
import os
import tempfile

import numpy as np

from conftest import assert_same, cli, cli_json

PAPER_REAL_CCT_RF1 = 0.2235  # s, Table II, X_c = 0.36, R_f = 1 ohm
PAPER_CCT_TOLERANCE = 0.003  # SPEC §1: the model reproduces Table II to about 0.3%
CSV_ROUNDING = 5e-7  # half the last printed digit of simulate's trace CSV (6 decimals)


def test_cct_equals_the_cli_and_the_paper(lyapkit):
    r = lyapkit.cct(rf=1)
    assert_same(cli_json("cct", "--rf", "1"), r.to_dict())
    assert abs(r.cct - PAPER_REAL_CCT_RF1) / PAPER_REAL_CCT_RF1 < PAPER_CCT_TOLERANCE


def test_cct_without_jumps_and_other_parameters_equals_the_cli(lyapkit):
    p = lyapkit.Params(Xc=0.24)
    r = lyapkit.cct(rf=3, params=p, no_jump=True)
    assert_same(cli_json("cct", "--rf", "3", "--set", "Xc=0.24", "--no-jump"), r.to_dict())
    assert r.switching_jumps is False


def test_model_equals_the_cli(lyapkit):
    p = lyapkit.Params().set("Xc", 0.6).set("Ki", "60")
    assert p.Xc == 0.6 and p.Ki == 60.0
    want = cli_json("model", "--set", "Xc=0.6", "--set", "Ki=60")
    assert_same(want, lyapkit.model(p).to_dict())


def test_zubov_equals_the_cli_coefficients_included(lyapkit):
    r = lyapkit.zubov(degree=8, phi=[1, 0, 0.05], rf=0.5)
    want = cli_json("zubov", "--degree", "8", "--phi", "1,0,0.05", "--rf", "0.5")
    for unbound in ("phi_terms", "tuned_phi"):
        want.pop(unbound)
    assert_same(want, r.to_dict())
    assert r.coefficients.shape == (len(want["coefficients"]), 3)


def test_zubov_w_form_in_double_equals_the_cli(lyapkit):
    r = lyapkit.zubov(degree=6, phi=(1, 0, 1), form="w", arithmetic="double")
    want = cli_json("zubov", "--degree", "6", "--phi", "1,0,1", "--form", "w", "--double")
    for unbound in ("phi_terms", "tuned_phi"):
        want.pop(unbound)
    assert_same(want, r.to_dict())


def test_ablm_equals_the_cli(lyapkit):
    for approx in ("ray", "trapezoid", "none"):
        want = cli_json("ablm", "--approx", approx, "--rf", "3")
        want.pop("warning")
        want.pop("paper_ecct", None)
        assert_same(want, lyapkit.ablm(approx=approx, rf=3).to_dict())


def test_sd_equals_the_cli_with_arrays(lyapkit):
    # X_c = 0.31: thin LOS arcs on the lines and no strict omega_cr (its note) — as the CLI's.
    for xc, thin in ((0.24, False), (0.31, True)):
        r = lyapkit.sd(params=lyapkit.Params(Xc=xc), step=1.0)
        want = cli_json("sd", "--set", f"Xc={xc}", "--step", "1")
        assert_same(want, r.to_dict())
        assert all(isinstance(b, np.ndarray) and b.shape[1] == 2 for b in r.boundary)
        assert r.los_fraction.shape == (len(want["los_fraction"]), 2)
        assert (len(r.thin_los_arcs) > 0) == thin and (r.omega_cr_note is not None) == thin
        assert r.omega_cr is None or not thin


def test_codegen_writes_the_clis_header(lyapkit):
    with tempfile.TemporaryDirectory() as tmp:
        cli_file = os.path.join(tmp, "cli.h")
        py_file = os.path.join(tmp, "py.h")
        cli("codegen", "--method", "zubov", "--degree", "6", "--lang", "cpp", "--precision",
            "float", "--name", "pll_v", "--out", cli_file)
        text = lyapkit.codegen(degree=6, lang="cpp", precision="float", name="pll_v",
                               out=py_file)
        with open(cli_file) as f:
            want = f.read()
        with open(py_file) as f:
            assert f.read() == want
        assert text == want


def test_polynomial_is_vectorised_and_matches_its_coefficients(lyapkit):
    V = lyapkit.zubov(degree=10).V
    rng = np.random.default_rng(7)
    x1 = rng.uniform(-1, 1, (4, 5))
    x2 = rng.uniform(-10, 10, (4, 5))
    # Independent evaluation: the sum of the coefficient table's monomials.
    want = sum(c * x1 ** int(i) * x2 ** int(j) for i, j, c in V.coefficients)
    got = V(x1, x2)
    assert got.shape == (4, 5)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)
    assert V(0.0, 0.0) == 0.0
    assert np.asarray(V(x1[0], 0.5)).shape == (5,)  # broadcasting


def test_params_round_trip_and_toml(lyapkit):
    p = lyapkit.Params(Ki=50, phi_I=0.1)
    d = p.to_dict()
    assert d["Ki"] == 50.0 and d["phi_I"] == 0.1 and d["Xc"] == 0.36
    with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
        f.write("Xc = 0.24\nKp = 12\n")
    try:
        q = lyapkit.Params.from_toml(f.name)
        assert (q.Xc, q.Kp) == (0.24, 12.0)
        assert_same(cli_json("model", "--config", f.name)["params"], lyapkit.model(q).to_dict()["params"],
                    "params")
    finally:
        os.unlink(f.name)


def test_atrm_equals_the_cli(lyapkit):
    r = lyapkit.atrm(degrees=[6, 10], rf=1)
    want = cli_json("atrm", "--degrees", "6,10", "--rf", "1")
    assert_same(want, r.to_dict())
    assert len(r.expansions) == 2 and r.expansions[-1]["V"].degree == 10


def test_simulate_equals_the_cli_and_its_trace_csv(lyapkit):
    with tempfile.TemporaryDirectory() as tmp:
        csv = os.path.join(tmp, "trace.csv")
        r = lyapkit.simulate(fault_duration=0.27, reset="omega", degree=8, trace=csv)
        cli_csv = os.path.join(tmp, "cli.csv")
        want = cli_json("simulate", "--fault-duration", "0.27", "--reset", "omega", "--degree",
                        "8", "--trace", cli_csv)
        want["trace_csv"] = csv
        assert_same(want, r.to_dict())
        with open(cli_csv) as f:
            header = f.readline().strip().split(",")
            rows = np.loadtxt(f, delimiter=",")
    # The NumPy columns are the CSV's columns, by name; the CSV prints 6 decimals.
    assert rows.shape[0] == r.trace["t"].size
    for k, name in enumerate(header):
        np.testing.assert_allclose(r.trace[name].astype(float), rows[:, k], rtol=0, atol=CSV_ROUNDING)


def test_zubov_region_lies_on_the_level(lyapkit):
    z = lyapkit.zubov(degree=8)
    x1, x2 = z.region[:, 0] - z.sep_delta, z.region[:, 1]
    np.testing.assert_array_equal(z.region[0], z.region[-1])  # closed
    # On each ray the first crossing of c (bisected), unless V < c up to the search radius
    # (2 pi rad, 60 rad/s: CriticalLevelOptions), where the point lies on that ellipse.
    on_level = np.isclose(z.V(x1, x2), z.c, rtol=1e-9)
    at_radius = np.isclose((x1 / (2 * np.pi)) ** 2 + (x2 / 60.0) ** 2, 1.0)
    assert np.all(on_level | at_radius)
    assert on_level.mean() > 0.5


def test_atrm_regions_lie_on_each_expansions_level(lyapkit):
    r = lyapkit.atrm(degrees=[4, 8])
    for row in r.expansions:
        region = row["region"]
        x1, x2 = region[:, 0] - r.sep_delta, region[:, 1]
        np.testing.assert_array_equal(region[0], region[-1])  # closed
        # As zubov's region: the first crossing of the level on each ray, or the search radius.
        on_level = np.isclose(row["V"](x1, x2), row["level"], rtol=1e-9)
        at_radius = np.isclose((x1 / (2 * np.pi)) ** 2 + (x2 / 60.0) ** 2, 1.0)
        assert np.all(on_level | at_radius)
        assert on_level.mean() > 0.5


def test_ablm_function_and_violations_against_eq_5_and_7(lyapkit):
    r = lyapkit.ablm(approx="ray")
    post = lyapkit.model().stages["post-fault"]
    Pm, Pe, D, th, ds = post["Pm"], post["Pe"], post["D"], post["theta1"], r.sep_delta

    def V(x1, x2):  # eq. (5) with the ray damping term (7), typed here independently
        d = ds + x1
        return (0.5 * x2 ** 2 - Pm * x1 - Pe * (np.cos(d - th) - np.cos(ds - th))
                + D * x2 * np.sin(d - th) + D * (np.cos(d - th) - np.cos(ds - th)) * x2 / x1)

    def vdot(x1, x2):  # ∇V·F with F of eq. (3), central differences
        d = ds + x1
        f1, f2 = x2, Pm - Pe * np.sin(d - th) - D * np.cos(d - th) * x2
        h = 1e-6
        return (V(x1 + h * f1, x2 + h * f2) - V(x1 - h * f1, x2 - h * f2)) / (2 * h)

    x1, x2 = np.array([0.3, -1.0, 2.0]), np.array([2.0, -5.0, 10.0])
    np.testing.assert_allclose(r.V(x1, x2), V(x1, x2), rtol=1e-12)
    assert r.violations.shape[1] == 3 and len(r.violations) > 0  # SPEC §4: ABLM is radical
    v = r.violations
    assert np.all(V(v[:, 0], v[:, 1]) < r.c)
    np.testing.assert_allclose(v[:, 2], vdot(v[:, 0], v[:, 1]), rtol=1e-4)
    assert np.all(v[:, 2] > 0)
    worst = r.lyapunov_violation
    assert worst["vdot"] == v[:, 2].max()
