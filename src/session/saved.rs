//! The session kept and shared: the autosave (JSON text holding the edit as typed) and the
//! share link ([`crate::link`], holding the last valid designs and the view).

use super::{Edit, History, Redraw, Session};
use crate::design::Design;
use crate::error::{Error, Result};
use crate::grid::MapKind;
use crate::link::{self, Compare, Embed, LinkState, View};
use crate::presets;
use serde::{Deserialize, Serialize};

/// What the autosave holds besides the edit.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Saved {
    edit: Edit,
    /// The last valid design (what the maps showed), for an edit that is not valid yet.
    #[serde(default)]
    design: Option<Design>,
    #[serde(default)]
    preset: String,
    #[serde(default)]
    compare: bool,
    #[serde(default)]
    partner: Option<Design>,
    #[serde(default)]
    partner_source: String,
    #[serde(default)]
    pose: Option<(f64, f64)>,
}

/// What an opened link asks of the page besides the designs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Opened {
    /// The maps to show, in order.
    pub maps: Vec<MapKind>,
    /// The embed flags.
    pub embed: Embed,
}

impl Session {
    /// The whole session as JSON text (for the browser's storage): the edit as typed, the last
    /// valid design, compare mode and its partner, the pose.
    pub fn save_state(&self) -> String {
        let s = Saved {
            edit: self.edit.clone(),
            design: Some(self.primary.design.clone()),
            preset: self.preset.clone(),
            compare: self.compare,
            partner: self.partner.as_ref().map(|p| p.design.clone()),
            partner_source: self.partner_source.clone(),
            pose: Some(self.pose),
        };
        serde_json::to_string(&s).unwrap_or_default()
    }

    /// Restores a state of [`Session::save_state`]. A state that does not read is an error and
    /// changes nothing; an edit that is not a valid design is restored as typed (the maps show
    /// its last valid design) and its problems are the error.
    pub fn restore_state(&mut self, text: &str) -> Result<()> {
        let s: Saved = serde_json::from_str(text).map_err(|e| {
            Error::parse(format!(
                "saved state: {e}; it was not restored (it is kept in the browser)"
            ))
        })?;
        let e = &s.edit;
        if e.transmission.len() != e.stiffness.len()
            || e.transmission.iter().any(|r| r.len() != e.cables.len())
        {
            return Err(Error::parse(
                "saved state: its C matrix does not match its cables; it was not restored",
            ));
        }
        let mut s = s;
        s.edit.forces.fit(s.edit.transmission.len());
        if let Some(d) = s.design
            && d.validate().is_ok()
            && d != self.primary.design
        {
            self.set_primary(d)?;
        }
        self.edit = s.edit;
        self.preset = s.preset;
        self.history = History::new(self.edit.clone());
        self.partner_source = s.partner_source;
        let applied = self.apply();
        if let Some(p) = s.pose {
            self.pose = p;
        }
        if let Some(d) = s.partner
            && d.validate().is_ok()
        {
            self.set_partner_design(d)?;
        }
        self.compare = s.compare && self.partner.is_some();
        self.mark(Redraw::All);
        applied
    }

    /// The share link of the session (last valid design, compare partner, pose) as the fragment
    /// text `v1.…`, with the given embed flags.
    pub fn share_link(&self, embed: Embed) -> String {
        let compare = self
            .slot(1)
            .map(|p| match presets::get(&self.partner_source) {
                Some(d) if d == p.design => Compare::Preset(self.partner_source.clone()),
                _ => Compare::Design(Box::new(p.design.clone())),
            });
        let state = LinkState {
            design: self.primary.design.clone(),
            view: View {
                maps: MapKind::ALL.to_vec(),
                compare,
                pose: Some([self.pose.0, self.pose.1]),
                phi: None,
                embed,
            },
        };
        link::encode(&state)
    }

    /// Opens a share link (fragment text, with or without `#`, or a whole URL). A bad link is
    /// an error and changes nothing.
    pub fn open_link(&mut self, text: &str) -> Result<Opened> {
        let st = link::decode(text)?;
        // Check the partner before changing anything.
        let partner = match &st.view.compare {
            Some(Compare::Preset(id)) => {
                let d = presets::get(id).ok_or_else(|| {
                    Error::parse(format!(
                        "link: it compares with a preset \"{id}\" this page does not have \
                         — ask the sender for a new link"
                    ))
                })?;
                Some((id.clone(), d))
            }
            Some(Compare::Design(d)) => Some((String::new(), (**d).clone())),
            None => None,
        };
        let preset = presets::all().into_iter().find(|p| p.design == st.design);
        self.preset = preset.map(|p| p.id.to_string()).unwrap_or_default();
        self.load_design(st.design.clone())?;
        match partner {
            Some((source, d)) => {
                self.partner_source = source;
                self.set_partner_design(d)?;
            }
            None => self.compare = false,
        }
        if let Some([x, y]) = st.view.pose
            && x.is_finite()
            && y.is_finite()
        {
            self.pose = (x, y);
        }
        self.history = History::new(self.edit.clone());
        self.mark(Redraw::All);
        Ok(Opened {
            maps: st.view.maps,
            embed: st.view.embed,
        })
    }
}
