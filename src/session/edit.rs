//! The edit state of a [`super::Session`]: every input's raw text, so that nothing typed is thrown away, and the
//! conversion to a [`Design`] that reports every problem with the design-file field it concerns.
//!
//! Field paths are the design file's (`cables[2].base[0]`, `transmission[1][3]`,
//! `axial_stiffness[0]`, `workspace.nx`, ...), the same strings the core's errors name, so the
//! page marks the input whose `data-field` matches an error.

use super::forces::ForcesEdit;
use crate::design::{AxialStiffness, Cable, Design, Platform, Workspace, limits};
use crate::error::Error;
use serde::{Deserialize, Serialize};

/// One cable row of the anchors table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CableEdit {
    /// Base anchor x, y as typed.
    pub base: [String; 2],
    /// Platform point x, y as typed (used when the platform is rigid).
    pub platform: [String; 2],
    /// The cable's layer (a whole number; cables on different layers never interfere).
    #[serde(default = "zero")]
    pub layer: String,
}

fn zero() -> String {
    "0".into()
}

/// The workspace inputs as typed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorkspaceEdit {
    /// x_min, x_max.
    pub x: [String; 2],
    /// y_min, y_max.
    pub y: [String; 2],
    /// Cells along x.
    pub nx: String,
    /// Cells along y.
    pub ny: String,
    /// Orientation, degrees (the slider's unit; the design file holds radians).
    pub phi_deg: String,
    /// The design's phi in radians, used while `phi_deg` still shows it (so that an
    /// orientation that is not a whole millionth of a degree is kept exactly).
    #[serde(default)]
    pub phi: Option<f64>,
    /// The orientation range lo, hi in degrees (both empty: none).
    #[serde(default)]
    pub phi_range_deg: [String; 2],
    /// The design's range in radians, used while `phi_range_deg` still shows it (kept exactly,
    /// as `phi`).
    #[serde(default)]
    pub phi_range: Option<[f64; 2]>,
    /// Orientations sampled in the range (empty: none).
    #[serde(default)]
    pub nphi: String,
}

/// Everything the design panel shows, as typed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Edit {
    /// Design name.
    pub name: String,
    /// Point or rigid.
    pub platform: Platform,
    /// Anchors table.
    pub cables: Vec<CableEdit>,
    /// C, actuators x cables, 0/1.
    pub transmission: Vec<Vec<u8>>,
    /// E S per actuator, as typed.
    pub stiffness: Vec<String>,
    /// Workspace and grid.
    pub workspace: WorkspaceEdit,
    /// L, kept from the design file (not edited on the page).
    #[serde(default)]
    pub characteristic_length: Option<f64>,
    /// The `forces` section as typed.
    #[serde(default = "no_forces")]
    pub forces: ForcesEdit,
    /// The sections the page keeps from the design file without editors of their own (yet):
    /// the platform's mass and gravity (put back into `forces` while it is on) and the path.
    #[serde(default)]
    pub kept: Kept,
}

/// What [`Edit`] keeps of a design file as it is: see [`Edit::kept`].
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Kept {
    /// `forces.mass`.
    pub mass: Option<crate::design::Mass>,
    /// `forces.gravity`.
    pub gravity: Option<[f64; 2]>,
    /// `trajectory`.
    pub trajectory: Option<crate::motion::Trajectory>,
}

fn no_forces() -> ForcesEdit {
    ForcesEdit::of(None, 0)
}

/// The text shown for a number: the shortest that reads back as the same f64, except that
/// floating-point noise such as 0.15000000000000002 (= 0.05 + 0.1) is shown with 12
/// significant digits.
pub fn num(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let plain = format!("{v}");
    if plain.len() <= 12 || !v.is_finite() {
        return plain;
    }
    let digits = (11 - v.abs().log10().floor() as i32).clamp(0, 15) as usize;
    let r = format!("{v:.digits$}");
    let r = if r.contains('.') {
        r.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        r
    };
    match r.parse::<f64>() {
        Ok(p) if (p - v).abs() <= 1e-11 * v.abs() => r,
        _ => plain,
    }
}

/// Radians as degrees rounded to the millionth (the text of the orientation input).
fn deg6(r: f64) -> f64 {
    (r.to_degrees() * 1.0e6).round() / 1.0e6
}

impl Edit {
    /// The edit state showing a design.
    pub fn of(d: &Design) -> Edit {
        let m = d.actuator_count();
        Edit {
            name: d.name.clone(),
            platform: d.platform,
            cables: d
                .cables
                .iter()
                .map(|c| {
                    let b = c.platform_point();
                    CableEdit {
                        base: [num(c.base[0]), num(c.base[1])],
                        platform: [num(b[0]), num(b[1])],
                        layer: c.layer.to_string(),
                    }
                })
                .collect(),
            transmission: d.transmission.clone(),
            stiffness: d.axial_stiffness.values(m).into_iter().map(num).collect(),
            workspace: WorkspaceEdit {
                x: [num(d.workspace.x[0]), num(d.workspace.x[1])],
                y: [num(d.workspace.y[0]), num(d.workspace.y[1])],
                nx: d.workspace.nx.to_string(),
                ny: d.workspace.ny.to_string(),
                phi_deg: deg(d.workspace.phi),
                phi: Some(d.workspace.phi),
                phi_range_deg: (d.workspace.phi_range)
                    .map_or_else(Default::default, |r| r.map(deg)),
                phi_range: d.workspace.phi_range,
                nphi: d.workspace.nphi.map_or_else(String::new, |n| n.to_string()),
            },
            characteristic_length: d.characteristic_length,
            forces: ForcesEdit::of(d.forces.as_ref(), m),
            kept: Kept {
                mass: d.forces.as_ref().and_then(|f| f.mass.clone()),
                gravity: d.forces.as_ref().and_then(|f| f.gravity),
                trajectory: d.trajectory.clone(),
            },
        }
    }

    /// The design this edit state describes, or every problem found as [`Error::Invalid`]
    /// (parse problems first, then the core's validation).
    pub fn design(&self) -> Result<Design, Error> {
        let mut p = Parser::default();
        let rigid = self.platform == Platform::Rigid;
        let mut cables = Vec::with_capacity(self.cables.len());
        for (j, c) in self.cables.iter().enumerate() {
            let pair = |p: &mut Parser, part: &str, t: &[String; 2]| {
                [0, 1].map(|a| p.number(format!("cables[{j}].{part}[{a}]"), &t[a], COORDINATE))
            };
            let base = pair(&mut p, "base", &c.base);
            let platform = rigid.then(|| pair(&mut p, "platform", &c.platform));
            let layer = p.layer(format!("cables[{j}].layer"), &c.layer);
            cables.push(Cable {
                base,
                platform,
                layer,
            });
        }
        let stiffness: Vec<f64> = (self.stiffness.iter().enumerate())
            .map(|(i, t)| p.number(format!("axial_stiffness[{i}]"), t, STIFFNESS))
            .collect();
        let w = &self.workspace;
        let x = [0, 1].map(|a| p.number(format!("workspace.x[{a}]"), &w.x[a], COORDINATE));
        let y = [0, 1].map(|a| p.number(format!("workspace.y[{a}]"), &w.y[a], COORDINATE));
        let phi_deg = p.number("workspace.phi".into(), &w.phi_deg, "an angle in degrees");
        let (phi_range, nphi) = p.range(w);
        let nx = p.cells("workspace.nx", &w.nx);
        let ny = p.cells("workspace.ny", &w.ny);
        let mut forces = self.forces.section(&mut p, rigid);
        if let Some(f) = forces.as_mut() {
            (f.mass, f.gravity) = (self.kept.mass.clone(), self.kept.gravity);
        }
        if !p.problems.is_empty() {
            return Err(Error::Invalid(p.problems));
        }
        let axial_stiffness = match stiffness.first() {
            Some(&v0) if stiffness.iter().all(|&v| v == v0) => AxialStiffness::Uniform(v0),
            _ => AxialStiffness::PerActuator(stiffness),
        };
        let design = Design {
            name: self.name.clone(),
            platform: self.platform,
            cables,
            transmission: self.transmission.clone(),
            axial_stiffness,
            workspace: Workspace {
                x,
                y,
                phi: match w.phi {
                    Some(r) if num(deg6(r)) == w.phi_deg.trim() => r,
                    _ => phi_deg.to_radians(),
                },
                nx,
                ny,
                phi_range,
                nphi,
            },
            characteristic_length: self.characteristic_length,
            forces,
            trajectory: self.kept.trajectory.clone(),
            synthesis: None,
        };
        design.validate().map_err(|e| Error::Invalid(vec![e]))?;
        Ok(design)
    }

    /// Sets one field from its text (kept as typed, whatever it holds).
    pub fn set_field(&mut self, field: &str, text: &str) -> Result<(), Error> {
        let bad = || {
            Error::Usage(format!(
                "the page sent an edit of an unknown field \"{}\"",
                short(field)
            ))
        };
        let text = text.to_string();
        if field == "name" {
            self.name = text;
            return Ok(());
        }
        if field == "platform" {
            self.platform = match text.as_str() {
                "point" => Platform::Point,
                "rigid" => Platform::Rigid,
                _ => return Err(bad()),
            };
            return Ok(());
        }
        if let Some(rest) = field.strip_prefix("workspace.") {
            let w = &mut self.workspace;
            let slot = match rest {
                "x[0]" => &mut w.x[0],
                "x[1]" => &mut w.x[1],
                "y[0]" => &mut w.y[0],
                "y[1]" => &mut w.y[1],
                "nx" => &mut w.nx,
                "ny" => &mut w.ny,
                "phi" => &mut w.phi_deg,
                "phi_range[0]" => &mut w.phi_range_deg[0],
                "phi_range[1]" => &mut w.phi_range_deg[1],
                "nphi" => &mut w.nphi,
                _ => return Err(bad()),
            };
            *slot = text;
            return Ok(());
        }
        if let Some(rest) = field.strip_prefix("forces.") {
            return match self.forces.set(rest, text) {
                true => Ok(()),
                false => Err(super::forces::unknown(field)),
            };
        }
        if let Some(rest) = field.strip_prefix("axial_stiffness[") {
            let i = index(rest.strip_suffix(']').ok_or_else(bad)?).ok_or_else(bad)?;
            *self.stiffness.get_mut(i).ok_or_else(bad)? = text;
            return Ok(());
        }
        if let Some(rest) = field.strip_prefix("cables[") {
            let (j, rest) = rest.split_once("].").ok_or_else(bad)?;
            let j = index(j).ok_or_else(bad)?;
            let cable = self.cables.get_mut(j).ok_or_else(bad)?;
            let slot = match rest {
                "base[0]" => &mut cable.base[0],
                "base[1]" => &mut cable.base[1],
                "platform[0]" => &mut cable.platform[0],
                "platform[1]" => &mut cable.platform[1],
                "layer" => &mut cable.layer,
                _ => return Err(bad()),
            };
            *slot = text;
            return Ok(());
        }
        Err(bad())
    }

    /// Flips c_ij.
    pub fn toggle(&mut self, i: usize, j: usize) -> Result<(), Error> {
        let c = self
            .transmission
            .get_mut(i)
            .and_then(|r| r.get_mut(j))
            .ok_or_else(|| Error::Usage(format!("there is no cell ({}, {}) in C", i + 1, j + 1)))?;
        *c ^= 1;
        Ok(())
    }

    /// Appends a cable at the centre of the workspace's top edge, driven by no actuator yet
    /// unless there is exactly one actuator.
    pub fn add_cable(&mut self) -> Result<(), Error> {
        if self.cables.len() >= limits::MAX_CABLES {
            return Err(Error::field(
                "cables",
                format!(
                    "already has the cap of {} cables: remove one first",
                    limits::MAX_CABLES
                ),
            ));
        }
        let template = self.cables.last().cloned().unwrap_or(CableEdit {
            base: ["0".into(), "0".into()],
            platform: ["0".into(), "0".into()],
            layer: zero(),
        });
        self.cables.push(template);
        let m = self.transmission.len();
        for (i, row) in self.transmission.iter_mut().enumerate() {
            row.push(u8::from(i + 1 == m));
        }
        Ok(())
    }

    /// Removes cable j and its column of C.
    pub fn remove_cable(&mut self, j: usize) -> Result<(), Error> {
        if j >= self.cables.len() {
            return Err(Error::Usage(format!("there is no cable {}", j + 1)));
        }
        if self.cables.len() == 1 {
            return Err(Error::field(
                "cables",
                "has only one cable: a design needs at least one",
            ));
        }
        self.cables.remove(j);
        for row in &mut self.transmission {
            row.remove(j);
        }
        Ok(())
    }

    /// Appends an actuator (a row of C) with the E S of the last one, driving nothing yet.
    pub fn add_actuator(&mut self) -> Result<(), Error> {
        if self.transmission.len() >= limits::MAX_ACTUATORS {
            return Err(Error::field(
                "transmission",
                format!(
                    "already has the cap of {} actuators: remove one first",
                    limits::MAX_ACTUATORS
                ),
            ));
        }
        self.transmission.push(vec![0; self.cables.len()]);
        let es = self.stiffness.last().cloned().unwrap_or_else(|| "1".into());
        self.stiffness.push(es);
        self.forces.add_actuator();
        Ok(())
    }

    /// Removes actuator i (its row of C and its E S).
    pub fn remove_actuator(&mut self, i: usize) -> Result<(), Error> {
        if i >= self.transmission.len() {
            return Err(Error::Usage(format!("there is no actuator {}", i + 1)));
        }
        if self.transmission.len() == 1 {
            return Err(Error::field(
                "transmission",
                "has only one actuator: a design needs at least one",
            ));
        }
        self.transmission.remove(i);
        self.stiffness.remove(i);
        self.forces.remove_actuator(i);
        Ok(())
    }
}

const COORDINATE: &str = "a coordinate in metres";
const STIFFNESS: &str = "a positive axial stiffness E S in newtons";

/// Reads the numbers of an edit, collecting a problem for every one that does not read.
#[derive(Default)]
pub(crate) struct Parser {
    problems: Vec<Error>,
}

impl Parser {
    pub(crate) fn number(&mut self, field: String, text: &str, what: &str) -> f64 {
        let t = text.trim();
        if t.is_empty() {
            self.problems
                .push(Error::field(field, format!("is empty: type {what}")));
            return 0.0;
        }
        t.parse::<f64>().unwrap_or_else(|_| {
            let msg = format!("\"{}\" is not a number: type {what}", short(t));
            self.problems.push(Error::field(field, msg));
            0.0
        })
    }

    fn cells(&mut self, field: &str, text: &str) -> usize {
        let t = text.trim();
        t.parse::<usize>().unwrap_or_else(|_| {
            let msg = format!(
                "\"{}\" is not a whole number: give between 1 and {} cells",
                short(t),
                limits::MAX_GRID_SIDE
            );
            self.problems.push(Error::field(field, msg));
            1
        })
    }
}

/// Degrees to the millionth, as the page shows an angle in radians.
fn deg(rad: f64) -> String {
    num(deg6(rad))
}

impl Parser {
    /// A cable's layer: a whole number (the core checks its cap).
    fn layer(&mut self, field: String, text: &str) -> u32 {
        let t = text.trim();
        t.parse::<u32>().unwrap_or_else(|_| {
            let msg = format!(
                "\"{}\" is not a whole number: give the cable's layer, 0 or more (cables on \
                 different layers run in parallel planes)",
                short(t)
            );
            self.problems.push(Error::field(field, msg));
            0
        })
    }

    /// The orientation range (degrees as typed, radians in the design) and its samples: none
    /// when all three are empty; what is typed otherwise, for the core to check.
    fn range(&mut self, w: &WorkspaceEdit) -> (Option<[f64; 2]>, Option<usize>) {
        let [lo, hi] = &w.phi_range_deg;
        let blank = |t: &str| t.trim().is_empty();
        if blank(lo) && blank(hi) && blank(&w.nphi) {
            return (None, None);
        }
        let range = (!blank(lo) || !blank(hi)).then(|| {
            [0, 1].map(|a| {
                let f = format!("workspace.phi_range[{a}]");
                let typed = &w.phi_range_deg[a];
                let v = self.number(f, typed, "an angle in degrees").to_radians();
                match w.phi_range {
                    Some(r) if deg(r[a]) == typed.trim() => r[a],
                    _ => v,
                }
            })
        });
        let nphi = (!blank(&w.nphi)).then(|| {
            let t = w.nphi.trim();
            t.parse::<usize>().unwrap_or_else(|_| {
                let msg = format!(
                    "\"{}\" is not a whole number: give the orientations to sample, 2 or more",
                    short(t)
                );
                self.problems.push(Error::field("workspace.nphi", msg));
                2
            })
        });
        (range, nphi)
    }
}

fn index(s: &str) -> Option<usize> {
    s.parse().ok()
}

/// At most 40 characters of user text, for messages.
pub(crate) fn short(s: &str) -> String {
    let mut out: String = s.chars().take(40).collect();
    if s.chars().count() > 40 {
        out.push('…');
    }
    out
}
