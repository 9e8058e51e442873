//! The page's forces feature: the force analysis of the last valid design at the session's
//! pose ([`ForcesPart`], from [`super::Session::forces`]) and the figure's rows of force maps
//! ([`with_force_maps`]). The forces section as typed is part of the edit model
//! ([`super::edit::ForcesEdit`]); switching it on or off is an edit
//! ([`super::Session::set_forces`]). While the Motion panel shows a sample of the path, the
//! panel shows that sample's forces ([`PathWrench`], [`ForcesPart::on_path`]).

use super::slot::Slot;
use crate::forces::{ForceSpec, Required};
use crate::render::Svg;
use crate::render::forces::{ForceView, force_maps};

/// The forces of one slot at a pose: what the page's forces panel shows.
#[derive(Debug, Clone, Copy)]
pub struct ForcesPart<'a> {
    slot: &'a Slot,
    pose: (f64, f64),
    path: Option<PathWrench>,
}

/// A sample of the path shown by the Motion panel: its time, orientation and required wrench
/// with its inertia and gravity ([`ForceSpec::required_moving`], as
/// [`crate::motion::Motion::sample`] computes it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathWrench {
    /// t, s.
    pub t: f64,
    /// The sample's phi (rigid platforms), rad.
    pub phi: f64,
    /// The required box of the sample.
    pub required: Required,
}

impl<'a> ForcesPart<'a> {
    /// The forces of `slot` at `pose` (metres).
    pub fn new(slot: &'a Slot, pose: (f64, f64)) -> Self {
        ForcesPart {
            slot,
            pose,
            path: None,
        }
    }

    /// The forces of a path's sample at the pose instead of the platform's at rest: its
    /// required wrench and (rigid) its phi; unchanged with `None`.
    pub fn on_path(mut self, path: Option<PathWrench>) -> Self {
        self.path = path;
        self
    }

    /// The path's sample shown, if any.
    pub fn path(&self) -> Option<&PathWrench> {
        self.path.as_ref()
    }

    /// Whether the design (the last valid one) has a `forces` section.
    pub fn on(&self) -> bool {
        self.slot.design.forces.is_some()
    }

    /// The force analysis at the pose (tensions, W and the required box, the tension
    /// polygon), of the path's sample when there is one ([`ForcesPart::on_path`]); `None`
    /// without a `forces` section or where the pose has no analysis (a cable of zero length).
    pub fn at_pose(&self) -> Option<ForceView> {
        let p = self.slot;
        let spec = ForceSpec::new(&p.design).ok()??;
        let (x, y) = self.pose;
        match self.path {
            Some(w) => ForceView::at_for(&p.robot, &spec, (x, y, w.phi), w.required),
            None => ForceView::at(&p.robot, &spec, x, y, p.design.workspace.phi),
        }
    }

    /// The text of the forces at the pose (see [`crate::report::forces_text`]), headed by the
    /// path's time when it is a sample's; "" without a `forces` section.
    pub fn text(&self) -> String {
        let Some(v) = self.at_pose() else {
            return String::new();
        };
        let text = crate::report::forces_text(&v);
        match self.path {
            Some(w) => format!(
                "at t = {:.3} s on the path (its inertia and gravity):\n{text}",
                w.t
            ),
            None => text,
        }
    }
}

/// The figure `doc` with, under it, a row of the two force maps for each slot that has them
/// (the figure itself when none has). Each drawing says its own size ([`Svg`]).
pub(crate) fn with_force_maps(doc: Svg, slots: &[&Slot]) -> Svg {
    slots
        .iter()
        .filter_map(|s| force_maps(&s.maps))
        .fold(doc, Svg::above)
}
