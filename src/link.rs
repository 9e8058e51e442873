//! Share links: the whole state of the page (a design and how it is viewed) in a URL fragment.
//!
//! Entry points: [`encode`] gives the fragment text `v1.<base64url>` or `v2.<base64url>`,
//! [`decode`] reads one back (with or without the leading `#`, or a whole URL) and validates
//! the design with [`Design::validate`]. [`LinkState`] and [`View`] are what a link holds.
//!
//! # Versions
//!
//! The text before the first `.` names the format. Each version has its own decoder module
//! (`v1`, `v2`) whose format is never changed once links of it exist, so a v1 link keeps
//! opening after v2 was added: [`decode`] dispatches on the prefix. [`encode`] writes v1 when
//! the state's designs use none of the fields v1 cannot hold (layers, orientation range,
//! forces), else v2: the links of existing designs stay exactly what they were (and keep
//! opening in a page that reads v1 only), and no design pays for fields it does not use.
//!
//! # Format v1
//!
//! `v1.` then base64url without padding of a blob: one mode byte (0 = stored, 1 = raw deflate;
//! the encoder keeps whichever is shorter) and the body. The body is the design, then view
//! records.
//!
//! - A number is a varint `z`; `e = z & 15`. For `e < 15` the value is `zigzag(z >> 4) / 10^e`
//!   (so 0, 1, 0.5 and 0.125 take one or two bytes); `e = 15` is followed by the 8 bytes of the
//!   f64, little-endian. The encoder uses a decimal form only when it gives the same f64 bits.
//! - Design: a flags byte (bit 0 rigid, 1 name, 2 one E S per actuator, 3 characteristic length,
//!   4 platform points follow, 5 non-zero phi), k, m (varints), the name (length, UTF-8), k base
//!   anchors (x, y), [a k-bit presence mask and the present platform points], C as m k bits
//!   row-major (least significant bit first), E S (one number, or a count and the numbers), the
//!   workspace x, y ranges, [phi], nx, ny, [characteristic length].
//! - View records, each `tag, length, payload`; unknown tags are skipped so that a link made by a
//!   newer page still opens (its extra view settings are dropped): 1 maps shown (one byte per
//!   map, [`MapKind::ALL`] order), 2 compare preset id, 3 compare design, 4 pose (x, y), 5 phi,
//!   6 embed flags (bit 0 embed, 1 editors, 2 editable). A default view writes no records.
//!
//! # Format v2
//!
//! `v2.` then the same blob as v1 (mode byte, body; the same numbers, varints and view
//! records), except that every design (the edited one, and a compare design in record 3) is
//! the v1 design followed by an extension:
//!
//! - a flags byte: bit 0 layers, 1 `phi_range`, 2 `nphi`, 3 `forces`;
//! - [k layers (varints)], [phi_range lo, hi], [nphi (varint)], [forces];
//! - forces: a flags byte (bit 0 `tension.min` is a list, 1 `tension.max` is a list, 2 a load
//!   force other than +0, 3 `load.at`, 4 `load.moment`, 5 a tolerance force other than +0,
//!   6 `tolerance.moment`), then `tension.min` and `tension.max` (one number, or a count and the
//!   numbers), [load force x, y], [at x, y], [moment], [tolerance force x, y], [tolerance
//!   moment].
//!
//! Unknown flag bits are refused ("uses features this version does not know"), as in v1. A
//! design without the new fields costs one byte more in v2 than in v1 (the extension's flags).
//!
//! # Format v3
//!
//! `v3.` then v1's blob of the whole state as compact JSON (the design file as
//! [`Design::to_json`] writes it, and the view): written only for designs with a field that
//! v2 cannot hold (`forces.mass`, `forces.gravity`, `trajectory`), so that every section of the
//! design file, and any added later, travels without another format.

//! # Hostile input
//!
//! [`decode`] never panics and never allocates more than a few tens of kilobytes: the text, the
//! decompressed body, every count and every string are capped before anything is allocated,
//! and every error reads "link: ... — ask the sender for a new link".

use crate::design::{AxialStiffness, Cable, Design, Platform, Workspace, limits};
use crate::error::{Error, Result};
use crate::grid::MapKind;
use serde::{Deserialize, Serialize};

/// Longest fragment text [`decode`] reads, in characters.
pub const MAX_LINK_CHARS: usize = 32 * 1024;
/// Largest decoded body, in bytes (two designs at every cap fit in well under a quarter of it).
pub const MAX_BODY_BYTES: usize = 64 * 1024;
/// Longest compare preset id, in bytes.
pub const MAX_PRESET_ID: usize = 32;
/// The newest version [`encode`] writes (it writes v1 for designs that v1 can hold).
pub const CURRENT_VERSION: &str = "v3";

/// Everything a link restores: the design and how it is viewed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinkState {
    /// The design being edited.
    pub design: Design,
    /// How it is shown.
    #[serde(default)]
    pub view: View,
}

/// The design shown beside the edited one in compare mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Compare {
    /// One of [`crate::presets`], by id.
    Preset(String),
    /// A design of its own.
    Design(Box<Design>),
}

/// Embed mode for iframes in course pages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Embed {
    /// Show the maps and robot view only.
    pub enabled: bool,
    /// Show the editors too.
    pub editors: bool,
    /// Let the reader change the design.
    pub editable: bool,
}

/// How a design is viewed. Every field has a default, so a view written by an older or newer
/// page reads as far as it goes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct View {
    /// The maps shown, in order; default all four.
    pub maps: Vec<MapKind>,
    /// Compare mode partner, if any.
    pub compare: Option<Compare>,
    /// Pose of the inspector (x, y), metres.
    pub pose: Option<[f64; 2]>,
    /// Orientation of the inspected pose, radians (rigid platform); default the workspace phi.
    pub phi: Option<f64>,
    /// Embed flags.
    pub embed: Embed,
}

impl Default for View {
    fn default() -> Self {
        View {
            maps: MapKind::ALL.to_vec(),
            compare: None,
            pose: None,
            phi: None,
            embed: Embed::default(),
        }
    }
}

impl LinkState {
    /// A design with the default view.
    pub fn of(design: Design) -> LinkState {
        LinkState {
            design,
            view: View::default(),
        }
    }
}

/// The fragment text (without `#`) for a state: v1 when its designs use nothing that v1
/// cannot hold (so links of such designs stay exactly as they were, and open in older pages),
/// else v2.
pub fn encode(state: &LinkState) -> String {
    let compare = match &state.view.compare {
        Some(Compare::Design(d)) => Some(&**d),
        _ => None,
    };
    let needs = |f: fn(&Design) -> bool| f(&state.design) || compare.is_some_and(f);
    if needs(v3::needs) {
        v3::encode(state)
    } else if needs(v2::needs) {
        v2::encode(state)
    } else {
        v1::encode(state)
    }
}

/// Reads a link: the fragment text with or without its `#`, or a whole URL. The design (and a
/// compare design) is validated.
pub fn decode(text: &str) -> Result<LinkState> {
    let text = text.trim();
    if text.len() > MAX_LINK_CHARS {
        return Err(link_error(format!(
            "it is {} characters long, more than the {MAX_LINK_CHARS} a link can be",
            text.len()
        )));
    }
    let fragment = match text.find('#') {
        Some(i) => &text[i + 1..],
        None => text,
    };
    let Some((version, payload)) = fragment.split_once('.') else {
        return Err(link_error(
            "it has no version prefix such as \"v1.\" (was it cut short?)".to_string(),
        ));
    };
    match version {
        "v1" => v1::decode(payload),
        "v2" => v2::decode(payload),
        "v3" => v3::decode(payload),
        v if v.len() <= 8 && v.starts_with('v') && v[1..].bytes().all(|b| b.is_ascii_digit()) => {
            Err(Error::parse(format!(
                "link: it is a {v} link, newer than this version of the tool (it reads v1, v2 \
                 and v3): reload the page to update the tool, or ask the sender for a v3 link"
            )))
        }
        _ => Err(link_error(
            "it does not start with a version such as \"v1.\" (was it cut short?)".to_string(),
        )),
    }
}

fn link_error(what: String) -> Error {
    Error::parse(format!("link: {what} — ask the sender for a new link"))
}

/// The v1 format. Frozen: change it only by adding a module beside it. v2 is v1 with an
/// extension after each design, and uses this module's pieces (numbers, varints, the view
/// records, the packing), which are therefore frozen for both.
mod v1 {
    use super::*;
    use base64::Engine as _;
    use base64::engine::general_purpose::URL_SAFE_NO_PAD_INDIFFERENT as B64;

    const MODE_STORED: u8 = 0;
    const MODE_DEFLATE: u8 = 1;

    const F_RIGID: u8 = 1;
    const F_NAME: u8 = 2;
    const F_PER_ACTUATOR: u8 = 4;
    const F_CHAR_LENGTH: u8 = 8;
    const F_PLATFORM: u8 = 16;
    const F_PHI: u8 = 32;
    const F_KNOWN: u8 = 63;

    const T_MAPS: u64 = 1;
    const T_COMPARE_PRESET: u64 = 2;
    const T_COMPARE_DESIGN: u64 = 3;
    const T_POSE: u64 = 4;
    const T_PHI: u64 = 5;
    const T_EMBED: u64 = 6;

    const RAW: u64 = 15;
    const POW10: [f64; 15] = [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14,
    ];

    pub(super) struct Writer(pub(super) Vec<u8>);

    impl Writer {
        pub(super) fn varint(&mut self, mut v: u64) {
            while v >= 0x80 {
                self.0.push((v as u8) | 0x80);
                v >>= 7;
            }
            self.0.push(v as u8);
        }

        pub(super) fn number(&mut self, v: f64) {
            const LIMIT: f64 = (1u64 << 53) as f64;
            for (e, p) in POW10.iter().enumerate() {
                let scaled = (v * p).round();
                if scaled.is_nan() || scaled.abs() >= LIMIT {
                    break;
                }
                let mantissa = scaled as i64;
                if ((mantissa as f64) / p).to_bits() == v.to_bits() {
                    let zigzag = ((mantissa << 1) ^ (mantissa >> 63)) as u64;
                    self.varint((zigzag << 4) | e as u64);
                    return;
                }
            }
            self.varint(RAW);
            self.0.extend_from_slice(&v.to_le_bytes());
        }

        fn bytes(&mut self, b: &[u8]) {
            self.varint(b.len() as u64);
            self.0.extend_from_slice(b);
        }

        fn bits(&mut self, bits: impl Iterator<Item = bool>) {
            let mut byte = 0u8;
            let mut n = 0;
            for b in bits {
                byte |= (b as u8) << n;
                n += 1;
                if n == 8 {
                    self.0.push(byte);
                    byte = 0;
                    n = 0;
                }
            }
            if n > 0 {
                self.0.push(byte);
            }
        }

        fn record(&mut self, tag: u64, payload: &Writer) {
            self.varint(tag);
            self.bytes(&payload.0);
        }
    }

    pub(super) fn write_design(w: &mut Writer, d: &Design) {
        let k = d.cables.len();
        let m = d.transmission.len();
        let has_platform = d.cables.iter().any(|c| c.platform.is_some());
        let mut flags = 0;
        if d.platform == Platform::Rigid {
            flags |= F_RIGID;
        }
        if !d.name.is_empty() {
            flags |= F_NAME;
        }
        if matches!(d.axial_stiffness, AxialStiffness::PerActuator(_)) {
            flags |= F_PER_ACTUATOR;
        }
        if d.characteristic_length.is_some() {
            flags |= F_CHAR_LENGTH;
        }
        if has_platform {
            flags |= F_PLATFORM;
        }
        if d.workspace.phi.to_bits() != 0 {
            flags |= F_PHI;
        }
        w.0.push(flags);
        w.varint(k as u64);
        w.varint(m as u64);
        if !d.name.is_empty() {
            w.bytes(d.name.as_bytes());
        }
        for c in &d.cables {
            w.number(c.base[0]);
            w.number(c.base[1]);
        }
        if has_platform {
            w.bits(d.cables.iter().map(|c| c.platform.is_some()));
            for b in d.cables.iter().filter_map(|c| c.platform) {
                w.number(b[0]);
                w.number(b[1]);
            }
        }
        w.bits(
            d.transmission
                .iter()
                .flat_map(|row| (0..k).map(move |j| row.get(j).is_some_and(|&c| c != 0))),
        );
        match &d.axial_stiffness {
            AxialStiffness::Uniform(v) => w.number(*v),
            AxialStiffness::PerActuator(vs) => {
                w.varint(vs.len() as u64);
                for v in vs {
                    w.number(*v);
                }
            }
        }
        let ws = &d.workspace;
        for v in [ws.x[0], ws.x[1], ws.y[0], ws.y[1]] {
            w.number(v);
        }
        if flags & F_PHI != 0 {
            w.number(ws.phi);
        }
        w.varint(ws.nx as u64);
        w.varint(ws.ny as u64);
        if let Some(l) = d.characteristic_length {
            w.number(l);
        }
    }

    /// The view records; a compare design is written by `design` (the version's own).
    pub(super) fn write_view(w: &mut Writer, v: &View, design: fn(&mut Writer, &Design)) {
        let default = View::default();
        if v.maps != default.maps {
            let mut p = Writer(Vec::new());
            for kind in &v.maps {
                let i = MapKind::ALL.iter().position(|k| k == kind).unwrap_or(0);
                p.0.push(i as u8);
            }
            w.record(T_MAPS, &p);
        }
        match &v.compare {
            None => {}
            Some(Compare::Preset(id)) => w.record(T_COMPARE_PRESET, &Writer(id.as_bytes().into())),
            Some(Compare::Design(d)) => {
                let mut p = Writer(Vec::new());
                design(&mut p, d);
                w.record(T_COMPARE_DESIGN, &p);
            }
        }
        if let Some([x, y]) = v.pose {
            let mut p = Writer(Vec::new());
            p.number(x);
            p.number(y);
            w.record(T_POSE, &p);
        }
        if let Some(phi) = v.phi {
            let mut p = Writer(Vec::new());
            p.number(phi);
            w.record(T_PHI, &p);
        }
        if v.embed != Embed::default() {
            let e = v.embed;
            let flags = e.enabled as u8 | (e.editors as u8) << 1 | (e.editable as u8) << 2;
            w.record(T_EMBED, &Writer(vec![flags]));
        }
    }

    pub fn encode(state: &LinkState) -> String {
        let mut body = Writer(Vec::new());
        write_design(&mut body, &state.design);
        write_view(&mut body, &state.view, write_design);
        pack("v1", &body.0)
    }

    /// `version.` and the blob of a body: the mode byte (stored or raw deflate, whichever is
    /// shorter) and the body, base64url without padding.
    pub(super) fn pack(version: &str, body: &[u8]) -> String {
        let deflated = miniz_oxide::deflate::compress_to_vec(body, 10);
        let mut blob = Vec::with_capacity(1 + body.len());
        if deflated.len() < body.len() {
            blob.push(MODE_DEFLATE);
            blob.extend_from_slice(&deflated);
        } else {
            blob.push(MODE_STORED);
            blob.extend_from_slice(body);
        }
        format!("{version}.{}", B64.encode(&blob))
    }

    pub(super) struct Reader<'a> {
        pub(super) data: &'a [u8],
        pub(super) pos: usize,
    }

    pub(super) type R<T> = std::result::Result<T, String>;

    const CUT: &str = "it ends too early (was it cut short?)";

    impl<'a> Reader<'a> {
        pub(super) fn byte(&mut self) -> R<u8> {
            let b = *self.data.get(self.pos).ok_or(CUT)?;
            self.pos += 1;
            Ok(b)
        }

        pub(super) fn varint(&mut self) -> R<u64> {
            let mut v = 0u64;
            for shift in (0..64).step_by(7) {
                let b = self.byte()?;
                let bits = (b & 0x7f) as u64;
                if shift == 63 && bits > 1 {
                    break;
                }
                v |= bits << shift;
                if b & 0x80 == 0 {
                    return Ok(v);
                }
            }
            Err("a number in it is too long".into())
        }

        /// A count, checked against `cap` before anything is allocated for it.
        pub(super) fn count(&mut self, what: &str, cap: usize) -> R<usize> {
            let v = self.varint()?;
            if v > cap as u64 {
                return Err(format!("it has {v} {what}, more than the cap of {cap}"));
            }
            Ok(v as usize)
        }

        fn take(&mut self, n: usize) -> R<&'a [u8]> {
            let end = self.pos.checked_add(n).ok_or(CUT)?;
            let s = self.data.get(self.pos..end).ok_or(CUT)?;
            self.pos = end;
            Ok(s)
        }

        pub(super) fn number(&mut self) -> R<f64> {
            let z = self.varint()?;
            let e = z & 15;
            if e == RAW {
                if z != RAW {
                    return Err("a number in it is malformed".into());
                }
                let b = self.take(8)?;
                let mut a = [0u8; 8];
                a.copy_from_slice(b);
                return Ok(f64::from_le_bytes(a));
            }
            let zigzag = z >> 4;
            let mantissa = ((zigzag >> 1) as i64) ^ -((zigzag & 1) as i64);
            Ok(mantissa as f64 / POW10[e as usize])
        }

        fn bits(&mut self, n: usize) -> R<Vec<bool>> {
            let bytes = self.take(n.div_ceil(8))?;
            Ok((0..n).map(|i| bytes[i / 8] >> (i % 8) & 1 == 1).collect())
        }

        fn text(&mut self, what: &str, cap: usize) -> R<String> {
            let n = self.count(&format!("bytes in its {what}"), cap)?;
            let b = self.take(n)?;
            String::from_utf8(b.to_vec()).map_err(|_| format!("its {what} is not valid UTF-8"))
        }

        pub(super) fn done(&self) -> bool {
            self.pos >= self.data.len()
        }
    }

    pub(super) fn read_design(r: &mut Reader<'_>) -> R<Design> {
        let flags = r.byte()?;
        if flags & !F_KNOWN != 0 {
            return Err("its design uses features this version does not know".into());
        }
        let k = r.count("cables", limits::MAX_CABLES)?;
        let m = r.count("actuators", limits::MAX_ACTUATORS)?;
        let name = if flags & F_NAME != 0 {
            r.text("name", limits::MAX_NAME * 4)?
        } else {
            String::new()
        };
        let mut cables = Vec::with_capacity(k);
        for _ in 0..k {
            let base = [r.number()?, r.number()?];
            cables.push(Cable {
                base,
                platform: None,
                layer: 0,
            });
        }
        if flags & F_PLATFORM != 0 {
            let present = r.bits(k)?;
            for (c, p) in cables.iter_mut().zip(present) {
                if p {
                    c.platform = Some([r.number()?, r.number()?]);
                }
            }
        }
        let bits = r.bits(m * k)?;
        let transmission = (0..m)
            .map(|i| (0..k).map(|j| bits[i * k + j] as u8).collect())
            .collect();
        let axial_stiffness = if flags & F_PER_ACTUATOR != 0 {
            let n = r.count("stiffness values", limits::MAX_ACTUATORS)?;
            let mut vs = Vec::with_capacity(n);
            for _ in 0..n {
                vs.push(r.number()?);
            }
            AxialStiffness::PerActuator(vs)
        } else {
            AxialStiffness::Uniform(r.number()?)
        };
        let x = [r.number()?, r.number()?];
        let y = [r.number()?, r.number()?];
        let phi = if flags & F_PHI != 0 { r.number()? } else { 0.0 };
        let nx = r.count("grid cells along x", limits::MAX_GRID_SIDE)?;
        let ny = r.count("grid cells along y", limits::MAX_GRID_SIDE)?;
        let characteristic_length = if flags & F_CHAR_LENGTH != 0 {
            Some(r.number()?)
        } else {
            None
        };
        Ok(Design {
            name,
            platform: if flags & F_RIGID != 0 {
                Platform::Rigid
            } else {
                Platform::Point
            },
            cables,
            transmission,
            axial_stiffness,
            workspace: Workspace {
                x,
                y,
                phi,
                nx,
                ny,
                phi_range: None,
                nphi: None,
            },
            characteristic_length,
            forces: None,
            trajectory: None,
            synthesis: None,
        })
    }

    pub(super) fn check_number(what: &str, v: f64, cap: f64) -> R<()> {
        if !v.is_finite() || v.abs() > cap {
            return Err(format!("its {what} is not a usable number"));
        }
        Ok(())
    }

    /// The view records; a compare design is read by `design` (the version's own).
    pub(super) fn read_view(
        r: &mut Reader<'_>,
        design: fn(&mut Reader<'_>) -> R<Design>,
    ) -> R<View> {
        let mut view = View::default();
        while !r.done() {
            let tag = r.varint()?;
            let n = r.count("bytes in a view setting", MAX_BODY_BYTES)?;
            let mut p = Reader {
                data: r.take(n)?,
                pos: 0,
            };
            match tag {
                T_MAPS => {
                    if n > 4 * MapKind::ALL.len() {
                        return Err("its list of maps is too long".into());
                    }
                    // map kinds this version does not know are dropped
                    view.maps = p
                        .data
                        .iter()
                        .filter_map(|&i| MapKind::ALL.get(i as usize).copied())
                        .collect();
                }
                T_COMPARE_PRESET => {
                    let ok = n <= MAX_PRESET_ID
                        && p.data
                            .iter()
                            .all(|b| b.is_ascii_alphanumeric() || *b == b'-' || *b == b'_');
                    if !ok {
                        return Err("its compare preset is not a preset id".into());
                    }
                    view.compare = Some(Compare::Preset(
                        String::from_utf8_lossy(p.data).into_owned(),
                    ));
                }
                T_COMPARE_DESIGN => {
                    let d = design(&mut p)?;
                    if !p.done() {
                        return Err("its compare design has trailing bytes".into());
                    }
                    d.validate()
                        .map_err(|e| format!("its compare design is not valid ({e})"))?;
                    view.compare = Some(Compare::Design(Box::new(d)));
                }
                T_POSE => {
                    let (x, y) = (p.number()?, p.number()?);
                    check_number("pose", x, limits::MAX_COORDINATE)?;
                    check_number("pose", y, limits::MAX_COORDINATE)?;
                    view.pose = Some([x, y]);
                }
                T_PHI => {
                    let phi = p.number()?;
                    check_number("phi", phi, 1.0e3)?;
                    view.phi = Some(phi);
                }
                T_EMBED => {
                    let f = p.byte()?;
                    view.embed = Embed {
                        enabled: f & 1 != 0,
                        editors: f & 2 != 0,
                        editable: f & 4 != 0,
                    };
                }
                // a setting from a newer page: skipped
                _ => {}
            }
        }
        Ok(view)
    }

    /// The body of a link's payload (after `version.`), inflated and capped.
    pub(super) fn unpack(payload: &str) -> Result<Vec<u8>> {
        let blob = B64
            .decode(payload)
            .map_err(|_| link_error("it holds characters that are not base64url".into()))?;
        let Some((&mode, data)) = blob.split_first() else {
            return Err(link_error("it is empty".into()));
        };
        let body = match mode {
            MODE_STORED => data.to_vec(),
            MODE_DEFLATE => {
                miniz_oxide::inflate::decompress_to_vec_with_limit(data, MAX_BODY_BYTES).map_err(
                    |_| {
                        link_error(format!(
                            "its compressed data is damaged or expands past {MAX_BODY_BYTES} bytes"
                        ))
                    },
                )?
            }
            _ => return Err(link_error("its storage mode is unknown".into())),
        };
        if body.len() > MAX_BODY_BYTES {
            return Err(link_error(format!(
                "it holds more than {MAX_BODY_BYTES} bytes"
            )));
        }
        Ok(body)
    }

    pub fn decode(payload: &str) -> Result<LinkState> {
        read_state(&unpack(payload)?, read_design)
    }

    /// A body: the design (read by `design`), validated, then the view records.
    pub(super) fn read_state(
        body: &[u8],
        design: fn(&mut Reader<'_>) -> R<Design>,
    ) -> Result<LinkState> {
        let mut r = Reader { data: body, pos: 0 };
        let d = design(&mut r).map_err(link_error)?;
        d.validate().map_err(|e| {
            link_error(format!(
                "the design in it is not valid ({e}); it cannot be opened"
            ))
        })?;
        let view = read_view(&mut r, design).map_err(link_error)?;
        Ok(LinkState { design: d, view })
    }
}

/// The v2 format: v1's body with an extension after each design (the edited one and a compare
/// design) for the fields added with the force analysis and rigid-platform work. Frozen once
/// links of it exist: change it only by adding a `v3` module beside it.
mod v2 {
    use super::v1::{self, R, Reader, Writer};
    use super::*;
    use crate::design::{Forces, Load, PerActuator, TensionBounds, Tolerance};

    // extension flags
    const X_LAYERS: u8 = 1;
    const X_PHI_RANGE: u8 = 2;
    const X_NPHI: u8 = 4;
    const X_FORCES: u8 = 8;
    const X_KNOWN: u8 = 15;

    // forces flags
    const F_MIN_LIST: u8 = 1;
    const F_MAX_LIST: u8 = 2;
    const F_LOAD_FORCE: u8 = 4;
    const F_LOAD_AT: u8 = 8;
    const F_LOAD_MOMENT: u8 = 16;
    const F_TOL_FORCE: u8 = 32;
    const F_TOL_MOMENT: u8 = 64;
    const F_KNOWN: u8 = 127;

    /// Whether `d` uses a field that v1 cannot hold.
    pub fn needs(d: &Design) -> bool {
        d.cables.iter().any(|c| c.layer != 0)
            || d.workspace.phi_range.is_some()
            || d.workspace.nphi.is_some()
            || d.forces.is_some()
    }

    pub fn encode(state: &LinkState) -> String {
        let mut body = Writer(Vec::new());
        write_design(&mut body, &state.design);
        v1::write_view(&mut body, &state.view, write_design);
        v1::pack("v2", &body.0)
    }

    pub fn decode(payload: &str) -> Result<LinkState> {
        v1::read_state(&v1::unpack(payload)?, read_design)
    }

    /// Bit-exact "is not +0.0 and +0.0" (so that -0.0 survives).
    fn nonzero2(v: [f64; 2]) -> bool {
        v[0].to_bits() != 0 || v[1].to_bits() != 0
    }

    fn write_design(w: &mut Writer, d: &Design) {
        v1::write_design(w, d);
        let ws = &d.workspace;
        let layers = d.cables.iter().any(|c| c.layer != 0);
        let flags = (layers as u8 * X_LAYERS)
            | (ws.phi_range.is_some() as u8 * X_PHI_RANGE)
            | (ws.nphi.is_some() as u8 * X_NPHI)
            | (d.forces.is_some() as u8 * X_FORCES);
        w.0.push(flags);
        if layers {
            for c in &d.cables {
                w.varint(c.layer as u64);
            }
        }
        if let Some([lo, hi]) = ws.phi_range {
            w.number(lo);
            w.number(hi);
        }
        if let Some(n) = ws.nphi {
            w.varint(n as u64);
        }
        if let Some(f) = &d.forces {
            write_forces(w, f);
        }
    }

    fn write_per_actuator(w: &mut Writer, v: &PerActuator) {
        match v {
            PerActuator::Uniform(x) => w.number(*x),
            PerActuator::List(xs) => {
                w.varint(xs.len() as u64);
                for x in xs {
                    w.number(*x);
                }
            }
        }
    }

    fn write_forces(w: &mut Writer, f: &Forces) {
        let (t, l, tol) = (&f.tension, &f.load, &f.tolerance);
        let flags = (matches!(t.min, PerActuator::List(_)) as u8 * F_MIN_LIST)
            | (matches!(t.max, PerActuator::List(_)) as u8 * F_MAX_LIST)
            | (nonzero2(l.force) as u8 * F_LOAD_FORCE)
            | (l.at.is_some() as u8 * F_LOAD_AT)
            | (l.moment.is_some() as u8 * F_LOAD_MOMENT)
            | (nonzero2(tol.force) as u8 * F_TOL_FORCE)
            | (tol.moment.is_some() as u8 * F_TOL_MOMENT);
        w.0.push(flags);
        write_per_actuator(w, &t.min);
        write_per_actuator(w, &t.max);
        let force = Some(l.force).filter(|&v| nonzero2(v));
        let tol_force = Some(tol.force).filter(|&v| nonzero2(v));
        for [a, b] in [force, l.at].into_iter().flatten() {
            w.number(a);
            w.number(b);
        }
        if let Some(m) = l.moment {
            w.number(m);
        }
        if let Some([a, b]) = tol_force {
            w.number(a);
            w.number(b);
        }
        if let Some(m) = tol.moment {
            w.number(m);
        }
    }

    fn read_design(r: &mut Reader<'_>) -> R<Design> {
        let mut d = v1::read_design(r)?;
        let flags = r.byte()?;
        if flags & !X_KNOWN != 0 {
            return Err("its design uses features this version does not know".into());
        }
        if flags & X_LAYERS != 0 {
            for c in &mut d.cables {
                let v = r.varint()?;
                c.layer = u32::try_from(v).map_err(|_| format!("it has a layer of {v}"))?;
            }
        }
        if flags & X_PHI_RANGE != 0 {
            d.workspace.phi_range = Some([r.number()?, r.number()?]);
        }
        if flags & X_NPHI != 0 {
            d.workspace.nphi = Some(r.count("orientations", limits::MAX_GRID_POSES)?);
        }
        if flags & X_FORCES != 0 {
            d.forces = Some(read_forces(r)?);
        }
        Ok(d)
    }

    fn read_per_actuator(r: &mut Reader<'_>, list: bool, what: &str) -> R<PerActuator> {
        if !list {
            return Ok(PerActuator::Uniform(r.number()?));
        }
        let n = r.count(what, limits::MAX_ACTUATORS)?;
        let mut xs = Vec::with_capacity(n);
        for _ in 0..n {
            xs.push(r.number()?);
        }
        Ok(PerActuator::List(xs))
    }

    /// Two numbers if `flag` is set in `flags`.
    fn read_pair(r: &mut Reader<'_>, flags: u8, flag: u8) -> R<Option<[f64; 2]>> {
        if flags & flag == 0 {
            return Ok(None);
        }
        Ok(Some([r.number()?, r.number()?]))
    }

    /// A number if `flag` is set in `flags`.
    fn read_one(r: &mut Reader<'_>, flags: u8, flag: u8) -> R<Option<f64>> {
        if flags & flag == 0 {
            return Ok(None);
        }
        Ok(Some(r.number()?))
    }

    /// The forces section; its values are checked by [`Design::validate`] afterwards.
    fn read_forces(r: &mut Reader<'_>) -> R<Forces> {
        let flags = r.byte()?;
        if flags & !F_KNOWN != 0 {
            return Err("its forces use features this version does not know".into());
        }
        let min = read_per_actuator(r, flags & F_MIN_LIST != 0, "minimum tensions")?;
        let max = read_per_actuator(r, flags & F_MAX_LIST != 0, "maximum tensions")?;
        let force = read_pair(r, flags, F_LOAD_FORCE)?.unwrap_or_default();
        let at = read_pair(r, flags, F_LOAD_AT)?;
        let moment = read_one(r, flags, F_LOAD_MOMENT)?;
        let tol_force = read_pair(r, flags, F_TOL_FORCE)?.unwrap_or_default();
        let tol_moment = read_one(r, flags, F_TOL_MOMENT)?;
        Ok(Forces {
            mass: None,
            gravity: None,
            tension: TensionBounds { min, max },
            load: Load { force, at, moment },
            tolerance: Tolerance {
                force: tol_force,
                moment: tol_moment,
            },
        })
    }
}

/// The v3 format: `v3.` then v1's blob (mode byte, stored or raw deflate, base64url) of the
/// state as compact JSON: the design file with every section (motion's `mass`, `gravity` and
/// `trajectory`, and any section added later, travel as the design file writes them) and the
/// view. Written only for designs that v2 cannot hold, so every older link stays as it was.
/// The body is capped as v1's ([`MAX_BODY_BYTES`]), read by serde_json (whose nesting limit
/// holds), and the designs validated.
mod v3 {
    use super::*;

    /// Whether `d` uses a field that v2 cannot hold.
    pub fn needs(d: &Design) -> bool {
        let moving = d
            .forces
            .as_ref()
            .is_some_and(|f| f.mass.is_some() || f.gravity.is_some());
        moving || d.trajectory.is_some()
    }

    pub fn encode(state: &LinkState) -> String {
        // a LinkState is plain data: it always serialises
        let body = serde_json::to_vec(state).unwrap_or_default();
        v1::pack("v3", &body)
    }

    pub fn decode(payload: &str) -> Result<LinkState> {
        let body = v1::unpack(payload)?;
        let state: LinkState = serde_json::from_slice(&body)
            .map_err(|e| link_error(format!("its design cannot be read ({e})")))?;
        let designs = std::iter::once(&state.design).chain(match &state.view.compare {
            Some(Compare::Design(d)) => Some(&**d),
            _ => None,
        });
        for d in designs {
            d.validate().map_err(|e| {
                link_error(format!(
                    "the design in it is not valid ({e}); it cannot be opened"
                ))
            })?;
        }
        Ok(state)
    }
}
