"""The maps' layout (shape, axes, orientation, NaN) checked against independent computations:
the axes against the closed form of a cell centre, each map value against the per-pose
analysis (Design.pose, nalgebra's matrices rather than the grid's lane kernel), and the global
indices against the maps they summarise."""

from __future__ import annotations

import numpy as np
import pytest

import cdpr
from conftest import PRESETS


def lopsided() -> cdpr.Design:
    """fig3a with one base anchor moved, so that no map is symmetric in x or in y (a test of
    the orientation could not fail on a symmetric map)."""
    model = cdpr.preset("fig3a").to_dict()
    model["cables"][0]["base"] = [model["cables"][0]["base"][0] * 0.8,
                                  model["cables"][0]["base"][1] * 0.7]
    model["name"] = "lopsided"
    return cdpr.Design(model)


@pytest.mark.parametrize("pid", PRESETS)
def test_shapes_and_axes(pid):
    d = cdpr.preset(pid)
    nx, ny = 11, 6
    ev = d.evaluate(nx=nx, ny=ny)
    (x0, x1), (y0, y1) = ev.grid["x"], ev.grid["y"]
    # the cell centres: x_min + (i + 1/2) (x_max - x_min) / nx; to 1e-12 of the range (the
    # core may round the product in another order)
    assert ev.x.shape == (nx,) and ev.y.shape == (ny,)
    assert np.allclose(ev.x, x0 + (np.arange(nx) + 0.5) * (x1 - x0) / nx, rtol=0, atol=1e-12 * (x1 - x0))
    assert np.allclose(ev.y, y0 + (np.arange(ny) + 0.5) * (y1 - y0) / ny, rtol=0, atol=1e-12 * (y1 - y0))
    for name, m in ev.maps.items():
        assert m.shape == (ny, nx) and m.dtype == np.float64, name
        assert m.flags.c_contiguous, name


def test_maps_are_indexed_map_row_y_column_x():
    d = lopsided()
    nx, ny = 9, 7
    ev = d.evaluate(nx=nx, ny=ny)
    dex = ev.dexterity
    finite = np.nan_to_num(dex, nan=-1.0)
    assert not np.array_equal(finite, finite[::-1, :]) and not np.array_equal(finite, finite[:, ::-1])
    for r in range(ny):
        for c in range(nx):
            p = d.pose(float(ev.x[c]), float(ev.y[r]))
            assert ev.wrench_closure[r, c] == float(p.indices["wrench_closure"])
            for name in ["dexterity", "stiffness_index", "stiffness_magnitude"]:
                want = p.indices[name]
                got = ev.maps[name][r, c]
                if want is None:
                    assert np.isnan(got), (name, r, c)
                else:
                    # the map holds f32 (relative rounding 6e-8); the lane kernel and the
                    # per-pose path may differ in the last f64 bits: 1e-6 relative
                    assert got == pytest.approx(want, rel=1e-6), (name, r, c)


@pytest.mark.parametrize("pid", PRESETS)
def test_global_indices_summarise_the_maps(pid):
    ev = cdpr.preset(pid).evaluate(nx=16, ny=12, over="grid")
    g = ev.global_
    wc = ev.wrench_closure
    assert set(np.unique(wc)) <= {0.0, 1.0}
    assert g["wrench_closure_poses"] == int(wc.sum())
    assert g["wcw"] == pytest.approx(wc.mean(), rel=1e-12)
    for name, key in [("dexterity", "gdi"), ("stiffness_index", "gsi"),
                      ("stiffness_magnitude", "gsm")]:
        m = ev.maps[name]
        assert int(np.isnan(m).sum()) == g["undefined"][name]
        if g[key] is None:
            assert np.isnan(m).all()
        else:
            # the global mean sums the f64 values, the map keeps f32: 1e-6 relative
            assert g[key] == pytest.approx(float(np.nanmean(m)), rel=1e-6), key
    assert g["interference_free"] == pytest.approx(ev.interference_free.mean(), rel=1e-12)
    if "wfw" in g:
        assert g["wfw"] == pytest.approx(ev.wrench_feasible.mean(), rel=1e-12)


def test_maps_false_gives_the_same_global_indices():
    d = cdpr.preset("rigid8p")
    with_maps = d.evaluate(nx=20, ny=15)
    without = d.evaluate(nx=20, ny=15, maps=False)
    assert without.maps == {}
    assert without.global_ == with_maps.global_
    assert np.array_equal(without.x, with_maps.x) and np.array_equal(without.y, with_maps.y)


def test_pose_arrays():
    d = cdpr.preset("rigid8p-load")
    p = d.pose(0.0, 0.0)
    n, m, k = 3, d.actuators, d.cables
    assert p.A.shape == (n, m) and p.J.shape == (m, n) and p.K.shape == (n, n)
    assert p.lengths.shape == (k,) and p.unit_vectors.shape == (k, 2)
    assert p.total_lengths.shape == (m,)
    # independent checks: unit vectors have length 1, K is symmetric
    assert np.allclose(np.linalg.norm(p.unit_vectors, axis=1), 1.0, atol=1e-12)
    assert np.allclose(p.K, p.K.T, rtol=1e-12, atol=1e-9 * np.abs(p.K).max())
    assert p.phi == 0.0
    assert set(p.forces) == {"wrench_feasible", "capacity_margin", "tensions", "tension_margin"}
    if p.forces["tensions"] is not None:
        assert p.forces["tensions"].shape == (m,)
    q = cdpr.preset("fig3a").pose(0.5, 0.5)
    assert q.A.shape == (2, 3) and q.phi is None and q.forces is None
