"""envsim.welch on arrays much longer than the chunk the binding streams
through the GIL boundary (2**15 samples, or 4 segments if longer): the same
numbers as scipy.signal.welch (rtol 1e-9), the same bits as the CLI's
sample-by-sample stream (`envsim psd`), whatever the input's layout or dtype,
the same errors, and a concurrent writer never changes the result silently."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import scipy.signal as ss

import envsim
from interrupt import ctrl_c_latency
from envsim import _envsim
from test_envelope import envsim_bin

CHUNK = 1 << 15
N = 7 * CHUNK + 12_345  # eight chunks, the last one partial


def _signal(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(n)
    return rng.standard_normal(n) + 0.4 * np.sin(0.07 * t) + 1e-3 * t + 3.0


def _close(a: np.ndarray, b: np.ndarray) -> None:
    np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-12 * float(np.max(np.abs(b))))


CONFIGS = [
    dict(nperseg=4096),
    dict(nperseg=1000, noverlap=900, window="hamming", detrend="linear"),
    dict(nperseg=3333, noverlap=0, window="boxcar", detrend=False, scaling="spectrum"),
    dict(nperseg=777, nfft=1024, window=("tukey", 0.3)),
    dict(nperseg=2**14, noverlap=5000, window="blackman"),  # chunk = 4 segments
    dict(nperseg=512, average="median"),
]


@pytest.mark.parametrize("cfg", CONFIGS)
def test_long_input_equals_scipy(cfg: dict) -> None:
    x = _signal(N, 1)
    f, p = envsim.welch(x, fs=250.0, **cfg)
    f2, p2 = ss.welch(x, fs=250.0, **cfg)
    np.testing.assert_allclose(f, f2, rtol=1e-14)
    _close(p, p2)
    # Two-sided too.
    _, p = envsim.welch(x, fs=250.0, return_onesided=False, **cfg)
    _, p2 = ss.welch(x, fs=250.0, return_onesided=False, **cfg)
    _close(p, p2)


def _cli_args(cfg: dict) -> list[str]:
    args = ["--nperseg", str(cfg["nperseg"])]
    for k in ("noverlap", "nfft", "scaling", "average"):
        if k in cfg:
            args += [f"--{k}", str(cfg[k])]
    if "window" in cfg:
        w = cfg["window"]
        args += ["--window", f"{w[0]}:{w[1]}" if isinstance(w, tuple) else w]
    if "detrend" in cfg:
        args += ["--detrend", "none" if cfg["detrend"] is False else cfg["detrend"]]
    return args


@pytest.mark.parametrize("cfg", CONFIGS[:4] + CONFIGS[5:])
def test_long_input_has_the_bits_of_the_cli_stream(cfg: dict, tmp_path: Path) -> None:
    # The CLI pushes one sample at a time; the binding streams chunks of
    # 2**15: both must give Welch::psd's bits (shortest round-trip text both
    # ways, so the comparison is exact).
    x = _signal(N, 2)
    src = tmp_path / "x.csv"
    src.write_text("z\n" + "\n".join(repr(float(v)) for v in x) + "\n")
    out = subprocess.run(
        [envsim_bin(), "-q", "psd", "--column", "z", "--fs", "250", *_cli_args(cfg), str(src)],
        capture_output=True, text=True, check=True,
    ).stdout
    table = np.array([[float(v) for v in line.split(",")] for line in out.splitlines()[1:]])
    f, p = envsim.welch(x, fs=250.0, **cfg)
    assert np.array_equal(f, table[:, 0])
    assert np.array_equal(p, table[:, 1])


def test_layouts_and_dtypes_give_the_same_bits() -> None:
    base = _signal(3 * N, 3)
    strided = base[::3]  # a non-contiguous float64 view, gathered chunk by chunk
    want = envsim.welch(np.ascontiguousarray(strided), fs=2.0, nperseg=2048)[1]
    assert np.array_equal(envsim.welch(strided, fs=2.0, nperseg=2048)[1], want)
    assert np.array_equal(envsim.welch(strided.tolist(), fs=2.0, nperseg=2048)[1], want)
    assert np.array_equal(envsim.welch(tuple(strided), fs=2.0, nperseg=2048)[1], want)
    _close(want, ss.welch(strided, fs=2.0, nperseg=2048)[1])
    for dtype in (np.float32, np.int32, np.int64):
        xi = (strided * 100).astype(dtype)
        got = envsim.welch(xi, fs=2.0, nperseg=2048)[1]
        assert np.array_equal(got, envsim.welch(xi.astype(np.float64), fs=2.0, nperseg=2048)[1])
        _close(got, ss.welch(xi.astype(np.float64), fs=2.0, nperseg=2048)[1])


def test_errors_are_unchanged_on_long_input() -> None:
    x = _signal(N, 4)
    # A NaN past the first chunks is named by its index in the whole array.
    for at in (5, CHUNK - 1, CHUNK, 5 * CHUNK + 17, N - 1):
        bad = x.copy()
        bad[at] = np.nan
        with pytest.raises(envsim.EnvsimError, match=rf"x\[{at}\]"):
            envsim.welch(bad, fs=1.0, nperseg=4096)
        with pytest.raises(envsim.EnvsimError, match=rf"x\[{at}\]"):
            envsim.welch(bad[::-1][::-1].tolist(), fs=1.0, nperseg=4096)
    # A NaN is reported before the input is found too short.
    bad = x[:100].copy()
    bad[50] = np.inf
    with pytest.raises(envsim.EnvsimError, match=r"x\[50\]"):
        envsim.welch(bad, fs=1.0, nperseg=4096)
    with pytest.raises(envsim.EnvsimError, match="fewer than the 4096"):
        envsim.welch(x[:4095], fs=1.0, nperseg=4096)
    with pytest.raises(envsim.EnvsimError, match=f"fewer than the {N}"):
        envsim.welch(x[: N - 1], fs=1.0, nperseg=N)
    with pytest.raises(envsim.EnvsimError, match="2-D"):
        _envsim.welch(x[:240_000].reshape(-1, 5), fs=1.0)
    with pytest.raises(envsim.EnvsimError, match="fs"):
        envsim.welch(x, fs=-1.0)
    with pytest.raises(envsim.EnvsimError, match="overflowed"):
        envsim.welch(np.tile([1e308, -1e308], N // 2), nperseg=4096)


def test_a_concurrent_writer_never_changes_the_result_silently() -> None:
    # Another thread writes NaN into the array while the call runs. The
    # binding copies a chunk with the GIL held, then transforms it without:
    # the writer can run between chunks, so a chunk not yet read may contain
    # its NaN — then the call refuses it (EnvsimError); a chunk already read
    # is a private copy that no write reaches. Never a different number.
    rng = np.random.default_rng(7)
    x = rng.standard_normal(40 * CHUNK)
    stop = threading.Event()

    def scribble() -> None:
        while not stop.is_set():
            x[::1000] = np.nan
            time.sleep(0)

    outcomes = {"same": 0, "refused": 0}
    for _ in range(3):
        x[:] = rng.standard_normal(x.size)
        want = envsim.welch(x.copy(), fs=1.0, nperseg=4096)[1]
        t = threading.Thread(target=scribble)
        stop.clear()
        t.start()
        try:
            try:
                got = envsim.welch(x, fs=1.0, nperseg=4096)[1]
            except envsim.EnvsimError as e:
                assert "NaN is not finite" in str(e), e
                outcomes["refused"] += 1
            else:
                np.testing.assert_array_equal(got, want)
                outcomes["same"] += 1
        finally:
            stop.set()
            t.join()
    assert sum(outcomes.values()) == 3


RESIZE_DRIVER = textwrap.dedent(
    r"""
    import threading
    import numpy as np
    import envsim

    rng = np.random.default_rng(12)
    outcomes = {"same": 0, "refused": 0}
    for _ in range(6):
        x = rng.standard_normal(100 * 2**15)
        want = envsim.welch(x.copy(), nperseg=4096)[1]
        go = threading.Event()

        def shrink(x=x, go=go):
            go.wait()
            # Frees the buffer the call reads chunk by chunk (a use-after-free
            # if a chunk were read without the GIL or through a stale pointer).
            x.resize(0, refcheck=False)

        t = threading.Thread(target=shrink)
        t.start()
        go.set()
        try:
            got = envsim.welch(x, nperseg=4096)[1]
        except envsim.EnvsimError as e:
            assert "resized" in str(e) or "fewer than" in str(e), e
            outcomes["refused"] += 1
        else:
            assert np.array_equal(got, want)
            outcomes["same"] += 1
        t.join()
        assert x.size == 0
    print(outcomes)
    """
)


def test_resizing_the_input_during_the_call_is_refused_not_a_crash() -> None:
    r = subprocess.run([sys.executable, "-c", RESIZE_DRIVER], capture_output=True, text=True, timeout=600)
    # A crash (SIGSEGV, abort) gives a negative return code.
    assert r.returncode == 0, (r.returncode, r.stderr[-2000:])
    assert "refused" in r.stdout, r.stdout


CTRL_C = textwrap.dedent(
    r"""
    import time
    import numpy as np
    import envsim
    x = np.random.default_rng(1).standard_normal(10**6)
    print("start", flush=True)
    t0 = time.monotonic()
    try:
        # About 10^6 transforms of 4096 points (one per sample): far longer
        # than the test's 30 s if it is not interrupted.
        envsim.welch(x, nperseg=4096, noverlap=4095)
        print("done", flush=True)
    except KeyboardInterrupt:
        print(f"interrupted {time.monotonic() - t0:.3f}", flush=True)
    """
)


def test_ctrl_c_interrupts_a_long_streamed_call() -> None:
    # Signals are checked between chunks, and a chunk holds at most 16
    # segment starts: heavy overlap does not make Ctrl-C wait.
    latency = ctrl_c_latency(CTRL_C)
    print(f"Ctrl-C to KeyboardInterrupt: {latency:.3f} s (process exit included)")
