//! `cdpr pose DESIGN.json X Y [PHI]`: every matrix and index at one pose, and with a `forces`
//! section the force analysis there ([`crate::statics::pose_forces`]); and for every design the
//! cables that interfere or cross the platform ([`crate::interference`]).

use super::args::PoseArgs;
use super::{Io, Outcome, read_design, usage, write_json};
use crate::design::Platform;
use crate::forces::ForceSpec;
use crate::interference::{Interference, Report};
use crate::robot::Robot;
use crate::statics::{PoseForces, pose_forces};
use nalgebra::DMatrix;
use serde::Serialize;

#[derive(Serialize)]
struct PoseIn {
    x: f64,
    y: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    phi: Option<f64>,
}

#[derive(Serialize)]
struct PoseOut<'a> {
    name: &'a str,
    platform: Platform,
    pose: PoseIn,
    lengths: Vec<f64>,
    unit_vectors: Vec<[f64; 2]>,
    total_lengths: Vec<f64>,
    wrench_matrix: Vec<Vec<f64>>,
    jacobian: Vec<Vec<f64>>,
    stiffness_matrix: Vec<Vec<f64>>,
    dexterity: Option<f64>,
    stiffness_index: Option<f64>,
    stiffness_magnitude: Option<f64>,
    wrench_closure: bool,
    /// With a `forces` section: `wrench_feasible`, `capacity_margin`, `tensions`,
    /// `tension_margin`.
    #[serde(flatten)]
    forces: Option<PoseForces>,
    /// The interfering pairs [i, j], cable numbers from 1, i < j.
    interference: Vec<[usize; 2]>,
    /// The cables (from 1) that cross the platform's outline (none on a point platform).
    platform_crossing: Vec<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    characteristic_length: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    note: Option<&'static str>,
}

/// The rows of a matrix.
fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// `cdpr pose`.
pub fn run(args: &PoseArgs, io: &mut Io<'_>) -> Outcome {
    let (x, y, phi) = (args.x, args.y, args.phi);
    let design = read_design(&args.design, io.stdin)?;
    let phi = match (design.platform, phi) {
        (Platform::Point, Some(_)) => {
            return Err(usage(
                "PHI: a point platform has no orientation: leave PHI out, or set platform to \
                 \"rigid\"",
            ));
        }
        (Platform::Point, None) => None,
        (Platform::Rigid, phi) => Some(phi.unwrap_or(design.workspace.phi)),
    };
    let robot = Robot::new(&design)?;
    let a = robot.analyse(x, y, phi.unwrap_or(0.0))?;
    let forces =
        ForceSpec::new(&design)?.map(|spec| pose_forces(&robot, &spec, &a, phi.unwrap_or(0.0)));
    let mut contacts = Report::new();
    Interference::new(&design)?.at(x, y, phi.unwrap_or(0.0), &mut contacts);
    let rigid = design.platform == Platform::Rigid;
    let out = PoseOut {
        name: &design.name,
        platform: design.platform,
        pose: PoseIn { x, y, phi },
        lengths: a.lengths,
        unit_vectors: a.unit_vectors,
        total_lengths: a.total_lengths,
        wrench_matrix: rows(&a.wrench_matrix),
        jacobian: rows(&a.jacobian),
        stiffness_matrix: rows(&a.stiffness_matrix),
        dexterity: a.indices.dexterity,
        stiffness_index: a.indices.stiffness_index,
        stiffness_magnitude: a.indices.stiffness_magnitude,
        wrench_closure: a.indices.wrench_closure,
        forces,
        interference: contacts.pairs().collect(),
        platform_crossing: contacts.platform_crossing().collect(),
        characteristic_length: a.characteristic_length,
        note: rigid.then_some(super::eval::RIGID_NOTE),
    };
    write_json(io.stdout, &out, false)
}
