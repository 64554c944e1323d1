"""Long calls release the GIL: Python code of another thread runs while they compute."""
import threading
import time


def test_other_threads_run_during_a_long_call(lyapkit):
    window = []

    def work():
        t0 = time.perf_counter()
        lyapkit.zubov(degree=20)
        window.extend([t0, time.perf_counter()])

    worker = threading.Thread(target=work)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    t0, t1 = window
    # Holding the GIL inside the call would stop this thread for the whole call, but for the
    # interpreter's switch interval (5 ms) before the call enters C++: no tick in the middle
    # half of a call of 40 ms or more. Released, this thread ticks on through it (counted as a
    # share, not as a largest gap, so that a loaded machine descheduling it now and then
    # does not fail the test).
    assert t1 - t0 > 0.04, f"the call took {t1 - t0:.3f} s: too short to tell"
    middle = [t for t in ticks if t0 + 0.25 * (t1 - t0) < t < t1 - 0.25 * (t1 - t0)]
    assert middle, f"main thread stalled through the middle of a {t1 - t0:.3f} s call"
