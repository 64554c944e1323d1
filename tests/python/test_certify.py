"""lyapkit.certify equals `lyapkit certify --json` on the same inputs (issue 11's command)."""
from conftest import assert_same, cli_json


def test_certify_zubov_equals_the_cli(lyapkit):
    want = cli_json("certify", "--method", "zubov", "--degree", "8", "--phi", "1,0,0.05")
    got = lyapkit.certify(method="zubov", degree=8, phi=[1, 0, 0.05])
    assert_same(want, got.to_dict())
    assert got.certified and got.c_certified >= 0.98 * got.c_verified
    # V is the candidate, in shifted coordinates: 0 at the SEP.
    assert got.V(0.0, 0.0) == 0.0


def test_certify_atrm_at_a_given_level_without_search_equals_the_cli(lyapkit):
    want = cli_json("certify", "--method", "atrm", "--degrees", "6", "--no-search")
    got = lyapkit.certify(method="atrm", degrees=[6], search=False)
    assert_same(want, got.to_dict())
    assert got.proofs == 1
