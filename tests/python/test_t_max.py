"""t_max= of every binding with a CCT or eCCT equals the CLI's --t-max: at R_f = 23.2 ohm the real
CCT is above 2 s (tests/apps/cli_t_max_test.cpp simulates both sides of it), found with t_max=5
and null, with the reason, without."""
import os

import pytest

from conftest import assert_same, cli_json

GFL_FILE = os.path.join(os.path.dirname(__file__), "..", "..", "models", "gfl.toml")


def test_t_max_finds_a_cct_beyond_two_seconds_as_the_cli(lyapkit):
    gfl = lyapkit.ModelFile.load(GFL_FILE, ["Rf_ohm=23.2"])
    calls = [
        (lyapkit.zubov, {"rf": 23.2}, ["zubov", "--rf", "23.2"], ("phi_terms", "tuned_phi")),
        (lyapkit.certify, {"rf": 23.2}, ["certify", "--rf", "23.2"], ()),
        (lyapkit.ablm, {"rf": 23.2}, ["ablm", "--rf", "23.2"], ("warning",)),
        (lyapkit.zubov, {"model": gfl},
         ["zubov", "--model", GFL_FILE, "--set", "Rf_ohm=23.2"], ()),
        (lyapkit.certify, {"model": gfl},
         ["certify", "--model", GFL_FILE, "--set", "Rf_ohm=23.2"], ()),
    ]
    for call, kwargs, args, unbound in calls:
        want = cli_json(*args, "--t-max", "5")
        for key in unbound:
            want.pop(key)
        got = call(**kwargs, t_max=5)
        assert_same(want, got.to_dict(), " ".join(args))
        assert got.cct > 2 and got.ecct > 2, args
    # Without t_max: null, with the reason, as the CLI.
    want = cli_json("zubov", "--rf", "23.2")
    for key in ("phi_terms", "tuned_phi"):
        want.pop(key)
    got = lyapkit.zubov(rf=23.2)
    assert_same(want, got.to_dict())
    assert got.cct is None and got.ecct is None and not got.conservative
    assert "not known to be conservative" in got.ecct_message


def test_atrm_t_max_equals_the_cli(lyapkit):
    want = cli_json("atrm", "--degrees", "6", "--rf", "23.2", "--t-max", "5")
    got = lyapkit.atrm(degrees=[6], rf=23.2, t_max=5)
    assert_same(want, got.to_dict())
    assert got.cct > 2 and got.ecct > 2 and got.conservative


@pytest.mark.parametrize("call", ["zubov", "certify", "atrm", "ablm"])
def test_bad_t_max_names_the_field(lyapkit, call):
    with pytest.raises(lyapkit.Error, match=r"t_max must be in \(0, 100\] s, got 0"):
        getattr(lyapkit, call)(t_max=0)
