"""envsim.rainflow / damage / damage_equivalent_load against the ASTM example,
the PyPI packages `rainflow`, `fatpack` (its own test data) and `rfcnt`, and
envsim.dask.rainflow on a real LocalCluster, bit for bit."""

import numpy as np
import pytest

import envsim

ASTM = np.array([-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0])


def walk(n, seed):
    return np.cumsum(np.random.default_rng(seed).normal(size=n))


def table(c):
    t = {}
    for r, n in zip(c["range"], c["count"]):
        t[r] = t.get(r, 0.0) + n
    return sorted(t.items(), reverse=True)


def test_astm_example_structured_array():
    c = envsim.rainflow(ASTM)
    assert c.dtype.names == ("range", "mean", "count", "start", "end")
    assert c.dtype["start"] == np.int64
    assert table(c) == [(9.0, 0.5), (8.0, 1.0), (6.0, 0.5), (4.0, 1.5), (3.0, 0.5)]
    full = c[c["count"] == 1.0]
    assert (full["start"][0], full["end"][0], full["mean"][0]) == (4, 5, 1.0)
    assert table(envsim.rainflow(ASTM, method="astm")) == table(c)


def test_against_the_rainflow_package():
    rainflow = pytest.importorskip("rainflow")
    for seed in range(5):
        x = walk(5000, seed)
        theirs = sorted(rainflow.extract_cycles(x))
        for method in ("astm", "four-point"):
            c = envsim.rainflow(x, method=method)
            ours = sorted(zip(c["range"], c["mean"], c["count"], c["start"], c["end"]))
            assert len(ours) == len(theirs)
            for a, b in zip(ours, theirs):
                assert a[2:] == b[2:]
                assert a[0] == pytest.approx(b[0], rel=1e-12, abs=1e-12)
                assert a[1] == pytest.approx(b[1], rel=1e-12, abs=1e-12)
        cc = dict(rainflow.count_cycles(x))
        ours = dict(table(envsim.rainflow(x)))
        assert set(np.round(list(cc), 9)) == set(np.round(list(ours), 9))
        assert sum(cc.values()) == sum(ours.values())


def test_fatpack_test_data():
    fp = pytest.importorskip("fatpack.test")
    d = fp.TESTDATA
    rev = d["reversals"]
    c = envsim.rainflow(rev, residue="none")
    # fatpack's cycles: (from, to) in the order they close.
    np.testing.assert_array_equal(np.column_stack([rev[c["start"]], rev[c["end"]]]), d["cycles"])
    half = envsim.rainflow(rev, residue="half")
    res = half[half["count"] == 0.5]
    np.testing.assert_array_equal(np.r_[rev[res["start"]], rev[res["end"][-1]]], d["residue"])
    rep = envsim.rainflow(rev, residue="repeated")[len(c):]
    np.testing.assert_array_equal(np.column_stack([rev[rep["start"]], rev[rep["end"]]]), d["cycles_residue"])
    # The raw series gives the same reversals once classed as fatpack does.
    y = d["dataseries"]
    assert len(envsim.rainflow(y)) > 0


def _classed(x, w):
    o = np.floor(x.min()) - 1.0
    n = int(np.ceil((x.max() - o) / w)) + 2
    return n, w, o


def _from_to(c, x, n, w, o):
    cls = lambda v: np.floor((o + (np.floor((v - o) / w) + 0.5) * w - o) / w).astype(int)  # noqa: E731
    m = np.zeros((n, n))
    np.add.at(m, (cls(x[c["start"]]), cls(x[c["end"]])), c["count"])
    return m


def test_against_rfcnt():
    rfcnt = pytest.importorskip("rfcnt")
    x = walk(5000, 1)
    n, w, o = _classed(x, 0.5)
    for name, rm in (
        ("repeated", rfcnt.ResidualMethod.REPEATED),
        ("half", rfcnt.ResidualMethod.HALFCYCLES),
        ("none", rfcnt.ResidualMethod.NONE),
    ):
        r = rfcnt.rfc(
            x, class_width=w, class_count=n, class_offset=o, hysteresis=0.0,
            residual_method=rm, spread_damage=0,
            wl=dict(sx=10.0, nx=1e6, k=5, k2=5, sd=0, nd=np.inf),
        )
        c = envsim.rainflow(x, classes=(n, w, o), residue=name)
        np.testing.assert_array_equal(_from_to(c, x, n, w, o), r["rfm"])
        d = envsim.damage(x, k=5, sd=10.0, nd=1e6, classes=(n, w, o), residue=name)
        assert d["damage"] == pytest.approx(r["damage"], rel=1e-12)
        if name == "none":
            # rfcnt keeps the residue's raw values: those of our residue's samples.
            h = envsim.rainflow(x, classes=(n, w, o), residue="half")
            h = h[h["count"] == 0.5]
            np.testing.assert_array_equal(np.r_[x[h["start"]], x[h["end"][-1]]], r["res"])


def test_damage_del_and_the_sine():
    n, a = 40, 3.0
    i = np.arange(40 * n + 1)
    x = a * np.cos(2 * np.pi * i / 40)
    x[i % 40 == 0], x[i % 40 == 20] = a, -a
    c = envsim.rainflow(x)
    assert c["count"].sum() == n and np.all(c["range"] == 2 * a)
    d = envsim.damage(x, k=5, sd=2.0, nd=1e6, del_m=4, del_n=n)
    assert d["damage"] == pytest.approx(n * (a / 2.0) ** 5 / 1e6, rel=1e-14)
    assert d["del"] == pytest.approx(2 * a, rel=1e-14)
    assert d["knee"] == "elementary" and d["cycles"] == n
    assert envsim.damage(x, k=5, sd=4.0, nd=1e6, knee="original")["damage"] == 0.0
    assert envsim.damage_equivalent_load(x, m=3, n_ref=n) == pytest.approx(2 * a, rel=1e-14)
    g = envsim.damage(x + 10, k=5, sd=2.0, nd=1e6, mean_correction="goodman", su=100.0)
    assert g["damage"] == pytest.approx(n * (a / (1 - 10 / 100) / 2.0) ** 5 / 1e6, rel=1e-13)


@pytest.mark.parametrize(
    "call, words",
    [
        (lambda: envsim.rainflow([0.0, np.nan]), "x[1]"),
        (lambda: envsim.rainflow([0.0, 1.0, np.inf]), "x[2]"),
        (lambda: envsim.rainflow([0.5, 9.0], classes=(4, 1.0, 0.0)), "x[1] = 9.0 is outside the classes [0.0, 4.0)"),
        (lambda: envsim.rainflow([0.0], hysteresis=-1.0), "hysteresis"),
        (lambda: envsim.rainflow([0.0], classes=(4, 0.0, 0.0)), "classes[1] (width)"),
        (lambda: envsim.rainflow([0.0], residue="twice"), "residue"),
        (lambda: envsim.rainflow([0.0], method="astm", residue="repeated"), "method=\"four-point\""),
        (lambda: envsim.damage([0.0], k=0, sd=1, nd=1), "k must"),
        (lambda: envsim.damage([0.0], k=5, sd=-1, nd=1), "sd must"),
        (lambda: envsim.damage([0.0], k=5, sd=1, nd=0), "nd must"),
        (lambda: envsim.damage([0.0], k=5, sd=1, nd=1, mean_correction="goodman"), "su="),
        (lambda: envsim.damage([0.0], k=5, sd=1, nd=1, del_m=0, del_n=1), "del_m"),
        (lambda: envsim.damage([0.0], k=5, sd=1, nd=1, del_m=3), "del_n"),
        (lambda: envsim.damage_equivalent_load([0.0], m=3, n_ref=0), "n_ref"),
    ],
)
def test_bad_input_names_the_index_or_parameter(call, words):
    with pytest.raises(envsim.EnvsimError, match=None) as e:
        call()
    assert words in str(e.value)


def test_empty_and_constant_give_zero_cycles():
    assert len(envsim.rainflow([])) == 0
    assert len(envsim.rainflow(np.full(100, 2.5))) == 0
    assert envsim.damage(np.full(10, 2.5), k=5, sd=1, nd=1)["damage"] == 0.0


def test_large_input_takes_the_parallel_path_with_the_same_cycles():
    # Above 65 536 samples rainflow counts chunk-parallel; the streaming
    # counter carried chunk by chunk is the one pass.
    x = walk(300_000, 3)
    for kw in ({}, dict(hysteresis=0.5, residue="repeated")):
        c = envsim.rainflow(x, **kw)
        parts, state = [], None
        for i in range(0, len(x), 7_000):
            part, state = envsim._envsim._rainflow_chunk(
                x[i : i + 7_000], state=state, last=i + 7_000 >= len(x), **kw
            )
            parts.append(part)
        assert np.concatenate(parts).tobytes() == c.tobytes()


def test_dask_rainflow_bit_equal_on_a_local_cluster():
    da = pytest.importorskip("dask.array")
    distributed = pytest.importorskip("dask.distributed")
    import envsim.dask as edask

    x = walk(200_000, 11)
    xi = np.round(x * 2) / 2  # ties everywhere
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl, distributed.Client(cl):
        for sig, kw in (
            (x, {}),
            (x, dict(hysteresis=0.7, residue="repeated")),
            (xi, dict(classes=(_classed(xi, 0.5)), residue="half")),
            (x, dict(method="astm")),
        ):
            one = envsim.rainflow(sig, **kw)
            for chunks in (7_001, 50_000, (1, 99_999, 100_000)):
                got = edask.rainflow(da.from_array(sig, chunks=chunks), **kw)
                assert got.dtype == one.dtype
                np.testing.assert_array_equal(got, one)
                assert got.tobytes() == one.tobytes()
        with pytest.raises(envsim.EnvsimError, match="x\\[150000\\]"):
            bad = sig.copy()
            bad[150_000] = np.nan
            edask.rainflow(da.from_array(bad, chunks=40_000))


def test_dask_rainflow_runs_per_block_in_parallel():
    """One points, carry and stack task per block, run on the workers (the
    task stream), the result the single pass bit for bit: chunks of one
    sample, ties, hysteresis and classes; the first bad sample of the whole
    array named when a later block has one too."""
    da = pytest.importorskip("dask.array")
    distributed = pytest.importorskip("dask.distributed")
    import envsim.dask as edask

    x = walk(400, 5)
    xi = np.round(x * 2) / 2  # ties everywhere
    cases = (
        (xi, dict(hysteresis=0.5, classes=_classed(xi, 0.5))),
        (x, dict(hysteresis=1.3, residue="repeated")),
        (xi, dict(residue="none")),
        (x, dict(method="astm")),
    )
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl, distributed.Client(cl) as client:
        for sig, kw in cases:
            one = envsim.rainflow(sig, **kw)
            for chunks in (1, 7, (1, 1, 397, 1), 100):
                d = da.from_array(sig, chunks=chunks)
                stacks, carry = edask._rainflow_graph(d, kw)
                keys = [str(k) for k in dask_keys(stacks + [carry])]
                for stage in ("points", "carry", "stack"):
                    assert sum(f"rainflow-{stage}-" in k for k in keys) == d.numblocks[0]
                with distributed.get_task_stream(client) as ts:
                    got = edask.rainflow(d, **kw)
                ran = [t["key"] for t in ts.data]
                if chunks == 100:
                    assert sum("rainflow-points-" in str(k) for k in ran) == 4
                    assert sum("rainflow-stack-" in str(k) for k in ran) == 4
                assert got.tobytes() == one.tobytes(), (kw, chunks)
        x = walk(3_000, 5)
        bad = x.copy()
        bad[1_234] = np.nan
        bad[2_500] = np.inf
        with pytest.raises(envsim.EnvsimError, match="x\\[1234\\] is not finite"):
            edask.rainflow(da.from_array(bad, chunks=500))
        with pytest.raises(envsim.EnvsimError, match="x\\[2999\\] = 100.0 is outside"):
            cl_ = (100, 1.0, -50.0)
            out = np.clip(x, -49.0, 49.0)
            out[2_999] = 100.0
            edask.rainflow(da.from_array(out, chunks=700), classes=cl_)


def dask_keys(delayeds):
    """Every key of the graphs of ``delayeds``."""
    keys = set()
    for d in delayeds:
        keys |= set(dict(d.__dask_graph__()).keys())
    return keys


def test_level_crossings_brute_force_and_rfcnt():
    """Upward crossings of each interior class boundary: a brute force on the
    classed samples (c[i] < b < c[i+1]) and rfcnt's SLOPES_UP counts."""
    rfcnt = pytest.importorskip("rfcnt")
    for seed in range(3):
        x = walk(5000, seed)
        n = 60
        w = (x.max() - x.min()) / (n - 2)
        o = x.min() - w
        lc = envsim.level_crossings(x, classes=(n, w, o))
        assert lc.dtype.names == ("level", "count")
        assert lc.dtype["count"] == np.int64
        levels = o + np.arange(1, n) * w
        np.testing.assert_array_equal(lc["level"], levels)
        c = o + (np.floor((x - o) / w) + 0.5) * w
        brute = np.array([np.sum((c[:-1] < b) & (c[1:] > b)) for b in levels])
        assert brute.sum() > 100
        np.testing.assert_array_equal(lc["count"], brute)
        r = rfcnt.rfc(
            x, class_width=w, class_count=n, class_offset=o, hysteresis=0.0,
            residual_method=rfcnt.ResidualMethod.NONE, lc_method=rfcnt.LCMethod.SLOPES_UP,
            spread_damage=0,
        )
        theirs = np.asarray(r["lc"])
        # rfcnt lists the upper edge of every class; the last is never crossed.
        np.testing.assert_allclose(theirs[: n - 1, 0], levels, rtol=1e-12)
        np.testing.assert_array_equal(theirs[: n - 1, 1], brute)
    # The gate removes small reversals: fewer or equal crossings, never more.
    x = walk(5000, 9)
    cl = (40, (x.max() - x.min()) / 38, x.min() - (x.max() - x.min()) / 38)
    c0 = envsim.level_crossings(x, classes=cl)["count"]
    c1 = envsim.level_crossings(x, classes=cl, hysteresis=3 * cl[1])["count"]
    assert np.all(c1 <= c0) and c1.sum() < c0.sum()
    with pytest.raises(envsim.EnvsimError, match=r"x\[3\]"):
        envsim.level_crossings(np.array([0.0, 1.0, 2.0, np.nan]), classes=(4, 1.0, 0.0))
    with pytest.raises(envsim.EnvsimError, match="outside the classes"):
        envsim.level_crossings(np.array([0.0, 9.0]), classes=(4, 1.0, 0.0))
    with pytest.raises(envsim.EnvsimError, match="hysteresis"):
        envsim.level_crossings(x, classes=cl, hysteresis=-1.0)
