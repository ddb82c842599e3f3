"""Envelope filters: envsim against scipy.ndimage.grey_dilation, same data, one process.

* RWF, R0 = 0.3135 m at dx = 1 mm (627 taps): envsim.rigid_wheel vs
  grey_dilation(z, structure=sqrt(R^2 - x^2), footprint=ones, mode="constant",
  cval=-inf) - R. Target: >= 10x.
* DEC, the TNO cam at 4000 N (919 taps): envsim.tandem_cam vs grey_dilation with
  the cam structure plus the tandem average/difference in numpy (np.interp).
  Target: >= 5x.
* Window flatness: envsim's cost per sample at 3000 taps per side vs 50 (same
  road, radius / a_e set to the window). Target: 3000 taps <= 2.5x the time of
  50, i.e. the printed ratio >= 0.4.

The road is an ISO 8608 class D profile (random-phase harmonics, numpy) at 1 mm.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

import envsim
from scipy_cmp import timeit


def iso_road(n: int, dx: float, gd_n0: float = 1024e-6, seed: int = 8608) -> np.ndarray:
    """ISO 8608 road by inverse real FFT: A_k = sqrt(2 Gd(n_k) dn), random phases."""
    rng = np.random.default_rng(seed)
    m = n // 2 + 1
    dn = 1.0 / (n * dx)
    nk = np.arange(m) * dn
    with np.errstate(divide="ignore"):
        gd = np.where(nk >= 0.011, gd_n0 * (nk / 0.1) ** -2.0, 0.0)
    amp = np.sqrt(2.0 * gd * dn)
    spec = amp * np.exp(1j * rng.uniform(0, 2 * np.pi, m)) * n / 2
    return np.fft.irfft(spec, n)


def half_width(extent: float, dx: float) -> int:
    w = int(np.floor(extent / dx))
    while (w + 1) * dx <= extent:
        w += 1
    while w > 0 and w * dx > extent:
        w -= 1
    return w


def scipy_rwf(z: np.ndarray, dx: float, r: float) -> np.ndarray:
    w = half_width(r, dx)
    xj = np.arange(-w, w + 1) * dx
    s = np.sqrt(np.maximum(r * r - xj * xj, 0.0))
    return ndimage.grey_dilation(z, structure=s, footprint=np.ones_like(s), mode="constant", cval=-np.inf) - r


def scipy_dec(z: np.ndarray, dx: float, a_e: float, b_e: float, c_e: float, l_s: float):
    w = half_width(a_e, dx)
    j = np.arange(-w, w + 1) * dx
    s = b_e * (1.0 - np.minimum(np.abs(j / a_e), 1.0) ** c_e) ** (1.0 / c_e)
    h = ndimage.grey_dilation(z, structure=s, footprint=np.ones_like(s), mode="constant", cval=-np.inf) - b_e
    pos = np.arange(len(z)) * dx
    hp = np.interp(pos + l_s / 2, pos, h)
    hm = np.interp(pos - l_s / 2, pos, h)
    return (hp + hm) / 2, (hp - hm) / l_s


def run(report, quick: bool = False) -> None:
    n = 100_000 if quick else 1_000_000
    dx = 0.001
    z = iso_road(n, dx)
    r = envsim.R0
    cam = envsim.cam_params()

    # RWF
    w = envsim.rigid_wheel(z, dx=dx, radius=r)
    ref = scipy_rwf(z, dx, r)
    assert np.allclose(w, ref, rtol=0, atol=1e-12), "RWF differs from grey_dilation"
    t_env = timeit(lambda: envsim.rigid_wheel(z, dx=dx, radius=r))
    t_ref = timeit(lambda: scipy_rwf(z, dx, r))
    report.row("envelope", f"rwf R0, N={n}, {2 * half_width(r, dx) + 1} taps", t_env, "scipy grey_dilation", t_ref, ">= 15x")

    # DEC
    wd, bd = envsim.tandem_cam(z, dx=dx, **cam)
    wr, br = scipy_dec(z, dx, **cam)
    assert np.allclose(wd, wr, rtol=0, atol=1e-12) and np.allclose(bd, br, rtol=0, atol=1e-9), "DEC differs"
    t_env = timeit(lambda: envsim.tandem_cam(z, dx=dx, **cam))
    t_ref = timeit(lambda: scipy_dec(z, dx, **cam))
    report.row(
        "envelope", f"dec TNO cam, N={n}, {2 * half_width(cam['a_e'], dx) + 1} taps", t_env,
        "grey_dilation + numpy tandem", t_ref, ">= 5x",
    )

    run_boundary(report, z, dx)

    # Window flatness (cost per sample, same road; the window set by the size).
    for name, fn in [
        ("rwf", lambda taps: (lambda: envsim.rigid_wheel(z, dx=dx, radius=(taps + 0.5) * dx))),
        ("dec", lambda taps: (lambda: envsim.tandem_cam(z, dx=dx, a_e=(taps + 0.5) * dx, b_e=cam["b_e"],
                                                        c_e=cam["c_e"], l_s=cam["l_s"]))),
    ]:
        t50 = timeit(fn(50), repeat=5)
        t3000 = timeit(fn(3000), repeat=5)
        report.row("envelope", f"{name} window flatness: 3000 taps/side (vs 50)", t3000,
                   f"envsim {name} at 50 taps/side", t50, ">= 0.4x (3000 <= 2.5x 50)")


def rust_core(z: np.ndarray, dx: float) -> dict[str, tuple[float, str]]:
    """Seconds of the Rust core (best of 3) and its sum(w), per line of
    ``target/release/examples/timing`` on the same array: ``copy`` (two new
    arrays from z), ``scp``/``rwf``/``dec`` (``Envelope::apply(&z)``) and
    ``scp+copy``... (one copy of z, then ``Envelope::apply_vec``: what the
    Python call does)."""
    import subprocess
    import tempfile
    from pathlib import Path

    exe = Path(__file__).resolve().parents[2] / "target" / "release" / "examples" / "timing"
    if not exe.exists():
        raise SystemExit(f"{exe} not found: cargo build --release -p envsim-envelope --example timing")
    with tempfile.NamedTemporaryFile(suffix=".f64") as f:
        np.ascontiguousarray(z, dtype="<f8").tofile(f.name)
        text = subprocess.run([str(exe), "0", repr(dx), f.name], check=True, capture_output=True).stdout.decode()
    out = {}
    for line in text.splitlines():
        parts = line.split()
        if parts and parts[0].split("+")[0].split("-")[0] in ("scp", "rwf", "dec", "copy"):
            ns = float(parts[parts.index("ns/sample") - 1])
            out[parts[0]] = (ns * 1e-9 * len(z), parts[-1])
    return out


# Issue 24's targets for the core, ns per sample at 1e6 samples, dx = 1 mm.
CORE_NS = {"scp": 3.0, "rwf": 25.0, "dec": 30.0}


def run_boundary(report, z: np.ndarray, dx: float) -> None:
    """The Rust core against issue 24's targets (ns/sample; SCP within 2x of
    the copy of the bytes it reads and writes), and the Python call against
    the same work in Rust (one copy of z, then ``apply_vec``) on the same
    array: target, the call within 1.10x."""
    core = rust_core(z, dx)
    n = len(z)
    for model in ("scp", "rwf", "dec"):
        t = core[model][0]
        report.row("envelope", f"core {model} Envelope::apply (new arrays), {n} samples, ns/sample", t * 1e9 / n,
                   f"target {CORE_NS[model]:g} ns/sample", CORE_NS[model],
                   f">= 1x ({model} <= {CORE_NS[model]:g} ns/sample)", unit="ns")
    # `apply` writes two new arrays: most of its time is the first touch of
    # their pages (as for the copy into two new arrays beside it); `apply_into`
    # on two buffers the caller owns and has touched before is the filter's
    # own cost (as the CLI's reused block buffers see it), against the same
    # copy into such buffers.
    report.row("envelope", f"core scp Envelope::apply_into, touched buffers, {n} samples, ns/sample",
               core["scp-into"][0] * 1e9 / n, f"target {CORE_NS['scp']:g} ns/sample", CORE_NS["scp"],
               f">= 1x (scp <= {CORE_NS['scp']:g} ns/sample)", unit="ns")
    report.row("envelope", "core scp apply (2 new arrays) vs a copy into 2 new arrays", core["scp"][0],
               "copy of z to 2 new arrays (crates/envelope/examples/timing.rs)", core["copy"][0],
               ">= 0.5x (scp <= 2x the copy)")
    report.row("envelope", "core scp apply_into (touched) vs a copy into 2 touched arrays", core["scp-into"][0],
               "copy of z into 2 touched arrays (timing)", core["copy-into"][0], ">= 0.5x (scp <= 2x the copy)")
    for model in ("scp", "rwf", "dec"):
        w, _ = envsim.filter(z, dx=dx, model=model)
        t_core, sum_core = core[f"{model}+copy"]
        same = repr(float(np.sum(w))) == sum_core or repr(float(sum(w.tolist()))) == sum_core
        t_py = timeit(lambda: envsim.filter(z, dx=dx, model=model), repeat=5)
        report.row("envelope", f"python filter(model={model}) vs Rust core, same z" + ("" if same else " (sums differ!)"),
                   t_py, "copy + Envelope::apply_vec (timing)", t_core, ">= 0.909x (call <= 1.10x core)")
