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
