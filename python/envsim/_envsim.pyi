"""Type stubs of the extension module ``envsim._envsim`` (hand-written, checked by stubtest)."""

import os as _os
from typing import Any, TypedDict, overload

import numpy as np
import numpy.typing as npt
from typing_extensions import Unpack

class _TyreOptions(TypedDict, total=False):
    """The tyre keywords of ``filter`` and ``envelope_halo`` (a typo is a type error)."""

    tir: str | _os.PathLike[str]
    radius: float
    a_e: float
    b_e: float
    c_e: float
    l_s: float
    load: float
    contact_length: str
    zeta: float

class _SimulateEnvelopeOptions(TypedDict, total=False):
    """The envelope keywords of ``simulate`` (with ``model``; a typo is a type error)."""

    radius: float
    contact_length: str
    zeta: float
    a_e: float
    b_e: float
    c_e: float
    l_s: float

class _CamOptions(TypedDict, total=False):
    """The cam keywords of ``filter_3d``."""

    a_e: float
    b_e: float
    c_e: float
    l_s: float
    load: float
    contact_length: str
    zeta: float

__all__ = [
    "CrgRoad",
    "EnvsimError",
    "EnvsimFileError",
    "R0",
    "__version__",
    "_rainflow_chunk",
    "_rainflow_points",
    "_rainflow_carry",
    "_rainflow_stack",
    "_rainflow_merge",
    "band_rms",
    "cam_params",
    "damage",
    "damage_equivalent_load",
    "classify",
    "classify_details",
    "coherence",
    "comfort",
    "csd",
    "envelope_halo",
    "filter",
    "filter_3d",
    "frf_h1",
    "iri",
    "iso8608_road",
    "level_crossings",
    "mf_fx",
    "modes",
    "obstacle_road",
    "periodogram",
    "rainflow",
    "read_crg",
    "read_rdf",
    "read_tir",
    "resample",
    "rigid_wheel",
    "simulate",
    "study",
    "tandem_cam",
    "third_octave_bands",
    "tyre_params",
    "vehicle_modes",
    "vehicle_params",
    "vehicle_simulate",
    "weight",
    "weighting_response",
    "weighting_sos",
    "welch",
    "write_crg",
]

__version__: str

class EnvsimError(ValueError):
    """Bad input to envsim: a profile, a parameter or an option out of range."""

class EnvsimFileError(OSError):
    """A file envsim was asked to read could not be read (an OSError)."""

# --- envelope: begin ---
R0: float

def filter(
    z: npt.ArrayLike,
    *,
    dx: float,
    model: str = "dec",
    **tyre: Unpack[_TyreOptions],
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Effective road ``(w, beta)`` of ``z`` (m, every ``dx`` m) through ``model``
    ("scp", "rwf" or "dec"); tyre options: radius (rwf); contact_length
    ("tno"/"paper"), load, zeta, a_e, b_e, c_e, l_s (dec); tir (a .tir file)."""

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

# --- width3d: begin ---
import os as _os

def filter_3d(
    road: object,
    *,
    v: float = 0.0,
    track: float | None = None,
    width: float | None = None,
    n_width: int | None = None,
    tir: str | _os.PathLike[str] | None = None,
    **cam: Unpack[_CamOptions],
) -> dict[str, npt.NDArray[np.float64]]:
    """Enveloping across the width (dec3d) of a grid road (``read_crg`` or
    ``(u, v, z)`` arrays): ``{"u", "w", "beta_y", "beta_x", "kappa"}`` (suffixes
    ``_l``/``_r`` with ``track``); cam options as for ``filter``."""

# --- width3d: end ---

# --- ring: begin ---
import os as _os
from typing import Any as _Any

def simulate(
    w: npt.ArrayLike,
    *,
    dx: float,
    speed: float,
    beta: npt.ArrayLike | None = None,
    params: str | _os.PathLike[str] | dict[str, _Any] | None = None,
    tir: str | _os.PathLike[str] | None = None,
    integrator: str = "rk4",
    dt: float | None = None,
    model: str | None = None,
    slope: str = "central",
    dynamic_contact: bool = False,
    in_plane: bool = False,
    in_plane_options: dict[str, _Any] | None = None,
    load: float | None = None,
    **envelope_options: Unpack[_SimulateEnvelopeOptions],
) -> dict[str, npt.NDArray[np.float64]]:
    """Rigid-ring tyre response to the effective road ``w`` (m, every ``dx`` m) at
    ``speed`` (m/s), or to a raw road enveloped with ``model`` ("scp", "rwf",
    "dec"); ``params``: preset name, TOML path or dict, or ``tir``: a .tir file;
    integrator "rk4", "implicit" or "exact"; ``slope`` "central" or "none";
    ``dynamic_contact`` (DEC). Keys: t, x, w, beta, fz, f_axle, z_/v_/a_<mass>.
    ``in_plane=True``: the in-plane rigid ring of ``tir`` (default TNO 205/60 R15),
    extra keys fx, f_axle_x, x_b, theta_b, omega, slip, r_e (x_hub with an axle
    compliance); ``in_plane_options``: slip_model ("linear"/"mf"), rolling_radius
    ("mf"/"constant"), quarter_car, axle_compliance, axle_k, axle_c (as the CLI's
    --slip-model, --rolling-radius, --quarter-car, --axle-compliance, --axle-k, --axle-c).
    ``load``: the static wheel load of a fixed-axle tyre, N (--load; also the paper
    cam's); with ``model``, ``radius``, ``contact_length``, ``zeta``, ``a_e``, ``b_e``,
    ``c_e``, ``l_s`` as the CLI's --radius, --contact-length, ... --l-s."""

def modes(
    params: str | _os.PathLike[str] | dict[str, _Any] | None = None,
    *,
    tir: str | _os.PathLike[str] | None = None,
    in_plane: bool = False,
    speed: float = 10.0,
    in_plane_options: dict[str, _Any] | None = None,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Natural frequencies (Hz) and damping ratios of the linearised in-contact model
    (``in_plane=True``: the in-plane rigid ring of ``tir`` free rolling at ``speed``,
    ``in_plane_options`` as for ``simulate``)."""

def mf_fx(
    kappa: npt.ArrayLike, fz: float, *, tir: str | _os.PathLike[str] | None = None
) -> npt.NDArray[np.float64]:
    """MF 6.1 pure longitudinal slip force Fx0 (N) at the slips ``kappa`` and load
    ``fz`` (N), TNO 205/60 R15 coefficients or those of ``tir``."""

def tyre_params(preset: str = "tno-205-60-r15") -> dict[str, _Any]:
    """A parameter preset as a dict with the TOML's structure."""

# --- ring: end ---

# --- spectral: begin ---
_Window = str | tuple[str, float] | npt.ArrayLike | None

def welch(
    x: npt.ArrayLike,
    fs: float = 1.0,
    window: _Window = "hann_periodic",
    nperseg: int | None = None,
    noverlap: int | None = None,
    nfft: int | None = None,
    detrend: str | bool | None = "constant",
    return_onesided: bool = True,
    scaling: str = "density",
    *,
    average: str = "mean",
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Welch PSD ``(f, pxx)`` with scipy.signal.welch's arguments in its order
    and its conventions (periodic window, nperseg 256, noverlap nperseg//2,
    constant detrend, one-sided density; ``return_onesided=False``: two-sided
    in ``numpy.fft.fftfreq`` order). ``window``: a name, a ``(name,
    parameter)`` tuple (tukey, kaiser, gaussian) or an array (None: "hann");
    ``average``: "mean" or "median". ``nperseg > len(x)`` raises instead of
    shrinking. ``envsim.welch`` adds scipy's ``axis``."""

def csd(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    fs: float = 1.0,
    window: _Window = "hann_periodic",
    nperseg: int | None = None,
    noverlap: int | None = None,
    nfft: int | None = None,
    detrend: str | bool | None = "constant",
    return_onesided: bool = True,
    scaling: str = "density",
    *,
    average: str = "mean",
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.complex128]]:
    """Cross spectral density ``(f, pxy)``, ``pxy = mean(conj(X) Y)`` (scipy.signal.csd)."""

def coherence(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    fs: float = 1.0,
    window: _Window = "hann_periodic",
    nperseg: int | None = None,
    noverlap: int | None = None,
    nfft: int | None = None,
    detrend: str | bool | None = "constant",
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Magnitude-squared coherence ``(f, cxy)`` (scipy.signal.coherence); 0 where Pxx Pyy = 0."""

def frf_h1(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    fs: float = 1.0,
    window: _Window = "hann_periodic",
    nperseg: int | None = None,
    noverlap: int | None = None,
    nfft: int | None = None,
    detrend: str | bool | None = "constant",
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.complex128], npt.NDArray[np.float64]]:
    """FRF estimate ``(f, h1, cxy)``: ``h1 = Pxy / Pxx`` from input x to output y, and the coherence."""

def periodogram(
    x: npt.ArrayLike,
    fs: float = 1.0,
    window: _Window = "boxcar",
    nfft: int | None = None,
    detrend: str | bool | None = "constant",
    return_onesided: bool = True,
    scaling: str = "density",
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Periodogram ``(f, pxx)`` (scipy.signal.periodogram): one segment of the whole signal (window None: boxcar)."""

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

def classify_details(z: npt.ArrayLike, *, dx: float, nperseg: int | None = None) -> dict[str, Any]:
    """All of the classification under the keys of ``envsim classify --json``: class, gd_n0,
    gd_n0_unit, class_mean_gd_n0, class_range, rms, band_rms, band, bins, nperseg, dx,
    samples, free_fit (gd_n0, waviness), iri (m/km or None)."""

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

def resample(
    x: npt.ArrayLike, z: npt.ArrayLike, *, dx: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Linear interpolation of ``(x, z)`` onto ``x[0] + k*dx`` up to ``x[-1]`` (the values of ``numpy.interp``)."""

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
    realisations: int | None = None,
    params: str | os.PathLike[str] | dict[str, Any] | None = None,
    cam: str | None = None,
    integrator: str | None = None,
    lead_in: float | None = None,
    stretch_start: float | None = None,
    nperseg: int | None = None,
    step_height: float | None = None,
    reduced: bool = False,
    tir: str | os.PathLike[str] | None = None,
    threads: int | None = None,
) -> list[str]:
    """Run the reference study and write report.md, CSV tables and SVG figures to ``out_dir``."""
    ...
# --- study: end ---

# --- formats: begin ---
import typing as _t

@_t.final
class CrgRoad:
    """An OpenCRG road: grid ``u`` (along), ``v`` (across, > 0 left), heights ``z`` (nu x nv, NaN kept)."""

    @property
    def u(self) -> npt.NDArray[np.float64]: ...
    @property
    def v(self) -> npt.NDArray[np.float64]: ...
    @property
    def z(self) -> npt.NDArray[np.float64]: ...
    @property
    def x(self) -> npt.NDArray[np.float64]: ...
    @property
    def y(self) -> npt.NDArray[np.float64]: ...
    @property
    def encoding(self) -> str: ...
    @property
    def header(self) -> dict[str, dict[str, float | str]]: ...
    def filled(self) -> npt.NDArray[np.float64]:
        """The grid with NaN cells filled "keep last" along v."""
    @_t.overload
    def eval(self, u: float, v: float) -> float: ...
    @_t.overload
    def eval(self, u: npt.ArrayLike, v: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    def profile(self, v: float = 0.0) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """The long section at lateral position ``v``: ``(u, z)``."""

def read_crg(path: str | os.PathLike[str]) -> CrgRoad:
    """Read an OpenCRG file (any of the eight encodings)."""

def write_crg(
    path: str | os.PathLike[str],
    u: npt.ArrayLike,
    v: npt.ArrayLike,
    z: npt.ArrayLike,
    *,
    fmt: str = "KRBI",
) -> None:
    """Write a CRG file (``u`` uniform, ``v`` ascending, ``z`` len(u) x len(v)); ``fmt`` KRBI or LDFI."""

def read_rdf(
    path: str | os.PathLike[str],
    *,
    dx: float | None = None,
    v: float = 0.0,
    length: float | None = None,
    x_from: float | None = None,
    x_to: float | None = None,
) -> dict[str, _t.Any]:
    """Read a road data file (.rdf); with ``dx`` also the line ``line_x``, ``line_z``
    at y = ``v`` (left track for v >= 0) from ``x_from`` to ``x_to`` (default: the
    road's range, a far flat lead-in/run-out left out, said in ``line_notes``)."""

def read_tir(path: str | os.PathLike[str]) -> dict[str, dict[str, _t.Any]]:
    """Read a tyre property file (.tir): section -> {KEY: value}, numbers in SI;
    a section's tables under "tables" (block, columns, line, values, cells)."""

# --- formats: end ---

# --- iri: begin ---
@overload
def iri(z: npt.ArrayLike, *, dx: float, segment: None = None) -> float:
    """International Roughness Index (ASTM E1926) of the whole profile, m/km."""

@overload
def iri(
    z: npt.ArrayLike, *, dx: float, segment: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """IRI per segment of ``segment`` m: ``(starts, ends, values)``."""
# --- iri: end ---

# --- scale: begin ---
def envelope_halo(*, dx: float, model: str = "dec", **tyre: Unpack[_TyreOptions]) -> int:
    """Samples of road each side of an output sample that ``filter`` with these
    options reads: the overlap a chunked or distributed filter needs."""

# --- scale: end ---

# --- fatigue: begin ---
def rainflow(
    x: npt.ArrayLike,
    *,
    hysteresis: float = 0.0,
    classes: tuple[int, float, float] | None = None,
    residue: str = "half",
    method: str = "four-point",
) -> npt.NDArray[np.void]:
    """Rainflow cycles: a structured array ``range, mean, count, start, end``."""

def damage(
    x: npt.ArrayLike,
    *,
    k: float,
    sd: float,
    nd: float,
    knee: str = "elementary",
    mean_correction: str | None = None,
    su: float | None = None,
    hysteresis: float = 0.0,
    classes: tuple[int, float, float] | None = None,
    residue: str = "half",
    method: str = "four-point",
    del_m: float | None = None,
    del_n: float | None = None,
) -> dict[str, Any]:
    """Palmgren-Miner damage (and the DEL with ``del_m``, ``del_n``) and the settings."""

def damage_equivalent_load(
    x: npt.ArrayLike,
    *,
    m: float,
    n_ref: float,
    hysteresis: float = 0.0,
    classes: tuple[int, float, float] | None = None,
    residue: str = "half",
    method: str = "four-point",
) -> float:
    """The constant range doing the damage of ``x``'s cycles in ``n_ref`` cycles (slope ``m``)."""

def level_crossings(
    x: npt.ArrayLike,
    *,
    classes: tuple[int, float, float],
    hysteresis: float = 0.0,
) -> npt.NDArray[np.void]:
    """Upward crossings of each interior class boundary: a structured array ``level, count``."""

def _rainflow_chunk(
    x: npt.ArrayLike,
    *,
    state: str | None,
    last: bool,
    hysteresis: float = 0.0,
    classes: tuple[int, float, float] | None = None,
    residue: str = "half",
    method: str = "four-point",
) -> tuple[npt.NDArray[np.void], str | None]: ...
def _rainflow_points(
    x: npt.ArrayLike,
    *,
    first: int,
    hysteresis: float = 0.0,
    classes: tuple[int, float, float] | None = None,
    residue: str = "half",
    method: str = "four-point",
) -> bytes: ...
def _rainflow_carry(
    x: npt.ArrayLike,
    points: bytes,
    carry: bytes | None,
    *,
    hysteresis: float = 0.0,
    classes: tuple[int, float, float] | None = None,
    residue: str = "half",
    method: str = "four-point",
) -> bytes: ...
def _rainflow_stack(
    points: bytes,
    carry: bytes,
    *,
    hysteresis: float = 0.0,
    classes: tuple[int, float, float] | None = None,
    residue: str = "half",
    method: str = "four-point",
) -> bytes: ...
def _rainflow_merge(
    stacks: list[bytes],
    carry: bytes,
    *,
    hysteresis: float = 0.0,
    classes: tuple[int, float, float] | None = None,
    residue: str = "half",
    method: str = "four-point",
) -> npt.NDArray[np.void]: ...
# --- fatigue: end ---

# --- comfort: begin ---
@overload
def weighting_response(name: str, f: float) -> complex: ...
@overload
def weighting_response(name: str, f: npt.ArrayLike) -> npt.NDArray[np.complex128]: ...
def weighting_sos(name: str, fs: float) -> npt.NDArray[np.float64]:
    """The ``(n, 6)`` scipy ``sos`` array of the weighting's digital realisation at ``fs``."""

def weight(x: npt.ArrayLike, fs: float, weighting: str = "Wk", axis: int = -1) -> npt.NDArray[np.float64]:
    """``x`` frequency-weighted along ``axis`` (ISO 8041-1), each lane from rest."""

def comfort(x: npt.ArrayLike, fs: float, weighting: str = "Wk", tau: float = 1.0) -> dict[str, Any]:
    """ISO 2631-1 metrics of ``x`` (m/s²): the keys of ``envsim comfort --json``."""

# --- comfort: end ---

# --- vehicle: begin ---
def vehicle_simulate(
    road: str
    | _os.PathLike[str]
    | tuple[npt.ArrayLike, npt.ArrayLike, npt.ArrayLike]
    | list[npt.ArrayLike],
    *,
    preset: str | None = None,
    params: str | _os.PathLike[str] | dict[str, _Any] | None = None,
    speed: float,
    model: str = "dec",
    v: float = 0.0,
    tir: str | _os.PathLike[str] | None = None,
    integrator: str = "rk4",
    dt: float | None = None,
    slope: str = "central",
    track_width: float | None = None,
    seat: bool = False,
    points: dict[str, tuple[float, float]] | None = None,
    in_plane: bool = False,
    in_plane_options: dict[str, _Any] | None = None,
) -> dict[str, npt.NDArray[np.float64]]:
    """The full car on ``road`` at ``speed`` (m/s): an OpenCRG path (wheels at
    ``v ± T/2``, each path through ``model`` "scp"/"rwf"/"dec" or "dec3d") or
    ``(x, z_left, z_right)`` arrays; the car from ``preset`` or ``params``
    (TOML path or dict); keys t, x, z_body, theta, phi, a_body, theta_dd,
    phi_dd, a_seat, fz_*, travel_*, deflection_*, w_* (fl, fr, rl, rr), with
    ``in_plane=True`` (the in-plane ring on every wheel; ``in_plane_options``
    as ``simulate``'s, ``quarter_car`` refused) fx_*, slip_*, omega_*, then
    z_<name>, a_<name> of each of ``points`` ({name: (x, y)}, m ahead of and
    left of the centre of mass)."""

def vehicle_modes(
    *,
    preset: str | None = None,
    params: str | _os.PathLike[str] | dict[str, _Any] | None = None,
    tir: str | _os.PathLike[str] | None = None,
    track_width: float | None = None,
    seat: bool = False,
    damped: bool = False,
    in_plane: bool = False,
    speed: float = 10.0,
    in_plane_options: dict[str, _Any] | None = None,
) -> dict[str, _Any]:
    """Modes of the linearised full car: ``label`` (list of str), ``freq_hz`` and
    ``damping_ratio`` (arrays), lowest first; ``damped=True``: the eigenvalues
    of the damped state matrix, with ``damped_freq_hz``, ``re``, ``im`` too;
    ``in_plane=True``: the damped modes with the in-plane ring free rolling at
    ``speed`` (m/s), the belt's in-plane modes labelled too."""

def vehicle_params(preset: str = "sedan") -> dict[str, _Any]:
    """A car preset as a dict with the TOML's structure (``vehicle params``)."""

# --- vehicle: end ---
