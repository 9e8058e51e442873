"""Design.motion and Design.synthesise equal `cdpr motion` and `cdpr synth`'s JSON, exactly.

Both sides run the same Rust functions (cdpr::motion::Motion::run, cdpr::synthesis::synthesize)
on the same design, so every float is compared with ==, no tolerance: the command prints f64
in serde_json's shortest round-trip form, which json.loads reads back to the same f64. The
command's null is NaN in the arrays (checked position by position, so that a NaN where the
command has a number, or the reverse, fails).
"""

from __future__ import annotations

import numpy as np
import pytest

import cdpr
from cdpr._support import json_text


def as_array(rows) -> np.ndarray:
    """The command's numbers (nested lists, null = undefined) as float64, NaN for null."""
    return np.array(
        [[np.nan if v is None else v for v in r] if isinstance(r, list) else
         (np.nan if r is None else r) for r in rows],
        dtype=np.float64,
    )


def same(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal shapes, NaN at the same places, every other value equal (==)."""
    return a.shape == b.shape and bool(np.array_equal(a, b, equal_nan=True))


@pytest.fixture(scope="module")
def moved(cli):
    d = cdpr.preset("payload3b-move")
    return d, d.motion(), cli.json("motion", "-", design=d)


def test_motion_equals_cli(moved):
    d, mo, out = moved
    s = out["samples"]
    n, k, m = len(s), d.cables, d.actuators
    assert len(mo) == n == 201  # 2 s every 10 ms, both ends
    assert mo.name == out["name"] and mo.platform == "point"
    for col in ("pose", "velocity", "acceleration", "lengths", "actuator_lengths",
                "actuator_speeds"):
        assert same(getattr(mo, col), as_array([x[col] for x in s])), col
    assert same(mo.t, as_array([x["t"] for x in s]))
    for col in ("tension_margin", "capacity_margin"):
        assert same(getattr(mo, col), as_array([x[col] for x in s])), col
    tensions = as_array([x["tensions"] if x["tensions"] is not None else [None] * m for x in s])
    assert same(mo.tensions, tensions)
    assert mo.wrench_feasible.tolist() == [x["wrench_feasible"] for x in s]
    assert mo.wrench_closure.tolist() == [x["wrench_closure"] for x in s]
    assert [[list(p) for p in ps] for ps in mo.interference] == [x["interference"] for x in s]
    assert mo.platform_crossing == [x["platform_crossing"] for x in s]
    assert mo.summary == out["summary"]
    assert mo.infeasible == out["infeasible"]
    # the preset's documented interval (presets.rs: infeasible from t = 1.664 s to 1.770 s)
    assert len(mo.infeasible) == 1 and 1.66 < mo.infeasible[0][0] < mo.infeasible[0][1] < 1.78
    assert mo.infeasible_samples.sum() == out["summary"]["infeasible_samples"] > 0


def test_motion_shapes_and_dtypes(moved):
    d, mo, _ = moved
    n, k, m = len(mo), d.cables, d.actuators
    assert (k, m) == (8, 4)
    assert mo.t.shape == (n,)
    for col in ("pose", "velocity", "acceleration"):
        assert getattr(mo, col).shape == (n, 2)  # a point platform: x, y
    assert mo.lengths.shape == (n, k)
    for col in ("actuator_lengths", "actuator_speeds", "tensions"):
        assert getattr(mo, col).shape == (n, m)
    for col in ("tension_margin", "capacity_margin"):
        assert getattr(mo, col).shape == (n,) and getattr(mo, col).dtype == np.float64
    for col in ("wrench_feasible", "wrench_closure", "infeasible_samples"):
        assert getattr(mo, col).shape == (n,) and getattr(mo, col).dtype == np.bool_
    # where the tensions are NaN no tension in the bounds holds the wrench: not feasible
    none = np.isnan(mo.tensions).all(axis=1)
    assert not mo.wrench_feasible[none].any()
    # the path starts at the first waypoint (presets.rs: (0.15, 0.1) at t = 0), at rest
    assert mo.t[0] == 0.0 and mo.pose[0].tolist() == [0.15, 0.1]
    assert mo.velocity[0].tolist() == [0.0, 0.0]


def test_motion_dt_equals_cli(cli):
    d = cdpr.preset("payload3b-move")
    mo = d.motion(dt=0.25)
    out = cli.json("motion", "-", "--dt", "0.25", design=d)
    assert len(mo) == len(out["samples"]) == 9
    assert same(mo.capacity_margin, as_array([x["capacity_margin"] for x in out["samples"]]))
    assert mo.summary == out["summary"] and mo.infeasible == out["infeasible"]


def test_motion_refusals(cli, tmp_path):
    model = cdpr.preset("payload3b-move").to_dict()
    model["trajectory"]["points"] = model["trajectory"]["points"][:1]
    with pytest.raises(cdpr.DesignError) as e:
        cdpr.Design(model)
    assert e.value.field == "trajectory.points"
    assert "at least two" in str(e.value)
    path = tmp_path / "one-point.json"
    path.write_text(json_text(model))
    assert str(e.value) == cli.error("motion", str(path))  # the command's line
    with pytest.raises(cdpr.DesignError) as e:
        cdpr.preset("fig3a").motion()
    assert e.value.field == "trajectory"
    for dt in (0.0, -1.0, float("nan"), 1e-12):
        with pytest.raises(cdpr.DesignError) as e:
            cdpr.preset("payload3b-move").motion(dt=dt)
        assert e.value.field == "dt", dt


SYNTH = ("--evaluations", "2000", "--seed", "1", "--threads", "1", "--quiet")


@pytest.fixture(scope="module")
def synthesised(cli):
    d = cdpr.preset("synth3b")
    return d, d.synthesise(seed=1, evaluations=2000, threads=1), cli.json("synth", "-", *SYNTH,
                                                                          design=d)


def test_synthesise_equals_cli(synthesised):
    _, found, out = synthesised
    assert isinstance(found.design, cdpr.Design)
    assert found.design.to_dict() == out["design"]
    assert found.objective == out["objective"]
    assert found.certificate == out["certificate"]
    assert found.evaluations == out["evaluations"] <= 2000
    assert (found.candidates, found.pruned) == (out["candidates"], out["pruned"])
    assert found.top == out["top"] and len(found.top) == 5
    assert found.pareto == out.get("pareto") is None  # one actuator count: no front
    assert found.seconds > 0


def test_synthesise_result_checks_out(synthesised):
    d, found, _ = synthesised
    # an independent check of the certificate's claim: the design found, evaluated pose by
    # pose on a grid over the region [0.3, 0.7]^2 (presets.rs), never has a capacity margin
    # below the certified lower bound (the bound holds over the continuous region)
    assert found.certificate["certified"] is True
    bound = found.certificate["lower_bound"]
    for x in np.linspace(0.3, 0.7, 5):
        for y in np.linspace(0.3, 0.7, 5):
            assert found.design.pose(x, y).forces["capacity_margin"] >= bound
    # the best of top is the design returned
    assert found.top[0]["objective"] == found.objective
    assert found.design.transmission == found.top[0]["transmission"]
    assert d.cables == found.design.cables and found.design.actuators == 4


def test_synthesise_threads_do_not_change_the_result(synthesised):
    d, found, _ = synthesised
    again = d.synthesise(seed=1, evaluations=2000, threads=2, top=2)
    assert again.design == found.design and again.objective == found.objective
    assert again.top == found.top[:2]


def test_synthesise_refusals():
    d = cdpr.preset("synth3b")
    for kw, field in (({"evaluations": 0}, "evaluations"), ({"threads": 0}, "threads"),
                      ({"top": 0}, "top"), ({"evaluations": 10**12}, "evaluations")):
        with pytest.raises(cdpr.DesignError) as e:
            d.synthesise(**kw)
        assert e.value.field == field, kw
    with pytest.raises(cdpr.DesignError) as e:
        cdpr.preset("fig3a").synthesise(evaluations=10)
    assert e.value.field == "synthesis"
    model = d.to_dict()
    model["synthesis"]["anchors"] = model["synthesis"]["anchors"][:3]
    with pytest.raises(cdpr.DesignError) as e:
        cdpr.Design(model)
    assert e.value.field.startswith("synthesis.anchors")


def test_synthesise_releases_the_gil():
    """As test_parallel's test for evaluate: with a switch interval of 100 s the main thread
    runs while the worker is inside synthesise only if synthesise lets go of the GIL (without
    it the worker holds the GIL from start to end and the main thread counts nothing)."""
    import sys
    import threading
    import time

    d = cdpr.preset("synth3b")
    done = threading.Event()
    counted = [0]

    def work():
        d.synthesise(seed=1, evaluations=2000, threads=1)
        done.set()

    old = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    try:
        t = threading.Thread(target=work)
        t.start()
        while not done.is_set():
            counted[0] += 1
            if counted[0] % 100 == 0:
                time.sleep(0)
        t.join()
    finally:
        sys.setswitchinterval(old)
    assert counted[0] > 0, "the main thread never ran while synthesise computed"
