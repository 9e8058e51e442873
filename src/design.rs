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
        }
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
        match &self.axial_stiffness {
            AxialStiffness::Uniform(v) => check_stiffness("axial_stiffness".into(), *v)?,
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
            }
        }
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
                    "{} x {} = {} poses is more than the cap of {MAX_GRID_POSES}: lower nx or ny",
                    w.nx,
                    w.ny,
                    w.nx * w.ny
                ),
            ));
        }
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
}

/// A JSON parser's message with what to do about it appended.
pub(crate) fn with_remedy(m: &str) -> String {
    let remedy = if m.contains("untagged enum AxialStiffness") {
        return "axial_stiffness: give one E S in newtons for every actuator, or a list with \
                one per actuator"
            .to_string();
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
