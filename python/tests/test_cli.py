"""The package's answers equal the `cdpr` command's JSON for every preset, exactly.

Both run the same Rust functions, so every float is compared with ==, no tolerance. The one
conversion: the command prints the maps' f32 values (serde's shortest decimal that reads back
as the same f32), the package gives them widened to float64; so a map value of the command is
read back into float32 and widened (np.float32(v) -> float64), which is exact both ways, and
then compared with ==.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import cdpr
from conftest import PRESETS

NX, NY = 23, 17  # not square, so that swapped axes show


def cli_map(values, nx: int, ny: int) -> np.ndarray:
    """A map of `cdpr eval --maps` (row-major, x fastest, null = undefined) as (ny, nx)."""
    a = np.array([np.nan if v is None else v for v in values], dtype=np.float32)
    return a.astype(np.float64).reshape(ny, nx)


def test_presets_list_equals_cli(cli):
    assert cdpr.presets() == cli.json("presets", "--json")


@pytest.mark.parametrize("pid", PRESETS)
def test_preset_json_equals_cli(cli, pid):
    assert cdpr.preset(pid).to_json() + "\n" == cli.run("preset", pid).stdout
    assert cdpr.preset(pid).to_dict() == cli.json("preset", pid)


@pytest.mark.parametrize("over", ["wcw", "grid"])
@pytest.mark.parametrize("pid", PRESETS)
def test_evaluate_global_equals_cli(cli, pid, over):
    d = cdpr.preset(pid)
    ev = d.evaluate(nx=NX, ny=NY, over=over, maps=False)
    out = cli.json("eval", "-", "--nx", str(NX), "--ny", str(NY), "--over", over, design=d)
    assert ev.global_ == out["global"]
    assert ev.grid == out["grid"]
    assert ev.poses == out["poses"] == NX * NY
    assert ev.name == out["name"] and ev.platform == out["platform"]
    assert ev.characteristic_length == out.get("characteristic_length")
    assert ev.note == out.get("note")
    assert ev.maps == {}


@pytest.mark.parametrize("pid", PRESETS)
def test_evaluate_maps_equal_cli(cli, pid):
    d = cdpr.preset(pid)
    ev = d.evaluate(nx=NX, ny=NY)
    out = cli.json("eval", "-", "--nx", str(NX), "--ny", str(NY), "--maps", design=d)
    assert ev.global_ == out["global"]
    assert set(ev.maps) == set(out["maps"])
    for name, values in out["maps"].items():
        got = ev.maps[name]
        assert got.dtype == np.float64 and got.shape == (NY, NX), name
        assert np.array_equal(got, cli_map(values, NX, NY), equal_nan=True), name
        assert getattr(ev, name) is got


def probe_points(d: cdpr.Design):
    """A few cell centres of the design's own grid (inside the workspace, off its edges)."""
    ev = d.evaluate(nx=7, ny=5, maps=False)
    return [(float(ev.x[i]), float(ev.y[j])) for i, j in [(1, 1), (3, 2), (5, 3), (6, 4)]]


def assert_pose_equal(p: cdpr.Pose, out: dict):
    assert p.name == out["name"] and p.platform == out["platform"]
    assert (p.x, p.y, p.phi) == (out["pose"]["x"], out["pose"]["y"], out["pose"].get("phi"))
    assert np.array_equal(p.lengths, out["lengths"])
    assert np.array_equal(p.unit_vectors, out["unit_vectors"])
    assert np.array_equal(p.total_lengths, out["total_lengths"])
    assert np.array_equal(p.A, out["wrench_matrix"])
    assert np.array_equal(p.J, out["jacobian"])
    assert np.array_equal(p.K, out["stiffness_matrix"])
    for k in ["dexterity", "stiffness_index", "stiffness_magnitude", "wrench_closure"]:
        assert p.indices[k] == out[k], k
    if "wrench_feasible" in out:
        f = dict(p.forces)
        t = f.pop("tensions")
        assert (t is None) == (out["tensions"] is None)
        if t is not None:
            assert np.array_equal(t, out["tensions"])
        for k, v in f.items():
            assert v == out[k], k
    else:
        assert p.forces is None
    assert [list(ij) for ij in p.interference] == out["interference"]
    assert p.platform_crossing == out["platform_crossing"]
    assert p.characteristic_length == out.get("characteristic_length")
    assert p.note == out.get("note")


@pytest.mark.parametrize("pid", PRESETS)
def test_pose_equals_cli(cli, pid):
    d = cdpr.preset(pid)
    for x, y in probe_points(d):
        assert_pose_equal(d.pose(x, y), cli.json("pose", "-", repr(x), repr(y), design=d))
        if d.platform == "rigid":
            p = d.pose(x, y, phi=0.125)
            assert_pose_equal(p, cli.json("pose", "-", repr(x), repr(y), "0.125", design=d))


@pytest.mark.parametrize("pid", PRESETS)
def test_link_equals_cli(cli, pid):
    d = cdpr.preset(pid)
    link = d.link()
    assert link == cli.run("link", "-", design=d).stdout.strip()
    url = "https://example.org/cdpr/"
    assert d.link(url) == cli.run("link", "-", "--url", url, design=d).stdout.strip()
    back = cdpr.Design.from_link(url + link)
    assert back.to_json() + "\n" == cli.run("unlink", link).stdout
    assert back == d


def test_explore_and_shards_equal_cli(cli, tmp_path):
    d = cdpr.preset("fig3a")
    grid = ["--nx", "12", "--ny", "10"]
    whole = cdpr.explore(d, actuators=3, nx=12, ny=10, top=0)
    assert whole == cli.json("explore", "-", "--actuators", "3", *grid, "--top", "0", design=d)
    assert len(whole) == cdpr.candidates(d, 3) == 966  # S(8, 3), Stirling's closed form
    paths, parts = [], []
    for i in range(3):
        part = cdpr.explore(d, actuators=3, nx=12, ny=10, shard=(i, 3), top=50)
        out = cli.run("explore", "-", "--actuators", "3", *grid, "--shard", f"{i + 1}/3",
                      "--top", "50", design=d).stdout
        assert part == json.loads(out)
        path = tmp_path / f"part{i}.json"
        path.write_text(out)
        paths.append(str(path))
        parts.append(part)
    merged = cdpr.merge(parts, top=10)
    assert merged == cli.json("merge", *paths, "--top", "10")
    assert cdpr.merge(paths, top=10) == merged  # parts written by the command merge too
    assert cdpr.merge([Path(p).read_text() for p in paths], top=10) == merged
    assert merged == whole[:10]  # the shards partition the enumeration


def test_explore_selection_and_forces_equal_cli(cli):
    d = cdpr.preset("payload3b")
    args = ["--actuators", "3", "--nx", "9", "--ny", "8"]
    got = cdpr.explore(d, actuators=3, nx=9, ny=8, rank="wfw+gdi", min={"wcw": 0.2},
                       distinct=True, top=15)
    want = cli.json("explore", "-", *args, "--rank", "wfw+gdi", "--min-wcw", "0.2",
                    "--distinct", "--top", "15", design=d)
    assert got == want and got and "wfw" in got[0]["global"]
    front = cdpr.explore(d, actuators=3, nx=9, ny=8, pareto="gdi,capacity", top=0)
    assert front == cli.json("explore", "-", *args, "--pareto", "gdi,capacity", "--top", "0",
                             design=d)
    assert cdpr.explore(d, actuators=3, nx=9, ny=8, pareto=("gdi", "capacity"), top=0) == front
