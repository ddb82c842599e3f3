#!/usr/bin/env python3
"""Ride comfort against scipy, side by side in one process (called by ``make compare``).

Weighting + every metric of ``envsim.comfort`` on 10^7 samples at 1 kHz (Wk,
tau = 1 s, MSDV with Wf), one core, against ``scipy.signal.sosfilt`` with the
same sections (``envsim.weighting_sos``) plus numpy metrics written as the
fastest honest numpy program (the running window by a cumulative sum, not the
test oracle's O(n L) convolution; the exponential mean by ``lfilter``). Both
sides are first checked equal to the oracle of tests/python/test_comfort.py
(rel 1e-9). Issue target: >= 6x (goal 10x), judged on the wall-time ratio;
the on-CPU ratio (``time.process_time``, which other jobs on a shared
machine do not inflate) is printed beside it, with the CPU model and load.

Usage: python benches/comfort_scipy.py [--quick]
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np
import scipy.signal as ss

import envsim

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "tests", "python"))
from floor_pairs import cpu_model  # noqa: E402
from test_comfort import _numpy_metrics  # noqa: E402

TARGET, GOAL = 6.0, 10.0


def clock(fn) -> tuple[float, float]:
    """Wall time and on-CPU time (all threads) of one call of ``fn``, s."""
    w0, c0 = time.perf_counter(), time.process_time()
    fn()
    return time.perf_counter() - w0, time.process_time() - c0


def best_pairs(fa, fb, repeat: int = 3) -> tuple[tuple[float, float], tuple[float, float]]:
    """Best wall and on-CPU times of ``fa`` and of ``fb``, timed in turn
    (a, b, a, b, ...) so that a change of load falls on both."""
    runs = [(clock(fa), clock(fb)) for _ in range(repeat)]
    return tuple(tuple(min(r[k][i] for r in runs) for i in range(2)) for k in range(2))


def numpy_comfort(x: np.ndarray, fs: float, sos_w: np.ndarray, sos_f: np.ndarray, tau: float = 1.0) -> dict:
    """The metrics of ``envsim.comfort`` with scipy and numpy, as fast as they go."""
    y = ss.sosfilt(sos_w, x)
    yf = ss.sosfilt(sos_f, x)
    y2 = y * y
    n, length = len(y), int(round(tau * fs))
    c = np.cumsum(y2)
    win = c.copy()
    win[length:] -= c[:-length]
    lin = np.sqrt(np.maximum(win, 0.0) / length)
    d = np.exp(-1 / (tau * fs))
    expo = np.sqrt(ss.lfilter([1 - d], [1, -d], y2))
    a_w = np.sqrt(c[-1] / n)
    vdv = (np.dot(y2, y2) / fs) ** 0.25
    return {
        "a_w": a_w,
        "vdv": vdv,
        "mtvv_linear": lin.max(),
        "mtvv_exponential": expo.max(),
        "crest_factor": np.abs(y).max() / a_w,
        "msdv": np.sqrt(np.dot(yf, yf) / fs),
    }


def main() -> int:
    quick = "--quick" in sys.argv[1:]
    fs, n = 1000.0, 10**6 if quick else 10**7
    rng = np.random.default_rng(1)
    t = np.arange(n) / fs
    x = 0.5 * np.sin(2 * np.pi * 4.0 * t) + 0.3 * rng.standard_normal(n)
    sos_w, sos_f = envsim.weighting_sos("Wk", fs), envsim.weighting_sos("Wf", fs)
    ours = envsim.comfort(x, fs)
    fast = numpy_comfort(x, fs, sos_w, sos_f)
    oracle = _numpy_metrics(x[: 10**6], fs, "Wk", 1.0)
    check = envsim.comfort(x[: 10**6], fs)
    for k, v in oracle.items():
        assert abs(check[k] / v - 1) < 1e-9, (k, check[k], v)
    for k, v in fast.items():
        assert abs(ours[k] / v - 1) < 1e-9, (k, ours[k], v)
    sections = sos_w.shape[0] + sos_f.shape[0]
    load0 = os.getloadavg()[0]
    (te, ce), (tr, cr) = best_pairs(lambda: envsim.comfort(x, fs), lambda: numpy_comfort(x, fs, sos_w, sos_f))
    load1 = os.getloadavg()[0]
    ratio = tr / te
    verdict = "PASS" if ratio >= TARGET else "FAIL"
    print(f"comfort: {n} samples at {fs:g} Hz, Wk + Wf ({sections} sections), all metrics")
    print(f"  CPU: {cpu_model()}, {os.cpu_count()} cores; load average {load0:.2f} before, {load1:.2f} after")
    print(f"  envsim.comfort {te * 1e3:9.1f} ms   scipy sosfilt + numpy {tr * 1e3:9.1f} ms   ratio {ratio:5.1f}x  "
          f"(target >= {TARGET:g}x: {verdict}; goal {GOAL:g}x)")
    print(f"  on-CPU time    {ce * 1e3:9.1f} ms                         {cr * 1e3:9.1f} ms   ratio {cr / ce:5.1f}x")
    print(f"  envsim: {te * 1e9 / n:.2f} ns/sample wall, {ce * 1e9 / n:.2f} on-CPU")
    return 0


if __name__ == "__main__":
    sys.exit(main())
