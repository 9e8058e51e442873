//! Import of CASPR models (issue 16): [`import`] turns a CASPR bodies file, cables file and
//! (optionally) trajectories file into a design file.
//!
//! What is read:
//!
//! - bodies: exactly one `link_rigid` (several links are refused) with a `PLANAR_XY`,
//!   `PLANAR_XZ` or `PLANAR_YZ` joint (a rigid platform: (x, y, theta) maps to (x, y, phi) with
//!   phi = theta for XY and YZ, and phi = -theta for XZ, whose rotation is about y) or a
//!   point-mass `P_XY` joint (a point platform); `mass`, the inertia about the plane's normal
//!   (`Izz`, `Iyy`, `Ixx`; `ref="com"`), `com_location`; the joint's `q_min`/`q_max` as the
//!   workspace (else the anchors' bounding box) and `q_initial`'s angle as its phi. Gravity is
//!   CASPR's, (0, 0, -9.81) m/s²: none in an XY plane, [0, -9.81] in an XZ or YZ one.
//! - cables: the `cable_set` named (or the file's `default_cable_set`, or the first);
//!   each `cable_ideal` with two attachments, link 0 (the base anchor) and link 1 (the
//!   platform point, relative to the centre of mass when `attachment_reference="com"`, to the
//!   joint when `"joint"`); `force_min`/`force_max` as the tension bounds. One actuator per
//!   cable (C = identity).
//! - trajectories: the joint-space trajectory named (or the first), wherever CASPR's files
//!   put it (the older `<trajectories><trajectory>`, a `<joint_trajectories>` root, or
//!   `<trajectories><joint_trajectories>`): a `linear_spline_trajectory` (positions), a
//!   `cubic_spline_trajectory` (and `q_dot`), a `quintic_spline_trajectory` or an older
//!   `trajectory` (and `q_ddot`) as that interpolation; its `time_step`; `time_definition`
//!   absolute or relative (each time after the previous point's); the first point at t = 0,
//!   as CASPR puts it. Other kinds (parabolic blends, average-velocity cubics, operational
//!   space) are refused by name.
//! - the joint's `<parent><location>`: the design's frame is the joint's (its poses are
//!   CASPR's q), so the base anchors are moved by minus the location (said in a warning).
//!
//! Anything else (another joint type, a spring or pulley cable, via points, several links) is
//! refused by name; what is read but has no place in a design (an out-of-plane coordinate)
//! is returned as a warning. Never silently dropped.

use crate::design::{
    AxialStiffness, Cable, Design, Forces, Load, Mass, PerActuator, Platform, TensionBounds,
    Tolerance, Workspace,
};
use crate::error::{Error, Result};
use crate::motion::{Interpolation, Trajectory, Waypoint};
use roxmltree::{Document, Node, ParsingOptions};

/// A design made from CASPR files, and what the conversion had to say.
#[derive(Debug, Clone)]
pub struct Imported {
    /// The design (validated).
    pub design: Design,
    /// Things read that the design cannot hold, one sentence each.
    pub warnings: Vec<String>,
}

/// The joint's plane: which two of CASPR's coordinates are the design's x and y, and the sign
/// of the angle.
#[derive(Debug, Clone, Copy)]
struct Plane {
    axes: [usize; 2],
    sign: f64,
    /// The inertia element about the plane's normal.
    inertia: &'static str,
    rigid: bool,
    gravity: [f64; 2],
}

fn fail(file: &str, message: impl std::fmt::Display) -> Error {
    Error::Usage(format!("{file}: {message}"))
}

fn parse<'a>(file: &str, text: &'a str) -> Result<Document<'a>> {
    let opts = ParsingOptions {
        allow_dtd: true,
        ..ParsingOptions::default()
    };
    Document::parse_with_options(text, opts)
        .map_err(|e| fail(file, format!("is not XML ({e}): give a CASPR model file")))
}

fn elements<'a, 'b>(n: Node<'a, 'b>, tag: &'static str) -> impl Iterator<Item = Node<'a, 'b>> {
    n.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == tag)
}

fn child<'a, 'b>(n: Node<'a, 'b>, tag: &'static str) -> Option<Node<'a, 'b>> {
    elements(n, tag).next()
}

/// The numbers of a whitespace-separated list.
fn numbers(file: &str, what: &str, text: &str) -> Result<Vec<f64>> {
    text.split_whitespace()
        .map(|s| {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| fail(file, format!("{what}: '{s}' is not a number")))
        })
        .collect()
}

fn vector(file: &str, what: &str, n: Node, len: usize) -> Result<Vec<f64>> {
    let v = numbers(file, what, n.text().unwrap_or(""))?;
    if v.len() != len {
        return Err(fail(
            file,
            format!("{what}: has {} numbers, expected {len}", v.len()),
        ));
    }
    Ok(v)
}

fn number(file: &str, what: &str, n: Option<Node>) -> Result<Option<f64>> {
    match n {
        None => Ok(None),
        Some(n) => Ok(Some(vector(file, what, n, 1)?[0])),
    }
}

/// Reads the one link of the bodies file: its plane, mass, inertia, centre of mass, workspace.
struct Body {
    plane: Plane,
    /// Where the joint sits in the base frame (`<parent><location>`), in the plane: the
    /// design's frame is the joint's, so base anchors are given relative to it.
    origin: [f64; 2],
    name: String,
    mass: Option<f64>,
    inertia: f64,
    com: [f64; 2],
    range: Option<([f64; 2], [f64; 2])>,
    phi: f64,
}

/// The plane of a CASPR joint type.
fn plane_of(kind: &str) -> Result<Plane> {
    const F: &str = "BODIES.xml";
    let g = [0.0, -9.81];
    match kind {
        "PLANAR_XY" => Ok(Plane {
            axes: [0, 1],
            sign: 1.0,
            inertia: "Izz",
            rigid: true,
            gravity: [0.0; 2],
        }),
        "PLANAR_XZ" => Ok(Plane {
            axes: [0, 2],
            sign: -1.0,
            inertia: "Iyy",
            rigid: true,
            gravity: g,
        }),
        "PLANAR_YZ" => Ok(Plane {
            axes: [1, 2],
            sign: 1.0,
            inertia: "Ixx",
            rigid: true,
            gravity: g,
        }),
        "P_XY" => Ok(Plane {
            axes: [0, 1],
            sign: 1.0,
            inertia: "Izz",
            rigid: false,
            gravity: [0.0; 2],
        }),
        other => Err(fail(
            F,
            format!(
                "joint type '{other}' cannot be imported: use PLANAR_XY, PLANAR_XZ, \
                 PLANAR_YZ or P_XY"
            ),
        )),
    }
}

fn read_body(text: &str, warnings: &mut Vec<String>) -> Result<Body> {
    const F: &str = "BODIES.xml";
    let doc = parse(F, text)?;
    let root = doc.root_element();
    let links = if root.tag_name().name() == "links" {
        root
    } else {
        child(root, "links").ok_or_else(|| fail(F, "has no <links>: give a CASPR bodies file"))?
    };
    let all: Vec<Node> = links.children().filter(|c| c.is_element()).collect();
    if all.len() != 1 || all[0].tag_name().name() != "link_rigid" {
        return Err(fail(
            F,
            format!(
                "has {} links ({}): cdpr models one rigid link (the platform); several links \
                 cannot be imported",
                all.len(),
                all.iter()
                    .map(|n| n.tag_name().name())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    let link = all[0];
    let joint = child(link, "joint").ok_or_else(|| fail(F, "link_rigid has no <joint>"))?;
    let plane = plane_of(joint.attribute("type").unwrap_or(""))?;
    let dof = if plane.rigid { 3 } else { 2 };
    let q = |attr: &str| -> Result<Option<Vec<f64>>> {
        joint
            .attribute(attr)
            .map(|t| {
                let v = numbers(F, &format!("joint {attr}"), t)?;
                if v.len() != dof {
                    return Err(fail(
                        F,
                        format!("joint {attr}: has {} numbers, expected {dof}", v.len()),
                    ));
                }
                Ok(v)
            })
            .transpose()
    };
    let range = match (q("q_min")?, q("q_max")?) {
        (Some(lo), Some(hi)) => Some(([lo[0], hi[0]], [lo[1], hi[1]])),
        _ => None,
    };
    let phi = q("q_initial")?
        .filter(|_| plane.rigid)
        // + 0.0: a zero angle is 0, not -0, under PLANAR_XZ's sign
        .map_or(0.0, |v| plane.sign * v[2] + 0.0);
    let (mass, com, inertia) = read_physical(link, plane, warnings)?;
    let origin = read_origin(link, plane, warnings)?;
    Ok(Body {
        plane,
        origin,
        name: link.attribute("name").unwrap_or("link 1").to_string(),
        mass,
        inertia,
        com,
        range,
        phi,
    })
}

/// The joint's place in the base frame, in the plane (`<parent><location>`; the origin
/// without one). The link's parent must be the base (link 0).
fn read_origin(link: Node, plane: Plane, warnings: &mut Vec<String>) -> Result<[f64; 2]> {
    const F: &str = "BODIES.xml";
    let Some(parent) = child(link, "parent") else {
        return Ok([0.0; 2]);
    };
    let num = number(F, "parent num", child(parent, "num"))?.unwrap_or(0.0);
    if num != 0.0 {
        return Err(fail(
            F,
            format!("the link's parent is link {num}: the platform must hang from the base (0)"),
        ));
    }
    let Some(loc) = child(parent, "location") else {
        return Ok([0.0; 2]);
    };
    let v = vector(F, "parent location", loc, 3)?;
    let normal = 3 - plane.axes[0] - plane.axes[1];
    if v[normal] != 0.0 {
        warnings.push(format!(
            "the parent location's out-of-plane coordinate {} is ignored",
            v[normal]
        ));
    }
    let origin = [v[plane.axes[0]], v[plane.axes[1]]];
    if origin != [0.0; 2] {
        warnings.push(format!(
            "the joint sits at ({}, {}) in the base frame: the design's frame is the joint's \
             (its poses are CASPR's q), so the base anchors are moved by ({}, {})",
            origin[0], origin[1], -origin[0], -origin[1]
        ));
    }
    Ok(origin)
}

/// The mass, the centre of mass in the plane and the inertia about its normal.
fn read_physical(
    link: Node,
    plane: Plane,
    warnings: &mut Vec<String>,
) -> Result<(Option<f64>, [f64; 2], f64)> {
    const F: &str = "BODIES.xml";
    let physical = child(link, "physical");
    let mass = number(F, "mass", physical.and_then(|p| child(p, "mass")))?;
    let com3 = match physical.and_then(|p| child(p, "com_location")) {
        Some(n) => vector(F, "com_location", n, 3)?,
        None => vec![0.0; 3],
    };
    let normal = 3 - plane.axes[0] - plane.axes[1];
    if com3[normal] != 0.0 {
        warnings.push(format!(
            "com_location's out-of-plane coordinate {} is ignored",
            com3[normal]
        ));
    }
    let com = [com3[plane.axes[0]], com3[plane.axes[1]]];
    let mut inertia = 0.0;
    if let Some(i) = physical.and_then(|p| child(p, "inertia")) {
        let reference = i.attribute("ref").unwrap_or("com");
        if reference != "com" {
            return Err(fail(
                F,
                format!("inertia ref=\"{reference}\" cannot be imported: give it about the com"),
            ));
        }
        let el = i
            .children()
            .find(|c| c.is_element() && c.tag_name().name() == plane.inertia);
        inertia = number(F, plane.inertia, el)?.unwrap_or(0.0);
    }
    if !plane.rigid && (com != [0.0, 0.0] || inertia != 0.0) {
        warnings
            .push("a point mass (P_XY) has no centre-of-mass offset or inertia: ignored".into());
    }
    Ok((mass, if plane.rigid { com } else { [0.0, 0.0] }, inertia))
}

/// Cable `j` of the set (an element `c`).
fn read_cable(c: Node, j: usize, body: &Body, warnings: &mut Vec<String>) -> Result<CableRow> {
    const F: &str = "CABLES.xml";
    let [ax, ay] = body.plane.axes;
    let normal = 3 - ax - ay;
    let name = c.attribute("name").unwrap_or("").to_string();
    let tag = c.tag_name().name();
    if tag != "cable_ideal" {
        return Err(fail(
            F,
            format!(
                "cable {} ('{name}') is a {tag}: only cable_ideal can be imported (no springs, pulleys or other cable models)",
                j + 1
            ),
        ));
    }
    let attachments: Vec<Node> = child(c, "attachments")
        .map(|a| elements(a, "attachment").collect())
        .unwrap_or_default();
    if attachments.len() != 2 {
        return Err(fail(
            F,
            format!(
                "cable {} ('{name}') has {} attachments: via points cannot be imported (give the base anchor and the platform point)",
                j + 1,
                attachments.len()
            ),
        ));
    }
    let (mut base, mut plat) = (None, None);
    for a in &attachments {
        let link = number(F, "attachment link", child(*a, "link"))?.unwrap_or(-1.0);
        let loc = child(*a, "location").ok_or_else(|| {
            fail(
                F,
                format!("cable {}: an attachment has no <location>", j + 1),
            )
        })?;
        let v = vector(F, "attachment location", loc, 3)?;
        if v[normal] != 0.0 {
            warnings.push(format!(
                "cable {}: the out-of-plane coordinate {} of an attachment is ignored",
                j + 1,
                v[normal]
            ));
        }
        let p = [v[ax], v[ay]];
        match link as i64 {
            0 => base = Some([p[0] - body.origin[0], p[1] - body.origin[1]]),
            1 => plat = Some(p),
            other => {
                return Err(fail(
                    F,
                    format!(
                        "cable {}: attachment on link {other}: only link 0 (the base) and link 1 (the platform) exist",
                        j + 1
                    ),
                ));
            }
        }
    }
    let (Some(base), Some(mut plat)) = (base, plat) else {
        return Err(fail(
            F,
            format!(
                "cable {} ('{name}') needs one attachment on link 0 and one on link 1",
                j + 1
            ),
        ));
    };
    match c.attribute("attachment_reference").unwrap_or("joint") {
        "com" => plat = [plat[0] + body.com[0], plat[1] + body.com[1]],
        "joint" => {}
        other => {
            return Err(fail(
                F,
                format!(
                    "cable {}: attachment_reference '{other}': use com or joint",
                    j + 1
                ),
            ));
        }
    }
    if !body.plane.rigid && plat != [0.0, 0.0] {
        warnings.push(format!(
            "cable {}: a point mass has no platform points: its offset is ignored",
            j + 1
        ));
        plat = [0.0, 0.0];
    }
    let props = child(c, "properties");
    let min = number(F, "force_min", props.and_then(|p| child(p, "force_min")))?;
    let max = number(F, "force_max", props.and_then(|p| child(p, "force_max")))?;
    Ok((base, plat, min, max))
}

/// One cable: (base anchor, platform point relative to the joint, force_min, force_max).
type CableRow = ([f64; 2], [f64; 2], Option<f64>, Option<f64>);

fn read_cables(
    text: &str,
    set: Option<&str>,
    body: &Body,
    warnings: &mut Vec<String>,
) -> Result<Vec<CableRow>> {
    const F: &str = "CABLES.xml";
    let doc = parse(F, text)?;
    let root = doc.root_element();
    let sets: Vec<Node> = elements(root, "cable_set").collect();
    let wanted = set.or(root.attribute("default_cable_set"));
    let chosen = match wanted {
        Some(id) => sets
            .iter()
            .find(|s| s.attribute("id") == Some(id))
            .copied()
            .ok_or_else(|| {
                let ids: Vec<&str> = sets.iter().filter_map(|s| s.attribute("id")).collect();
                fail(
                    F,
                    format!("has no cable_set '{id}': use one of {}", ids.join(", ")),
                )
            })?,
        None => *sets.first().ok_or_else(|| fail(F, "has no <cable_set>"))?,
    };
    let mut out = Vec::new();
    for (j, c) in chosen.children().filter(|c| c.is_element()).enumerate() {
        out.push(read_cable(c, j, body, warnings)?);
    }
    if out.is_empty() {
        return Err(fail(F, "the cable set has no cables"));
    }
    Ok(out)
}

/// The joint-space trajectory elements of CASPR's loader, and the interpolation cdpr gives
/// each (`None`: known to CASPR but not one cdpr interpolates). `trajectory` is the older
/// format's element: its points carry q, q_dot and q_ddot, read as a quintic spline.
const TRAJECTORY_KINDS: [(&str, Option<Interpolation>); 6] = [
    ("trajectory", Some(Interpolation::Quintic)),
    ("linear_spline_trajectory", Some(Interpolation::Linear)),
    ("cubic_spline_trajectory", Some(Interpolation::Cubic)),
    ("quintic_spline_trajectory", Some(Interpolation::Quintic)),
    ("cubic_spline_average_velocity_trajectory", None),
    ("parabolic_blend_trajectory", None),
];

/// The trajectory elements of a trajectories file, wherever CASPR's files put them: under
/// the root (`<trajectories>` of the older format, or a `<joint_trajectories>` root) or under
/// the root's `<joint_trajectories>` and `<operational_trajectories>`.
fn trajectory_elements<'a, 'b>(root: Node<'a, 'b>) -> Vec<Node<'a, 'b>> {
    let holders = std::iter::once(root).chain(root.children().filter(|c| {
        c.is_element()
            && matches!(
                c.tag_name().name(),
                "joint_trajectories" | "operational_trajectories"
            )
    }));
    holders
        .flat_map(|h| h.children())
        .filter(|c| c.is_element() && c.tag_name().name().ends_with("trajectory"))
        .collect()
}

/// The trajectory `id` among `all` (the first without an id; two with the same id: the
/// first, with a warning).
fn choose_trajectory<'a, 'b>(
    all: &[Node<'a, 'b>],
    id: Option<&str>,
    warnings: &mut Vec<String>,
) -> Result<Node<'a, 'b>> {
    const F: &str = "TRAJECTORIES.xml";
    let Some(id) = id else {
        return all
            .first()
            .copied()
            .ok_or_else(|| fail(F, "has no <trajectory>"));
    };
    let same: Vec<Node> = all
        .iter()
        .filter(|t| t.attribute("id") == Some(id))
        .copied()
        .collect();
    if same.len() > 1 {
        warnings.push(format!(
            "{} trajectories have the id '{id}': the first is imported",
            same.len()
        ));
    }
    same.first().copied().ok_or_else(|| {
        let ids: Vec<&str> = all.iter().filter_map(|t| t.attribute("id")).collect();
        fail(
            F,
            format!("has no trajectory '{id}': use one of {}", ids.join(", ")),
        )
    })
}

/// The interpolation of trajectory element `tr` and whether its times are relative; a kind
/// cdpr does not interpolate, an operational-space trajectory and another
/// `time_definition` refused by name.
fn trajectory_kind(tr: Node, name: &str) -> Result<(Interpolation, bool)> {
    const F: &str = "TRAJECTORIES.xml";
    let tag = tr.tag_name().name();
    if tr.parent_element().map(|p| p.tag_name().name()) == Some("operational_trajectories") {
        return Err(fail(
            F,
            format!(
                "trajectory '{name}' is an operational-space <{tag}>: only joint-space \
                 trajectories (the platform's x, y and angle) can be imported"
            ),
        ));
    }
    let interpolation = TRAJECTORY_KINDS
        .iter()
        .find(|(t, _)| *t == tag)
        .and_then(|(_, i)| *i)
        .ok_or_else(|| {
            fail(
                F,
                format!(
                    "trajectory '{name}' is a <{tag}>: cdpr interpolates \
                     linear_spline_trajectory, cubic_spline_trajectory and \
                     quintic_spline_trajectory"
                ),
            )
        })?;
    let relative = match tr.attribute("time_definition") {
        None | Some("absolute") => false,
        Some("relative") => true,
        Some(other) => {
            return Err(fail(
                F,
                format!("trajectory '{name}': time_definition '{other}': use absolute or relative"),
            ));
        }
    };
    Ok((interpolation, relative))
}

fn read_trajectory(
    text: &str,
    id: Option<&str>,
    body: &Body,
    warnings: &mut Vec<String>,
) -> Result<Trajectory> {
    const F: &str = "TRAJECTORIES.xml";
    let doc = parse(F, text)?;
    let all = trajectory_elements(doc.root_element());
    let tr = choose_trajectory(&all, id, warnings)?;
    let name = tr.attribute("id").unwrap_or("(no id)");
    let tag = tr.tag_name().name();
    let (interpolation, relative) = trajectory_kind(tr, name)?;
    let time_step = tr
        .attribute("time_step")
        .map(|t| numbers(F, "time_step", t))
        .transpose()?
        .and_then(|v| v.first().copied())
        .unwrap_or(0.01);
    let dof = if body.plane.rigid { 3 } else { 2 };
    let map = |v: Vec<f64>| -> Vec<f64> {
        let mut p = vec![v[0], v[1]];
        if body.plane.rigid {
            p.push(body.plane.sign * v[2] + 0.0);
        }
        p
    };
    // what each interpolation reads of a point (CASPR's loaders read the same)
    let (reads_velocity, reads_acceleration) = match interpolation {
        Interpolation::Linear => (false, false),
        Interpolation::Cubic => (true, false),
        Interpolation::Quintic => (true, true),
    };
    let mut ignored = Vec::new();
    let mut points: Vec<Waypoint> = Vec::new();
    let pts = child(tr, "points").ok_or_else(|| fail(F, "the trajectory has no <points>"))?;
    for (i, p) in elements(pts, "point").enumerate() {
        let t = point_time(p, i, name, relative, points.last(), warnings)?;
        let q = child(p, "q").ok_or_else(|| fail(F, format!("point {}: has no <q>", i + 1)))?;
        let rate =
            |tag: &'static str, reads: bool, ignored: &mut Vec<&'static str>| match child(p, tag) {
                Some(n) if reads => vector(F, tag, n, dof).map(map).map(Some),
                Some(_) => {
                    if !ignored.contains(&tag) {
                        ignored.push(tag);
                    }
                    Ok(None)
                }
                None => Ok(None),
            };
        points.push(Waypoint {
            t,
            pose: map(vector(F, "q", q, dof)?),
            velocity: rate("q_dot", reads_velocity, &mut ignored)?,
            acceleration: rate("q_ddot", reads_acceleration, &mut ignored)?,
        });
    }
    if !ignored.is_empty() {
        let kind = match interpolation {
            Interpolation::Linear => "linear",
            Interpolation::Cubic => "cubic",
            Interpolation::Quintic => "quintic",
        };
        warnings.push(format!(
            "trajectory '{name}' is a <{tag}>: its points' {} are ignored, as CASPR's {kind} \
             spline ignores them",
            ignored.join(" and "),
        ));
    }
    Ok(Trajectory {
        interpolation,
        time_step,
        points,
    })
}

/// The time of point `i` (element `p`) of trajectory `name`: CASPR starts every trajectory
/// at t = 0, whatever its first point says (a warning when it says otherwise); a relative
/// time is added to the previous point's.
fn point_time(
    p: Node,
    i: usize,
    name: &str,
    relative: bool,
    previous: Option<&Waypoint>,
    warnings: &mut Vec<String>,
) -> Result<f64> {
    const F: &str = "TRAJECTORIES.xml";
    let given = p
        .attribute("time")
        .map(|t| {
            numbers(F, "point time", t)?
                .first()
                .copied()
                .ok_or_else(|| fail(F, format!("point {}: an empty time", i + 1)))
        })
        .transpose()?;
    Ok(match (i, given) {
        (0, g) => {
            if let Some(g) = g.filter(|&g| g != 0.0) {
                warnings.push(format!(
                    "trajectory '{name}': the first point's time {g} is taken as 0, as CASPR \
                     does"
                ));
            }
            0.0
        }
        (_, Some(g)) if relative => previous.map_or(0.0, |q| q.t) + g,
        (_, Some(g)) => g,
        (_, None) => return Err(fail(F, format!("point {}: has no time", i + 1))),
    })
}

/// The workspace: the joint's q_min/q_max along each axis where they span one, else the
/// anchors' extent there (a flat extent, anchors on one line, gets the other axis's), each
/// fallback said in a warning.
fn workspace_of(
    body: &Body,
    rows: &[CableRow],
    warnings: &mut Vec<String>,
) -> ([f64; 2], [f64; 2]) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for (b, ..) in rows {
        for a in 0..2 {
            lo[a] = lo[a].min(b[a]);
            hi[a] = hi[a].max(b[a]);
        }
    }
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-3);
    for a in 0..2 {
        if hi[a] - lo[a] < 1e-9 * span {
            (lo[a], hi[a]) = (lo[a] - 0.5 * span, hi[a] + 0.5 * span);
        }
    }
    let Some((x, y)) = body.range else {
        warnings.push(
            "the joint has no q_min/q_max: the workspace is the anchors' bounding box".into(),
        );
        return ([lo[0], hi[0]], [lo[1], hi[1]]);
    };
    let mut out = [x, y];
    for (a, name) in [(0, "x"), (1, "y")] {
        let [q0, q1] = out[a];
        if q1 <= q0 {
            warnings.push(format!(
                "the joint's q_min/q_max span nothing along {name} ({q0} to {q1}): the \
                 workspace takes the anchors' extent there ({} to {})",
                lo[a], hi[a]
            ));
            out[a] = [lo[a], hi[a]];
        }
    }
    (out[0], out[1])
}

/// The design of a CASPR model (see the [module docs](self)); `cable_set` and `trajectory`
/// choose among the files' sets and trajectories by id.
pub fn import(
    bodies: &str,
    cables: &str,
    trajectories: Option<&str>,
    cable_set: Option<&str>,
    trajectory: Option<&str>,
) -> Result<Imported> {
    let mut warnings = Vec::new();
    let body = read_body(bodies, &mut warnings)?;
    let rows = read_cables(cables, cable_set, &body, &mut warnings)?;
    let k = rows.len();
    let (xr, yr) = workspace_of(&body, &rows, &mut warnings);
    let bounds: Option<(Vec<f64>, Vec<f64>)> = rows
        .iter()
        .map(|r| Some((r.2?, r.3?)))
        .collect::<Option<Vec<_>>>()
        .map(|v| v.into_iter().unzip());
    if bounds.is_none() && rows.iter().any(|r| r.2.is_some() || r.3.is_some()) {
        warnings.push(
            "only some cables give force_min and force_max: no tension bounds imported".into(),
        );
    }
    if bounds.is_none() && body.mass.is_some() {
        warnings.push(
            "without force_min/force_max there is no forces section: the mass is not imported"
                .into(),
        );
    }
    let rigid = body.plane.rigid;
    let forces = bounds.map(|(min, max)| Forces {
        tension: TensionBounds {
            min: PerActuator::List(min),
            max: PerActuator::List(max),
        },
        load: Load::default(),
        tolerance: Tolerance::default(),
        mass: body.mass.map(|m| Mass {
            mass: m,
            inertia: rigid.then_some(body.inertia),
            com: rigid.then_some(body.com),
        }),
        gravity: (body.mass.is_some() && body.plane.gravity != [0.0; 2])
            .then_some(body.plane.gravity),
    });
    let design = Design {
        name: format!("CASPR: {}", body.name.chars().take(150).collect::<String>()),
        platform: if rigid {
            Platform::Rigid
        } else {
            Platform::Point
        },
        cables: rows
            .iter()
            .map(|(b, p, ..)| Cable {
                base: *b,
                platform: rigid.then_some(*p),
                layer: 0,
            })
            .collect(),
        transmission: (0..k)
            .map(|i| (0..k).map(|j| u8::from(i == j)).collect())
            .collect(),
        axial_stiffness: AxialStiffness::Uniform(1.0),
        workspace: Workspace {
            x: xr,
            y: yr,
            phi: body.phi,
            nx: 101,
            ny: 101,
            phi_range: None,
            nphi: None,
        },
        characteristic_length: None,
        forces,
        trajectory: trajectories
            .map(|t| read_trajectory(t, trajectory, &body, &mut warnings))
            .transpose()?,
        synthesis: None,
    };
    design.validate()?;
    Ok(Imported { design, warnings })
}
