"""simulate's ``load`` and envelope keywords are the CLI's ``--load`` and
envelope flags: the same set-up gives the same numbers bit for bit, each
keyword changes the result, and a keyword the set-up has no use for is
refused by name."""

from __future__ import annotations

import pathlib

import numpy as np
import pytest
from test_setup import DX, cli, road, same

import envsim

# (Python keywords, CLI flags): each on a raw road through the DEC cam.
CASES = [
    ({"load": 3200.0}, ["--load", "3200"]),
    ({"contact_length": "paper"}, ["--contact-length", "paper"]),
    ({"contact_length": "paper", "load": 3000.0, "zeta": 0.6}, ["--contact-length", "paper", "--load", "3000", "--zeta", "0.6"]),
    ({"a_e": 0.4, "b_e": 0.25, "c_e": 1.4, "l_s": 0.1}, ["--a-e", "0.4", "--b-e", "0.25", "--c-e", "1.4", "--l-s", "0.1"]),
]


@pytest.mark.parametrize("kw,flags", CASES)
def test_keywords_are_the_cli_flags(tmp_path: pathlib.Path, kw: dict, flags: list[str]) -> None:
    z = road()
    path = tmp_path / "road.csv"
    path.write_text("x,z\n" + "".join(f"{repr(i * DX)},{float(v)!r}\n" for i, v in enumerate(z)))
    py = envsim.simulate(z, dx=DX, speed=20.0, params="tno-205-60-r15", model="dec", **kw)
    same(py, cli(["simulate", str(path), "--preset", "tno-205-60-r15", "--speed", "20", "--model", "dec", *flags]))
    plain = envsim.simulate(z, dx=DX, speed=20.0, params="tno-205-60-r15", model="dec")
    assert not np.array_equal(py["fz"], plain["fz"]), kw


def test_radius_reaches_the_rigid_wheel() -> None:
    z = road()
    a = envsim.simulate(z, dx=DX, speed=20.0, model="rwf", radius=0.25)
    b = envsim.simulate(z, dx=DX, speed=20.0, model="rwf")
    assert not np.array_equal(a["w"], b["w"])


def test_envelope_keywords_need_a_model_and_typos_are_type_errors() -> None:
    w = np.zeros(200)
    with pytest.raises(envsim.EnvsimError):
        envsim.simulate(w, dx=DX, speed=10.0, a_e=0.4)
    with pytest.raises(TypeError, match="radus"):
        envsim.simulate(w, dx=DX, speed=10.0, model="rwf", radus=0.3)  # type: ignore[call-arg]
