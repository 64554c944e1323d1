"""lyapkit.certify equals `lyapkit certify --json` on the same inputs (issue 11's command), with
the outcome words of issue 21: certified, refuted (with a counterexample) or not decided."""
from conftest import assert_same, cli_json


def test_certify_zubov_equals_the_cli(lyapkit):
    want = cli_json("certify", "--method", "zubov", "--degree", "8", "--phi", "1,0,0.05")
    got = lyapkit.certify(method="zubov", degree=8, phi=[1, 0, 0.05])
    assert_same(want, got.to_dict())
    assert got.certified and got.c_certified >= 0.98 * got.c_verified
#V is the candidate, in shifted coordinates : 0 at the SEP.
    assert got.V(0.0, 0.0) == 0.0


def test_certify_atrm_at_a_given_level_without_search_equals_the_cli(lyapkit):
    want = cli_json("certify", "--method", "atrm", "--degrees", "6", "--no-search")
    got = lyapkit.certify(method="atrm", degrees=[6], search=False)
    assert_same(want, got.to_dict())
    assert got.proofs == 1


def test_certify_refuted_names_its_counterexample_as_the_cli(lyapkit):
    want = cli_json("certify", "--method", "zubov", "--degree", "16", "--level", "0.86", "--no-search")
    got = lyapkit.certify(method="zubov", degree=16, level=0.86, search=False)
    assert_same(want, got.to_dict())
    assert got.decision == "refuted" and not got.certified and got.c_refuted == 0.86
    x = got.counterexample
#The point is in{V <= c } and V is the candidate : its double value agrees with the balls.
    assert x["v"][1] <= 0.86 and x["vdot"][0] > 0
    assert x["v"][0] - 1e-12 <= got.V(*x["point"]) <= x["v"][1] + 1e-12


def test_atrm_certified_is_the_provers_decision_at_kp5(lyapkit):
    r = lyapkit.atrm(params=lyapkit.Params(Kp=5))
    assert r.sampled and r.certified and r.decision == "certified"
    assert r.certify["level"] == r.level and r.certify["decision"] == "certified"
    assert r.conservative and r.ecct <= r.cct
