"""envsim.weighting_response / weight / comfort against scipy: the analog
definition through scipy.signal.freqs, the sections through scipy.signal.sosfilt
and sosfreqz, the metrics recomputed with numpy."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
import scipy.signal as ss

import envsim

Q = 1 / np.sqrt(2)
# SPEC §13 / ISO 8041-1 Table 3: f1, f2, (f3, f4, Q4), (f5, Q5, f6, Q6), K.
PARAMS = {
    "Wk": (0.4, 100, (12.5, 12.5, 0.63), (2.37, 0.91, 3.35, 0.91), 1.0),
    "Wd": (0.4, 100, (2.0, 2.0, 0.63), None, 1.0),
    "Wf": (0.08, 0.63, (np.inf, 0.25, 0.86), (0.0625, 0.80, 0.1, 0.80), 1.0),
    "Wc": (0.4, 100, (8.0, 8.0, 0.63), None, 1.0),
    "We": (0.4, 100, (1.0, 1.0, 0.63), None, 1.0),
    "Wj": (0.4, 100, None, (3.75, 0.91, 5.32, 0.91), 1.0),
    "Wb": (0.4, 100, (16, 16, 0.55), (2.5, 0.9, 4.0, 0.95), 1.024),
    "Wm": (10**-0.1, 100, (5.684, 5.684, 0.5), None, 1.0),
}
LOW_EDGE = {"Wf": 10**-1.05, "Wm": 10**-0.05}


def analog_ba(name: str) -> tuple[np.ndarray, np.ndarray]:
    """The weighting as one analog transfer function b(s)/a(s) (numpy polynomials)."""
    f1, f2, t, step, k = PARAMS[name]
    w = lambda f: 2 * np.pi * f  # noqa: E731
    b, a = np.array([k]), np.array([1.0])
    stages = [([1, 0, 0], [1, w(f1) / Q, w(f1) ** 2]), ([w(f2) ** 2], [1, w(f2) / Q, w(f2) ** 2])]
    if t is not None:
        f3, f4, q4 = t
        num = [1 / w(f3), 1] if np.isfinite(f3) else [1]
        stages.append((num, [1 / w(f4) ** 2, 1 / (q4 * w(f4)), 1]))
    if step is not None:
        f5, q5, f6, q6 = step
        stages.append(([1, w(f5) / q5, w(f5) ** 2], [1, w(f6) / q6, w(f6) ** 2]))
    for n, d in stages:
        b, a = np.polymul(b, n), np.polymul(a, d)
    return b, a


@pytest.mark.parametrize("name", list(PARAMS))
def test_weighting_response_is_the_analog_definition(name: str) -> None:
    f = np.geomspace(0.02, 400, 300)
    b, a = analog_ba(name)
    _, h = ss.freqs(b, a, worN=2 * np.pi * f)
    got = envsim.weighting_response(name, f)
    np.testing.assert_allclose(got, h, rtol=1e-9)
    assert isinstance(envsim.weighting_response(name.lower(), 4.0), complex)


@pytest.mark.parametrize("fs", [256.0, 1000.0, 4096.0])
@pytest.mark.parametrize("name", list(PARAMS))
def test_the_sections_are_within_tolerance_of_the_analog_definition(name: str, fs: float) -> None:
    sos = envsim.weighting_sos(name, fs)
    assert sos.shape[1] == 6 and np.all(sos[:, 3] == 1.0)
    lo = LOW_EDGE.get(name, 10**-0.35)
    f = np.geomspace(lo, fs / 10, 4000)
    _, hd = ss.sosfreqz(sos, worN=f, fs=fs)
    b, a = analog_ba(name)
    _, ha = ss.freqs(b, a, worN=2 * np.pi * f)
    r = hd / ha
    assert np.max(np.abs(np.abs(r) - 1)) < 0.005
    assert np.max(np.abs(np.degrees(np.angle(r)))) < 1.0


def test_weight_is_sosfilt_with_the_sections_along_any_axis() -> None:
    rng = np.random.default_rng(3)
    x = rng.standard_normal((3, 5000))
    for name, fs in [("Wk", 1000.0), ("Wd", 256.0), ("Wf", 50.0)]:
        sos = envsim.weighting_sos(name, fs)
        want = ss.sosfilt(sos, x, axis=-1)
        np.testing.assert_allclose(envsim.weight(x, fs, name), want, rtol=1e-10, atol=1e-13)
        np.testing.assert_allclose(envsim.weight(x.T, fs, name, axis=0), want.T, rtol=1e-10, atol=1e-13)
    # Carried state: two halves through sosfilt with zi equal the whole.
    sos = envsim.weighting_sos("Wk", 1000.0)
    y1, zi = ss.sosfilt(sos, x[0, :2000], zi=np.zeros((sos.shape[0], 2)))
    y2, _ = ss.sosfilt(sos, x[0, 2000:], zi=zi)
    np.testing.assert_allclose(np.concatenate([y1, y2]), envsim.weight(x[0], 1000.0), rtol=1e-10, atol=1e-13)


def _numpy_metrics(x: np.ndarray, fs: float, name: str, tau: float) -> dict[str, float]:
    y = ss.sosfilt(envsim.weighting_sos(name, fs), x)
    yf = ss.sosfilt(envsim.weighting_sos("Wf", fs), x)
    n, length = len(y), int(round(tau * fs))
    a_w = np.sqrt(np.mean(y**2))
    lin = np.sqrt(np.convolve(y**2, np.ones(length))[:n] / length)
    d = np.exp(-1 / (tau * fs))
    expo = np.sqrt(ss.lfilter([1 - d], [1, -d], y**2))
    vdv = (np.sum(y**4) / fs) ** 0.25
    t = n / fs
    return {
        "a_w": a_w,
        "vdv": vdv,
        "mtvv_linear": lin.max(),
        "mtvv_exponential": expo.max(),
        "crest_factor": np.abs(y).max() / a_w,
        "mtvv_ratio": lin.max() / a_w,
        "vdv_ratio": vdv / (a_w * t**0.25),
        "msdv": np.sqrt(np.sum(yf**2) / fs),
        "duration": t,
    }


@pytest.mark.parametrize("name,tau", [("Wk", 1.0), ("Wd", 0.5), ("Wb", 2.0)])
def test_comfort_is_the_numpy_metrics_of_the_sosfilt_output(name: str, tau: float) -> None:
    fs = 500.0
    t = np.arange(int(40 * fs)) / fs
    rng = np.random.default_rng(7)
    x = 0.8 * np.sin(2 * np.pi * 5.3 * t) + 0.2 * rng.standard_normal(t.size)
    got = envsim.comfort(x, fs, weighting=name, tau=tau)
    want = _numpy_metrics(x, fs, name, tau)
    for k, v in want.items():
        assert got[k] == pytest.approx(v, rel=1e-9), k
    assert got["weighting"] == name and got["fs"] == fs and got["tau"] == tau


def test_a_sine_gives_the_analytic_a_w_and_vdv() -> None:
    fs, amp, f0, dur = 1000.0, 1.3, 6.3, 120.0
    x = amp * np.sin(2 * np.pi * f0 * np.arange(int(dur * fs)) / fs)
    g = abs(envsim.weighting_response("Wk", f0))
    r = envsim.comfort(x, fs)
    assert r["a_w"] == pytest.approx(amp * g / np.sqrt(2), rel=6e-3)
    # mean(sin^4) = 3/8 over whole periods.
    assert r["vdv"] == pytest.approx(amp * g * (3 * dur / 8) ** 0.25, rel=6e-3)
    # 0.97 m/s² lies in two overlapping Annex C bands, named by both.
    assert r["comfort"] == "fairly uncomfortable to uncomfortable"


def envsim_bin() -> str:
    """The CLI: ENVSIM_BIN, else the release build of this checkout (the rule of the other CLI tests)."""
    env = os.environ.get("ENVSIM_BIN")
    path = Path(env) if env else Path(__file__).resolve().parents[2] / "target" / "release" / "envsim"
    if not path.exists():
        pytest.fail(f"envsim binary not found at {path}: build it (cargo build --release) or set ENVSIM_BIN")
    return str(path)


def test_the_dict_has_the_cli_json_keys_in_the_same_order() -> None:
    fs = 200.0
    x = np.sin(2 * np.pi * 3.0 * np.arange(2000) / fs)
    d = envsim.comfort(x, fs)
    csv = "a\n" + "\n".join(repr(float(v)) for v in x) + "\n"
    out = subprocess.run(
        [envsim_bin(), "comfort", "-", "--column", "a", "--fs", str(fs), "--json"],
        input=csv.encode(),
        capture_output=True,
        check=True,
    )
    j = json.loads(out.stdout)  # (a dict keeps the file's order)
    assert list(j) == list(d)
    assert list(d)[:13] == [
        "a_w", "vdv", "mtvv_linear", "mtvv_exponential", "crest_factor", "mtvv_ratio",
        "vdv_ratio", "comfort", "msdv", "duration", "fs", "weighting", "tau",
    ]  # fmt: skip
    for k, v in j.items():
        assert d[k] == (pytest.approx(v, rel=1e-12) if isinstance(v, float) else v), k


def test_bad_input_raises_envsim_error() -> None:
    x = np.zeros(1000)
    x[17] = np.nan
    with pytest.raises(envsim.EnvsimError, match="sample 17"):
        envsim.comfort(x, 256.0)
    with pytest.raises(envsim.EnvsimError, match=r"x\[17\]"):
        envsim.weight(x, 256.0)
    with pytest.raises(envsim.EnvsimError, match="Wk, Wd, Wf, Wc, We, Wj, Wb, Wm"):
        envsim.weight(np.zeros(10), 256.0, "Wz")
    with pytest.raises(envsim.EnvsimError, match="fs"):
        envsim.comfort(np.zeros(1000), 0.0)
    with pytest.raises(envsim.EnvsimError, match="lowest usable fs is 178.2"):
        envsim.weighting_sos("Wk", 100.0)
    with pytest.raises(envsim.EnvsimError, match="shorter than the integration time"):
        envsim.comfort(np.zeros(100), 256.0)
    with pytest.raises(ValueError):
        envsim.weight(np.zeros(10), 256.0, axis=3)


COMFORT_RESIZE = r"""
import threading
import numpy as np
import envsim
rng = np.random.default_rng(12)
outcomes = {"same": 0, "refused": 0}
for _ in range(6):
    x = rng.standard_normal(2_000_000)
    want = envsim.comfort(x.copy(), 1000.0)
    go = threading.Event()
    def shrink(x=x, go=go):
        go.wait()
        x.resize(0, refcheck=False)  # frees the buffer the call streams from
    t = threading.Thread(target=shrink)
    t.start()
    go.set()
    try:
        got = envsim.comfort(x, 1000.0)
    except envsim.EnvsimError:
        outcomes["refused"] += 1
    else:
        assert got == want, (got, want)
        outcomes["same"] += 1
    t.join()
print(outcomes)
"""


def test_resizing_the_input_during_comfort_is_refused_not_a_crash() -> None:
    # comfort streams x in steps with the GIL released between them: a resize
    # from another thread must be seen (refused), never read through.
    import sys

    r = subprocess.run([sys.executable, "-c", COMFORT_RESIZE], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, (r.returncode, r.stderr[-2000:])
    assert "refused" in r.stdout, r.stdout
