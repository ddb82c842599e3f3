"""Ctrl-C during a long call: the tests that run a script in a child
process, wait for it to print ``start``, send it SIGINT and expect it to
print ``interrupted`` (its ``KeyboardInterrupt`` handler) and exit 0."""

from __future__ import annotations

import signal
import subprocess
import sys
import time


def ctrl_c_latency(script: str) -> float:
    """Runs ``script`` with this Python, interrupts it one second after it
    printed ``start`` and returns the seconds from the signal to its exit."""
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout is not None
    assert p.stdout.readline().strip() == "start"
    time.sleep(1.0)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        p.kill()
        raise AssertionError("the call was not interrupted within 30 s") from None
    latency = time.monotonic() - sent
    assert p.returncode == 0, err
    assert out.startswith("interrupted"), (out, err)
    return latency
