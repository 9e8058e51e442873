//! Forces at one pose: wrench feasibility, the capacity margin and the tension distribution
//! of [`crate::forces`], taken on the wrench matrix of a [`PoseAnalysis`] (what `cdpr pose`
//! prints and the page shows at the platform's pose).
//!
//! The columns of A come from [`PoseAnalysis::wrench_matrix`], whose moment row is in N m per
//! N; for a rigid platform it is divided by the characteristic length L here, as the force
//! analysis (and the indices) work in, so that the capacity margin and the tensions' equation
//! are in newtons. The tensions themselves are in newtons whatever the platform.

use crate::forces::{self, ForceSpec};
use crate::robot::{PoseAnalysis, Robot};
use serde::Serialize;

/// The force analysis at one pose.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoseForces {
    /// Rank A = n and the whole required box (the load and its tolerance) lies in the available
    /// wrench set W.
    pub wrench_feasible: bool,
    /// The capacity margin, N: the smallest distance between a facet of W and the required box
    /// (negative when the box sticks out); `None` when rank A < n.
    pub capacity_margin: Option<f64>,
    /// The tensions tau (N, one per actuator) of minimum 2-norm that hold the load within the
    /// bounds; `None` when no tensions in the bounds hold it.
    pub tensions: Option<Vec<f64>>,
    /// min_i min(tau_i - tau_min_i, tau_max_i - tau_i), N, of those tensions; `None` without
    /// them.
    pub tension_margin: Option<f64>,
}

/// The force analysis of `robot` at the pose of `analysis` (orientation `phi`, ignored for a
/// point platform), with the bounds and load of `spec` (the design's `forces` section, see
/// [`ForceSpec::new`]).
pub fn pose_forces(
    robot: &Robot,
    spec: &ForceSpec,
    analysis: &PoseAnalysis,
    phi: f64,
) -> PoseForces {
    pose_forces_for(robot, spec, analysis, &spec.required(phi))
}

/// [`pose_forces`] with another required box than the platform's at rest: `required`, e.g.
/// the one a sample of a path needs with its inertia ([`ForceSpec::required_moving`]).
pub fn pose_forces_for(
    robot: &Robot,
    spec: &ForceSpec,
    analysis: &PoseAnalysis,
    required: &crate::forces::Required,
) -> PoseForces {
    let a = &analysis.wrench_matrix;
    let m = a.ncols();
    let (capacity_margin, tensions) = if a.nrows() == 2 {
        let cols: Vec<[f64; 2]> = (0..m).map(|i| [a[(0, i)], a[(1, i)]]).collect();
        (
            forces::capacity_margin_2d(
                &cols,
                &spec.tmin,
                &spec.tmax,
                required.centre2(),
                required.half2(),
            ),
            forces::tensions(&cols, &spec.tmin, &spec.tmax, required.centre2()),
        )
    } else {
        let inv_l = 1.0 / robot.characteristic_length();
        let cols: Vec<[f64; 3]> = (0..m)
            .map(|i| [a[(0, i)], a[(1, i)], a[(2, i)] * inv_l])
            .collect();
        (
            forces::capacity_margin_3d(
                &cols,
                &spec.tmin,
                &spec.tmax,
                required.centre,
                required.half,
            ),
            forces::tensions(&cols, &spec.tmin, &spec.tmax, required.centre),
        )
    };
    let tension_margin = tensions
        .as_deref()
        .map(|t| forces::tension_margin(t, &spec.tmin, &spec.tmax));
    PoseForces {
        wrench_feasible: forces::wrench_feasible(capacity_margin),
        capacity_margin,
        tensions,
        tension_margin,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;

    /// The square of side 1 with a point platform at its centre, one cable per actuator,
    /// bounds [5, 50] N and a weight of 49.05 N with a tolerance of 2 N each way. The unit
    /// vectors are the diagonals (+-1, +-1)/sqrt(2), so W is the square of half-width
    /// 2 x 22.5 = 45 N along each diagonal around A mid = 0, and the margin is
    /// 45 - (49.05 + 2 + 2) / sqrt(2). By the mirror symmetry x -> -x the tensions of the lower
    /// cables are equal (a), and of the upper (b), with (2b - 2a) / sqrt(2) = 49.05; the 2-norm
    /// then falls with a down to its bound: a = 5, b = 5 + 49.05 / sqrt(2).
    #[test]
    fn centre_of_the_square_by_hand() {
        let d = Design::from_json(
            r#"{"platform": "point",
                "cables": [{"base": [0, 0]}, {"base": [1, 0]}, {"base": [1, 1]}, {"base": [0, 1]}],
                "transmission": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                "workspace": {"x": [0.1, 0.9], "y": [0.1, 0.9], "nx": 3, "ny": 3},
                "forces": {"tension": {"min": 5, "max": 50}, "load": {"force": [0, -49.05]},
                           "tolerance": {"force": [2, 2]}}}"#,
        )
        .unwrap();
        let robot = Robot::new(&d).unwrap();
        let spec = ForceSpec::new(&d).unwrap().unwrap();
        let p = pose_forces(&robot, &spec, &robot.analyse(0.5, 0.5, 0.0).unwrap(), 0.0);
        let r2 = std::f64::consts::SQRT_2;
        let margin = 45.0 - 53.05 / r2;
        // a handful of roundings of numbers of size 50
        assert!((p.capacity_margin.unwrap() - margin).abs() < 1e-12, "{p:?}");
        assert!(p.wrench_feasible);
        let b = 5.0 + 49.05 / r2;
        let t = p.tensions.unwrap();
        for (got, want) in t.iter().zip([5.0, 5.0, b, b]) {
            assert!((got - want).abs() < 1e-12, "{t:?}");
        }
        assert_eq!(p.tension_margin, Some(0.0));
    }
}
