"""envsim on chunked :mod:`dask.array` data: one machine's cores or a cluster.

Install with ``pip install envsim[dask]``.

* :func:`filter` runs :func:`envsim.filter` on every chunk together with
  ``envsim.envelope_halo(...)`` samples of each neighbour (``map_overlap``
  with ``boundary="none"``: at the two ends of the whole array there is
  nothing, so the ends behave exactly like the single-machine ends, where the
  samples beyond the profile do not exist). Every output sample then sees the
  same road as on one machine, and the result is equal **bit for bit** to
  ``envsim.filter`` on the whole array, whatever the chunking.
* :func:`welch` computes, per chunk, the Welch estimate of the segments that
  start in that chunk (reading up to ``nperseg - 1`` samples of the next one)
  and combines them weighted by their segment counts: the sum of all segment
  periodograms over their number, equal to ``envsim.welch`` on the whole array
  to rounding.

* :func:`rainflow` counts every chunk on a worker at once and merges them
  exactly: each task finds its chunk's turning points with a fresh detector
  (``rainflow-points``); a chain of small tasks (``rainflow-carry``) replays
  the true detector, carrying a few numbers from chunk to chunk, over each
  chunk's head only, until it meets the fresh one; each chunk's true points
  are counted on an empty four-point stack with the records of the exact
  merge (``rainflow-stack``); the driver merges the stacks in order
  (``envsim::fatigue`` ``chunked`` and ``par_stack``; docs/fatigue.md, "Dask,
  in parallel"). The cycles are those of ``envsim.rainflow`` on the whole
  array, bit for bit and in the same order, whatever the chunking.

All work with any scheduler; with ``dask.distributed`` the chunks are
processed on the workers and only the results travel.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
import numpy.typing as npt

try:
    import dask
    import dask.array as da
except ImportError as e:  # pragma: no cover - depends on the environment
    raise ImportError(
        "envsim.dask needs dask: pip install 'envsim[dask]' (or dask[array])"
    ) from e

from . import _envsim

__all__ = ["filter", "rainflow", "welch"]


def _merge_small_chunks(chunks: tuple[int, ...], least: int) -> tuple[int, ...]:
    """Chunk sizes of at least ``least`` samples (neighbours merged in order)."""
    out: list[int] = []
    acc = 0
    for c in chunks:
        acc += c
        if acc >= least:
            out.append(acc)
            acc = 0
    if acc:
        if out:
            out[-1] += acc
        else:
            out.append(acc)
    return tuple(out)


def _filter_block(
    block: np.ndarray,
    *,
    halo: int,
    starts: tuple[int, ...],
    dx: float,
    model: str,
    tyre: dict[str, Any],
    block_info: dict[Any, Any] | None = None,
) -> np.ndarray:
    assert block_info is not None
    (i,) = block_info[0]["chunk-location"]
    (n_chunks,) = block_info[0]["num-chunks"]
    offset = starts[i]
    left = 0 if i == 0 else halo
    right = 0 if i == n_chunks - 1 else halo
    # Name a bad height by its index in the whole array (the library would
    # name its index within this extended block); the library checks again.
    bad = np.flatnonzero(~np.isfinite(block))
    if bad.size:
        raise _envsim.EnvsimError(
            f"non-finite road height {block[bad[0]]} at sample {offset - left + bad[0]}"
        )
    w, beta = _envsim.filter(block, dx=dx, model=model, **tyre)
    stop = len(block) - right
    return np.stack([w[left:stop], beta[left:stop]])


def filter(
    darr: Any, *, dx: float, model: str = "dec", **tyre: float | str
) -> tuple[Any, Any]:
    """Effective road ``(w, beta)`` of a 1-D dask array ``darr`` of heights (m,
    every ``dx`` m), as two lazy dask arrays with ``darr``'s chunks.

    Options as :func:`envsim.filter`. Chunks shorter than the halo are merged
    with their neighbours first (an array shorter than the halo becomes one
    chunk, filtered without overlap). Bad options raise :class:`envsim.EnvsimError`
    at once; bad heights (NaN, infinity) raise it when computed, naming the
    first bad sample of the chunk by its index in the whole array.
    """
    if darr.ndim != 1:
        raise _envsim.EnvsimError(
            f"z must be a 1-D array, got {darr.ndim} dimension(s)"
        )
    depth = _envsim.envelope_halo(dx=dx, model=model, **tyre)
    darr = darr.astype(np.float64)
    chunks = darr.chunks[0]
    if len(chunks) > 1 and min(chunks) < max(depth, 1):
        darr = darr.rechunk((_merge_small_chunks(chunks, max(depth, 1)),))
        chunks = darr.chunks[0]
    if len(chunks) == 1:
        # One chunk (perhaps shorter than the halo, which map_overlap refuses:
        # "Overlap depth is larger than smallest chunksize"): no neighbour,
        # no overlap needed; the block is the whole array.
        depth = 0
    starts = tuple(int(s) for s in np.cumsum((0,) + chunks[:-1]))
    func = functools.partial(
        _filter_block, halo=depth, starts=starts, dx=dx, model=model, tyre=tyre
    )
    both = da.map_overlap(
        func,
        darr,
        depth={0: depth},
        boundary={0: "none"},
        trim=False,
        allow_rechunk=False,
        new_axis=0,
        chunks=((2,), chunks),
        dtype=np.float64,
        meta=np.empty((0, 0), dtype=np.float64),
    )
    return both[0], both[1]


def _segment_psd(
    x: np.ndarray, fs: float, options: dict[str, Any]
) -> tuple[np.ndarray, np.ndarray, int]:
    f, p = _envsim.welch(x, fs=fs, **options)
    nperseg, step = options["nperseg"], options["nperseg"] - options["noverlap"]
    return f, p, (len(x) - nperseg) // step + 1


def _combine(parts: list[tuple[np.ndarray, np.ndarray, int]]) -> tuple[np.ndarray, np.ndarray]:
    total = sum(n for _, _, n in parts)
    acc = np.zeros_like(parts[0][1])
    for _, p, n in parts:
        acc += p * n
    return parts[0][0], acc / total


def welch(
    darr: Any,
    *,
    fs: float = 1.0,
    window: str = "hann",
    nperseg: int | None = None,
    noverlap: int | None = None,
    nfft: int | None = None,
    detrend: str | bool | None = None,
    scaling: str = "density",
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Welch PSD ``(f, pxx)`` of a 1-D dask array, computed chunk by chunk;
    options and conventions as :func:`envsim.welch` (segment ``s`` starts at
    ``s * (nperseg - noverlap)``, the last partial segment is dropped). Returns
    numpy arrays (the computation runs on the current scheduler).
    """
    if darr.ndim != 1:
        raise _envsim.EnvsimError(
            f"x must be a 1-D array, got {darr.ndim} dimension(s)"
        )
    nperseg = 256 if nperseg is None else int(nperseg)
    noverlap = nperseg // 2 if noverlap is None else int(noverlap)
    options: dict[str, Any] = dict(
        window=window,
        nperseg=nperseg,
        noverlap=noverlap,
        nfft=nfft,
        detrend=detrend,
        scaling=scaling,
    )
    n = darr.shape[0]
    step = nperseg - noverlap
    if nperseg <= 0 or step <= 0 or n < nperseg:
        # Let the single-machine function word the error.
        return _envsim.welch(np.asarray(darr[: min(n, nperseg)]), fs=fs, **options)
    n_seg = (n - nperseg) // step + 1
    bounds = np.cumsum((0,) + darr.chunks[0])
    parts = []
    darr = darr.astype(np.float64)
    for c0, c1 in zip(bounds[:-1], bounds[1:]):
        first = -(-int(c0) // step)  # first segment starting at or after c0
        last = min(n_seg, -(-int(c1) // step))  # segments starting before c1
        if first >= last:
            continue
        piece = darr[first * step : (last - 1) * step + nperseg]
        parts.append(dask.delayed(_segment_psd)(piece, fs, options))
    (f, pxx), = dask.compute(dask.delayed(_combine)(parts))
    return f, pxx


def _rainflow_graph(
    darr: Any, options: dict[str, Any]
) -> tuple[list[Any], Any]:
    """The delayed stage-3 records of every block and the last block's carry
    (see the module's notes); tasks named ``rainflow-points-…``,
    ``rainflow-carry-…``, ``rainflow-stack-…``, one of each per block."""
    blocks = darr.astype(np.float64).to_delayed().ravel()
    starts = np.concatenate([[0], np.cumsum(darr.chunks[0])[:-1]]).astype(np.int64)
    token = dask.base.tokenize(darr, sorted(options.items()))
    carry: Any = None
    stacks = []
    for k, (b, first) in enumerate(zip(blocks, starts)):
        pts = dask.delayed(_envsim._rainflow_points, pure=True)(
            b, first=int(first), **options, dask_key_name=f"rainflow-points-{token}-{k}"
        )
        carry = dask.delayed(_envsim._rainflow_carry, pure=True)(
            b, pts, carry, **options, dask_key_name=f"rainflow-carry-{token}-{k}"
        )
        stacks.append(
            dask.delayed(_envsim._rainflow_stack, pure=True)(
                pts, carry, **options, dask_key_name=f"rainflow-stack-{token}-{k}"
            )
        )
    return stacks, carry


def rainflow(
    darr: Any,
    *,
    hysteresis: float = 0.0,
    classes: tuple[int, float, float] | None = None,
    residue: str = "half",
    method: str = "four-point",
) -> np.ndarray:
    """Rainflow cycles of a 1-D dask array, as :func:`envsim.rainflow` on the
    whole array (same structured array, same order, bit for bit).

    Each block is counted on a worker, all at once; only a few numbers per
    block travel along the chain from block to block, and the blocks' stacks
    are merged exactly on the driver (see the module's notes). Sample
    indices count from the start of the whole array. Bad options raise
    :class:`envsim.EnvsimError` at once, bad samples when computed (the
    first bad sample of the whole array, by its index there).
    """
    if darr.ndim != 1:
        raise _envsim.EnvsimError(
            f"x must be a 1-D array, got {darr.ndim} dimension(s)"
        )
    options: dict[str, Any] = dict(
        hysteresis=hysteresis, classes=classes, residue=residue, method=method
    )
    _envsim.rainflow(np.empty(0), **options)  # the options' errors, now
    if darr.numblocks[0] == 0 or darr.shape[0] == 0:
        return _envsim.rainflow(np.empty(0), **options)
    stacks, carry = _rainflow_graph(darr, options)
    stacks, last = dask.compute(stacks, carry)
    return _envsim._rainflow_merge(list(stacks), last, **options)
