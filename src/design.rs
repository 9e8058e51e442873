//! The design file: the one interchange format of the project (files, the page, share links,
//! the command line). [`Design::from_json`] parses it, rejecting unknown fields, and
//! [`Design::validate`] checks it against the limits in [`limits`].

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Caps that keep a hostile or mistaken design from freezing the tab or the machine.
pub mod limits {
    /// Most cables a design may have.
    pub const MAX_CABLES: usize = 64;
    /// Most actuators a design may have.
    pub const MAX_ACTUATORS: usize = 32;
    /// Most grid cells along one axis.
    pub const MAX_GRID_SIDE: usize = 2048;
    /// Most grid poses (nx * ny).
    pub const MAX_GRID_POSES: usize = 1 << 22;
    /// Largest absolute coordinate, in metres (a frame a thousand kilometres wide is a typo).
    pub const MAX_COORDINATE: f64 = 1.0e6;
    /// Longest design name, in characters.
    pub const MAX_NAME: usize = 200;
    /// Highest cable layer (cables on different layers run in parallel planes).
    pub const MAX_LAYER: u32 = 64;
    /// Largest tension bound, load force or tolerance, in newtons (and largest moment, in N m).
    pub const MAX_FORCE: f64 = 1.0e9;
    /// Largest |phi| of an orientation range, in radians (two full turns).
    pub const MAX_PHI_RANGE: f64 = 2.0 * std::f64::consts::PI;
    /// Largest platform mass, kg, and moment of inertia, kg m^2.
    pub const MAX_MASS: f64 = 1.0e6;
    /// Largest gravity component, m/s^2 (a hundred times the Earth's).
    pub const MAX_GRAVITY: f64 = 1.0e3;
}
use limits::*;

/// Whether the platform is a point (2 DOF: x, y) or a rigid body (3 DOF: x, y, phi).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Platform {
    /// A point platform: n = 2, pose (x, y).
    Point,
    /// A rigid platform: n = 3, pose (x, y, phi), with the moment row of eq. 4.
    Rigid,
}

impl Platform {
    /// Degrees of freedom n.
    pub fn dof(self) -> usize {
        match self {
            Platform::Point => 2,
            Platform::Rigid => 3,
        }
    }
}

/// One cable: from base anchor a_j (frame) to platform point b_j (platform frame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cable {
    /// a_j, metres, in the fixed frame.
    pub base: [f64; 2],
    /// b_j, metres, in the platform frame; omitted (zero) for a point platform.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub platform: Option<[f64; 2]>,
    /// The plane the cable runs in (0 to [`MAX_LAYER`]): cables on different layers never
    /// interfere with each other. Default 0, omitted when 0.
    #[serde(default, skip_serializing_if = "is_zero_u32")]
    pub layer: u32,
}

fn is_zero_u32(v: &u32) -> bool {
    *v == 0
}

impl Cable {
    /// b_j, zero when omitted.
    pub fn platform_point(&self) -> [f64; 2] {
        self.platform.unwrap_or([0.0, 0.0])
    }
}

/// E_i S_i: one number for every actuator, or one per actuator (N).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum AxialStiffness {
    /// The same E S for every actuator.
    Uniform(f64),
    /// E_i S_i, one per actuator (row of C).
    PerActuator(Vec<f64>),
}

impl Default for AxialStiffness {
    fn default() -> Self {
        AxialStiffness::Uniform(1.0)
    }
}

impl AxialStiffness {
    /// E_i S_i for actuator i (0-based), given m actuators.
    pub fn values(&self, m: usize) -> Vec<f64> {
        match self {
            AxialStiffness::Uniform(v) => vec![*v; m],
            AxialStiffness::PerActuator(v) => v.clone(),
        }
    }
}

/// The rectangle over which maps are taken, and its grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Workspace {
    /// [x_min, x_max], metres.
    pub x: [f64; 2],
    /// [y_min, y_max], metres.
    pub y: [f64; 2],
    /// Constant orientation of a rigid platform over the maps, radians.
    #[serde(default)]
    pub phi: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// [lo, hi], radians: the range of orientations of a rigid platform for the orientation
    /// workspaces, sampled at `nphi` angles, ends included. Rigid platforms only, with `nphi`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phi_range: Option<[f64; 2]>,
    /// Number of sampled orientations in `phi_range` (at least 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nphi: Option<usize>,
}

impl Workspace {
    /// The sampled orientations phi_s = lo + (hi - lo) s / (nphi - 1), s = 0..nphi-1, when the
    /// workspace has an orientation range. The last is `hi` itself (the formula's rounding can
    /// miss it by an ulp, e.g. for [-1.7e-4, -1.2e-5]), so both ends are sampled exactly.
    pub fn phi_samples(&self) -> Option<Vec<f64>> {
        let ([lo, hi], n) = (self.phi_range?, self.nphi?);
        let last = n.saturating_sub(1).max(1);
        let at = |s: usize| {
            if s == last {
                hi
            } else {
                lo + (hi - lo) * s as f64 / last as f64
            }
        };
        Some((0..n).map(at).collect())
    }
}

/// A value per actuator: one number for every actuator, or a list with one per actuator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PerActuator {
    /// The same value for every actuator.
    Uniform(f64),
    /// One value per actuator (row of C).
    List(Vec<f64>),
}

impl PerActuator {
    /// The value for every actuator, given m actuators (a list is returned as it is).
    pub fn values(&self, m: usize) -> Vec<f64> {
        match self {
            PerActuator::Uniform(v) => vec![*v; m],
            PerActuator::List(v) => v.clone(),
        }
    }
}

/// Bounds on each actuator's tension tau_i, N: every cable of actuator i carries tau_i.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TensionBounds {
    /// tau_min, N (>= 0).
    pub min: PerActuator,
    /// tau_max, N (> tau_min).
    pub max: PerActuator,
}

/// The external wrench acting on the platform.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Load {
    /// [fx, fy], N, in the fixed frame.
    #[serde(default)]
    pub force: [f64; 2],
    /// Where the force acts, metres in the platform frame (rigid platforms only; default the
    /// reference point): it adds the moment (R(phi) at) x force.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<[f64; 2]>,
    /// An extra pure moment, N m (rigid platforms only; default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moment: Option<f64>,
}

impl Load {
    fn is_default(&self) -> bool {
        *self == Load::default()
    }
}

/// Half-widths of the box of extra external wrenches around the load that the robot must
/// also hold (disturbances, accelerations).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// [dx, dy], N (>= 0).
    #[serde(default)]
    pub force: [f64; 2],
    /// d_moment, N m (>= 0; rigid platforms only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moment: Option<f64>,
}

impl Tolerance {
    fn is_default(&self) -> bool {
        *self == Tolerance::default()
    }
}

/// The platform's mass (issue 16): what gravity and the accelerations of a path act on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mass {
    /// m, kg (> 0).
    pub mass: f64,
    /// I, kg m^2, about the centre of mass and the plane's normal (rigid platforms only,
    /// >= 0; default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<f64>,
    /// The centre of mass, m, in the platform frame (rigid platforms only; default the
    /// reference point).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub com: Option<[f64; 2]>,
}

/// The optional `forces` section: tension bounds, the load and its tolerance box.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Forces {
    /// Bounds on the actuator tensions.
    pub tension: TensionBounds,
    /// The external wrench; default none.
    #[serde(default, skip_serializing_if = "Load::is_default")]
    pub load: Load,
    /// The tolerance box around the load; default zero (the load alone).
    #[serde(default, skip_serializing_if = "Tolerance::is_default")]
    pub tolerance: Tolerance,
    /// The platform's mass, inertia and centre of mass (issue 16); none: a massless platform
    /// (the load alone, today's numbers).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<Mass>,
    /// g, m/s^2, in the fixed frame (default [0, 0]: a horizontal plane); it acts on `mass`
    /// at its centre of mass, so that `load` is any *other* external wrench.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<[f64; 2]>,
}

/// A planar CDPR design, exactly as the design file spells it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Free text shown as the design's title.
    #[serde(default)]
    pub name: String,
    /// `"point"` or `"rigid"`.
    pub platform: Platform,
    /// Cables j = 1..k.
    pub cables: Vec<Cable>,
    /// C, m x k, c_ij = 1 when cable j is driven by actuator i (eq. 5).
    pub transmission: Vec<Vec<u8>>,
    /// E_i S_i (eq. 14), N.
    #[serde(default)]
    pub axial_stiffness: AxialStiffness,
    /// The grid of poses for the maps.
    pub workspace: Workspace,
    /// L, metres: turns the rotation coordinate of a rigid platform into a length so that the
    /// condition numbers do not depend on units. Default: the largest |b_j|.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub characteristic_length: Option<f64>,
    /// Tension bounds and load for the force analysis; none: no force analysis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub forces: Option<Forces>,
    /// A path of the platform over time (issue 16, [`crate::motion`]); none: no motion.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<crate::motion::Trajectory>,
    /// The requirement a design is synthesised for (issue 17, [`crate::synthesis`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub synthesis: Option<crate::synthesis::Synthesis>,
}

fn check_coordinate(field: String, v: f64) -> Result<()> {
    if !v.is_finite() {
        return Err(Error::field(
            field,
            "is not a number: type a coordinate in metres",
        ));
    }
    if v.abs() > MAX_COORDINATE {
        return Err(Error::field(
            field,
            format!("{v} m is beyond the limit of {MAX_COORDINATE} m: type a coordinate in metres"),
        ));
    }
    Ok(())
}

impl Design {
    /// Parses a design file; unknown fields and wrong types are errors naming the field.
    pub fn from_json(text: &str) -> Result<Design> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let design: Design = serde_path_to_error::deserialize(&mut *de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner().to_string();
            if path == "." || path.is_empty() {
                Error::parse(with_remedy(&format!("design file: {inner}")))
            } else {
                Error::parse_at(&path, with_remedy(&format!("{path}: {inner}")))
            }
        })?;
        // text after the design's closing brace is a mistake too
        de.end()
            .map_err(|e| Error::parse(with_remedy(&format!("design file: {e}"))))?;
        design.validate()?;
        Ok(design)
    }

    /// The design as pretty JSON (a design file).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Number of cables k.
    pub fn cable_count(&self) -> usize {
        self.cables.len()
    }

    /// Number of actuators m (rows of C).
    pub fn actuator_count(&self) -> usize {
        self.transmission.len()
    }

    /// Checks every field; the first problem found is returned with its field and a remedy.
    pub fn validate(&self) -> Result<()> {
        if self.name.chars().count() > MAX_NAME {
            return Err(Error::field(
                "name",
                format!("is longer than {MAX_NAME} characters: shorten it"),
            ));
        }
        self.validate_cables()?;
        self.validate_transmission()?;
        self.validate_stiffness()?;
        self.validate_workspace()?;
        self.validate_orientation_range()?;
        if let Some(l) = self.characteristic_length
            && (!l.is_finite() || l <= 0.0 || l > MAX_COORDINATE)
        {
            return Err(Error::field(
                "characteristic_length",
                "must be a positive length in metres",
            ));
        }
        if self.platform == Platform::Rigid
            && self.characteristic_length.is_none()
            && self.cables.iter().all(|c| c.platform_point() == [0.0, 0.0])
        {
            return Err(Error::field(
                "cables",
                "a rigid platform needs at least one non-zero platform point: give the b_j, \
                 or set platform to \"point\"",
            ));
        }
        if let Some(f) = &self.forces {
            self.validate_forces(f)?;
            self.validate_mass(f)?;
        }
        if let Some(t) = &self.trajectory {
            crate::motion::validate(t, self.platform)?;
        }
        if let Some(s) = &self.synthesis {
            crate::synthesis::validate(self, s)?;
        }
        Ok(())
    }

    /// `forces.mass` and `forces.gravity` (issue 16): a positive finite mass, inertia and
    /// centre of mass on rigid platforms only, gravity finite and only with a mass.
    fn validate_mass(&self, f: &Forces) -> Result<()> {
        if let Some(g) = f.gravity {
            for (a, v) in g.iter().enumerate() {
                if !v.is_finite() || v.abs() > MAX_GRAVITY {
                    return Err(Error::field(
                        format!("forces.gravity[{a}]"),
                        format!("is not a usable acceleration: give m/s^2 within {MAX_GRAVITY}"),
                    ));
                }
            }
            if f.mass.is_none() {
                return Err(Error::field(
                    "forces.gravity",
                    "acts on forces.mass, which is missing: give the platform's mass (kg), \
                     or remove gravity (a weight without a mass goes in forces.load.force)",
                ));
            }
        }
        let Some(mass) = &f.mass else {
            return Ok(());
        };
        if !mass.mass.is_finite() || mass.mass <= 0.0 || mass.mass > MAX_MASS {
            return Err(Error::field(
                "forces.mass.mass",
                format!(
                    "is {}: give the platform's mass in kg, above 0 and at most {MAX_MASS:e}",
                    mass.mass
                ),
            ));
        }
        let point = self.platform == Platform::Point;
        let rigid_only = |field: &str| {
            Error::field(
                field,
                "a point platform does not turn: remove it, or set platform to \"rigid\"",
            )
        };
        if let Some(i) = mass.inertia {
            if point {
                return Err(rigid_only("forces.mass.inertia"));
            }
            if !i.is_finite() || !(0.0..=MAX_MASS).contains(&i) {
                return Err(Error::field(
                    "forces.mass.inertia",
                    format!("is {i}: give kg m^2, 0 or more and at most {MAX_MASS:e}"),
                ));
            }
        }
        if let Some(com) = mass.com {
            if point {
                return Err(rigid_only("forces.mass.com"));
            }
            for (a, v) in com.iter().enumerate() {
                check_coordinate(format!("forces.mass.com[{a}]"), *v)?;
            }
        }
        Ok(())
    }

    fn validate_cables(&self) -> Result<()> {
        let k = self.cables.len();
        if k == 0 {
            return Err(Error::field("cables", "is empty: add at least one cable"));
        }
        if k > MAX_CABLES {
            return Err(Error::field(
                "cables",
                format!("has {k} cables, more than the cap of {MAX_CABLES}: remove some"),
            ));
        }
        for (j, c) in self.cables.iter().enumerate() {
            for (a, v) in c.base.iter().enumerate() {
                check_coordinate(format!("cables[{j}].base[{a}]"), *v)?;
            }
            if let Some(b) = c.platform {
                for (a, v) in b.iter().enumerate() {
                    check_coordinate(format!("cables[{j}].platform[{a}]"), *v)?;
                }
                if self.platform == Platform::Point && (b[0] != 0.0 || b[1] != 0.0) {
                    return Err(Error::field(
                        format!("cables[{j}].platform"),
                        format!(
                            "cable {} has a platform point but the platform is a point: \
                             remove it or set platform to \"rigid\"",
                            j + 1
                        ),
                    ));
                }
            }
            if c.layer > MAX_LAYER {
                return Err(Error::field(
                    format!("cables[{j}].layer"),
                    format!(
                        "is {}: give a layer between 0 and {MAX_LAYER} (cables on different \
                         layers run in parallel planes)",
                        c.layer
                    ),
                ));
            }
        }
        Ok(())
    }

    fn validate_transmission(&self) -> Result<()> {
        let k = self.cables.len();
        let m = self.transmission.len();
        if m == 0 {
            return Err(Error::field(
                "transmission",
                "has no rows: add one row (actuator) per motor",
            ));
        }
        if m > MAX_ACTUATORS {
            return Err(Error::field(
                "transmission",
                format!("has {m} actuators, more than the cap of {MAX_ACTUATORS}: remove some"),
            ));
        }
        for (i, row) in self.transmission.iter().enumerate() {
            if row.len() != k {
                return Err(Error::field(
                    format!("transmission[{i}]"),
                    format!(
                        "has {} entries but there are {k} cables: give one 0/1 entry per cable",
                        row.len()
                    ),
                ));
            }
            if let Some(j) = row.iter().position(|&c| c > 1) {
                return Err(Error::field(
                    format!("transmission[{i}][{j}]"),
                    format!("is {}: entries of C are 0 or 1", row[j]),
                ));
            }
            if row.iter().all(|&c| c == 0) {
                return Err(Error::field(
                    format!("transmission[{i}]"),
                    format!(
                        "actuator {} drives no cable: set at least one entry of its row to 1, \
                         or remove the actuator",
                        i + 1
                    ),
                )
                .with_actuator(i));
            }
        }
        for j in 0..k {
            if self.transmission.iter().all(|row| row[j] == 0) {
                return Err(Error::field(
                    "transmission",
                    format!(
                        "cable {} is driven by no actuator: set a 1 in column {} of C, \
                         or remove the cable",
                        j + 1,
                        j + 1
                    ),
                )
                .with_cable(j));
            }
        }
        Ok(())
    }

    fn validate_stiffness(&self) -> Result<()> {
        let m = self.transmission.len();
        match &self.axial_stiffness {
            AxialStiffness::Uniform(v) => check_stiffness("axial_stiffness".into(), *v),
            AxialStiffness::PerActuator(vs) => {
                if vs.len() != m {
                    return Err(Error::field(
                        "axial_stiffness",
                        format!(
                            "has {} values but there are {m} actuators: give one E S per \
                             actuator, or a single number for all",
                            vs.len()
                        ),
                    ));
                }
                for (i, v) in vs.iter().enumerate() {
                    check_stiffness(format!("axial_stiffness[{i}]"), *v)?;
                }
                Ok(())
            }
        }
    }

    fn validate_workspace(&self) -> Result<()> {
        let w = &self.workspace;
        for (name, r) in [("x", w.x), ("y", w.y)] {
            for (a, v) in r.iter().enumerate() {
                check_coordinate(format!("workspace.{name}[{a}]"), *v)?;
            }
            if r[0] >= r[1] {
                return Err(Error::field(
                    format!("workspace.{name}"),
                    format!(
                        "[{}, {}] is empty: the first bound must be smaller than the second",
                        r[0], r[1]
                    ),
                ));
            }
        }
        if !w.phi.is_finite() || w.phi.abs() > 1.0e3 {
            return Err(Error::field(
                "workspace.phi",
                "is not a usable angle: give the orientation in radians",
            ));
        }
        for (name, n) in [("nx", w.nx), ("ny", w.ny)] {
            if n == 0 || n > MAX_GRID_SIDE {
                return Err(Error::field(
                    format!("workspace.{name}"),
                    format!("is {n}: give between 1 and {MAX_GRID_SIDE} cells"),
                ));
            }
        }
        if w.nx * w.ny > MAX_GRID_POSES {
            return Err(Error::field(
                "workspace",
                format!(
                    "{} x {} = {} poses is more than the cap of {MAX_GRID_POSES}: use fewer cells",
                    w.nx,
                    w.ny,
                    w.nx * w.ny
                ),
            ));
        }
        Ok(())
    }

    /// `phi_range` and `nphi` (issue 10): rigid only, both or neither, a non-empty range of
    /// usable angles, at least two samples, and the poses times the samples within the cap.
    fn validate_orientation_range(&self) -> Result<()> {
        let w = &self.workspace;
        let (range, n) = match (w.phi_range, w.nphi) {
            (None, None) => return Ok(()),
            (Some(_), None) => {
                return Err(Error::field(
                    "workspace.nphi",
                    "is missing: give the number of orientations to sample in phi_range \
                     (at least 2), or remove phi_range",
                ));
            }
            (None, Some(_)) => {
                return Err(Error::field(
                    "workspace.phi_range",
                    "is missing: give [lo, hi] in radians for nphi to sample, or remove nphi",
                ));
            }
            (Some(r), Some(n)) => (r, n),
        };
        if self.platform == Platform::Point {
            return Err(Error::field(
                "workspace.phi_range",
                "a point platform has no orientation: remove phi_range and nphi, or set \
                 platform to \"rigid\"",
            ));
        }
        for (a, v) in range.iter().enumerate() {
            if !v.is_finite() || v.abs() > MAX_PHI_RANGE {
                return Err(Error::field(
                    format!("workspace.phi_range[{a}]"),
                    "is not a usable angle: give radians between -2 pi and 2 pi",
                ));
            }
        }
        if range[0] >= range[1] {
            return Err(Error::field(
                "workspace.phi_range",
                format!(
                    "[{}, {}] is empty: the first bound must be smaller than the second",
                    range[0], range[1]
                ),
            ));
        }
        let poses = w.nx * w.ny;
        if poses.saturating_mul(2) > MAX_GRID_POSES {
            return Err(Error::field(
                "workspace",
                format!(
                    "{} x {} poses leave no room for 2 orientations within the cap of \
                     {MAX_GRID_POSES} poses: use fewer cells",
                    w.nx, w.ny
                ),
            ));
        }
        if n < 2 || poses.saturating_mul(n) > MAX_GRID_POSES {
            return Err(Error::field(
                "workspace.nphi",
                format!(
                    "is {n}: give at least 2 orientations, and at most {} for a {} x {} grid \
                     (poses times orientations within the cap of {MAX_GRID_POSES})",
                    MAX_GRID_POSES / poses,
                    w.nx,
                    w.ny
                ),
            ));
        }
        Ok(())
    }

    /// The `forces` section (issue 9): bounds 0 <= min < max per actuator, one value or one
    /// per actuator; finite load and tolerance within [`MAX_FORCE`]; no `at` or `moment` on a
    /// point platform; tolerances not negative.
    fn validate_forces(&self, f: &Forces) -> Result<()> {
        let m = self.transmission.len();
        let min = check_bounds("forces.tension.min", &f.tension.min, m)?;
        let max = check_bounds("forces.tension.max", &f.tension.max, m)?;
        for i in 0..m {
            if min[i] >= max[i] {
                let field = match (&f.tension.min, &f.tension.max) {
                    (_, PerActuator::List(_)) => format!("forces.tension.max[{i}]"),
                    (PerActuator::List(_), _) => format!("forces.tension.min[{i}]"),
                    _ => "forces.tension.max".to_string(),
                };
                return Err(Error::field(
                    field,
                    format!(
                        "actuator {}: max {} N is not above min {} N: make max larger than min",
                        i + 1,
                        max[i],
                        min[i]
                    ),
                ));
            }
        }
        for (a, v) in f.load.force.iter().enumerate() {
            check_force(format!("forces.load.force[{a}]"), *v, false)?;
        }
        for (a, v) in f.tolerance.force.iter().enumerate() {
            check_force(format!("forces.tolerance.force[{a}]"), *v, true)?;
        }
        let point = self.platform == Platform::Point;
        let rigid_only = |field: &str| {
            Error::field(
                field,
                "a point platform takes no moment: remove it, or set platform to \"rigid\"",
            )
        };
        if let Some(at) = f.load.at {
            if point {
                return Err(rigid_only("forces.load.at"));
            }
            for (a, v) in at.iter().enumerate() {
                check_coordinate(format!("forces.load.at[{a}]"), *v)?;
            }
        }
        if let Some(v) = f.load.moment {
            if point {
                return Err(rigid_only("forces.load.moment"));
            }
            check_force("forces.load.moment".into(), v, false)?;
        }
        if let Some(v) = f.tolerance.moment {
            if point {
                return Err(rigid_only("forces.tolerance.moment"));
            }
            check_force("forces.tolerance.moment".into(), v, true)?;
        }
        Ok(())
    }

    /// L used to scale the rotation coordinate: the field, else the largest |b_j|, else 1 m.
    pub fn characteristic_length(&self) -> f64 {
        if let Some(l) = self.characteristic_length {
            return l;
        }
        let r = self
            .cables
            .iter()
            .map(|c| {
                let b = c.platform_point();
                b[0].hypot(b[1])
            })
            .fold(0.0, f64::max);
        if r > 0.0 { r } else { 1.0 }
    }

    /// The largest absolute coordinate of the anchors, platform points and workspace bounds
    /// (at least 1e-300): the scale of the relative tolerances for a zero-length cable and
    /// for cables touching.
    pub fn extent(&self) -> f64 {
        self.cables
            .iter()
            .flat_map(|c| c.base.into_iter().chain(c.platform_point()))
            .chain(self.workspace.x)
            .chain(self.workspace.y)
            .fold(0.0f64, |a, v| a.max(v.abs()))
            .max(1e-300)
    }
}

/// A JSON parser's message with what to do about it appended.
pub(crate) fn with_remedy(m: &str) -> String {
    let remedy = if m.contains("untagged enum AxialStiffness") {
        return "axial_stiffness: give one E S in newtons for every actuator, or a list with \
                one per actuator"
            .to_string();
    } else if m.contains("untagged enum PerActuator") {
        let path = m.split(": ").next().unwrap_or("forces.tension");
        return format!(
            "{path}: give one tension in newtons for every actuator, or a list with one per \
             actuator"
        );
    } else if m.contains("unknown field") {
        "remove it or correct its spelling"
    } else if m.contains("missing field") {
        "add it"
    } else if m.contains("number out of range") {
        "write a finite number"
    } else if m.contains("expected value") || m.contains("expected ident") {
        "write a number, string, list or object there (JSON has no NaN or Infinity)"
    } else if m.contains("EOF while parsing") {
        "the design file is cut short or empty"
    } else if m.contains("trailing") {
        "remove what follows the design's closing brace"
    } else if m.contains("invalid value: integer") {
        "write a whole number of the allowed range (0 or more)"
    } else if m.contains("invalid type") {
        "change the value to the expected type"
    } else {
        return m.to_string();
    };
    format!("{m}: {remedy}")
}

fn check_stiffness(field: String, v: f64) -> Result<()> {
    if !v.is_finite() || v <= 0.0 || v > 1.0e15 {
        return Err(Error::field(
            field,
            "must be a positive axial stiffness E S in newtons",
        ));
    }
    Ok(())
}

/// A tension bound: one value for all actuators or one per actuator, each in [0, MAX_FORCE].
fn check_bounds(field: &str, b: &PerActuator, m: usize) -> Result<Vec<f64>> {
    if let PerActuator::List(vs) = b {
        if vs.len() != m {
            return Err(Error::field(
                field,
                format!(
                    "has {} values but there are {m} actuators: give one tension per actuator, \
                     or a single number for all",
                    vs.len()
                ),
            ));
        }
        for (i, v) in vs.iter().enumerate() {
            check_force(format!("{field}[{i}]"), *v, true)?;
        }
    } else if let PerActuator::Uniform(v) = b {
        check_force(field.to_string(), *v, true)?;
    }
    Ok(b.values(m))
}

/// A force (N) or moment (N m): finite, |v| <= MAX_FORCE, and not negative when
/// `non_negative` (a tolerance or a tension bound).
fn check_force(field: String, v: f64, non_negative: bool) -> Result<()> {
    if !v.is_finite() || v.abs() > MAX_FORCE {
        return Err(Error::field(
            field,
            format!("is not a usable force: give newtons (or N m) within {MAX_FORCE:e} in size"),
        ));
    }
    if non_negative && v < 0.0 {
        return Err(Error::field(
            field,
            format!("is {v}: it cannot be negative: give 0 or more"),
        ));
    }
    Ok(())
}
