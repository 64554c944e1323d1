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
    # Holding the GIL inside the call would stop this thread for the whole call: one gap
    # between its ticks as long as the call. Released, the gaps are thread switches (ms).
    inside = [t0] + [t for t in ticks if t0 < t < t1] + [t1]
    longest = max(b - a for a, b in zip(inside, inside[1:]))
    assert longest < 0.5 * (t1 - t0), f"main thread stalled {longest:.3f} s of a {t1 - t0:.3f} s call"
