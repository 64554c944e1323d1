"""Bad arguments raise lyapkit.Error (a ValueError) with the CLI's message."""
import os

import pytest

from conftest import cli


def assert_cli_message(error, *args, option=""):
    """The CLI's stderr line is the library's message, after `option: ` where the CLI names
    the flag that carried the input (the library names the parameter, not the flag)."""
    run = cli(*args, expect_ok=False)
    assert run.returncode != 0
    assert run.stderr.strip() == f"lyapkit: {option}{error.value}"


@pytest.mark.parametrize("call, args", [
    (lambda m: m.zubov(degree=50), ["zubov", "--degree", "50"]),
    (lambda m: m.zubov(phi=[1, 0]), ["zubov", "--phi", "1,0"]),
    (lambda m: m.zubov(form="u"), ["zubov", "--form", "u"]),
    (lambda m: m.cct(rf=-1), ["cct", "--rf", "-1"]),
    (lambda m: m.cct(tolerance=1.0), ["cct", "--tolerance", "1"]),
    (lambda m: m.ablm(approx="bad"), ["ablm", "--approx", "bad"]),
    (lambda m: m.codegen(lang="x"), ["codegen", "--method", "zubov", "--lang", "x", "--out", "x.h"]),
    (lambda m: m.codegen(name="int"), ["codegen", "--method", "zubov", "--name", "int", "--out", "x.h"]),
    (lambda m: m.sd(omega_lo=5.0), ["sd", "--omega-lo", "5"]),
    (lambda m: m.atrm(v0=[1, 2]), ["atrm", "--v0", "1,2"]),
    (lambda m: m.certify(method="sos"), ["certify", "--method", "sos"]),
    (lambda m: m.certify(phi=[1, 0]), ["certify", "--phi", "1,0"]),
    (lambda m: m.certify(level=-1.0), ["certify", "--level", "-1"]),
    (lambda m: m.certify(method="atrm", v0=[1, 2]), ["certify", "--method", "atrm", "--v0", "1,2"]),
    (lambda m: m.atrm(degrees=[6, 60]), ["atrm", "--degrees", "6,60"]),
    (lambda m: m.simulate(fault_duration=-1), ["simulate", "--fault-duration", "-1"]),
    (lambda m: m.simulate(fault_duration=0.1, lvrt="maybe"),
     ["simulate", "--fault-duration", "0.1", "--lvrt", "maybe"]),
    (lambda m: m.simulate(fault_duration=0.1, reset="both"),
     ["simulate", "--fault-duration", "0.1", "--reset", "both"]),
    (lambda m: m.model(m.Params(Ic=3.5)), ["model", "--set", "Ic=3.5"]),
])
def test_bad_argument_raises_the_clis_message(lyapkit, call, args):
    with pytest.raises(lyapkit.Error) as error:
        call(lyapkit)
    assert isinstance(error.value, ValueError)
    assert_cli_message(error, *args)


def test_missing_result_field_is_an_attribute_error(lyapkit):
    r = lyapkit.ablm()
    with pytest.raises(AttributeError, match="no field 'cctt'"):
        r.cctt


# A parameter override: the binding's message is the library's, the CLI's adds `--set: `.
# (Params(Foo=1) reads the number 1 as its round-trip text "1.0".)
@pytest.mark.parametrize("call, args", [
    (lambda m: m.model(m.Params(Foo=1)), ["model", "--set", "Foo=1.0"]),
    (lambda m: m.model(m.Params(Xc="abc")), ["model", "--set", "Xc=abc"]),
])
def test_bad_override_raises_the_librarys_message(lyapkit, call, args):
    with pytest.raises(lyapkit.Error) as error:
        call(lyapkit)
    assert str(error.value).startswith("parameter override '")
    assert_cli_message(error, *args, option="--set: ")


# Issue 22, item 8: an exception of the library that is not a lyapkit::Error (here CLN's
# floating-point underflow) reaches Python as lyapkit.Error with the CLI's message, not as
# RuntimeError.
def test_other_library_exceptions_raise_lyapkit_error(lyapkit, tmp_path):
    with pytest.raises(lyapkit.Error) as error:
        lyapkit.zubov(phi=[1e-308, 0, 1e-308], degree=4, uncertified=True)
    assert_cli_message(error, "zubov", "--phi", "1e-308,0,1e-308", "--degree", "4",
                       "--uncertified")
    smib = os.path.join(os.path.dirname(__file__), "..", "..", "models", "smib.toml")
    with open(smib) as f:
        text = f.read()
    assert "\nM = 0.1 " in text
    path = tmp_path / "tiny_inertia.toml"
    path.write_text(text.replace("\nM = 0.1 ", "\nM = 1e-308 "))
    with pytest.raises(lyapkit.Error) as error:
        lyapkit.ModelFile.load(str(path))
    assert_cli_message(error, "zubov", "--model", str(path))
