"""Type stubs of the extension module ``envsim._envsim`` (hand-written, checked by stubtest)."""

import numpy as np
import numpy.typing as npt

__version__: str

class EnvsimError(ValueError):
    """Bad input to envsim: a profile, a parameter or an option out of range."""

# --- envelope: begin ---
R0: float

def filter(
    z: npt.ArrayLike,
    *,
    dx: float,
    model: str = "dec",
    **tyre: float | str,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Effective road ``(w, beta)`` of ``z`` (m, every ``dx`` m) through ``model``
    ("scp", "rwf" or "dec"); tyre options: radius (rwf); contact_length
    ("tno"/"paper"), load, zeta, a_e, b_e, c_e, l_s (dec)."""

def rigid_wheel(z: npt.ArrayLike, *, dx: float, radius: float = ...) -> npt.NDArray[np.float64]:
    """Rigid wheel follower envelope ``w`` (m) of radius ``radius`` (default R0)."""

def tandem_cam(
    z: npt.ArrayLike,
    *,
    dx: float,
    a_e: float = ...,
    b_e: float = ...,
    c_e: float = ...,
    l_s: float | None = None,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Tandem elliptical cam ``(w, beta)``; defaults: the TNO 205/60 R15 cam at 4000 N."""

def cam_params(
    *, contact_length: str = "tno", load: float | None = None, zeta: float | None = None
) -> dict[str, float]:
    """DEC cam parameters ``{"a_e", "b_e", "c_e", "l_s"}`` (m) of a parameterisation."""

# --- envelope: end ---

# --- ring: begin ---
# --- ring: end ---

# --- spectral: begin ---
# --- spectral: end ---

# --- road: begin ---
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
