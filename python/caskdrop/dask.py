"""A Monte Carlo study split over ``dask.distributed`` workers, merged into exactly the result of
the single-process run.

Sample i of a study draws its crush factor, weight factor and drop angle from its own
counter-based random stream (seed, i) (the library's ``design/rng.rs``), so a sample is a pure
function of the deck, the study options, the seed and its index: any worker can compute any
range of indices. The chunks ``[start, stop)`` are run on the workers, gathered in index order
and merged by the library's statistics (the same code path as the single run's, checked bit for
bit by the tests), so ``caskdrop.dask.monte_carlo(deck, n, seed)`` equals
``deck.monte_carlo(n, seed)`` bit for bit (on workers with the same build and platform: the
normal draws go through the platform's ``ln`` and ``cos``).

    from dask.distributed import Client
    import caskdrop, caskdrop.dask
    client = Client("scheduler:8786")                   # or Client() for a local cluster
    r = caskdrop.dask.monte_carlo(caskdrop.load_deck("deck.toml"), 10_000_000, seed=7,
                                  chunk_size=20_000)
    r.exceedance                                        # the Wilson 95 % intervals

Each worker process builds the study (interpenetration areas and F-d curves, about a second)
once per deck and options and keeps it for the next chunks. Every chunk runs on one thread by
default (``parallel=False``): a worker runs as many chunks at once as it has threads, with the
GIL released. The merged samples are held by the client (about 80 bytes a sample: 0.8 GB for
10^7), as the single run holds them for its percentiles.
"""

from __future__ import annotations

import functools
import math
from typing import Any, Dict, List, Optional, Tuple

from . import Deck, MonteCarloResult, Study, load_deck

__all__ = ["monte_carlo", "chunks", "run_chunk"]

_StudyKey = Tuple[Tuple[str, str, Optional[str], float], Tuple[float, str, Any, bool]]


@functools.lru_cache(maxsize=8)
def _study(key: _StudyKey) -> Study:
    from . import _deck_from_state

    state, args = key
    return Study(_deck_from_state(*state), *args)


def run_chunk(key: _StudyKey, seed: int, start: int, stop: int, parallel: bool = False):
    """Samples ``start..stop`` of the study ``key`` (the deck's state and the study's
    arguments) under ``seed``, in the native column form (floats as their bytes). Runs on a
    worker; the study is built once per worker process and cached."""
    return _study(key)._native.sample_range(int(seed), int(start), int(stop), bool(parallel))


def chunks(samples: int, chunk_size: int) -> List[Tuple[int, int]]:
    """The index ranges ``[start, stop)`` covering ``0..samples`` in order."""
    if samples < 1:
        raise ValueError(f"samples {samples}: expected at least 1")
    if chunk_size < 1:
        raise ValueError(f"chunk_size {chunk_size}: expected at least 1")
    return [(a, min(a + chunk_size, samples)) for a in range(0, samples, chunk_size)]


def _concat(parts: List[Dict[str, Any]]) -> Dict[str, Any]:
    out: Dict[str, Any] = {}
    for name, (dtype, _) in parts[0].items():
        if dtype == "O":
            data: Any = [v for p in parts for v in p[name][1]]
        else:
            data = b"".join(bytes(p[name][1]) for p in parts)
        out[name] = (dtype, data)
    return out


def monte_carlo(
    deck: Any,
    samples: int,
    seed: int = 1,
    *,
    client: Any = None,
    chunk_size: Optional[int] = None,
    theta_step: float = 1.0,
    model: str = "planar",
    friction: Any = "none",
    paper_spin: bool = False,
    parallel: bool = False,
) -> MonteCarloResult:
    """The Monte Carlo study of ``deck`` (a :class:`caskdrop.Deck`, a path or TOML text) with
    ``samples`` drops under ``seed``, run in chunks of sample indices on the workers of a
    ``dask.distributed`` client (the current one when ``client`` is None) and merged: bit for
    bit :meth:`caskdrop.Deck.monte_carlo` with the same arguments.

    ``chunk_size``: samples per task (default: four tasks per worker thread, at least 100
    samples each); each task costs the scheduler a few milliseconds, so keep chunks of seconds
    of work (a drop takes a few milliseconds). ``parallel``: run each chunk on all the worker's
    cores (for workers with one thread each)."""
    from distributed import get_client

    if client is None:
        client = get_client()
    d: Deck = load_deck(deck)
    args = (float(theta_step), model, friction, bool(paper_spin))
    key: _StudyKey = (d._state(), args)
    # the client's own copy of the study checks the options before any task is sent, and
    # merges; cached like the workers', so a second study of the same deck starts at once
    st = _study(key)
    if chunk_size is None:
        threads = sum(client.nthreads().values()) or 1
        chunk_size = max(100, math.ceil(samples / (4 * threads)))
    bounds = chunks(int(samples), int(chunk_size))
    futures = client.map(
        run_chunk,
        [key] * len(bounds),
        [int(seed)] * len(bounds),
        [a for a, _ in bounds],
        [b for _, b in bounds],
        [bool(parallel)] * len(bounds),
        pure=True,
    )
    parts = client.gather(futures)
    return MonteCarloResult(st._native.merge_monte_carlo(int(seed), _concat(parts)))
