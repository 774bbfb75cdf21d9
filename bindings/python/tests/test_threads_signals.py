"""The GIL is released while solving, and Ctrl-C (SIGINT) interrupts a long run."""

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import pytest

import gearmesh


def test_gil_is_released_during_a_sweep():
    cfg = gearmesh.default_config()
    cfg["sweep"]["positions_per_cycle"] = 50_000
    pair = gearmesh.GearPair(cfg)
    done = threading.Event()

    def work():
        pair.sweep_torque([40.0, 60.0, 80.0])  # ~0.6 s of solving
        done.set()

    worker = threading.Thread(target=work)
    ticks = 0
    start = time.perf_counter()
    worker.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    elapsed = time.perf_counter() - start
    assert elapsed > 0.1, "the sweep finished too quickly to tell"
    # With the GIL held by the solver this thread could not tick at all until the end.
    # sleep(0.001) ticks at most ~1000/s (measured ~300/s here); 5 % of the ideal is a wide
    # margin on a busy machine, and a held GIL gives ~1 tick.
    assert ticks > 0.05 * elapsed / 0.001, (ticks, elapsed)


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT delivery differs on Windows")
def test_ctrl_c_interrupts_a_long_run():
    script = textwrap.dedent(
        """
        import sys, gearmesh
        cfg = gearmesh.default_config()
        cfg["sweep"]["positions_per_cycle"] = 1_000_000
        pair = gearmesh.GearPair(cfg)
        print("ready", flush=True)
        try:
            pair.sweep_torque([40.0] * 100)   # minutes of solving
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(3)
        sys.exit(0)
        """
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", script], stdout=subprocess.PIPE, text=True
    )
    try:
        assert proc.stdout.readline().strip() == "ready"
        time.sleep(0.3)
        sent = time.perf_counter()
        proc.send_signal(signal.SIGINT)
        rc = proc.wait(timeout=20)
        latency = time.perf_counter() - sent
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.stdout.read().strip() == "interrupted"
    assert rc == 3
    assert latency < 2.0, latency
