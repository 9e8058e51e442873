"""Errors are cdpr.DesignError (a ValueError) with the field as data and the command's message:
for a bad design file the message is the one line `cdpr eval` prints for the same text."""

from __future__ import annotations

import math
import pickle
from pathlib import Path

import pytest

import cdpr
from cdpr._support import json_text


def fig3a() -> dict:
    return cdpr.preset("fig3a").to_dict()


def with_base0(value) -> dict:
    m = fig3a()
    m["cables"][0]["base"][0] = value
    return m


def without_cable0_column() -> dict:
    m = fig3a()
    for row in m["transmission"]:
        row[0] = 0
    return m


def with_unknown_field() -> dict:
    m = fig3a()
    m["cabels"] = []
    return m


BAD_MODELS = {
    "wrong type": (with_base0("a"), "cables[0].base[0]"),
    "beyond the limit": (with_base0(1.0e9), "cables[0].base[0]"),
    "cable driven by no actuator": (without_cable0_column(), "transmission"),
    "unknown field": (with_unknown_field(), None),
}


@pytest.mark.parametrize("case", list(BAD_MODELS))
def test_bad_design_raises_the_commands_message(cli, tmp_path, case):
    model, field = BAD_MODELS[case]
    text = json_text(model)
    path = tmp_path / "bad.json"
    path.write_text(text)
    want = cli.error("eval", str(path))
    for given in [model, text, path, str(path)]:
        with pytest.raises(cdpr.DesignError) as info:
            cdpr.Design(given)
        e = info.value
        assert isinstance(e, ValueError)
        assert str(e) == e.message == want
        if field is not None:
            assert e.field == field
            assert field in str(e)


def test_the_cable_is_data():
    with pytest.raises(cdpr.DesignError) as info:
        cdpr.Design(without_cable0_column())
    assert info.value.cable == 0


def test_not_json_and_missing_file(cli, tmp_path):
    bad = tmp_path / "broken.json"
    bad.write_text("{nope")
    with pytest.raises(cdpr.DesignError) as info:
        cdpr.Design("{nope")
    assert str(info.value) == cli.error("eval", str(bad))
    missing = str(tmp_path / "no" / "such.json")
    with pytest.raises(cdpr.DesignError) as info:
        cdpr.Design(missing)
    assert str(info.value) == cli.error("eval", missing)
    with pytest.raises(TypeError):
        cdpr.Design(42)


def test_a_path_reads_as_the_file(tmp_path):
    path = tmp_path / "d.json"
    path.write_text(cdpr.preset("rigid8p").to_json())
    assert cdpr.Design(path) == cdpr.Design(str(path)) == cdpr.preset("rigid8p")
    assert cdpr.Design(Path(path).read_text()) == cdpr.preset("rigid8p")


def test_argument_errors_name_the_argument():
    d = cdpr.preset("fig3a")
    cases = [
        (lambda: d.evaluate(over="bogus"), "over"),
        (lambda: d.evaluate(nx=0), "nx"),
        (lambda: d.evaluate(ny=-3), "ny"),
        (lambda: d.evaluate(nx=100_000, ny=100_000), "workspace.nx"),
        (lambda: d.pose(0.0, 0.0, phi=0.1), "phi"),
        (lambda: d.link("https://x.org/#a"), "url"),
        (lambda: cdpr.preset("nope"), "name"),
        (lambda: cdpr.explore(d, actuators=3, shard=(3, 3)), "shard"),
        (lambda: cdpr.explore(d, actuators=3, rank="bogus"), "rank"),
        (lambda: cdpr.explore(d, actuators=3, min={"foo": 1.0}), "min"),
        (lambda: cdpr.explore(d, actuators=3, min={"gdi": math.nan}), "min"),
        (lambda: cdpr.explore(d, actuators=3, pareto="gdi,gdi"), "pareto"),
        (lambda: cdpr.explore(d, actuators=3, max_candidates=10), "max_candidates"),
        (lambda: cdpr.merge([[{"index": 0}]]), "parts"),
    ]
    for call, field in cases:
        with pytest.raises(cdpr.DesignError) as info:
            call()
        assert info.value.field == field, (field, str(info.value))
        assert str(info.value).startswith(field + ":"), str(info.value)


def test_a_pose_without_a_field():
    d = cdpr.preset("fig3a")
    with pytest.raises(cdpr.DesignError) as info:
        d.pose(math.nan, 0.0)
    assert info.value.field is None and "pose x is not a number" in str(info.value)


def test_forces_selection_without_forces_is_the_commands_message(cli):
    d = cdpr.preset("fig3a")
    with pytest.raises(cdpr.DesignError) as info:
        cdpr.explore(d, actuators=3, rank="wfw")
    assert info.value.field == "rank"
    assert "--" + str(info.value) == cli.error("explore", "-", "--actuators", "3", "--rank",
                                               "wfw", design=d)


def test_design_error_pickles_with_its_attributes():
    with pytest.raises(cdpr.DesignError) as info:
        cdpr.Design(with_base0(1.0e9))
    e = pickle.loads(pickle.dumps(info.value))
    assert type(e) is cdpr.DesignError
    assert (e.field, e.message, e.cable, e.actuator) == (
        info.value.field, info.value.message, info.value.cable, info.value.actuator)
