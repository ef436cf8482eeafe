"""How fast a Monte Carlo study runs on one process, and what splitting it over Dask costs.

    pip install ./python dask distributed
    python examples/python/bench_monte_carlo.py [--samples 2000] [--workers 2]

Prints: drops/s of the built-in deck's Monte Carlo study on one thread and on all cores of one
process; the Dask round trip of an empty chunk (scheduler, serialization, gather: the fixed cost
per task); the whole study on a LocalCluster of --workers processes at a few chunk sizes, with
the overhead per chunk over the same work on one process; the merge of the gathered chunks.
Every Dask result is checked bit for bit against the single-process run.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import caskdrop
import caskdrop.dask as cdask


def cpu_now() -> float:
    """CPU seconds of this process and all its children alive (the Dask workers and nannies;
    a LocalCluster's scheduler runs in this process)."""
    import psutil  # a dependency of distributed

    me = psutil.Process()
    t = 0.0
    for p in [me] + me.children(recursive=True):
        try:
            c = p.cpu_times()
            t += c.user + c.system
        except psutil.Error:
            pass
    return t


def best_of(k, f):
    ts = []
    for _ in range(k):
        t0 = time.perf_counter()
        out = f()
        ts.append(time.perf_counter() - t0)
    return min(ts), out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=2000)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--step", type=float, default=15.0, help="sweep step of the study, deg")
    a = ap.parse_args()
    n, seed = a.samples, 1
    print(f"cores: {os.cpu_count()}, load average {os.getloadavg()[0]:.2f}")

    deck = caskdrop.example_deck()
    t_study, st = best_of(1, lambda: deck.study(theta_step=a.step))
    print(f"study built (areas and F-d curves, once per process): {t_study:.2f} s")
    m1 = max(1, n // 4)
    c0, w0 = time.process_time(), time.perf_counter()
    st.sample_range(seed, 0, m1, parallel=False)
    cpu1, wall1 = time.process_time() - c0, time.perf_counter() - w0
    tall, single = best_of(1, lambda: st.monte_carlo(n, seed))
    print(f"one process, one thread: {m1 / cpu1:.0f} drops per CPU second ({m1 / wall1:.0f} "
          f"drops/s wall); all cores: {n / tall:.0f} drops/s wall ({n} drops in {tall:.2f} s)")

    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cl, Client(cl) as client:
        key = (deck._state(), st.args)
        # warm the workers' study caches
        client.gather([client.submit(cdask.run_chunk, key, seed, 0, 1, False, pure=False,
                                     workers=[w]) for w in client.nthreads()])
        m = 200
        t0 = time.perf_counter()
        client.gather([client.submit(cdask.run_chunk, key, seed, 0, 0, False, pure=False)
                       for _ in range(m)])
        many = (time.perf_counter() - t0) / m
        t0 = time.perf_counter()
        for _ in range(50):
            client.submit(cdask.run_chunk, key, seed, 0, 0, False, pure=False).result()
        one = (time.perf_counter() - t0) / 50
        print(f"Dask, an empty chunk: {one * 1e3:.1f} ms round trip one at a time, "
              f"{many * 1e3:.1f} ms per task with {m} in flight")
        runs = []
        cpu_drop = cpu1 / m1
        for chunk in (2, 10, 100, max(1, n // (4 * a.workers))):
            c0 = cpu_now()
            t0 = time.perf_counter()
            r = cdask.monte_carlo(deck, n, seed, client=client, chunk_size=chunk,
                                  theta_step=a.step)
            t = time.perf_counter() - t0
            cpu = cpu_now() - c0
            k = len(cdask.chunks(n, chunk))
            same = all(
                np.array_equal(np.asarray(r.samples[c]).astype("=f8").view(np.uint64),
                               np.asarray(single.samples[c]).astype("=f8").view(np.uint64))
                for c in ("peak g", "crush [m]", "crush / available", "theta [deg]")
            )
            runs.append((k, t, cpu))
            print(f"Dask, {a.workers} workers x 1 thread, chunks of {chunk} ({k} tasks): "
                  f"{t:.2f} s, {n / t:.0f} drops/s, {cpu:.2f} CPU s (the drops alone "
                  f"{n * cpu_drop:.2f}): {(cpu - n * cpu_drop) / k * 1e3:.1f} CPU ms per chunk; "
                  f"bit-identical: {same}")
        ks, ts, cs = np.array(runs, dtype=float).T
        print(f"Dask overhead per chunk, slope over the number of tasks: "
              f"{np.polyfit(ks, ts, 1)[0] * 1e3:.1f} ms wall, "
              f"{np.polyfit(ks, cs, 1)[0] * 1e3:.1f} ms CPU")
    parts = [st._native.sample_range(seed, i, min(i + n // 10, n), True)
             for i in range(0, n, max(1, n // 10))]
    t0 = time.perf_counter()
    st._native.merge_monte_carlo(seed, cdask._concat(parts))
    print(f"merge of {n} samples in {len(parts)} chunks: {(time.perf_counter() - t0) * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
