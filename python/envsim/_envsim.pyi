"""Type stubs of the extension module ``envsim._envsim`` (hand-written, checked by stubtest)."""

import numpy as np
import numpy.typing as npt

__version__: str

class EnvsimError(ValueError):
    """Bad input to envsim: a profile, a parameter or an option out of range."""

# --- envelope: begin ---
# --- envelope: end ---

# --- ring: begin ---
# --- ring: end ---

# --- spectral: begin ---
def welch(
    x: npt.ArrayLike,
    *,
    fs: float = 1.0,
    window: str = "hann",
    nperseg: int | None = None,
    noverlap: int | None = None,
    nfft: int | None = None,
    detrend: str | bool | None = None,
    scaling: str = "density",
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Welch PSD ``(f, pxx)`` with scipy.signal.welch's conventions (periodic
    window, nperseg 256, noverlap nperseg//2, constant detrend, one-sided
    density). ``nperseg > len(x)`` raises instead of shrinking."""

def csd(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    *,
    fs: float = 1.0,
    window: str = "hann",
    nperseg: int | None = None,
    noverlap: int | None = None,
    nfft: int | None = None,
    detrend: str | bool | None = None,
    scaling: str = "density",
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.complex128]]:
    """Cross spectral density ``(f, pxy)``, ``pxy = mean(conj(X) Y)`` (scipy.signal.csd)."""

def coherence(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    *,
    fs: float = 1.0,
    window: str = "hann",
    nperseg: int | None = None,
    noverlap: int | None = None,
    nfft: int | None = None,
    detrend: str | bool | None = None,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Magnitude-squared coherence ``(f, cxy)`` (scipy.signal.coherence); 0 where Pxx Pyy = 0."""

def frf_h1(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    *,
    fs: float = 1.0,
    window: str = "hann",
    nperseg: int | None = None,
    noverlap: int | None = None,
    nfft: int | None = None,
    detrend: str | bool | None = None,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.complex128], npt.NDArray[np.float64]]:
    """FRF estimate ``(f, h1, cxy)``: ``h1 = Pxy / Pxx`` from input x to output y, and the coherence."""

def periodogram(
    x: npt.ArrayLike,
    *,
    fs: float = 1.0,
    window: str = "boxcar",
    nfft: int | None = None,
    detrend: str | bool | None = None,
    scaling: str = "density",
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Periodogram ``(f, pxx)`` (scipy.signal.periodogram): one segment of the whole signal."""

def band_rms(f: npt.ArrayLike, psd: npt.ArrayLike, lo: float, hi: float) -> float:
    """RMS in ``[lo, hi]``: sqrt of the trapezoid integral of the linearly interpolated PSD."""

def third_octave_bands(
    f: npt.ArrayLike, psd: npt.ArrayLike
) -> tuple[
    npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]
]:
    """Base-10 one-third-octave bands ``(centre, lower, upper, mean_square)`` covered by the PSD."""

# --- spectral: end ---

# --- road: begin ---
def iso8608_road(
    cls: str | None = None,
    *,
    length: float,
    dx: float,
    seed: int,
    n_min: float = 0.011,
    n_max: float = 10.0,
    gd_n0: float | None = None,
    waviness: float = 2.0,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """ISO 8608 random road ``(x, z)`` in m: class ``cls`` "A".."H" at its geometric
    mean Gd(n0), or any ``gd_n0`` (m^3); x = 0, dx, ..., L; z[-1] == z[0]."""

def classify(z: npt.ArrayLike, *, dx: float) -> tuple[str, float]:
    """ISO 8608 ``(class_letter, gd_n0)`` of a profile (fit with exponent 2 over 0.011-2.83 cycles/m)."""

def classify_details(z: npt.ArrayLike, *, dx: float, nperseg: int | None = None) -> dict[str, str | float | int]:
    """All of the classification: class, gd_n0, free_gd_n0, free_waviness, rms, band_rms, n_lo, n_hi, n_bins, nperseg."""

def obstacle_road(
    kind: str,
    *,
    dx: float = 0.001,
    lead_in: float = 1.0,
    lead_out: float = 1.0,
    height: float | None = None,
    length: float | None = None,
    depth: float | None = None,
    amplitude: float | None = None,
    wavelength: float | None = None,
    cycles: float = 1.0,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Discrete test road ``(x, z)``: step, cleat, ramp, sine or pothole after ``lead_in`` m of flat road."""

# --- road: end ---

# --- study: begin ---
import os
from collections.abc import Sequence
from typing import Any

def study(
    out_dir: str | os.PathLike[str],
    *,
    speed: float | None = None,
    length: float | None = None,
    dx: float | None = None,
    classes: str | Sequence[str] | None = None,
    seeds: int | Sequence[int] | None = None,
    params: str | os.PathLike[str] | dict[str, Any] | None = None,
    cam: str | None = None,
    lead_in: float | None = None,
    stretch_start: float | None = None,
    nperseg: int | None = None,
    step_height: float | None = None,
    reduced: bool = False,
) -> list[str]:
    """Run the reference study and write report.md, CSV tables and SVG figures to ``out_dir``."""
    ...
# --- study: end ---
