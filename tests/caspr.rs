#![cfg(not(target_arch = "wasm32"))]
//! `cdpr import caspr` (issue 16) on CASPR-format files written here from what CASPR's own
//! planar models say (darwinlau/CASPR, data/model_config/models/SCDM/planar_manipulators:
//! KNTU_planar's four cables and 5 kg platform, simple_planar_xy's trajectories), and on
//! variants for every plane and every refusal.

mod common;

use cdpr::Platform;
use cdpr::caspr::import;
use cdpr::motion::Motion;
use common::cdpr;

/// A bodies file with one link on `joint`, the KNTU platform's mass and inertia.
fn bodies(joint: &str, com: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE bodies_system SYSTEM "../../../../templates/bodies.dtd">
<bodies_system>
  <links display_range="-1.5 1.5 -1.25 1.25 -0.25 0.25" view_angle="0 90">
    <link_rigid num="1" name="Platform">
      {joint}
      <physical>
        <mass>5</mass>
        <com_location>{com}</com_location>
        <end_location>0 0 0</end_location>
        <inertia ref="com">
          <Ixx>0.3</Ixx> <Iyy>0.2</Iyy> <Izz>0.1</Izz>
          <Ixy>0</Ixy> <Ixz>0</Ixz> <Iyz>0</Iyz>
        </inertia>
      </physical>
      <parent><num>0</num><location>0 0 0</location></parent>
    </link_rigid>
  </links>
</bodies_system>"#
    )
}

const XY_JOINT: &str =
    r#"<joint type="PLANAR_XY" q_initial="0 0 0.1" q_min="-1 -0.9 -3.1416" q_max="1 0.9 3.1416"/>"#;

/// One cable: anchor `a` (link 0) and platform point `b` (link 1), 3-D coordinates.
fn cable(name: &str, a: &str, b: &str, kind: &str) -> String {
    format!(
        r#"<{kind} name="{name}" attachment_reference="com">
      <properties><force_min>0.001</force_min><force_max>60</force_max></properties>
      <attachments>
        <attachment><link>0</link><location>{a}</location></attachment>
        <attachment><link>1</link><location>{b}</location></attachment>
      </attachments>
    </{kind}>"#
    )
}

/// KNTU_planar's cables: anchors at (+-1.12, +-1.05), platform points (+-0.15, 0), in the
/// plane of `axes` (the third coordinate 0).
fn cables(plane: &str) -> String {
    let p = |u: f64, v: f64| match plane {
        "xz" => format!("{u} 0 {v}"),
        "yz" => format!("0 {u} {v}"),
        _ => format!("{u} {v} 0"),
    };
    let list = [
        ("cable 1", p(-1.12, -1.05), p(-0.15, 0.0)),
        ("cable 2", p(-1.12, 1.05), p(-0.15, 0.0)),
        ("cable 3", p(1.12, -1.05), p(0.15, 0.0)),
        ("cable 4", p(1.12, 1.05), p(0.15, 0.0)),
    ]
    .map(|(n, a, b)| cable(n, &a, &b, "cable_ideal"))
    .join("\n");
    format!(
        r#"<?xml version="1.0" encoding="utf-8"?>
<cables default_cable_set="original">
  <cable_set id="original">
{list}
  </cable_set>
  <cable_set id="two">
{}
{}
  </cable_set>
</cables>"#,
        cable("a", &p(-1.0, 0.0), &p(-0.1, 0.0), "cable_ideal"),
        cable("b", &p(1.0, 0.0), &p(0.1, 0.0), "cable_ideal")
    )
}

const TRAJECTORIES: &str = r#"<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE trajectories [
  <!ATTLIST trajectory id ID #REQUIRED>
]>
<trajectories>
  <trajectory id="x_simple" time_step="0.01">
    <points>
      <point><q>0.3 0.5 0.0</q><q_dot>0 0 0</q_dot><q_ddot>0 0 0</q_ddot></point>
      <point time="5.0"><q>0.7 0.5 0.0</q><q_dot>0 0 0</q_dot><q_ddot>0 0 0</q_ddot></point>
    </points>
  </trajectory>
  <trajectory id="general_1" time_step="0.05">
    <points>
      <point><q>0.1 0.2 0.1</q><q_dot>0 0 0</q_dot><q_ddot>0 0 0</q_ddot></point>
      <point time="2.0"><q>-0.2 0.3 -0.2</q><q_dot>0.1 0 0</q_dot><q_ddot>0 0 0</q_ddot></point>
      <point time="5.0"><q>0.3 -0.2 0.3</q><q_dot>0 0 0</q_dot><q_ddot>0 0 0</q_ddot></point>
    </points>
  </trajectory>
</trajectories>"#;

#[test]
fn kntu_planar_imports_as_a_rigid_design_with_its_trajectory() {
    let im = import(
        &bodies(XY_JOINT, "0 0 0"),
        &cables("xy"),
        Some(TRAJECTORIES),
        None,
        None,
    )
    .unwrap();
    assert!(im.warnings.is_empty(), "{:?}", im.warnings);
    let d = &im.design;
    assert_eq!(d.platform, Platform::Rigid);
    assert_eq!(d.cables.len(), 4);
    assert_eq!(d.cables[1].base, [-1.12, 1.05]);
    assert_eq!(d.cables[2].platform, Some([0.15, 0.0]));
    assert_eq!(
        d.transmission,
        vec![
            vec![1, 0, 0, 0],
            vec![0, 1, 0, 0],
            vec![0, 0, 1, 0],
            vec![0, 0, 0, 1]
        ]
    );
    assert_eq!(
        (d.workspace.x, d.workspace.y, d.workspace.phi),
        ([-1.0, 1.0], [-0.9, 0.9], 0.1)
    );
    let f = d.forces.as_ref().unwrap();
    assert_eq!(f.tension.min.values(4), vec![0.001; 4]);
    assert_eq!(f.tension.max.values(4), vec![60.0; 4]);
    let m = f.mass.as_ref().unwrap();
    assert_eq!(
        (m.mass, m.inertia, m.com),
        (5.0, Some(0.1), Some([0.0, 0.0]))
    );
    // CASPR's gravity is along -z: none in the XY plane
    assert_eq!(f.gravity, None);
    let t = d.trajectory.as_ref().unwrap();
    assert_eq!((t.time_step, t.points.len(), t.points[1].t), (0.01, 2, 5.0));
    assert_eq!(t.points[1].pose, vec![0.7, 0.5, 0.0]);
    // the design is a design: it round-trips and its path evaluates (501 samples)
    assert_eq!(&cdpr::Design::from_json(&d.to_json()).unwrap(), d);
    let path = Motion::new(d, None).unwrap().run();
    assert_eq!(path.len(), 501);
    // another trajectory and another cable set, by id
    let im = import(
        &bodies(XY_JOINT, "0 0 0"),
        &cables("xy"),
        Some(TRAJECTORIES),
        Some("two"),
        Some("general_1"),
    )
    .unwrap();
    assert_eq!(im.design.cables.len(), 2);
    let t = im.design.trajectory.unwrap();
    assert_eq!(
        (t.time_step, t.points[1].velocity.clone()),
        (0.05, Some(vec![0.1, 0.0, 0.0]))
    );
}

/// The attachment reference: with `com` the platform points are relative to the centre of
/// mass (com_location (0.02, 0.01) added), with `joint` to the joint.
#[test]
fn com_referenced_attachments_move_with_the_centre_of_mass() {
    let im = import(
        &bodies(XY_JOINT, "0.02 0.01 0"),
        &cables("xy"),
        None,
        None,
        None,
    )
    .unwrap();
    assert_eq!(im.design.cables[0].platform, Some([-0.15 + 0.02, 0.01]));
    assert_eq!(
        im.design.forces.unwrap().mass.unwrap().com,
        Some([0.02, 0.01])
    );
    let joint = cables("xy").replace(
        "attachment_reference=\"com\"",
        "attachment_reference=\"joint\"",
    );
    let im = import(&bodies(XY_JOINT, "0.02 0.01 0"), &joint, None, None, None).unwrap();
    assert_eq!(im.design.cables[0].platform, Some([-0.15, 0.0]));
}

/// PLANAR_XZ rotates about y: a platform point (bx, 0, bz) of the link frame sits at
/// (cos t bx + sin t bz, -sin t bx + cos t bz) in the x-z plane (R_y(t)), so the imported
/// design's cable lengths at (x, z, phi = -t) equal the 3-D lengths computed with R_y, to
/// 1e-12 m. Its inertia is Iyy and gravity is in the plane.
#[test]
fn planar_xz_maps_the_plane_and_the_sign_of_the_angle() {
    let joint = r#"<joint type="PLANAR_XZ" q_initial="0 0 0" q_min="-1 -0.9 -3.1416" q_max="1 0.9 3.1416"/>"#;
    let im = import(
        &bodies(joint, "0 0 0"),
        &cables("xz"),
        Some(TRAJECTORIES),
        None,
        Some("general_1"),
    )
    .unwrap();
    let d = &im.design;
    let f = d.forces.as_ref().unwrap();
    assert_eq!(f.mass.as_ref().unwrap().inertia, Some(0.2));
    assert_eq!(f.gravity, Some([0.0, -9.81]));
    let t = d.trajectory.as_ref().unwrap();
    assert_eq!(t.points[1].pose, vec![-0.2, 0.3, 0.2]);
    let robot = cdpr::Robot::new(d).unwrap();
    let (x, z, theta) = (0.12, -0.3, 0.4);
    let a = robot.analyse(x, z, -theta).unwrap();
    let anchors = [(-1.12, -1.05), (-1.12, 1.05), (1.12, -1.05), (1.12, 1.05)];
    let points = [-0.15, -0.15, 0.15, 0.15];
    for j in 0..4 {
        let (bx, bz) = (points[j], 0.0);
        // R_y(theta) (bx, 0, bz): x' = cos bx + sin bz, z' = -sin bx + cos bz
        let px = x + theta.cos() * bx + theta.sin() * bz;
        let pz = z - theta.sin() * bx + theta.cos() * bz;
        let l = (anchors[j].0 - px).hypot(anchors[j].1 - pz);
        assert!(
            (a.lengths[j] - l).abs() < 1e-12,
            "{j}: {} {l}",
            a.lengths[j]
        );
    }
}

#[test]
fn a_point_mass_p_xy_is_a_point_platform() {
    let joint = r#"<joint type="P_XY" q_initial="0 0"/>"#;
    let im = import(
        &bodies(joint, "0 0 0"),
        &cables("xy"),
        None,
        Some("two"),
        None,
    )
    .unwrap();
    assert_eq!(im.design.platform, Platform::Point);
    assert_eq!(im.design.cables[0].platform, None);
    // the workspace without q_min/q_max: the anchors' bounding box (flat: the other side's
    // extent), and both said
    assert_eq!(
        (im.design.workspace.x, im.design.workspace.y),
        ([-1.0, 1.0], [-1.0, 1.0])
    );
    assert!(
        im.warnings.iter().any(|w| w.contains("bounding box")),
        "{:?}",
        im.warnings
    );
    assert!(
        im.warnings
            .iter()
            .any(|w| w.contains("a point mass has no platform points"))
    );
}

#[test]
fn what_cannot_be_represented_is_refused_by_name() {
    let spring = cables("xy").replacen("cable_ideal", "cable_passive_spring", 2);
    let via = cables("xy").replacen(
        "<attachment><link>1</link>",
        "<attachment><link>0</link><location>0 0 0</location></attachment><attachment><link>1</link>",
        1,
    );
    let two_links = bodies(XY_JOINT, "0 0 0").replace(
        "</link_rigid>",
        "</link_rigid><link_rigid num=\"2\"><joint type=\"R_Z\"/></link_rigid>",
    );
    let spatial = bodies(r#"<joint type="SPHERICAL"/>"#, "0 0 0");
    let cases = [
        (bodies(XY_JOINT, "0 0 0"), spring, "cable_passive_spring"),
        (bodies(XY_JOINT, "0 0 0"), via, "via points"),
        (two_links, cables("xy"), "several links"),
        (spatial, cables("xy"), "SPHERICAL"),
        (bodies(XY_JOINT, "0 0 0"), "<cables".to_string(), "not XML"),
    ];
    for (b, c, word) in cases {
        let e = import(&b, &c, None, None, None).unwrap_err().to_string();
        assert!(e.contains(word), "{e} (wanted {word})");
    }
    let e = import(
        &bodies(XY_JOINT, "0 0 0"),
        &cables("xy"),
        None,
        Some("nine"),
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("original, two"), "{e}");
    let e = import(
        &bodies(XY_JOINT, "0 0 0"),
        &cables("xy"),
        Some(TRAJECTORIES),
        None,
        Some("z"),
    )
    .unwrap_err();
    assert!(e.to_string().contains("x_simple, general_1"), "{e}");
    // an out-of-plane coordinate is a warning, not dropped in silence
    let im = import(
        &bodies(XY_JOINT, "0 0 0.05"),
        &cables("xy"),
        None,
        None,
        None,
    )
    .unwrap();
    assert_eq!(im.warnings.len(), 1, "{:?}", im.warnings);
}

#[test]
fn the_command_writes_the_design_and_refuses_with_one_line() {
    let dir = std::env::temp_dir().join(format!("cdpr-caspr-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_string_lossy().into_owned()
    };
    let b = write("b.xml", &bodies(XY_JOINT, "0 0 0"));
    let c = write("c.xml", &cables("xy"));
    let t = write("t.xml", TRAJECTORIES);
    let (code, out, err) = cdpr(
        &["import", "caspr", &b, &c, &t, "--trajectory", "general_1"],
        "",
    );
    assert_eq!((code, err.as_str()), (0, ""));
    let d = cdpr::Design::from_json(&out).unwrap();
    assert_eq!(d.trajectory.unwrap().points.len(), 3);
    // the imported file runs through cdpr motion
    let (code, _, err) = cdpr(&["motion", "-", "--dt", "0.5"], &out);
    assert_eq!((code, err.as_str()), (0, ""));
    let (code, _, err) = cdpr(&["import", "caspr", &b, &c, "--trajectory", "x"], "");
    assert_eq!(code, 2);
    assert!(
        err.starts_with("cdpr: --trajectory:") && err.lines().count() == 1,
        "{err}"
    );
    let (code, _, err) = cdpr(&["import", "caspr", &b, "/nonexistent/c.xml"], "");
    assert_eq!(code, 2);
    assert!(err.starts_with("cdpr: CABLES.xml: cannot open"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The importer takes files from anyone: 3,000 mutations of the files above (bytes flipped,
/// runs deleted or repeated, numbers and tags spliced in) never panic, and every accepted
/// import is a valid design whose path (if any) compiles.
#[test]
fn mutated_files_never_panic() {
    let mut rng = common::Rng(0xca5b_0016);
    let files = [
        bodies(XY_JOINT, "0 0 0"),
        cables("xy"),
        TRAJECTORIES.to_string(),
    ];
    // the same with PoCaBot's layout: a <joint_trajectories> root of quintic splines, and a
    // joint hung off its plane
    let pocabot = [
        POCABOT_BODIES.to_string(),
        pocabot_cables(),
        POCABOT_TRAJECTORIES.to_string(),
    ];
    let tokens = [
        "NaN",
        "1e308",
        "-1",
        "<link>1</link>",
        "</attachment>",
        "<q>1 2</q>",
        "P_XY",
        "PLANAR_XZ",
        "time=\"0\"",
        "<point>",
        "\"",
        "<!DOCTYPE x [<!ENTITY a \"b\">]>",
        "time_definition=\"relative\"",
        "<linear_spline_trajectory id=\"x\">",
        "</cubic_spline_trajectory>",
        "<location>0.2 0.1 0</location>",
    ];
    let (mut accepted, mut refused) = (0, 0);
    for case in 0..3000 {
        let files = if case % 2 == 0 { &files } else { &pocabot };
        let which = rng.below(3);
        let mut t = files[which].clone().into_bytes();
        for _ in 0..1 + rng.below(3) {
            let i = rng.below(t.len());
            match rng.below(4) {
                0 => t[i] ^= 1 << rng.below(8),
                1 => {
                    let n = (1 + rng.below(12)).min(t.len() - i);
                    t.drain(i..i + n);
                }
                2 => {
                    let tok = tokens[rng.below(tokens.len())].as_bytes();
                    t.splice(i..i, tok.iter().copied());
                }
                _ => {
                    let n = (1 + rng.below(40)).min(t.len() - i);
                    let run = t[i..i + n].to_vec();
                    t.splice(i..i, run);
                }
            }
        }
        let text = String::from_utf8_lossy(&t).into_owned();
        let mut f = files.clone();
        f[which] = text;
        let got = std::panic::catch_unwind(|| import(&f[0], &f[1], Some(&f[2]), None, None));
        match got.expect("the importer panicked") {
            Ok(im) => {
                im.design.validate().unwrap();
                if im.design.trajectory.is_some() {
                    Motion::new(&im.design, None).unwrap();
                }
                accepted += 1;
            }
            Err(e) => {
                assert!(!e.to_string().contains('\n'), "{e}");
                refused += 1;
            }
        }
    }
    assert!(accepted > 100 && refused > 100, "{accepted} {refused}");
}

/// PoCaBot_planar's bodies: one PLANAR_XZ link of 0.02 kg, Iyy = 1, hung from the base at
/// (0, 0.207, 0) (off its plane).
const POCABOT_BODIES: &str = r#"<?xml version="1.0" encoding="utf-8"?>
<bodies_system>
  <links display_range="-0.5 0.5 -0.3 0.3 -0.035 0.9" view_angle="-32 21">
    <link_rigid num="1" name="PoCaBot_planar">
      <joint type="PLANAR_XZ" q_initial="0.0 0.0 0.0"/>
      <physical>
        <mass>0.02</mass>
        <com_location>0.0 0.0 0.0</com_location>
        <end_location>0.0 0.0 0.0</end_location>
        <inertia ref="com"><Ixx>1.0</Ixx><Iyy>1.0</Iyy><Izz>1.0</Izz><Ixy>0</Ixy><Ixz>0</Ixz><Iyz>0</Iyz></inertia>
      </physical>
      <parent><num>0</num><location>0 0.207 0.0</location></parent>
    </link_rigid>
  </links>
</bodies_system>"#;

/// PoCaBot_planar's anchors (x, z) and platform points (x, z), joint-referenced, 0..720 N.
const POCABOT_GEOMETRY: [((f64, f64), (f64, f64)); 4] = [
    ((-0.28, -0.388), (-0.050, -0.015)),
    ((-0.28, 0.388), (-0.050, 0.015)),
    ((0.28, 0.388), (0.050, 0.015)),
    ((0.28, -0.388), (0.050, -0.015)),
];

fn pocabot_cables() -> String {
    let list: Vec<String> = POCABOT_GEOMETRY
        .iter()
        .enumerate()
        .map(|(i, ((ax, az), (bx, bz)))| {
            format!(
                r#"    <cable_ideal name="cable {i}" attachment_reference="joint">
      <properties><force_min>0.0</force_min><force_max>720</force_max></properties>
      <attachments>
        <attachment><link>0</link><location>{ax} 0.0 {az}</location></attachment>
        <attachment><link>1</link><location>{bx} 0.0 {bz}</location></attachment>
      </attachments>
    </cable_ideal>"#
            )
        })
        .collect();
    format!(
        r#"<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE cables SYSTEM "../../../../templates/cables.dtd">
<cables default_cable_set="original">
  <cable_set id="original">
{}
  </cable_set>
</cables>"#,
        list.join("\n")
    )
}

/// PoCaBot_planar's trajectories file: a `<joint_trajectories>` root holding two
/// `quintic_spline_trajectory` elements that share the id `trajectory_1`, absolute times, the
/// first point without one.
const POCABOT_TRAJECTORIES: &str = r#"<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE joint_trajectories [
  <!ATTLIST linear_spline_trajectory id ID #REQUIRED>
  <!ATTLIST cubic_spline_trajectory id ID #REQUIRED>
  <!ATTLIST quintic_spline_trajectory id ID #REQUIRED>
]>
<joint_trajectories>
  <quintic_spline_trajectory id="trajectory_1" time_definition="absolute" time_step="0.05">
    <points>
      <point><q>0.0 0.0 0.0 </q><q_dot>0.0 0.0 0.0</q_dot><q_ddot>0.0 0.0 0.0</q_ddot></point>
      <point time="3.0"><q>0.0 0.13 0.0</q><q_dot>0.0 0.0 0.0</q_dot><q_ddot>0.0 0.0 0.0</q_ddot></point>
      <point time="6.0"><q>0.10 0.13 0.0</q><q_dot>0.0 0.0 0.0</q_dot><q_ddot>0.0 0.0 0.0</q_ddot></point>
      <point time="7.0"><q>0.10 0.13 -0.5</q><q_dot>0.0 0.0 0.0</q_dot><q_ddot>0.0 0.0 0.0</q_ddot></point>
      <point time="15.0"><q>-0.10 -0.13 -0.5</q><q_dot>0.0 0.0 0.0</q_dot><q_ddot>0.0 0.0 0.0</q_ddot></point>
      <point time="16.0"><q>-0.10 -0.13 0.0</q><q_dot>0.0 0.0 0.0</q_dot><q_ddot>0.0 0.0 0.0</q_ddot></point>
      <point time="18.0"><q>0.0 -0.13 0.0</q><q_dot>0.0 0.0 0.0</q_dot><q_ddot>0.0 0.0 0.0</q_ddot></point>
      <point time="22.0"><q>0.0 0.0 0.0</q><q_dot>0.0 0.0 0.0</q_dot><q_ddot>0.0 0.0 0.0</q_ddot></point>
      <point time="23.0"><q>0.0 0.0 0.0</q><q_dot>0.0 0.0 0.0</q_dot><q_ddot>0.0 0.0 0.0</q_ddot></point>
    </points>
  </quintic_spline_trajectory>
  <quintic_spline_trajectory id="trajectory_1" time_definition="absolute" time_step="0.05">
    <points>
      <point><q>0.0 0.0 0.0</q><q_dot>0.0 0.0 0.0</q_dot><q_ddot>0.0 0.0 0.0</q_ddot></point>
      <point time="5.0"><q>0.0 -0.15 0.0</q><q_dot>0.0 0.0 0.0</q_dot><q_ddot>0.0 0.0 0.0</q_ddot></point>
    </points>
  </quintic_spline_trajectory>
</joint_trajectories>"#;

/// The 3-D length of PoCaBot's cable `j` at CASPR's q = (x, z, theta) of a PLANAR_XZ joint:
/// the platform point R_y(theta) b added to (x, z); the joint's out-of-plane offset changes
/// no length (every attachment has y = 0 and the link moves in its plane).
fn pocabot_length(j: usize, (x, z, theta): (f64, f64, f64)) -> f64 {
    let ((ax, az), (bx, bz)) = POCABOT_GEOMETRY[j];
    let px = x + theta.cos() * bx + theta.sin() * bz;
    let pz = z - theta.sin() * bx + theta.cos() * bz;
    (ax - px).hypot(az - pz)
}

/// CASPR's PoCaBot_planar model as its files are laid out: the trajectory file's root is
/// `<joint_trajectories>` with `quintic_spline_trajectory` elements; the joint's parent
/// location is off the plane (a warning); two trajectories share an id (a warning, the first
/// imported). Every sample of the imported path has the 3-D lengths of CASPR's geometry at
/// q = (x, z, -phi), to 1e-12 m.
#[test]
fn pocabot_planar_imports_from_its_joint_trajectories_file() {
    let im = import(
        POCABOT_BODIES,
        &pocabot_cables(),
        Some(POCABOT_TRAJECTORIES),
        None,
        Some("trajectory_1"),
    )
    .unwrap();
    let w = im.warnings.join("\n");
    assert!(
        w.contains("out-of-plane coordinate 0.207 is ignored"),
        "{w}"
    );
    assert!(
        w.contains("2 trajectories have the id 'trajectory_1'"),
        "{w}"
    );
    let d = &im.design;
    assert_eq!(d.platform, Platform::Rigid);
    assert_eq!(d.workspace.phi.to_bits(), 0.0f64.to_bits(), "0, not -0");
    for (c, ((ax, az), (bx, bz))) in d.cables.iter().zip(POCABOT_GEOMETRY) {
        assert_eq!((c.base, c.platform), ([ax, az], Some([bx, bz])));
    }
    let f = d.forces.as_ref().unwrap();
    let m = f.mass.as_ref().unwrap();
    assert_eq!(
        (m.mass, m.inertia, f.gravity),
        (0.02, Some(1.0), Some([0.0, -9.81]))
    );
    let t = d.trajectory.as_ref().unwrap();
    assert_eq!(t.interpolation, cdpr::motion::Interpolation::Quintic);
    let times: Vec<f64> = t.points.iter().map(|p| p.t).collect();
    assert_eq!(times, [0.0, 3.0, 6.0, 7.0, 15.0, 16.0, 18.0, 22.0, 23.0]);
    // theta = -0.5 about y is phi = +0.5 in the design's (x, z) plane
    assert_eq!(t.points[3].pose, vec![0.1, 0.13, 0.5]);
    let path = Motion::new(d, None).unwrap().run();
    assert_eq!(path.len(), 461); // 23 s at 50 ms
    let robot = cdpr::Robot::new(d).unwrap();
    for p in &path.pose {
        let a = robot.analyse(p[0], p[1], p[2]).unwrap();
        for j in 0..4 {
            let l = pocabot_length(j, (p[0], p[1], -p[2]));
            assert!(
                (a.lengths[j] - l).abs() < 1e-12,
                "{p:?} {j}: {} {l}",
                a.lengths[j]
            );
        }
    }
    assert!(path.infeasible.is_empty(), "{:?}", path.infeasible);
    // without an id: the first, and no warning about ids
    let first = import(
        POCABOT_BODIES,
        &pocabot_cables(),
        Some(POCABOT_TRAJECTORIES),
        None,
        None,
    )
    .unwrap();
    assert_eq!(first.design.trajectory.unwrap().points.len(), 9);
    assert!(!first.warnings.join("\n").contains("have the id"));
}

/// CASPR's newer trajectories file, `<trajectories><joint_trajectories>`: a linear spline with
/// relative times (each after the previous point: 0, 2, 2 + 3) whose q_dot is ignored, as
/// CASPR's linear loader ignores it (a warning); a cubic spline reads q_dot but not q_ddot;
/// the kinds cdpr does not interpolate and operational-space trajectories are refused by
/// name.
/// A newer-layout trajectories file with `body` among its joint-space trajectories.
fn newer_file(body: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="utf-8"?>
<trajectories>
  <joint_trajectories>
<linear_spline_trajectory id="lin" time_definition="relative" time_step="0.1">
  <points>
    <point><q>0.3 0.5 0.0</q><q_dot>1 1 1</q_dot></point>
    <point time="2.0"><q>0.7 0.5 0.1</q><q_dot>1 1 1</q_dot></point>
    <point time="3.0"><q>0.5 0.2 0.0</q></point>
  </points>
</linear_spline_trajectory>
<cubic_spline_trajectory id="cub" time_definition="absolute" time_step="0.05">
  <points>
    <point><q>0.3 0.5 0.0</q><q_dot>0 0 0</q_dot><q_ddot>0 0 0</q_ddot></point>
    <point time="2.0"><q>0.7 0.5 0.1</q><q_dot>0.1 0 0.2</q_dot><q_ddot>5 5 5</q_ddot></point>
    <point time="4.0"><q>0.5 0.2 0.0</q><q_dot>0 0 0</q_dot><q_ddot>0 0 0</q_ddot></point>
  </points>
</cubic_spline_trajectory>
<parabolic_blend_trajectory id="blend" time_definition="absolute" time_step="0.05">
  <points><point><q>0 0 0</q></point><point time="1"><q>0.1 0 0</q></point></points>
</parabolic_blend_trajectory>
{body}
  </joint_trajectories>
  <operational_trajectories>
<linear_spline_trajectory id="op" time_definition="absolute" time_step="0.05">
  <points><point><y>0 0</y></point><point time="1"><y>0.1 0</y></point></points>
</linear_spline_trajectory>
  </operational_trajectories>
</trajectories>"#
    )
}

/// The KNTU-like XY model with trajectory `id` of the trajectories file `text`.
fn import_trajectory(text: &str, id: &str) -> cdpr::Result<cdpr::caspr::Imported> {
    import(
        &bodies(XY_JOINT, "0 0 0"),
        &cables("xy"),
        Some(text),
        None,
        Some(id),
    )
}

#[test]
fn the_newer_trajectories_file_and_its_spline_kinds() {
    let text = newer_file("");
    let lin = import_trajectory(&text, "lin").unwrap();
    let t = lin.design.trajectory.as_ref().unwrap();
    assert_eq!(t.interpolation, cdpr::motion::Interpolation::Linear);
    let times: Vec<f64> = t.points.iter().map(|p| p.t).collect();
    assert_eq!((times, t.time_step), (vec![0.0, 2.0, 5.0], 0.1));
    assert!(
        t.points
            .iter()
            .all(|p| p.velocity.is_none() && p.acceleration.is_none())
    );
    let w = lin.warnings.join("\n");
    assert!(
        w.contains("'lin' is a <linear_spline_trajectory>: its points' q_dot are ignored"),
        "{w}"
    );
    // the path runs: linear from (0.3, 0.5) to (0.7, 0.5) over 2 s, at 0.2 m/s
    let path = Motion::new(&lin.design, None).unwrap().run();
    assert_eq!(path.len(), 51);
    assert!(
        (path.velocity[5][0] - 0.2).abs() < 1e-12,
        "{:?}",
        path.velocity[5]
    );
    let cub = import_trajectory(&text, "cub").unwrap();
    let t = cub.design.trajectory.as_ref().unwrap();
    assert_eq!(t.interpolation, cdpr::motion::Interpolation::Cubic);
    assert_eq!(t.points[1].velocity, Some(vec![0.1, 0.0, 0.2]));
    assert!(t.points.iter().all(|p| p.acceleration.is_none()));
    assert!(cub.warnings.join("\n").contains("q_ddot are ignored"));
    for (id, want) in [
        (
            "blend",
            "trajectory 'blend' is a <parabolic_blend_trajectory>: cdpr interpolates",
        ),
        (
            "op",
            "trajectory 'op' is an operational-space <linear_spline_trajectory>",
        ),
    ] {
        let e = import_trajectory(&text, id).unwrap_err().to_string();
        assert!(e.contains(want), "{id}: {e}");
    }
}

/// Another time_definition is refused by name; CASPR starts a trajectory at 0 whatever its
/// first point's time says (a warning).
#[test]
fn other_times_are_refused_or_start_at_zero() {
    let bad = newer_file(
        r#"<linear_spline_trajectory id="odd" time_definition="sometimes" time_step="0.1">
      <points><point><q>0 0 0</q></point><point time="1"><q>0.1 0 0</q></point></points>
    </linear_spline_trajectory>"#,
    );
    let e = import_trajectory(&bad, "odd").unwrap_err().to_string();
    assert!(
        e.contains("time_definition 'sometimes': use absolute or relative"),
        "{e}"
    );
    // CASPR starts a trajectory at 0 whatever its first point's time says
    let late = newer_file(
        r#"<linear_spline_trajectory id="late" time_definition="absolute" time_step="0.1">
      <points><point time="1"><q>0 0 0</q></point><point time="3"><q>0.1 0 0</q></point></points>
    </linear_spline_trajectory>"#,
    );
    let im = import_trajectory(&late, "late").unwrap();
    let times: Vec<f64> = (im.design.trajectory.unwrap().points.iter())
        .map(|p| p.t)
        .collect();
    assert_eq!(times, [0.0, 3.0]);
    assert!(
        im.warnings
            .join("\n")
            .contains("the first point's time 1 is taken as 0")
    );
}

/// A joint hung from the base at (0.2, -0.1) in its plane: the design's frame is the joint's,
/// so its poses are CASPR's q and its anchors are CASPR's minus (0.2, -0.1); the lengths at q
/// equal CASPR's |a - (location + q + R(theta) b)| by hand, to 1e-12 m; a warning says so.
/// A parent other than the base is refused.
#[test]
fn a_joints_parent_location_moves_the_frame_to_the_joint() {
    let hung = bodies(XY_JOINT, "0 0 0").replace(
        "<location>0 0 0</location></parent>",
        "<location>0.2 -0.1 0</location></parent>",
    );
    let im = import(&hung, &cables("xy"), None, None, None).unwrap();
    assert!(
        im.warnings
            .join("\n")
            .contains("the joint sits at (0.2, -0.1) in the base frame"),
        "{:?}",
        im.warnings
    );
    let robot = cdpr::Robot::new(&im.design).unwrap();
    let anchors = [(-1.12, -1.05), (-1.12, 1.05), (1.12, -1.05), (1.12, 1.05)];
    let points = [-0.15, -0.15, 0.15, 0.15];
    for (x, y, th) in [(0.0, 0.0, 0.0), (0.3, -0.2, 0.4), (-0.5, 0.6, -1.0)] {
        let a = robot.analyse(x, y, th).unwrap();
        for j in 0..4 {
            let px = 0.2 + x + th.cos() * points[j];
            let py = -0.1 + y + th.sin() * points[j];
            let l = (anchors[j].0 - px).hypot(anchors[j].1 - py);
            assert!(
                (a.lengths[j] - l).abs() < 1e-12,
                "{j}: {} {l}",
                a.lengths[j]
            );
        }
    }
    let child = bodies(XY_JOINT, "0 0 0").replace("<num>0</num>", "<num>2</num>");
    let e = import(&child, &cables("xy"), None, None, None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("the link's parent is link 2"), "{e}");
}

/// 2_DoF_VSD's point mass (P_XY, q_min (0, 0), q_max (0, 0.8)) and its four anchors at the
/// corners of 0.47 x 0.75: its own cables (cable_vsd_torsion_spring) are refused by name; with
/// ideal cables at the same anchors the workspace is q's along y and, as q spans nothing
/// along x, the anchors' extent there (a warning).
#[test]
fn a_joint_range_that_spans_nothing_falls_back_to_the_anchors() {
    let joint = r#"<joint type="P_XY" q_initial="0.235 0.375" q_min="0.0 0.0" q_max="0.0 0.8"/>"#;
    let body = bodies(joint, "0 0 0");
    let corners = ["0.0 0.0 0.0", "0.47 0.0 0.0", "0.47 0.75 0.0", "0 0.75 0.0"];
    let set = |kind: &str| {
        let list: Vec<String> = corners
            .iter()
            .enumerate()
            .map(|(i, a)| cable(&format!("cable {}", i + 1), a, "0 0 0", kind))
            .collect();
        format!(
            "<cables default_cable_set=\"basic\"><cable_set id=\"basic\">{}</cable_set></cables>",
            list.join("\n")
        )
    };
    let e = import(&body, &set("cable_vsd_torsion_spring"), None, None, None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("is a cable_vsd_torsion_spring: only cable_ideal"),
        "{e}"
    );
    let im = import(&body, &set("cable_ideal"), None, None, None).unwrap();
    let ws = &im.design.workspace;
    assert_eq!((ws.x, ws.y), ([0.0, 0.47], [0.0, 0.8]));
    let w = im.warnings.join("\n");
    assert!(w.contains("span nothing along x (0 to 0)"), "{w}");
    assert!(!w.contains("along y"), "{w}");
}
