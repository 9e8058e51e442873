//! The page's forces feature: the force analysis of the last valid design at the session's
//! pose ([`ForcesPart`], from [`super::Session::forces`]) and the figure's rows of force maps
//! ([`with_force_maps`]). The forces section as typed is part of the edit model
//! ([`super::edit::ForcesEdit`]); switching it on or off is an edit
//! ([`super::Session::set_forces`]).

use super::slot::Slot;
use crate::forces::ForceSpec;
use crate::render::Svg;
use crate::render::forces::{ForceView, force_maps};

/// The forces of one slot at a pose: what the page's forces panel shows.
#[derive(Debug, Clone, Copy)]
pub struct ForcesPart<'a> {
    slot: &'a Slot,
    pose: (f64, f64),
}

impl<'a> ForcesPart<'a> {
    /// The forces of `slot` at `pose` (metres).
    pub fn new(slot: &'a Slot, pose: (f64, f64)) -> Self {
        ForcesPart { slot, pose }
    }

    /// Whether the design (the last valid one) has a `forces` section.
    pub fn on(&self) -> bool {
        self.slot.design.forces.is_some()
    }

    /// The force analysis at the pose (tensions, W and the required box, the tension
    /// polygon); `None` without a `forces` section or where the pose has no analysis (a cable
    /// of zero length).
    pub fn at_pose(&self) -> Option<ForceView> {
        let p = self.slot;
        let spec = ForceSpec::new(&p.design).ok()??;
        let (x, y) = self.pose;
        ForceView::at(&p.robot, &spec, x, y, p.design.workspace.phi)
    }

    /// The text of the forces at the pose (see [`crate::report::forces_text`]); "" without a
    /// `forces` section.
    pub fn text(&self) -> String {
        self.at_pose()
            .map_or_else(String::new, |v| crate::report::forces_text(&v))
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
