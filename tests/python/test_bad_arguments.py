"""Every public function of the module against bad arguments (issue 22, item 9): None, wrong
types, NaN, inf, negative, huge, empty text, bad paths, wrong array shapes. Each raises a Python
exception (lyapkit.Error, TypeError or ValueError; a valid but extreme value may also return),
and none crashes the interpreter.

The table runs in one child process (a segfault there is its negative return code, and the
last case it started names the call); each case holds one bad argument, the others valid."""
import math
import os
import subprocess
import sys

MODELS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "models")
SMIB = os.path.join(MODELS, "smib.toml")
VANDERPOL = os.path.join(MODELS, "vanderpol.toml")
GFL_LPF = os.path.join(MODELS, "gfl_pll_lpf.toml")

NAN, INF = math.nan, math.inf

# Bad values by the kind of argument (a number where one must be finite and in range, a count,
# a word from a list, a flag, a list of numbers, a file to read); None only where it is not the
# argument's "not given".
NUMBER = ["x", [1.0], NAN, INF, -INF]
REQUIRED_NUMBER = [None] + NUMBER
POSITIVE = NUMBER + [-1.0, 0.0, 1e308]
COUNT = ["x", 1.5, -1, 0, 10**6, 2**70]
WORD = [None, 1, "", "nonsense"]
FLAG = [None, "yes", 2]
VECTOR3 = ["x", [], [1.0, 2.0], [NAN, 0.0, 0.05], [INF, 0.0, 0.05], [[1.0, 0.0, 0.05]]]
READ_PATH = [None, 1, "", "/nonexistent/lyapkit/file", "/dev/zero", "/"]
WRITE_PATH = [1, "", "/nonexistent/lyapkit/out", "/"]
PARAMS = ["x", 1, {}]
MODEL_FILE = ["x", 1, {}]
STAGE = [None, 1, "", "during"]


def cases():
    """(label, call(lyapkit, context), raises) per bad argument; context from make_context;
    raises: the exceptions the call must raise, by name (empty: lyapkit.Error, TypeError or
    ValueError, or it may return: a valid but extreme value)."""
    table = []

    def add(function, argument, values, call, raises=("Error", "TypeError", "ValueError")):
        for v in values:
            table.append((f"{function}({argument}={v!r})",
                          lambda m, c, v=v, call=call: call(m, c, v), raises))

    add("model", "params", PARAMS, lambda m, c, v: m.model(v))
    add("cct", "model", MODEL_FILE, lambda m, c, v: m.cct(model=v))
    add("cct", "rf", POSITIVE, lambda m, c, v: m.cct(rf=v))
    add("cct", "params", PARAMS, lambda m, c, v: m.cct(params=v))
    add("cct", "no_jump", FLAG, lambda m, c, v: m.cct(no_jump=v))
    add("cct", "tolerance", POSITIVE + [None], lambda m, c, v: m.cct(tolerance=v))
    add("cct", "t_max", POSITIVE + [None], lambda m, c, v: m.cct(t_max=v))
    add("cct(model)", "no_jump", FLAG, lambda m, c, v: m.cct(model=c["smib"], no_jump=v))
    add("cct(model)", "tolerance", POSITIVE, lambda m, c, v: m.cct(model=c["smib"], tolerance=v))
    add("cct(model)", "t_max", POSITIVE, lambda m, c, v: m.cct(model=c["smib"], t_max=v))
    for option in ["delta_left", "delta_right", "omega_lo", "omega_hi"]:
        add("sd", option, NUMBER + [1e308, -1e308],
            lambda m, c, v, option=option: m.sd(**{option: v}))
    add("sd", "step", NUMBER + [-1.0, 0.0], lambda m, c, v: m.sd(step=v))
    add("sd", "los_tolerance", POSITIVE + [2.0], lambda m, c, v: m.sd(los_tolerance=v))
    add("sd", "params", PARAMS, lambda m, c, v: m.sd(params=v))
    add("zubov", "model", MODEL_FILE, lambda m, c, v: m.zubov(model=v))
    add("zubov", "degree", COUNT, lambda m, c, v: m.zubov(degree=v, uncertified=True))
    add("zubov", "phi", VECTOR3, lambda m, c, v: m.zubov(phi=v, degree=4, uncertified=True))
    add("zubov", "rf", POSITIVE, lambda m, c, v: m.zubov(rf=v, degree=4, uncertified=True))
    add("zubov", "params", PARAMS, lambda m, c, v: m.zubov(params=v, degree=4))
    add("zubov", "form", WORD, lambda m, c, v: m.zubov(form=v, degree=4, uncertified=True))
    add("zubov", "arithmetic", WORD,
        lambda m, c, v: m.zubov(arithmetic=v, degree=4, uncertified=True))
    add("zubov", "rays", COUNT, lambda m, c, v: m.zubov(rays=v, degree=4, uncertified=True))
    add("zubov", "uncertified", FLAG, lambda m, c, v: m.zubov(degree=4, uncertified=v))
    add("zubov", "t_max", POSITIVE, lambda m, c, v: m.zubov(degree=4, uncertified=True, t_max=v))
    add("zubov(model)", "degree", COUNT,
        lambda m, c, v: m.zubov(model=c["smib"], degree=v, uncertified=True))
    add("zubov(model)", "phi", VECTOR3[:2] + [[NAN, 0.0, 0.05], [1.0, 0.0, -1.0]],
        lambda m, c, v: m.zubov(model=c["smib"], phi=v, degree=4, uncertified=True))
    add("zubov(model)", "form", WORD,
        lambda m, c, v: m.zubov(model=c["smib"], form=v, degree=4, uncertified=True))
    add("ablm", "approx", WORD, lambda m, c, v: m.ablm(approx=v))
    add("ablm", "rf", POSITIVE, lambda m, c, v: m.ablm(rf=v))
    add("ablm", "params", PARAMS, lambda m, c, v: m.ablm(params=v))
    add("ablm", "t_max", POSITIVE, lambda m, c, v: m.ablm(t_max=v))
    codegen = dict(degree=4, uncertified=True)
    add("codegen", "model", MODEL_FILE, lambda m, c, v: m.codegen(model=v, **codegen))
    add("codegen", "degree", COUNT, lambda m, c, v: m.codegen(degree=v, uncertified=True))
    add("codegen", "phi", VECTOR3, lambda m, c, v: m.codegen(phi=v, **codegen))
    add("codegen", "rf", POSITIVE, lambda m, c, v: m.codegen(rf=v, **codegen))
    for option in ["lang", "precision", "name", "scheme", "arithmetic"]:
        add("codegen", option, [1, "", "int", "a b", "x */ y"] + ([] if option == "name" else ["c99"]),
            lambda m, c, v, option=option: m.codegen(**{option: v}, **codegen))
    add("codegen", "wrap", FLAG[1:], lambda m, c, v: m.codegen(wrap=v, **codegen))
    add("codegen", "rays", COUNT, lambda m, c, v: m.codegen(rays=v, **codegen))
    add("codegen", "out", WRITE_PATH, lambda m, c, v: m.codegen(out=v, **codegen))
    add("codegen", "uncertified", FLAG, lambda m, c, v: m.codegen(degree=4, uncertified=v))
    add("codegen(model)", "name", [1, "", "int", "a b"],
        lambda m, c, v: m.codegen(model=c["smib"], name=v, **codegen))
    add("codegen(model)", "out", WRITE_PATH,
        lambda m, c, v: m.codegen(model=c["smib"], out=v, **codegen))
    add("atrm", "v0", VECTOR3, lambda m, c, v: m.atrm(v0=v, degrees=[4]))
    add("atrm", "k0", POSITIVE, lambda m, c, v: m.atrm(k0=v, degrees=[4]))
    add("atrm", "degrees", ["x", [], [1], [-4], [4, 2**70], [4.5], [10**6]],
        lambda m, c, v: m.atrm(degrees=v))
    add("atrm", "rf", POSITIVE, lambda m, c, v: m.atrm(rf=v, degrees=[4]))
    add("atrm", "margin", POSITIVE, lambda m, c, v: m.atrm(margin=v, degrees=[4]))
    add("atrm", "t_max", POSITIVE, lambda m, c, v: m.atrm(degrees=[4], t_max=v))
    add("certify", "model", MODEL_FILE, lambda m, c, v: m.certify(model=v))
    add("certify", "method", WORD, lambda m, c, v: m.certify(method=v))
    add("certify", "degree", COUNT, lambda m, c, v: m.certify(degree=v))
    add("certify", "phi", VECTOR3, lambda m, c, v: m.certify(phi=v, degree=4))
    add("certify", "v0", VECTOR3, lambda m, c, v: m.certify(method="atrm", v0=v, degrees=[4]))
    add("certify", "k0", POSITIVE,
        lambda m, c, v: m.certify(method="atrm", k0=v, degrees=[4]))
    add("certify", "degrees", ["x", [], [1], [2**70]],
        lambda m, c, v: m.certify(method="atrm", degrees=v))
    add("certify", "level", NUMBER + [-1.0, 0.0], lambda m, c, v: m.certify(level=v, degree=4))
    # A level too small to grid (it crashed the 2-state prover): not decided, or an error.
    add("certify", "level", [1e-50, 5e-324], lambda m, c, v: m.certify(level=v, degree=4),
        raises=())
    add("certify", "rf", POSITIVE, lambda m, c, v: m.certify(rf=v, degree=4))
    add("certify", "params", PARAMS, lambda m, c, v: m.certify(params=v, degree=4))
    add("certify", "search", FLAG, lambda m, c, v: m.certify(search=v, degree=4))
    add("certify", "t_max", POSITIVE, lambda m, c, v: m.certify(degree=4, t_max=v))
    add("certify(model)", "method", WORD, lambda m, c, v: m.certify(model=c["smib"], method=v))
    add("certify(model)", "degree", COUNT, lambda m, c, v: m.certify(model=c["smib"], degree=v))
    add("certify(model)", "level", NUMBER + [-1.0, 0.0],
        lambda m, c, v: m.certify(model=c["smib"], level=v, degree=4))
    add("certify(model)", "level", [1e-50, 5e-324],
        lambda m, c, v: m.certify(model=c["smib"], level=v, degree=4), raises=())
    add("certify(model)", "phi", VECTOR3[:2] + [[NAN, 0.0, 0.05]],
        lambda m, c, v: m.certify(model=c["smib"], phi=v, degree=4))
    add("simulate", "fault_duration", REQUIRED_NUMBER + [-1.0, 1e308],
        lambda m, c, v: m.simulate(fault_duration=v))
    simulate = dict(fault_duration=0.1, degree=4)
    for option in ["reset", "lvrt", "limiter"]:
        add("simulate", option, WORD[1:] if option == "limiter" else WORD,
            lambda m, c, v, option=option: m.simulate(**{option: v}, **simulate))
    for option, values in [("fault_start", NUMBER + [-1.0, 1e308]), ("t_end", POSITIVE),
                           ("omega_reset", NUMBER + [1e308])]:
        add("simulate", option, values,
            lambda m, c, v, option=option: m.simulate(**{option: v}, **simulate))
    add("simulate", "degree", COUNT, lambda m, c, v: m.simulate(fault_duration=0.1, degree=v))
    add("simulate", "phi", VECTOR3, lambda m, c, v: m.simulate(phi=v, **simulate))
    add("simulate", "rays", COUNT, lambda m, c, v: m.simulate(rays=v, **simulate))
    add("simulate", "params", PARAMS, lambda m, c, v: m.simulate(params=v, **simulate))
    add("simulate", "trace", WRITE_PATH, lambda m, c, v: m.simulate(trace=v, **simulate))
    add("Params", "Xc", ["x", None, [1.0], NAN, INF], lambda m, c, v: m.Params(Xc=v))
    # A value out of its range is refused where the parameters are used (Params.validate).
    add("model(Params)", "Xc", [-1e3, 1e308], lambda m, c, v: m.model(m.Params(Xc=v)))
    add("Params", "key", [None, 1, "", "Foo"], lambda m, c, v: m.Params(**{str(v): 1.0}))
    add("Params.set", "key", [None, 1, "", "Foo"], lambda m, c, v: m.Params().set(v, 1.0))
    add("Params.set", "value", ["x", None, NAN, -INF], lambda m, c, v: m.Params().set("Ki", v))
    add("model(Params.set)", "value", [1e308], lambda m, c, v: m.model(m.Params().set("Ki", v)))
    add("Params.Kp", "value", ["x", None, NAN, INF],
        lambda m, c, v: setattr(m.Params(), "Kp", v))
    add("Params.from_toml", "path", READ_PATH, lambda m, c, v: m.Params.from_toml(v))
    add("Polynomial", "x1", [None, "x", [None], {}, object()], lambda m, c, v: c["V2"](v, 0.1))
    add("Polynomial", "x2", [None, "x", [[1.0], [None]]], lambda m, c, v: c["V2"](0.1, v))
    add("Polynomial", "(x1, x2)", [(None, None), ([1.0, 2.0], [1.0, 2.0, 3.0])],
        lambda m, c, v: c["V2"](*v))
    add("Polynomial.gradient", "x1", [None, "x", [1.0]],
        lambda m, c, v: c["V2"].gradient(v, 0.1))
    add("Polynomial.gradient", "y", [None, "x", [1.0], [1.0, 2.0, 3.0]],
        lambda m, c, v: c["VN"].gradient(v))
    # (x1, x2) are the states of a 2-state V only.
    add("Polynomial", "(x1, x2) of 3 states", [(0.1, 0.2)], lambda m, c, v: c["V3"](*v))
    add("AblmFunction", "x1", [None, "x", [None]], lambda m, c, v: c["ablm"](v, 0.1))
    add("Polynomial", "y", [None, "x", 1.0, [], [1.0], [[1.0, 2.0, 3.0]], [None, None],
                            [[1.0], [2.0]], object()],
        lambda m, c, v: c["VN"](v))
    add("ModelFile.load", "path", READ_PATH, lambda m, c, v: m.ModelFile.load(v))
    add("ModelFile.load", "overrides", ["D=0.2", [None], [1], ["D"], ["D=x"], ["Foo=1"],
                                        ["D=nan"]],
        lambda m, c, v: m.ModelFile.load(SMIB, v))
    add("ModelFile.parameters", "stage", STAGE, lambda m, c, v: c["smib"].parameters(v))
    add("ModelFile.derived", "stage", STAGE, lambda m, c, v: c["smib"].derived(v))
    add("ModelFile.rhs", "x", [None, "x", [], [1.0], [1.0, 2.0, 3.0], [[1.0, 2.0]], [None, 1.0]],
        lambda m, c, v: c["smib"].rhs(v))
    add("ModelFile.rhs", "stage", STAGE, lambda m, c, v: c["smib"].rhs([0.1, 0.0], v))
    for method in ["clearing_state", "stable_after_clearing"]:
        add(f"ModelFile.{method}", "t_c", REQUIRED_NUMBER + [-1.0, 1e308],
            lambda m, c, v, method=method: getattr(c["smib"], method)(v))
        add(f"ModelFile.{method}", "no_jump", FLAG,
            lambda m, c, v, method=method: getattr(c["smib"], method)(0.1, v))
    add("Result", "field", ["cctt", ""], lambda m, c, v: getattr(c["ablm_result"], v),
        raises=("AttributeError",))
    return table


def make_context(m):
    """The valid objects the cases call methods on."""
    ablm = m.ablm()
    return {"smib": m.ModelFile.load(SMIB),
            "V2": m.zubov(degree=4, uncertified=True).V,
            "VN": m.zubov(model=m.ModelFile.load(VANDERPOL), degree=4, uncertified=True).V,
            "V3": m.zubov(model=m.ModelFile.load(GFL_LPF), degree=4, uncertified=True).V,
            "ablm": ablm.V,
            "ablm_result": ablm}


def run_table(first=0):
    """Runs the cases from `first` on, printing `start K LABEL` before and `ok K` or
    `bad K WHY` after each."""
    import lyapkit as m
    context = make_context(m)
    table = cases()
    classes = {"Error": m.Error, "TypeError": TypeError, "ValueError": ValueError,
               "AttributeError": AttributeError}
    for k in range(first, len(table)):
        label, call, raises = table[k]
        allowed = tuple(classes[name] for name in raises or ("Error", "TypeError", "ValueError"))
        print(f"start {k} {label}", flush=True)
        try:
            call(m, context)
        except allowed:
            print(f"ok {k}", flush=True)
        except BaseException as e:  # pylint: disable=broad-except
            print(f"bad {k} raised {type(e).__name__}: {e}", flush=True)
        else:
            print(f"bad {k} raised nothing" if raises else f"ok {k}", flush=True)


def test_every_bad_argument_raises_and_none_crashes():
    run = subprocess.run([sys.executable, os.path.abspath(__file__)], capture_output=True,
                         text=True, timeout=300)
    lines = run.stdout.splitlines()
    started = [line for line in lines if line.startswith("start ")]
    assert run.returncode == 0, (f"the table's process ended with {run.returncode} in "
                                 f"{started[-1] if started else 'its set-up'}\n{run.stderr}")
    bad = [line for line in lines if line.startswith("bad ")]
    labels = {line.split()[1]: line for line in started}
    assert not bad, "\n".join(f"{labels[b.split()[1]]}: {b}" for b in bad)
    assert len(started) == len(cases()) == len([l for l in lines if l.startswith("ok ")])


if __name__ == "__main__":
    run_table(int(sys.argv[1]) if len(sys.argv) > 1 else 0)
