"""What a sharded run on other processes or machines needs: designs and parts pickle, and the
shards evaluated in worker processes merge into the whole run's answer."""

from __future__ import annotations

import multiprocessing
import pickle
from concurrent.futures import ProcessPoolExecutor

import cdpr


def test_a_design_pickles_as_itself():
    for p in cdpr.presets():
        d = cdpr.preset(p["id"])
        back = pickle.loads(pickle.dumps(d))
        assert type(back) is cdpr.Design and back == d and back.to_json() == d.to_json()


def test_shards_on_worker_processes_merge_into_the_whole_run():
    d = cdpr.preset("fig3a")
    n = 3
    ctx = multiprocessing.get_context("spawn")  # a fresh interpreter, as on another machine
    with ProcessPoolExecutor(max_workers=2, mp_context=ctx) as pool:
        futures = [pool.submit(cdpr.explore, d, 3, nx=10, ny=10, shard=(i, n), top=0, threads=1)
                   for i in range(n)]
        parts = [f.result() for f in futures]
    whole = cdpr.explore(d, actuators=3, nx=10, ny=10, top=0)
    assert sum(len(p) for p in parts) == len(whole) == 966
    assert cdpr.merge(parts, top=0) == whole
    assert cdpr.merge(parts, rank="gsi", top=7) == cdpr.explore(d, 3, nx=10, ny=10, rank="gsi",
                                                                top=7)
