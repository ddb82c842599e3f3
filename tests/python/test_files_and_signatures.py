"""The promises README makes at the Python boundary: a file that cannot be
read raises the OSError subclass ``open()`` would (FileNotFoundError,
IsADirectoryError), for every function that takes a file; and the spectral
functions have scipy.signal's signatures, positional order and defaults
included, with scipy's numbers."""

from __future__ import annotations

import inspect
import pathlib
from typing import Any, Callable

import numpy as np
import pytest
import scipy.signal

import envsim

DATA = pathlib.Path(__file__).resolve().parents[2] / "examples" / "data"
Z = 0.01 * np.sin(np.arange(400) * 0.05)

# name -> call(path): every way a public function reads a file.
FILE_CALLS: dict[str, Callable[[pathlib.Path], Any]] = {
    "read_tir": lambda p: envsim.read_tir(p),
    "read_crg": lambda p: envsim.read_crg(p),
    "read_rdf": lambda p: envsim.read_rdf(p),
    "filter(tir=)": lambda p: envsim.filter(Z, dx=0.005, tir=p),
    "envelope_halo(tir=)": lambda p: envsim.envelope_halo(dx=0.005, tir=p),
    "filter_3d(tir=)": lambda p: envsim.filter_3d(envsim.read_crg(DATA / "belgian_block.crg"), tir=p),
    "simulate(tir=)": lambda p: envsim.simulate(Z, dx=0.005, speed=10.0, tir=p),
    "simulate(params=)": lambda p: envsim.simulate(Z, dx=0.005, speed=10.0, params=p),
    "simulate(in_plane, tir=)": lambda p: envsim.simulate(Z, dx=0.005, speed=10.0, in_plane=True, tir=p),
    "modes(params)": lambda p: envsim.modes(p),
    "modes(tir=)": lambda p: envsim.modes(tir=p),
    "mf_fx(tir=)": lambda p: envsim.mf_fx([0.0, 0.1], 4000.0, tir=p),
    "vehicle_modes(params=)": lambda p: envsim.vehicle_modes(params=p),
    "vehicle_modes(tir=)": lambda p: envsim.vehicle_modes(preset="sedan", tir=p),
    "vehicle_simulate(crg, road)": lambda p: envsim.vehicle_simulate(p, preset="sedan", speed=10.0),
    "vehicle_simulate(tir=)": lambda p: envsim.vehicle_simulate(DATA / "belgian_block.crg", preset="sedan", speed=10.0, tir=p),
    "vehicle_simulate(params=)": lambda p: envsim.vehicle_simulate(DATA / "belgian_block.crg", speed=10.0, params=p),
    "study(tir=)": lambda p: envsim.study(p.parent / "out", reduced=True, tir=p),
    "study(params=)": lambda p: envsim.study(p.parent / "out", reduced=True, params=p),
}

# Parameters that name a file written, not read.
OUTPUTS = {("write_crg", "path"), ("study", "out_dir")}


def _file_parameters() -> set[tuple[str, str]]:
    """(function, parameter) of every file the stub's functions read: a
    parameter typed ``os.PathLike``, and the ``tir`` of ``**tyre`` options."""
    import ast

    stub = pathlib.Path(envsim.__file__).with_name("_envsim.pyi")
    tree = ast.parse(stub.read_text())
    typed_dicts = {
        n.name: {a.target.id for a in n.body if isinstance(a, ast.AnnAssign) and isinstance(a.target, ast.Name)}
        for n in tree.body
        if isinstance(n, ast.ClassDef)
    }
    found = set()
    for n in tree.body:
        if not isinstance(n, ast.FunctionDef):
            continue
        a = n.args
        for arg in a.posonlyargs + a.args + a.kwonlyargs:
            if arg.annotation is not None and "PathLike" in ast.unparse(arg.annotation):
                found.add((n.name, arg.arg))
        if a.kwarg is not None and a.kwarg.annotation is not None:
            unpacked = ast.unparse(a.kwarg.annotation)
            for name, keys in typed_dicts.items():
                if name in unpacked and "tir" in keys:
                    found.add((n.name, "tir"))
    return found - OUTPUTS


def test_every_file_parameter_has_a_case() -> None:
    """A new function or keyword taking a path gets a FILE_CALLS row."""
    covered = set()
    for name in FILE_CALLS:
        fn, _, rest = name.partition("(")
        param = rest.rstrip(")").split(",")[-1].strip().rstrip("=") if rest else "path"
        covered.add((fn, param))
    missing = _file_parameters() - covered
    assert not missing, f"no FILE_CALLS case for {sorted(missing)}"


@pytest.mark.parametrize("name", sorted(FILE_CALLS))
def test_a_missing_file_is_file_not_found(name: str, tmp_path: pathlib.Path) -> None:
    # The suffix each reader expects, so that only the file's absence is wrong.
    suffix = ".crg" if "crg" in name else ".rdf" if "rdf" in name else ".toml" if "params" in name else ".tir"
    missing = tmp_path / f"no-such{suffix}"
    with pytest.raises(FileNotFoundError) as e:
        FILE_CALLS[name](missing)
    assert e.value.filename == str(missing), e.value
    assert not isinstance(e.value, ValueError)
    if "params" not in name:  # (the TOML reader words its own message)
        assert str(e.value) == f"[Errno 2] No such file or directory: '{missing}'", e.value


@pytest.mark.parametrize("name", sorted(FILE_CALLS))
def test_a_directory_is_is_a_directory_error(name: str, tmp_path: pathlib.Path) -> None:
    suffix = ".crg" if "crg" in name else ".rdf" if "rdf" in name else ".toml" if "params" in name else ".tir"
    folder = tmp_path / f"folder{suffix}"
    folder.mkdir()
    with pytest.raises(IsADirectoryError):
        FILE_CALLS[name](folder)


def test_write_crg_into_a_missing_directory_is_file_not_found(tmp_path: pathlib.Path) -> None:
    with pytest.raises(FileNotFoundError):
        envsim.write_crg(tmp_path / "nope" / "a.crg", [0.0, 1.0], [0.0, 1.0], np.zeros((2, 2)))


SPECTRAL = ["welch", "csd", "coherence", "periodogram"]


@pytest.mark.parametrize("name", SPECTRAL)
def test_signatures_are_scipys(name: str) -> None:
    ours = inspect.signature(getattr(envsim, name)).parameters
    theirs = inspect.signature(getattr(scipy.signal, name)).parameters
    assert list(ours) == list(theirs), name
    for p in theirs:
        assert ours[p].kind == theirs[p].kind, (name, p)
        assert ours[p].default == theirs[p].default, (name, p, ours[p].default)


def _close(a: Any, b: Any) -> None:
    for x, y in zip(a, b):
        np.testing.assert_allclose(x, y, rtol=1e-10, atol=1e-14 * float(np.max(np.abs(y))))


SIG = np.sin(np.arange(8192) * 0.31) + 0.3 * np.cos(np.arange(8192) * 1.7) + 0.01 * np.arange(8192) % 3
SIG2 = np.roll(SIG, 5) * 0.7 + 0.2 * np.sin(np.arange(8192) * 2.2)


def test_positional_calls_as_in_scipy() -> None:
    _close(envsim.welch(SIG, 100.0, "hann", 4096), scipy.signal.welch(SIG, 100.0, "hann", 4096))
    _close(
        envsim.welch(SIG, 100.0, ("tukey", 0.25), 1024, 256, 2048, "linear", True, "spectrum"),
        scipy.signal.welch(SIG, 100.0, ("tukey", 0.25), 1024, 256, 2048, "linear", True, "spectrum"),
    )
    _close(envsim.csd(SIG, SIG2, 50.0, "hamming", 512), scipy.signal.csd(SIG, SIG2, 50.0, "hamming", 512))
    _close(
        envsim.coherence(SIG, SIG2, 50.0, "hann", 512, 128),
        scipy.signal.coherence(SIG, SIG2, 50.0, "hann", 512, 128),
    )
    _close(envsim.periodogram(SIG, 10.0, "hann", 10000), scipy.signal.periodogram(SIG, 10.0, "hann", 10000))


@pytest.mark.parametrize("nperseg,nfft", [(256, None), (255, None), (256, 301)])
@pytest.mark.parametrize("scaling", ["density", "spectrum"])
def test_two_sided_spectra_are_scipys(nperseg: int, nfft: int | None, scaling: str) -> None:
    kw = dict(nperseg=nperseg, nfft=nfft, return_onesided=False, scaling=scaling)
    _close(envsim.welch(SIG, 20.0, **kw), scipy.signal.welch(SIG, 20.0, **kw))
    _close(envsim.csd(SIG, SIG2, 20.0, **kw), scipy.signal.csd(SIG, SIG2, 20.0, **kw))
    _close(
        envsim.welch(SIG, 20.0, average="median", **kw),
        scipy.signal.welch(SIG, 20.0, average="median", **kw),
    )
    for n in [1000, 1001]:
        _close(
            envsim.periodogram(SIG[:n], 20.0, return_onesided=False, scaling=scaling),
            scipy.signal.periodogram(SIG[:n], 20.0, return_onesided=False, scaling=scaling),
        )
    # Along an axis too.
    two = np.stack([SIG, SIG2])
    _close(envsim.welch(two, 20.0, **kw), scipy.signal.welch(two, 20.0, **kw))


def test_the_extensions_spectral_functions_take_scipys_positional_order() -> None:
    from envsim import _envsim

    _close(_envsim.welch(SIG, 100.0, "hann", 4096), scipy.signal.welch(SIG, 100.0, "hann", 4096))
    f, h, c = _envsim.frf_h1(SIG, SIG2, 100.0, "hann", 512)
    _close((f, c), scipy.signal.coherence(SIG, SIG2, 100.0, "hann", 512))


def test_a_callable_detrend_is_refused_clearly() -> None:
    with pytest.raises(envsim.EnvsimError, match="detrend"):
        envsim.welch(SIG, 1.0, detrend=lambda x: x)


def test_a_misspelt_tyre_keyword_is_a_type_error(tmp_path: pathlib.Path) -> None:
    import subprocess
    import sys

    good = tmp_path / "good.py"
    good.write_text(
        "import numpy as np\nimport envsim\n"
        "z = np.zeros(100)\n"
        "w, beta = envsim.filter(z, dx=0.01, model='rwf', radius=0.3)\n"
        "w, beta = envsim.filter(z, dx=0.01, contact_length='paper', load=3000.0, tir='a.tir')\n"
        "n: int = envsim.envelope_halo(dx=0.01, a_e=0.4)\n"
        "f, p = envsim.welch(z, 100.0, 'hann', 64)\n"
    )
    bad = tmp_path / "bad.py"
    bad.write_text(
        "import numpy as np\nimport envsim\n"
        "envsim.filter(np.zeros(100), dx=0.01, radus=0.3)\n"
        "envsim.filter(np.zeros(100), dx=0.01, load='heavy')\n"
    )
    run = lambda p: subprocess.run(  # noqa: E731
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", str(p)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    ok = run(good)
    assert ok.returncode == 0, ok.stdout
    out = run(bad)
    assert out.returncode == 1, out.stdout
    assert 'Unexpected keyword argument "radus"' in out.stdout, out.stdout
    assert "load" in out.stdout and "incompatible type" in out.stdout, out.stdout
