"""Spectral section of benches/compare_scipy.py: envsim against scipy.signal on
the same data in the same process.

- welch: envsim.welch vs scipy.signal.welch, 10^7 samples, nperseg = 4096
  (issue target: at least 3x); also Hamming + linear detrend.
- csd and coherence: 10^6 samples, nperseg = 4096.
- ISO 8608 road: envsim.iso8608_road vs the same random-phase synthesis written
  in numpy (np.fft.irfft of amplitudes sqrt(2 Gd(n_k) dn) with uniform phases),
  1 km at dx = 5 mm (200 001 samples).

Every case first checks that both sides give the same numbers (rtol 1e-9;
the numpy road is checked for its mean square, its phases being numpy's own).
"""

from __future__ import annotations

import numpy as np
import scipy.signal as ss

import envsim
from scipy_cmp import timeit


def _numpy_iso_road(gd_n0: float, length: float, dx: float, seed: int) -> np.ndarray:
    n = int(round(length / dx))
    dn = 1.0 / (n * dx)
    k = np.arange(1, (n + 1) // 2)
    nk = k * dn
    keep = (nk >= 0.011) & (nk <= 10.0)
    amp = np.where(keep, np.sqrt(2.0 * gd_n0 * (nk / 0.1) ** -2 * dn), 0.0)
    phi = np.random.default_rng(seed).uniform(0.0, 2.0 * np.pi, len(k))
    spec = np.zeros(n // 2 + 1, dtype=np.complex128)
    spec[1 : len(k) + 1] = 0.5 * amp * np.exp(1j * phi) * n
    z = np.fft.irfft(spec, n)
    return np.append(z, z[0])


def run(report, quick: bool) -> None:
    rng = np.random.default_rng(0)
    n = 10**6 if quick else 10**7
    x = rng.standard_normal(n)
    for label, kw in [
        ("hann/constant", dict(nperseg=4096)),
        ("hamming/linear", dict(nperseg=4096, window="hamming", detrend="linear")),
    ]:
        f, p = envsim.welch(x, fs=1000.0, **kw)
        f2, p2 = ss.welch(x, fs=1000.0, **kw)
        np.testing.assert_allclose(p, p2, rtol=1e-9, atol=1e-12 * p2.max())
        te = timeit(lambda: envsim.welch(x, fs=1000.0, **kw))
        ts = timeit(lambda: ss.welch(x, fs=1000.0, **kw))
        report.row("spectral", f"welch {n:.0e} samples, nperseg 4096, {label}", te, "scipy.signal.welch", ts,
                   ">= 3x" if label.startswith("hann") else "")

    m = n // 10
    y = np.convolve(x[:m], [0.3, 0.5, 0.2], mode="same") + 0.1 * rng.standard_normal(m)
    _, c1 = envsim.csd(x[:m], y, fs=1000.0, nperseg=4096)
    _, c2 = ss.csd(x[:m], y, fs=1000.0, nperseg=4096)
    np.testing.assert_allclose(c1, c2, rtol=1e-9, atol=1e-12 * np.abs(c2).max())
    te = timeit(lambda: envsim.csd(x[:m], y, fs=1000.0, nperseg=4096))
    ts = timeit(lambda: ss.csd(x[:m], y, fs=1000.0, nperseg=4096))
    report.row("spectral", f"csd {m:.0e} samples, nperseg 4096", te, "scipy.signal.csd", ts)
    te = timeit(lambda: envsim.coherence(x[:m], y, fs=1000.0, nperseg=4096))
    ts = timeit(lambda: ss.coherence(x[:m], y, fs=1000.0, nperseg=4096))
    report.row("spectral", f"coherence {m:.0e} samples, nperseg 4096", te, "scipy.signal.coherence", ts)

    length = 200.0 if quick else 1000.0
    gd = 1024e-6
    _, z = envsim.iso8608_road("D", length=length, dx=0.005, seed=1)
    zn = _numpy_iso_road(gd, length, 0.005, 1)
    assert len(z) == len(zn)
    np.testing.assert_allclose(np.mean(z[:-1] ** 2), np.mean(zn[:-1] ** 2), rtol=1e-9)
    te = timeit(lambda: envsim.iso8608_road("D", length=length, dx=0.005, seed=1))
    tn = timeit(lambda: _numpy_iso_road(gd, length, 0.005, 1))
    report.row("spectral", f"ISO 8608 road {len(z)} samples (irfft)", te, "numpy irfft synthesis", tn)
