"""Ctrl-C during a long call (issue 22, item 9): certify(model=...) raises KeyboardInterrupt
within a second of SIGINT, and the module works on after it."""
import os
import signal
import subprocess
import sys
import time

MODELS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "models")

# The 3-state filter model's certificate takes about 20 s (18 proofs); SIGINT comes after 1 s.
CHILD = """
import sys, lyapkit
lpf, smib = (lyapkit.ModelFile.load(p) for p in sys.argv[1:3])
print("ready", flush=True)
try:
    lyapkit.certify(model=lpf)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
print("after:", lyapkit.certify(model=smib, degree=4, search=False).decision, flush=True)
"""


def test_sigint_stops_a_model_certify_within_a_second():
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, os.path.join(MODELS, "gfl_pll_lpf.toml"),
         os.path.join(MODELS, "smib.toml")], stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline() == "ready\n"
        time.sleep(1.0)
        child.send_signal(signal.SIGINT)
        sent = time.monotonic()
        line = child.stdout.readline()
        latency = time.monotonic() - sent
        rest = child.communicate(timeout=60)[0]
    finally:
        child.kill()
    assert line == "interrupted\n", line + rest
    assert latency < 2.0, f"KeyboardInterrupt {latency:.2f} s after SIGINT"
    assert rest == "after: certified\n"
    assert child.returncode == 0
