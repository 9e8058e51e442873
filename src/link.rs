//! Share links: the whole state of the page (a design and how it is viewed) in a URL fragment.
//!
//! Entry points: [`encode`] gives the fragment text `v1.<base64url>`, [`decode`] reads one back
//! (with or without the leading `#`, or a whole URL) and validates the design with
//! [`Design::validate`]. [`LinkState`] and [`View`] are what a link holds.
//!
//! # Versions
//!
//! The text before the first `.` names the format. Each version has its own decoder module
//! (`v1` today) that is never changed once links of it exist, so a v1 link keeps opening after
//! a v2 is added: [`decode`] dispatches on the prefix, [`encode`] writes the newest.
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
/// The version [`encode`] writes.
pub const CURRENT_VERSION: &str = "v1";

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

/// The fragment text (without `#`) for a state, in the newest format.
pub fn encode(state: &LinkState) -> String {
    v1::encode(state)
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
        v if v.len() <= 8 && v.starts_with('v') && v[1..].bytes().all(|b| b.is_ascii_digit()) => {
            Err(Error::parse(format!(
                "link: it is a {v} link, newer than this version of the tool (it reads v1): \
                 reload the page to update the tool, or ask the sender for a v1 link"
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

/// The v1 format. Frozen: change it only by adding a `v2` module beside it.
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

    struct Writer(Vec<u8>);

    impl Writer {
        fn varint(&mut self, mut v: u64) {
            while v >= 0x80 {
                self.0.push((v as u8) | 0x80);
                v >>= 7;
            }
            self.0.push(v as u8);
        }

        fn number(&mut self, v: f64) {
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

    fn write_design(w: &mut Writer, d: &Design) {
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

    fn write_view(w: &mut Writer, v: &View) {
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
                write_design(&mut p, d);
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
        write_view(&mut body, &state.view);
        let deflated = miniz_oxide::deflate::compress_to_vec(&body.0, 10);
        let mut blob = Vec::with_capacity(1 + body.0.len());
        if deflated.len() < body.0.len() {
            blob.push(MODE_DEFLATE);
            blob.extend_from_slice(&deflated);
        } else {
            blob.push(MODE_STORED);
            blob.extend_from_slice(&body.0);
        }
        format!("v1.{}", B64.encode(&blob))
    }

    struct Reader<'a> {
        data: &'a [u8],
        pos: usize,
    }

    type R<T> = std::result::Result<T, String>;

    const CUT: &str = "it ends too early (was it cut short?)";

    impl<'a> Reader<'a> {
        fn byte(&mut self) -> R<u8> {
            let b = *self.data.get(self.pos).ok_or(CUT)?;
            self.pos += 1;
            Ok(b)
        }

        fn varint(&mut self) -> R<u64> {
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
        fn count(&mut self, what: &str, cap: usize) -> R<usize> {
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

        fn number(&mut self) -> R<f64> {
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

        fn done(&self) -> bool {
            self.pos >= self.data.len()
        }
    }

    fn read_design(r: &mut Reader<'_>) -> R<Design> {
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
        })
    }

    fn check_number(what: &str, v: f64, cap: f64) -> R<()> {
        if !v.is_finite() || v.abs() > cap {
            return Err(format!("its {what} is not a usable number"));
        }
        Ok(())
    }

    fn read_view(r: &mut Reader<'_>) -> R<View> {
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
                    let d = read_design(&mut p)?;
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

    pub fn decode(payload: &str) -> Result<LinkState> {
        let blob = B64
            .decode(payload)
            .map_err(|_| link_error("it holds characters that are not base64url".into()))?;
        let Some((&mode, data)) = blob.split_first() else {
            return Err(link_error("it is empty".into()));
        };
        let inflated;
        let body: &[u8] = match mode {
            MODE_STORED => data,
            MODE_DEFLATE => {
                inflated = miniz_oxide::inflate::decompress_to_vec_with_limit(data, MAX_BODY_BYTES)
                    .map_err(|_| {
                        link_error(format!(
                            "its compressed data is damaged or expands past {MAX_BODY_BYTES} bytes"
                        ))
                    })?;
                &inflated
            }
            _ => return Err(link_error("its storage mode is unknown".into())),
        };
        if body.len() > MAX_BODY_BYTES {
            return Err(link_error(format!(
                "it holds more than {MAX_BODY_BYTES} bytes"
            )));
        }
        let mut r = Reader { data: body, pos: 0 };
        let design = read_design(&mut r).map_err(link_error)?;
        design.validate().map_err(|e| {
            link_error(format!(
                "the design in it is not valid ({e}); it cannot be opened"
            ))
        })?;
        let view = read_view(&mut r).map_err(link_error)?;
        Ok(LinkState { design, view })
    }
}
