"""Bad arguments raise lyapkit.Error (a ValueError) with the CLI's message, naming the argument
where the CLI names its flag."""
import os

import pytest

from conftest import cli


def assert_cli_message(error, *args, option="", field=None):
    """The CLI's stderr line is the library's message, after `option: ` where the CLI names
    the flag that carried the input (the library names the parameter, not the flag). Where the
    binding's message names its argument `field` ("COMMAND: lang must be ..."), the CLI's names
    the flag ("COMMAND: --lang must be ...") in the same words."""
    run = cli(*args, expect_ok=False)
    assert run.returncode != 0
    message = str(error.value)
    if field:
        assert f": {field} " in message or f": {field}:" in message, message
        message = message.replace(f": {field}", f": --{field}", 1)
    assert run.stderr.strip() == f"lyapkit: {option}{message}"


@pytest.mark.parametrize("call, args, field", [
    (lambda m: m.zubov(degree=50), ["zubov", "--degree", "50"], None),
    (lambda m: m.zubov(phi=[1, 0]), ["zubov", "--phi", "1,0"], "phi"),
    (lambda m: m.zubov(form="u"), ["zubov", "--form", "u"], "form"),
    (lambda m: m.cct(rf=-1), ["cct", "--rf", "-1"], "rf"),
    (lambda m: m.cct(tolerance=1.0), ["cct", "--tolerance", "1"], None),
    (lambda m: m.ablm(approx="bad"), ["ablm", "--approx", "bad"], "approx"),
    (lambda m: m.codegen(lang="x"), ["codegen", "--method", "zubov", "--lang", "x", "--out", "x.h"],
     "lang"),
    (lambda m: m.codegen(name="int"), ["codegen", "--method", "zubov", "--name", "int", "--out", "x.h"],
     None),
    (lambda m: m.sd(omega_lo=5.0), ["sd", "--omega-lo", "5"], None),
    (lambda m: m.atrm(v0=[1, 2]), ["atrm", "--v0", "1,2"], None),
    (lambda m: m.certify(method="sos"), ["certify", "--method", "sos"], None),
    (lambda m: m.certify(phi=[1, 0]), ["certify", "--phi", "1,0"], "phi"),
    (lambda m: m.certify(level=-1.0), ["certify", "--level", "-1"], None),
    (lambda m: m.certify(method="atrm", v0=[1, 2]), ["certify", "--method", "atrm", "--v0", "1,2"],
     None),
    (lambda m: m.atrm(degrees=[6, 60]), ["atrm", "--degrees", "6,60"], None),
    (lambda m: m.simulate(fault_duration=-1), ["simulate", "--fault-duration", "-1"], None),
    (lambda m: m.simulate(fault_duration=0.1, lvrt="maybe"),
     ["simulate", "--fault-duration", "0.1", "--lvrt", "maybe"], "lvrt"),
    (lambda m: m.simulate(fault_duration=0.1, reset="both"),
     ["simulate", "--fault-duration", "0.1", "--reset", "both"], None),
    (lambda m: m.model(m.Params(Ic=3.5)), ["model", "--set", "Ic=3.5"], None),
])
def test_bad_argument_raises_the_clis_message(lyapkit, call, args, field):
    with pytest.raises(lyapkit.Error) as error:
        call(lyapkit)
    assert isinstance(error.value, ValueError)
    assert_cli_message(error, *args, field=field)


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
