"""Design.from_caspr equals `cdpr import caspr` on the same files (PoCaBot_planar's layout,
written here after CASPR's own model: a PLANAR_XZ link hung off its plane, four ideal
cables, a <joint_trajectories> file of quintic splines), its warnings are UserWarnings, and
what cannot be imported raises DesignError naming it."""

from __future__ import annotations

import json
import math

import pytest

import cdpr

BODIES = """<?xml version="1.0" encoding="utf-8"?>
<bodies_system><links>
  <link_rigid num="1" name="PoCaBot_planar">
    <joint type="PLANAR_XZ" q_initial="0.0 0.0 0.0"/>
    <physical><mass>0.02</mass><com_location>0 0 0</com_location>
      <inertia ref="com"><Ixx>1</Ixx><Iyy>1</Iyy><Izz>1</Izz></inertia></physical>
    <parent><num>0</num><location>0 0.207 0.0</location></parent>
  </link_rigid>
</links></bodies_system>"""

GEOMETRY = [
    ((-0.28, -0.388), (-0.05, -0.015)),
    ((-0.28, 0.388), (-0.05, 0.015)),
    ((0.28, 0.388), (0.05, 0.015)),
    ((0.28, -0.388), (0.05, -0.015)),
]


def cables(kind: str = "cable_ideal") -> str:
    rows = "".join(
        f"""<{kind} name="cable {i}" attachment_reference="joint">
  <properties><force_min>0.0</force_min><force_max>720</force_max></properties>
  <attachments>
    <attachment><link>0</link><location>{ax} 0.0 {az}</location></attachment>
    <attachment><link>1</link><location>{bx} 0.0 {bz}</location></attachment>
  </attachments></{kind}>"""
        for i, ((ax, az), (bx, bz)) in enumerate(GEOMETRY)
    )
    return f'<cables default_cable_set="original"><cable_set id="original">{rows}</cable_set></cables>'


TRAJECTORIES = """<?xml version="1.0" encoding="utf-8"?>
<joint_trajectories>
  <quintic_spline_trajectory id="trajectory_1" time_definition="absolute" time_step="0.05">
    <points>
      <point><q>0 0 0</q><q_dot>0 0 0</q_dot><q_ddot>0 0 0</q_ddot></point>
      <point time="3.0"><q>0.0 0.13 0.0</q><q_dot>0 0 0</q_dot><q_ddot>0 0 0</q_ddot></point>
      <point time="7.0"><q>0.10 0.13 -0.5</q><q_dot>0 0 0</q_dot><q_ddot>0 0 0</q_ddot></point>
    </points>
  </quintic_spline_trajectory>
</joint_trajectories>"""


@pytest.fixture()
def files(tmp_path):
    paths = []
    for name, text in [("bodies", BODIES), ("cables", cables()), ("trajectories", TRAJECTORIES)]:
        p = tmp_path / f"PoCaBot_planar_{name}.xml"
        p.write_text(text)
        paths.append(p)
    return paths


def test_from_caspr_equals_the_command_and_warns(cli, files):
    with pytest.warns(UserWarning) as said:
        d = cdpr.Design.from_caspr(*files)
    said = [str(w.message) for w in said]
    assert said == [
        "CASPR import: the parent location's out-of-plane coordinate 0.207 is ignored",
        "CASPR import: the joint has no q_min/q_max: the workspace is the anchors' bounding box",
    ], said
    r = cli.run("import", "caspr", *map(str, files))
    assert json.loads(d.to_json()) == json.loads(r.stdout)
    assert "out-of-plane coordinate 0.207" in r.stderr
    # the same from the texts, and with str paths
    with pytest.warns(UserWarning):
        assert cdpr.Design.from_caspr(BODIES, cables(), TRAJECTORIES) == d
    with pytest.warns(UserWarning):
        assert cdpr.Design.from_caspr(*map(str, files), trajectory="trajectory_1") == d
    # theta = -0.5 about y is phi = +0.5; the path runs through the same core as cdpr motion
    m = d.motion()
    assert len(m) == 141
    i = 140
    x, z, phi = m.pose[i]
    assert max(abs(x - 0.1), abs(z - 0.13), abs(phi - 0.5)) < 1e-12, (x, z, phi)
    # the 3-D length of cable 1 with R_y(theta), theta = -phi, by hand
    (ax, az), (bx, bz) = GEOMETRY[0]
    th = -phi
    px, pz = x + math.cos(th) * bx + math.sin(th) * bz, z - math.sin(th) * bx + math.cos(th) * bz
    assert abs(m.lengths[i][0] - math.hypot(ax - px, az - pz)) < 1e-12


def test_what_cannot_be_imported_raises_naming_it(files):
    with pytest.raises(cdpr.DesignError, match="is a cable_vsd_torsion_spring: only cable_ideal"):
        cdpr.Design.from_caspr(BODIES, cables("cable_vsd_torsion_spring"))
    with pytest.raises(cdpr.DesignError, match="has no trajectory 'x': use one of trajectory_1"):
        cdpr.Design.from_caspr(*files, trajectory="x")
    with pytest.raises(cdpr.DesignError, match="trajectory: .*give trajectories too"):
        cdpr.Design.from_caspr(BODIES, cables(), trajectory="x")
    with pytest.raises(cdpr.DesignError, match="bodies: cannot open 'nowhere.xml'"):
        cdpr.Design.from_caspr("nowhere.xml", cables())
    with pytest.raises(TypeError, match="cables: give the path of a CASPR file or its XML text"):
        cdpr.Design.from_caspr(BODIES, 3)
