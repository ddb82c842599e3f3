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
# --- study: end ---
