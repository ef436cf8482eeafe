"""A Monte Carlo study split into chunks of sample indices (locally, and on a dask.distributed
LocalCluster of two worker processes) is bit for bit the single-process run."""

from __future__ import annotations

import pickle

import pytest

import caskdrop
from helpers import assert_tables_bit_equal

N, SEED, STEP = 90, 11, 15.0


@pytest.fixture(scope="module")
def study():
    return caskdrop.example_deck().study(theta_step=STEP)


@pytest.fixture(scope="module")
def single(study):
    return study.monte_carlo(N, seed=SEED)


def assert_same(a: caskdrop.MonteCarloResult, b: caskdrop.MonteCarloResult) -> None:
    assert a.seed == b.seed
    assert_tables_bit_equal(a.samples, b.samples)
    assert_tables_bit_equal(a.stats, b.stats)
    assert_tables_bit_equal(a.exceedance, b.exceedance)
    assert a.text == b.text


def test_chunks_merged_locally_equal_the_single_run(study, single):
    import pandas as pd

    parts = [study.sample_range(SEED, a, b, parallel=(a % 2 == 0))
             for a, b in [(0, 7), (7, 50), (50, 51), (51, N)]]
    merged = study.merge(SEED, pd.concat(parts, ignore_index=True))
    assert_same(merged, single)


def test_a_merge_needs_every_index_in_order(study):
    part = study.sample_range(SEED, 5, 9)
    with pytest.raises(caskdrop.InputError, match="must cover 0..4 in order"):
        study.merge(SEED, part)


def test_dask_local_cluster_equals_the_single_run(single):
    distributed = pytest.importorskip("distributed")
    import caskdrop.dask

    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        deck = caskdrop.example_deck()
        r = caskdrop.dask.monte_carlo(deck, N, seed=SEED, client=client, chunk_size=13,
                                      theta_step=STEP)
        assert_same(r, single)
        # the same study from the deck's text, the default chunking, each chunk on all cores
        r2 = caskdrop.dask.monte_carlo(deck.text, N, seed=SEED, client=client, theta_step=STEP,
                                       parallel=True)
        assert_same(r2, single)
        # a bad option fails before any task is sent
        with pytest.raises(caskdrop.InputError):
            caskdrop.dask.monte_carlo(deck, N, client=client, theta_step=7.0)


def test_decks_and_studies_pickle_as_their_text(study):
    d = caskdrop.load_deck(caskdrop.example_deck().text, name="text.toml").scaled(0.25)
    back = pickle.loads(pickle.dumps(d))
    assert (back.text, back.name, back.scale) == (d.text, d.name, d.scale)
    assert back.check() == d.check()
    s = pickle.loads(pickle.dumps(study))
    assert s.theta_step == study.theta_step and s.model == study.model
