"""The TNO 205/60 R15 vertical ring (``TyreParams::tno_205_60_r15``: a fixed
top at 4000 N, one belt mass, the contact) as the ``[tyre]`` tables of a
parameter file, for the tests that write their own vehicle or in-plane
parameter files."""


def tno_tyre_toml(name: str, **contact: float) -> str:
    """The ``[tyre]`` tables named ``name``; ``contact`` adds keys to
    ``[tyre.contact]`` (``k_cr=150000.0``)."""
    extra = "".join(f"{k} = {v!r}\n" for k, v in contact.items())
    return f"""[tyre]
name = "{name}"
gravity = 9.81

[tyre.top]
kind = "fixed"
static_load = 4000.0

[[tyre.mass]]
name = "belt"
mass = 7.698
k = 1784577.0130664457
c = 361.822361656403

[tyre.contact]
k = 237559.96366230378
c = 50.0
{extra}"""
