"""What a sharded run on other processes or machines needs: designs and parts pickle, and the
shards evaluated in worker processes merge into the whole run's answer."""

from __future__ import annotations

import multiprocessing
import pickle
import sys
import threading
import time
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


def test_evaluate_releases_the_gil():
    """With a switch interval of 100 s no thread is made to give up the GIL, so the main thread
    runs while the worker is inside evaluate(maps=False) only if evaluate lets go of it; and it
    does so exactly once, around the core's computation. Without that release the worker holds
    the GIL from its start to its end and the main thread counts nothing. (A 2048 x 2048 grid
    keeps the core busy long enough for the main thread to be woken.)"""
    d = cdpr.preset("fig3a")
    d.evaluate(nx=2, ny=2, maps=False)  # the first call imports numpy (I/O lets go of the GIL)
    done = threading.Event()
    counted = [0]

    def work():
        d.evaluate(nx=2048, ny=2048, maps=False)
        done.set()

    old = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    try:
        t = threading.Thread(target=work)
        t.start()  # returns once the worker lets go of the GIL: in evaluate, or at its end
        while not done.is_set():
            counted[0] += 1
            if counted[0] % 100 == 0:
                time.sleep(0)  # lets the worker take the GIL back to return
        t.join()
    finally:
        sys.setswitchinterval(old)
    assert counted[0] > 0, "the main thread never ran while evaluate computed"
