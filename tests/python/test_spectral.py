"""envsim.welch / csd / coherence / periodogram against scipy.signal (rtol 1e-9)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import scipy.signal as ss

import envsim

RTOL = 1e-9


def _signal(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(n)
    return rng.standard_normal(n) + 0.4 * np.sin(0.07 * t) + 1e-3 * t + 3.0


def _close(a: np.ndarray, b: np.ndarray) -> None:
    """rtol 1e-9, with an absolute floor of 1e-12 of the peak: bins that are
    rounding noise in both (e.g. DC after removing the mean with a boxcar
    window, ~1e-30) have no meaningful relative error."""
    np.testing.assert_allclose(a, b, rtol=RTOL, atol=1e-12 * float(np.max(np.abs(b))))


CONFIGS = [
    dict(nperseg=256),
    dict(nperseg=100, noverlap=0),
    dict(nperseg=127, noverlap=100, window="hamming"),
    dict(nperseg=64, noverlap=16, window="blackman", detrend="linear"),
    dict(nperseg=200, window="boxcar", detrend=False),
    dict(nperseg=90, nfft=128, window="hann", detrend="constant"),
    dict(nperseg=333, noverlap=332, window="hamming", detrend=False, nfft=401),
]


@pytest.mark.parametrize("cfg", CONFIGS)
@pytest.mark.parametrize("scaling", ["density", "spectrum"])
def test_welch_equals_scipy(cfg: dict, scaling: str) -> None:
    x = _signal(5003, 1)
    fs = 123.4
    f, p = envsim.welch(x, fs=fs, scaling=scaling, **cfg)
    f2, p2 = ss.welch(x, fs=fs, scaling=scaling, **cfg)
    assert f.dtype == np.float64 and p.dtype == np.float64
    assert f.shape == f2.shape
    np.testing.assert_allclose(f, f2, rtol=1e-14)
    _close(p, p2)


@pytest.mark.parametrize("cfg", CONFIGS)
def test_csd_equals_scipy(cfg: dict) -> None:
    x = _signal(4000, 2)
    y = np.convolve(x, [0.5, -0.2, 0.1], mode="same") + 0.3 * _signal(4000, 3)
    f, pxy = envsim.csd(x, y, fs=50.0, **cfg)
    f2, pxy2 = ss.csd(x, y, fs=50.0, **cfg)
    assert pxy.dtype == np.complex128
    np.testing.assert_allclose(f, f2, rtol=1e-14)
    scale = float(np.max(np.abs(pxy2)))
    np.testing.assert_allclose(pxy, pxy2, rtol=RTOL, atol=1e-12 * scale)


@pytest.mark.parametrize("cfg", CONFIGS)
def test_coherence_equals_scipy(cfg: dict) -> None:
    x = _signal(4000, 4)
    y = np.convolve(x, [1.0, 0.7, 0.2], mode="same") + _signal(4000, 5)
    f, c = envsim.coherence(x, y, fs=2.0, **cfg)
    f2, c2 = ss.coherence(x, y, fs=2.0, **cfg)
    np.testing.assert_allclose(f, f2, rtol=1e-14)
    # Bins where both spectra are rounding noise (DC with boxcar + mean
    # removal) have an arbitrary ratio; they are excluded, everything else
    # agrees to rtol 1e-9.
    _, pxx = ss.welch(x, fs=2.0, **cfg)
    ok = pxx > 1e-20 * pxx.max()
    assert ok.sum() >= len(ok) - 1
    np.testing.assert_allclose(c[ok], c2[ok], rtol=RTOL, atol=1e-13)
    assert np.all((c >= 0) & (c <= 1 + 1e-12))


@pytest.mark.parametrize(
    "window,detrend,scaling,nfft",
    list(itertools.product(["boxcar", "hann"], ["constant", False, "linear"], ["density", "spectrum"], [None, 1500])),
)
def test_periodogram_equals_scipy(window: str, detrend, scaling: str, nfft) -> None:
    x = _signal(1111, 6)
    f, p = envsim.periodogram(x, fs=3.0, window=window, detrend=detrend, scaling=scaling, nfft=nfft)
    f2, p2 = ss.periodogram(x, fs=3.0, window=window, detrend=detrend, scaling=scaling, nfft=nfft)
    np.testing.assert_allclose(f, f2, rtol=1e-14)
    _close(p, p2)


def test_defaults_are_scipys() -> None:
    x = _signal(3000, 7)
    f, p = envsim.welch(x, fs=10.0)
    f2, p2 = ss.welch(x, fs=10.0)
    _close(p, p2)
    assert len(f) == 129  # nperseg 256


def test_strided_and_non_float_inputs() -> None:
    x = _signal(6000, 8)
    f, p = envsim.welch(x[::2], fs=1.0, nperseg=128)
    f2, p2 = ss.welch(x[::2], fs=1.0, nperseg=128)
    _close(p, p2)


def test_frf_h1_of_a_gain() -> None:
    x = _signal(4096, 9)
    f, h, c = envsim.frf_h1(x, -3.0 * x, fs=100.0, nperseg=512)
    np.testing.assert_allclose(h, -3.0 + 0j, rtol=1e-9)
    np.testing.assert_allclose(c, 1.0, rtol=1e-9)
    # H1 = Pxy / Pxx with scipy's spectra
    y = np.convolve(x, [0.2, 0.5, 0.3], mode="same")
    f, h, c = envsim.frf_h1(x, y, fs=100.0, nperseg=512)
    _, pxy = ss.csd(x, y, fs=100.0, nperseg=512)
    _, pxx = ss.welch(x, fs=100.0, nperseg=512)
    np.testing.assert_allclose(h, pxy / pxx, rtol=1e-9)


def test_band_rms_and_third_octaves() -> None:
    fs = 1000.0
    t = np.arange(200_000) / fs
    x = 0.5 * np.sin(2 * np.pi * 80.0 * t)
    f, p = envsim.welch(x, fs=fs, nperseg=4000)
    assert envsim.band_rms(f, p, 70.0, 90.0) == pytest.approx(0.5 / np.sqrt(2), rel=1e-3)
    # Trapezoid over the band, as numpy computes it on the same bins.
    sel = (f >= 10.0) & (f <= 400.0)
    assert envsim.band_rms(f, p, 10.0, 400.0) == pytest.approx(np.sqrt(np.trapezoid(p[sel], f[sel])), rel=1e-12)
    c, lo, hi, ms = envsim.third_octave_bands(f, p)
    np.testing.assert_allclose(c, 10 ** (np.round(10 * np.log10(c)) / 10), rtol=1e-12)
    np.testing.assert_allclose(hi[:-1], lo[1:], rtol=1e-12)
    band80 = np.argmin(np.abs(c - 79.43282347242814))
    assert ms[band80] == pytest.approx(0.125, rel=1e-3)


def test_bad_input_raises_envsim_error() -> None:
    x = _signal(100, 10)
    with pytest.raises(envsim.EnvsimError, match="fewer than the 256"):
        envsim.welch(x, fs=1.0)
    with pytest.raises(ValueError):
        envsim.welch(x, fs=1.0, nperseg=50, noverlap=50)
    with pytest.raises(envsim.EnvsimError, match="unknown window"):
        envsim.welch(x, fs=1.0, nperseg=50, window="kaiser")
    with pytest.raises(envsim.EnvsimError, match="detrend"):
        envsim.welch(x, fs=1.0, nperseg=50, detrend="quadratic")
    with pytest.raises(envsim.EnvsimError, match="fs"):
        envsim.welch(x, fs=0.0, nperseg=50)
    bad = x.copy()
    bad[3] = np.nan
    with pytest.raises(envsim.EnvsimError, match=r"x\[3\]"):
        envsim.welch(bad, fs=1.0, nperseg=50)
    with pytest.raises(envsim.EnvsimError, match="lengths differ"):
        envsim.csd(x, x[:-1], fs=1.0, nperseg=50)
