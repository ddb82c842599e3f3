"""The Python boundary under hostile arguments: every public function, every
argument replaced by hostile values, in a subprocess. Each call must return
finite results or raise an ordinary Python exception: never a crash, never a
PanicException, never inf/NaN from finite input. Also: bounded recursion of
params dicts, Ctrl-C interrupts a long call, and arrays are copied before the
GIL is released."""

import pathlib
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import envsim
from interrupt import ctrl_c_latency

HOSTILE_DRIVER = textwrap.dedent(
    r"""
    import math, sys, tempfile
    import numpy as np
    import envsim

    def nonfinite(v):
        if isinstance(v, (tuple, list)):
            return any(nonfinite(x) for x in v)
        if isinstance(v, dict):
            return any(nonfinite(x) for x in v.values())
        if isinstance(v, np.ndarray) and v.dtype.kind in "fc":
            return not np.all(np.isfinite(v))
        if isinstance(v, float):
            return not math.isfinite(v)
        return False

    z = np.sin(np.arange(400) * 0.1) * 0.01
    big = np.array([1e308, -1e308] * 200)
    ARRAYS = [[], [0.0], [np.nan, 0.0, 0.0], [np.inf, 0.0, 0.0], big, np.zeros((3, 3)),
              "abc", None, [[1.0, 2.0]], np.arange(800.0)[::2], np.array(["a", "b"]),
              np.zeros(3, dtype=complex), [10**400, 1], {"a": 1}]
    NUMBERS = [0.0, -1.0, float("nan"), float("inf"), 1e-300, 1e308, "x", None, 10**400]
    SIZES = [0, -1, 1, 2**31, 2**62, 2**64 - 1, 2**64, 1e9, "8", None]
    NAMES = ["", "nope", "\x1b[31m", "a" * 10000, 0, None]
    selfref = {}
    selfref["s"] = selfref
    deep = {}
    d = deep
    for _ in range(100000):
        d["k"] = {}
        d = d["k"]
    PARAMS = [selfref, deep, {"mass": [selfref]}, {"gravity": 1e308}, "nope", 12, [1, 2],
              "/nonexistent/file.toml", {"top": {"kind": "free"}, "mass": []}]
    tmp = tempfile.mkdtemp()
    DATA = sys.argv[1]
    # Files for the readers: a small CRG, a road data file, the shipped .tir,
    # and damaged copies of them.
    gu, gv = np.arange(60) * 0.1, np.linspace(-1.0, 1.0, 5)
    gz = np.sin(gu)[:, None] * 0.01 + gv[None, :] * 0.001
    crg_file = tmp + "/small.crg"
    envsim.write_crg(crg_file, gu, gv, gz)
    rdf_file = tmp + "/r.rdf"
    with open(rdf_file, "w") as f:
        f.write("[UNITS]\nLENGTH = 'mm'\n[MODEL]\nMETHOD = '2D'\nROAD_TYPE = 'poly_line'\n"
                "[PARAMETERS]\n(XZ_DATA)\n{}\n0 0 0\n1000 10 20\n3000 30 40\n")
    tir_file = DATA + "/tno_205_60r15.tir"
    damaged = []
    for name, src in (("t.crg", crg_file), ("t.rdf", rdf_file), ("t.tir", tir_file)):
        data = open(src, "rb").read()
        for i, bad in enumerate((data[: len(data) // 2], data.replace(b"\n", b"\r\n"),
                                 b"\xff\x00" * 5000, data.replace(b"0", b"x"), b"")):
            path = f"{tmp}/{i}{name}"
            open(path, "wb").write(bad)
            damaged.append(path)
    PATHS = ["/nonexistent/x.crg", "", "\x00", tmp, 5, None, "a" * 5000 + ".crg"] + damaged
    crg = envsim.read_crg(crg_file)
    ROADS = [(gu, gv, gz), (gu, gv[:2], gz), (gu[::-1], gv, gz), (gu, gv, gz * np.nan),
             (gu, gv, gz * 1e308), (gu,), "abc", None, 5, (gu * 1e308, gv, gz), ([], [], [])]

    def base():
        w = envsim.filter(z, dx=0.01, model="rwf")[0]
        return {
            "filter": ((z,), dict(dx=0.01, model="dec")),
            "rigid_wheel": ((z,), dict(dx=0.01, radius=0.3)),
            "tandem_cam": ((z,), dict(dx=0.01, a_e=0.4, b_e=0.3, c_e=1.5, l_s=0.1)),
            "cam_params": ((), dict()),
            "simulate": ((w,), dict(dx=0.01, speed=10.0, beta=None, params=None,
                                    integrator="implicit", dt=None)),
            "modes": ((), dict(params=None)),
            "tyre_params": ((), dict(preset="quarter-car")),
            "welch": ((z,), dict(fs=100.0, window="hann", nperseg=64, noverlap=None,
                                 nfft=None, detrend="constant", scaling="density")),
            "csd": ((z, z), dict(fs=100.0, nperseg=64, nfft=None)),
            "coherence": ((z, z), dict(fs=100.0, nperseg=64, nfft=None)),
            "frf_h1": ((z, z + 1e-3), dict(fs=100.0, nperseg=64, nfft=None)),
            "periodogram": ((z,), dict(fs=100.0, window="boxcar", nfft=None)),
            "band_rms": ((np.arange(10.0), np.ones(10), 1.0, 5.0), dict()),
            "third_octave_bands": ((np.arange(1.0, 100.0), np.ones(99)), dict()),
            "iso8608_road": (("B",), dict(length=20.0, dx=0.05, seed=1)),
            "classify": ((np.random.default_rng(1).normal(0, 1e-3, 4000),), dict(dx=0.05)),
            "classify_details": ((np.random.default_rng(1).normal(0, 1e-3, 4000),),
                                 dict(dx=0.05, nperseg=None)),
            "obstacle_road": (("cleat",), dict(dx=0.01, height=0.01, length=0.05)),
            "resample": ((np.arange(10.0), np.arange(10.0)), dict(dx=0.5)),
            "study": ((tmp,), dict(reduced=True, length=5.0, classes="B", seeds=1)),
            "read_crg": ((crg_file,), dict()),
            "write_crg": ((tmp + "/out.crg", gu, gv, gz), dict(fmt="KRBI")),
            "read_rdf": ((rdf_file,), dict(dx=0.5, v=0.0, length=None, x_from=None, x_to=None)),
            "read_tir": ((tir_file,), dict()),
            "filter_3d": ((crg,), dict(v=0.0, track=None, width=None, n_width=None, tir=None)),
            "iri": ((np.random.default_rng(2).normal(0, 1e-3, 2000),), dict(dx=0.25, segment=None)),
            "crg.eval": ((0.5, 0.0), dict()),
            "crg.eval ": ((gu, np.zeros(len(gu))), dict()),
            "crg.profile": ((), dict(v=0.0)),
            "crg.filled": ((), dict()),
            "simulate ": ((z,), dict(dx=0.01, speed=10.0, model="dec", tir=tir_file,
                                     slope="none", dynamic_contact=True, integrator="implicit")),
            "modes ": ((), dict(tir=tir_file)),
        }

    def hostile_for(fname, name, value):
        if fname.startswith(("read_", "write_")) and name == "0" or name == "tir":
            return PATHS
        if fname == "filter_3d" and name == "0":
            return ROADS
        if name in ("fmt", "slope"):
            return NAMES
        if name == "n_width":
            return SIZES
        if name == "dynamic_contact":
            return [None, "yes", 2, float("nan")]
        if isinstance(value, np.ndarray) or isinstance(value, (list, tuple)):
            return ARRAYS
        if name in ("nperseg", "noverlap", "nfft", "seed", "seeds"):
            return SIZES
        if name in ("model", "window", "scaling", "detrend", "integrator", "preset",
                    "cls", "kind", "classes", "cam", "contact_length"):
            return NAMES
        if name == "params":
            return PARAMS
        if name == "out_dir" or fname == "study" and name == "0":
            return ["/nonexistent/dir/x", "\x00", 5]
        if isinstance(value, (float, int)) or value is None:
            return NUMBERS
        return NAMES

    calls = []
    for fname, (args, kwargs) in base().items():
        calls.append((fname, args, kwargs))
        for i, a in enumerate(args):
            for h in hostile_for(fname, str(i), a):
                calls.append((fname, args[:i] + (h,) + args[i + 1:], kwargs))
        for k, v in kwargs.items():
            for h in hostile_for(fname, k, v):
                calls.append((fname, args, {**kwargs, k: h}))
    # Keys the functions do not know, and the tyre options of filter.
    for h in NUMBERS:
        for key in ("radius", "a_e", "load", "zeta", "l_s"):
            calls.append(("filter", (z,), dict(dx=0.01, model="dec", **{key: h})))
    calls.append(("filter", (z,), dict(dx=0.01, bogus=1.0)))

    bad = []
    for n, (fname, args, kwargs) in enumerate(calls):
        print(f"CALL {n} {fname}", flush=True)
        try:
            name = fname.strip()
            obj = crg if name.startswith("crg.") else envsim
            r = getattr(obj, name.removeprefix("crg."))(*args, **kwargs)
        except BaseException as e:  # noqa: B036 - a PanicException is a BaseException
            if type(e).__name__ == "PanicException" or not isinstance(e, Exception):
                bad.append(f"{fname}: {type(e).__name__}: {e}")
            continue
        if nonfinite(r) and fname not in ("tyre_params",):
            bad.append(f"{fname}{tuple(type(a).__name__ for a in args)} {kwargs}: "
                       "non-finite result")
    print("BAD", len(bad))
    for b in bad:
        print("BAD:", b[:300])
    print("DONE", len(calls))
    """
)


def test_hostile_arguments_never_crash_or_panic() -> None:
    p = subprocess.run(
        [sys.executable, "-c", HOSTILE_DRIVER, str(pathlib.Path(__file__).resolve().parents[2] / "examples" / "data")],
        capture_output=True,
        text=True,
        timeout=600,
    )
    last = [line for line in p.stdout.splitlines() if line.startswith("CALL")][-1:]
    assert p.returncode == 0, f"crashed ({p.returncode}) after {last}: {p.stderr[-2000:]}"
    assert "\nDONE" in p.stdout, p.stdout[-2000:]
    bad = [line for line in p.stdout.splitlines() if line.startswith("BAD:")]
    assert not bad, "\n".join(bad)
    assert "PanicException" not in p.stderr


def test_self_referencing_and_deep_params_raise() -> None:
    d: dict = {}
    d["s"] = d
    with pytest.raises(envsim.EnvsimError, match="nested deeper"):
        envsim.modes(d)
    deep: dict = {}
    cur = deep
    for _ in range(100_000):
        cur["k"] = {}
        cur = cur["k"]
    with pytest.raises(envsim.EnvsimError, match="nested deeper"):
        envsim.modes(deep)


def test_sizes_are_refused_like_the_cli() -> None:
    x = np.zeros(1000)
    for kwargs in (dict(nperseg=10**9), dict(nperseg=256, nfft=2**33), dict(nperseg=256, nfft=2**62)):
        with pytest.raises(envsim.EnvsimError, match="limit"):
            envsim.welch(x, **kwargs)
    with pytest.raises(envsim.EnvsimError, match="limit"):
        envsim.periodogram(x, nfft=2**40)


def test_huge_finite_input_raises_naming_the_overflow() -> None:
    big = np.array([1e308, -1e308] * 100)
    with pytest.raises(envsim.EnvsimError, match="overflowed"):
        envsim.filter(big, dx=0.01, model="scp")
    with pytest.raises(envsim.EnvsimError, match="overflowed"):
        envsim.welch(big, nperseg=64)
    # Large but representable input is computed, not refused.
    w, beta = envsim.filter(big * 1e-10, dx=0.01, model="scp")
    assert np.all(np.isfinite(w)) and np.all(np.isfinite(beta))


CTRL_C = textwrap.dedent(
    r"""
    import sys, time
    import numpy as np
    import envsim
    w = np.zeros(200_000)
    print("start", flush=True)
    t0 = time.monotonic()
    try:
        # About 1e11 integration steps: hours if it is not interrupted.
        envsim.simulate(w, dx=0.005, speed=20.0, dt=1e-9, integrator="implicit")
    except KeyboardInterrupt:
        print(f"interrupted {time.monotonic() - t0:.3f}", flush=True)
    """
)


def test_ctrl_c_interrupts_a_long_call() -> None:
    latency = ctrl_c_latency(CTRL_C)
    print(f"Ctrl-C to KeyboardInterrupt: {latency:.3f} s (process exit included)")


def test_input_is_copied_before_the_gil_is_released() -> None:
    # Another thread writes NaN into the array while the call runs: the
    # result is that of the array as it was when the call started.
    rng = np.random.default_rng(7)
    z = rng.normal(0, 1e-3, 2_000_000)
    want = envsim.filter(z.copy(), dx=0.001, model="rwf")[0]
    stop = threading.Event()

    def scribble() -> None:
        while not stop.is_set():
            z[::1000] = np.nan
            time.sleep(0)

    for _ in range(3):
        z[:] = rng.normal(0, 1e-3, z.size)
        clean = z.copy()
        want = envsim.filter(clean, dx=0.001, model="rwf")[0]
        t = threading.Thread(target=scribble)
        stop.clear()
        # The copy happens before the thread can run (the GIL is held).
        t.start()
        try:
            got = None
            try:
                got = envsim.filter(z, dx=0.001, model="rwf")[0]
            except envsim.EnvsimError:
                pass  # the scribbler wrote before the call copied: refused, not silent
        finally:
            stop.set()
            t.join()
        if got is not None:
            np.testing.assert_array_equal(got, want)
