//! Share links: round trips (every preset, random designs), the frozen v1 and v2 formats,
//! version dispatch and hostile input.
// native only: proptest and the bitmap backend do not build for wasm32, and `wasm-pack test`
// builds every file in tests/ for the browser
#![cfg(not(target_arch = "wasm32"))]

mod common;

use base64::Engine as _;
use base64::engine::general_purpose::URL_SAFE_NO_PAD as B64;
use cdpr::design::{Forces, Load, PerActuator, TensionBounds, Tolerance};
use cdpr::link::{self, Compare, Embed, LinkState, View};
use cdpr::{AxialStiffness, Cable, Design, MapKind, Platform, Workspace, presets};
use common::cdpr;
use proptest::prelude::*;

fn full_view() -> View {
    View {
        maps: vec![MapKind::WrenchClosure, MapKind::Dexterity],
        compare: Some(Compare::Preset("fig4a".into())),
        pose: Some([0.25, 0.75]),
        phi: Some(0.1),
        embed: Embed {
            enabled: true,
            editors: false,
            editable: true,
        },
    }
}

/// Whether a design uses a field that only link v2 holds.
fn needs_v2(d: &Design) -> bool {
    d.forces.is_some()
        || d.cables.iter().any(|c| c.layer != 0)
        || d.workspace.phi_range.is_some()
        || d.workspace.nphi.is_some()
}

/// Whether a design uses a field that only link v3 holds (issue 16's sections).
fn needs_v3(d: &Design) -> bool {
    let f = d.forces.as_ref();
    f.is_some_and(|f| f.mass.is_some() || f.gravity.is_some()) || d.trajectory.is_some()
}

/// The version a link of `state` must have: v1 unless a design in it needs v2 or v3.
fn version_of(state: &LinkState) -> &'static str {
    let compare = match &state.view.compare {
        Some(Compare::Design(d)) => Some(&**d),
        _ => None,
    };
    let needs = |f: fn(&Design) -> bool| f(&state.design) || compare.is_some_and(f);
    if needs(needs_v3) {
        "v3."
    } else if needs(needs_v2) {
        "v2."
    } else {
        "v1."
    }
}

#[test]
fn every_preset_round_trips_and_stays_under_300_characters() {
    for p in presets::all() {
        for view in [View::default(), full_view()] {
            let state = LinkState {
                design: p.design.clone(),
                view,
            };
            let text = link::encode(&state);
            println!("{:8} {} characters: #{text}", p.id, text.len() + 1);
            assert!(text.starts_with(version_of(&state)), "{text}");
            // the `#` counts too; a v3 link (a path, a mass) holds the design file's JSON
            let cap = if text.starts_with("v3.") { 1500 } else { 300 };
            assert!(
                text.len() + 1 < cap,
                "{}: {} characters",
                p.id,
                text.len() + 1
            );
            assert_eq!(link::decode(&text).unwrap(), state, "{}", p.id);
            assert_eq!(link::decode(&format!("#{text}")).unwrap(), state);
            let url = format!("https://example.org/cdpr/index.html#{text}");
            assert_eq!(link::decode(&url).unwrap(), state);
        }
    }
}

#[test]
fn compare_design_round_trips() {
    let state = LinkState {
        design: presets::fig3b(),
        view: View {
            compare: Some(Compare::Design(Box::new(presets::rigid_parallelogram()))),
            ..View::default()
        },
    };
    let text = link::encode(&state);
    assert_eq!(link::decode(&text).unwrap(), state);
}

/// A link made by this encoder at the time v1 was frozen: fig3a, pose (0.5, 0.25), compare with
/// fig4a, maps dexterity and WCW. It must keep opening, whatever later versions add.
const FROZEN_V1: &str = "v1.AAIIAyRQYXJhbGxlbG9ncmFtLCAzIGFjdHVhdG9ycyAoRmlnLiAzYSkAIAAgICAgICAAIAAAAAAABzjAIAAgACBlZQECAAMCBWZpZzRhBAShAaIG";

#[test]
fn frozen_v1_link_still_opens() {
    let state = link::decode(FROZEN_V1).unwrap();
    assert_eq!(state.design, presets::fig3a());
    assert_eq!(
        state.view,
        View {
            maps: vec![MapKind::Dexterity, MapKind::WrenchClosure],
            compare: Some(Compare::Preset("fig4a".into())),
            pose: Some([0.5, 0.25]),
            phi: None,
            embed: Embed::default(),
        }
    );
}

#[test]
fn the_encoder_still_writes_the_frozen_text() {
    // The frozen state is small enough to be stored rather than deflated, so its text does not
    // depend on the compressor: the v1 encoder must keep writing exactly it.
    let state = link::decode(FROZEN_V1).unwrap();
    assert_eq!(link::encode(&state), FROZEN_V1);
}

#[test]
fn newer_and_unknown_versions_say_so() {
    // (v2 and v3 became versions this tool reads: v4 is the newer one now)
    let e = link::decode("#v4.AAAA").unwrap_err().to_string();
    assert!(e.contains("v4 link") && e.contains("newer"), "{e}");
    // a v3 link that is not JSON says so, as a link error
    let e = link::decode("#v3.AAAA").unwrap_err().to_string();
    assert!(
        e.starts_with("link: ") && e.contains("ask the sender"),
        "{e}"
    );
    for bad in ["", "#", "hello", "x1.AAAA", "#v1", "v.AA"] {
        let e = link::decode(bad).unwrap_err().to_string();
        assert!(e.starts_with("link: "), "{bad}: {e}");
        assert!(e.contains("ask the sender"), "{bad}: {e}");
    }
}

/// Unpacks a link into its body (inflating it if needed).
fn body_of(text: &str) -> Vec<u8> {
    let blob = B64.decode(text.split_once('.').unwrap().1).unwrap();
    match blob[0] {
        0 => blob[1..].to_vec(),
        1 => miniz_oxide::inflate::decompress_to_vec(&blob[1..]).unwrap(),
        m => panic!("mode {m}"),
    }
}

fn stored_link(body: &[u8]) -> String {
    let mut blob = vec![0u8];
    blob.extend_from_slice(body);
    format!("v1.{}", B64.encode(blob))
}

fn deflated_link(body: &[u8]) -> String {
    let mut blob = vec![1u8];
    blob.extend_from_slice(&miniz_oxide::deflate::compress_to_vec(body, 6));
    format!("v1.{}", B64.encode(blob))
}

#[test]
fn view_settings_of_a_newer_page_are_skipped() {
    let state = LinkState {
        design: presets::fig4b(),
        view: full_view(),
    };
    let mut body = body_of(&link::encode(&state));
    // tag 99 (unknown), 3 bytes of payload
    body.extend_from_slice(&[99, 3, 1, 2, 3]);
    assert_eq!(link::decode(&stored_link(&body)).unwrap(), state);
    assert_eq!(link::decode(&deflated_link(&body)).unwrap(), state);
    // an unknown map kind (index 9) is dropped, the known one kept
    let mut body = body_of(&link::encode(&LinkState::of(presets::fig4b())));
    body.extend_from_slice(&[1, 2, 9, 2]);
    let got = link::decode(&stored_link(&body)).unwrap();
    assert_eq!(got.view.maps, vec![MapKind::StiffnessMagnitude]);
}

#[test]
fn decimal_coordinates_take_few_bytes() {
    // fig4b: 4 cables at 0/1, C = I, one stiffness, the unit square, 101 x 101
    let mut d = presets::fig4b();
    d.name.clear();
    let body = body_of(&link::encode(&LinkState::of(d.clone())));
    // flags, k, m, 8 one-byte coordinates, 2 bytes of C bits, E S, 4 workspace bounds, nx, ny
    assert_eq!(body.len(), 1 + 1 + 1 + 8 + 2 + 1 + 4 + 1 + 1);
    // 0.125 and -2.5 take two bytes each instead of one, a value with no short decimal form
    // nine instead of one
    d.cables[0].base = [0.125, -2.5];
    d.cables[1].base = [std::f64::consts::PI, 1.0];
    let body2 = body_of(&link::encode(&LinkState::of(d.clone())));
    assert_eq!(body2.len(), body.len() + 2 + 8);
    assert_eq!(
        link::decode(&link::encode(&LinkState::of(d.clone())))
            .unwrap()
            .design,
        d
    );
}

#[test]
fn negative_zero_and_extreme_numbers_survive() {
    let mut d = presets::fig4a();
    d.cables[0].base = [-0.0, 1.0e-300];
    d.cables[1].base = [999_999.999_999, -1.0e6];
    d.axial_stiffness = AxialStiffness::PerActuator(vec![1.0e15, 5e-324, 0.1]);
    d.workspace.phi = -0.0;
    let s = LinkState::of(d.clone());
    let back = link::decode(&link::encode(&s)).unwrap();
    assert_eq!(back, s);
    assert_eq!(back.design.cables[0].base[0].to_bits(), (-0.0f64).to_bits());
    assert_eq!(back.design.workspace.phi.to_bits(), (-0.0f64).to_bits());
}

#[test]
fn invalid_designs_in_links_are_refused_with_the_field() {
    let mut d = presets::fig4a();
    d.workspace.nx = 0;
    let e = link::decode(&link::encode(&LinkState::of(d)))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("workspace.nx") && e.contains("ask the sender"),
        "{e}"
    );
    let mut d = presets::fig4a();
    d.transmission[2] = vec![0, 0, 0];
    let e = link::decode(&link::encode(&LinkState::of(d)))
        .unwrap_err()
        .to_string();
    assert!(e.contains("transmission[2]"), "{e}");
}

#[test]
fn hostile_counts_are_refused_before_allocating() {
    // flags 0, k = 2^60 (varint), m = 1
    let mut body = vec![0u8];
    body.extend_from_slice(&[0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x10]);
    body.push(1);
    let e = link::decode(&stored_link(&body)).unwrap_err().to_string();
    assert!(e.contains("cables") && e.contains("cap of 64"), "{e}");
    // a name claiming 10^9 bytes
    let body = [2u8, 1, 1, 0x80, 0x94, 0xeb, 0xdc, 0x03];
    let e = link::decode(&stored_link(&body)).unwrap_err().to_string();
    assert!(e.contains("name") && e.contains("cap"), "{e}");
    // an 11-byte varint
    let body = [
        0u8, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x01,
    ];
    let e = link::decode(&stored_link(&body)).unwrap_err().to_string();
    assert!(e.contains("too long"), "{e}");
}

#[test]
fn a_deflate_bomb_is_refused() {
    let zeros = vec![0u8; 8 << 20];
    let text = deflated_link(&zeros);
    assert!(text.len() < 40_000, "{}", text.len());
    let e = link::decode(&text).unwrap_err().to_string();
    assert!(e.contains("expands past"), "{e}");
    // and a text longer than the cap is refused before decoding
    let e = link::decode(&format!("v1.{}", "A".repeat(100_000)))
        .unwrap_err()
        .to_string();
    assert!(e.contains("characters long"), "{e}");
}

#[test]
fn every_prefix_and_every_flipped_byte_of_a_link_is_handled() {
    let state = LinkState {
        design: presets::rigid_parallelogram(),
        view: full_view(),
    };
    let text = link::encode(&state);
    for n in 0..text.len() {
        let _ = link::decode(&text[..n]);
    }
    let body = body_of(&text);
    let mut refused = 0;
    for i in 0..body.len() {
        for bit in 0..8 {
            let mut b = body.clone();
            b[i] ^= 1 << bit;
            if link::decode(&stored_link(&b)).is_err() {
                refused += 1;
            }
        }
    }
    // most flips still give some valid design (a coordinate changes), but some must be caught
    assert!(refused > 0);
}

fn arb_number() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-2000i64..2000).prop_map(|v| v as f64 / 100.0),
        (-1.0e6f64..1.0e6),
        Just(0.0),
        Just(-0.0),
    ]
}

prop_compose! {
    fn arb_design()(
        k in 1usize..=16,
        rigid in any::<bool>(),
        name in "\\PC{0,40}",
        seed in prop::collection::vec(any::<u8>(), 80),
        coords in prop::collection::vec(arb_number(), 16 * 4),
        stiff in prop::collection::vec(0.001f64..1.0e6, 16),
        per_actuator in any::<bool>(),
        ws in (arb_number(), 0.01f64..5.0, arb_number(), 0.01f64..5.0, arb_number()),
        nx in 1usize..=300, ny in 1usize..=300,
        char_length in prop::option::of(0.01f64..10.0),
    ) -> Design {
        let m = 1 + seed[0] as usize % k;
        let cables: Vec<Cable> = (0..k).map(|j| Cable {
            base: [coords[4 * j], coords[4 * j + 1]],
            platform: if rigid || seed[j + 1] % 3 == 0 {
                Some(if rigid { [coords[4 * j + 2], coords[4 * j + 3]] } else { [0.0, 0.0] })
            } else {
                None
            },
            layer: 0,
        }).collect();
        // actuator j drives cable j for j < m; the others go to a seeded actuator, some to two
        let mut transmission = vec![vec![0u8; k]; m];
        for j in 0..k {
            let i = if j < m { j } else { seed[j + 17] as usize % m };
            transmission[i][j] = 1;
            if seed[j + 33] % 5 == 0 {
                transmission[seed[j + 49] as usize % m][j] = 1;
            }
        }
        Design {
            name,
            platform: if rigid { Platform::Rigid } else { Platform::Point },
            cables,
            transmission,
            axial_stiffness: if per_actuator {
                AxialStiffness::PerActuator(stiff[..m].to_vec())
            } else {
                AxialStiffness::Uniform(stiff[0])
            },
            workspace: Workspace {
                x: [ws.0, ws.0 + ws.1],
                y: [ws.2, ws.2 + ws.3],
                phi: ws.4 / 1000.0,
                nx,
                ny,
                phi_range: None,
                nphi: None,
            },
            characteristic_length: if rigid { char_length.or(Some(0.1)) } else { char_length },
            forces: None,
            trajectory: None,
            synthesis: None,
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn random_designs_round_trip(design in arb_design(), pose in prop::option::of((arb_number(), arb_number())), embed in any::<u8>()) {
        prop_assume!(design.validate().is_ok());
        let state = LinkState {
            design,
            view: View {
                pose: pose.map(|(x, y)| [x, y]),
                embed: Embed { enabled: embed & 1 != 0, editors: embed & 2 != 0, editable: embed & 4 != 0 },
                ..View::default()
            },
        };
        let text = link::encode(&state);
        prop_assert!(text.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_' || b == b'.'));
        let back = link::decode(&text).unwrap();
        prop_assert_eq!(back, state);
    }
}

// ---------------------------------------------------------------------------------------
// v2: the forces section, layers and the orientation range

/// `d` in a vertical plane with 5 kg on it: tensions 5..80 N, a +-2 N tolerance box.
fn payload(mut d: Design) -> Design {
    d.forces = Some(Forces {
        mass: None,
        gravity: None,
        tension: TensionBounds {
            min: PerActuator::Uniform(5.0),
            max: PerActuator::Uniform(80.0),
        },
        load: Load {
            force: [0.0, -9.81 * 5.0],
            at: None,
            moment: None,
        },
        tolerance: Tolerance {
            force: [2.0, 2.0],
            moment: None,
        },
    });
    d
}

/// rigid8p with everything the forces section holds: per-actuator bounds, a load acting off
/// the reference point, a pure moment, a tolerance box with a moment.
fn rigid_load() -> Design {
    let mut d = presets::rigid_parallelogram();
    d.forces = Some(Forces {
        mass: None,
        gravity: None,
        tension: TensionBounds {
            min: PerActuator::List(vec![5.0, 5.0, 2.5, 0.0]),
            max: PerActuator::Uniform(50.0),
        },
        load: Load {
            force: [1.5, -49.05],
            at: Some([0.04, -0.01]),
            moment: Some(-0.25),
        },
        tolerance: Tolerance {
            force: [2.0, 0.5],
            moment: Some(0.5),
        },
    });
    d
}

/// rigid4x with its crossing cables on two layers and an orientation range.
fn layered_rigid() -> Design {
    let mut d = presets::rigid_traditional();
    d.cables[0].layer = 1;
    d.cables[2].layer = 1;
    d.workspace.phi_range = Some([-0.5, 0.5]);
    d.workspace.nphi = Some(21);
    d
}

#[test]
fn designs_with_new_fields_round_trip_as_v2_and_stay_short() {
    let mut with_forces = presets::rigid_parallelogram();
    with_forces.forces = rigid_load().forces;
    let designs = [
        ("fig3a + load", payload(presets::fig3a())),
        ("fig3b + load", payload(presets::fig3b())),
        ("fig4b + load", payload(presets::fig4b())),
        ("rigid8p + load", rigid_load()),
        ("rigid4x layers", layered_rigid()),
    ];
    for (what, design) in designs {
        for view in [View::default(), full_view()] {
            let state = LinkState {
                design: design.clone(),
                view,
            };
            let text = link::encode(&state);
            println!("{what:15} {} characters: #{text}", text.len() + 1);
            assert!(text.starts_with("v2."), "{text}");
            assert!(
                text.len() + 1 < 300,
                "{what}: {} characters",
                text.len() + 1
            );
            assert_eq!(link::decode(&text).unwrap(), state, "{what}");
        }
    }
    // the preset's own link is unchanged: v1
    let plain = link::encode(&LinkState::of(presets::rigid_parallelogram()));
    assert!(plain.starts_with("v1."), "{plain}");
}

#[test]
fn a_compare_design_with_forces_makes_the_link_v2() {
    let state = LinkState {
        design: presets::fig3a(),
        view: View {
            compare: Some(Compare::Design(Box::new(rigid_load()))),
            ..View::default()
        },
    };
    let text = link::encode(&state);
    assert!(text.starts_with("v2."), "{text}");
    assert_eq!(link::decode(&text).unwrap(), state);
}

/// The v2 link of a design with no new field: the v1 body with one zero byte (the extension's
/// flags) after the design.
fn v2_of_plain(d: &Design) -> Vec<u8> {
    let v1 = body_of(&link::encode(&LinkState::of(d.clone())));
    let mut body = v1.clone();
    body.push(0);
    body
}

fn stored_v2(body: &[u8]) -> String {
    let mut blob = vec![0u8];
    blob.extend_from_slice(body);
    format!("v2.{}", B64.encode(blob))
}

#[test]
fn v2_costs_one_byte_for_a_design_without_new_fields() {
    // rigid4x carries layers and an orientation range, the force presets forces: their links
    // are v2
    let (plain, extended): (Vec<_>, Vec<_>) = presets::all()
        .into_iter()
        .partition(|p| !needs_v2(&p.design));
    assert!(extended.iter().any(|p| p.id == "rigid4x"));
    for p in &extended {
        let text = link::encode(&LinkState::of(p.design.clone()));
        let v = if needs_v3(&p.design) { "v3." } else { "v2." };
        assert!(text.starts_with(v), "{}: {text}", p.id);
    }
    for p in plain {
        let body = v2_of_plain(&p.design);
        let state = link::decode(&stored_v2(&body)).unwrap();
        assert_eq!(state, LinkState::of(p.design.clone()), "{}", p.id);
        // the encoder keeps writing v1 for it, which is shorter by that byte
        let v1 = link::encode(&LinkState::of(p.design.clone()));
        assert!(v1.starts_with("v1."));
        // the v2 body is never deflated here; stored v1 and v2 differ by at most 2 characters
        if body_of(&v1).len() + 1 == B64.decode(&v1[3..]).unwrap().len() {
            assert!(stored_v2(&body).len() <= v1.len() + 2, "{}", p.id);
        }
    }
}

/// A link made by this encoder when v2 was frozen: rigid4x without its name, per-actuator
/// minimum tensions [5, 4, 2.5, 0], maximum 50, load [1.5, -49.05] at [0.04, -0.01] with a
/// moment of -0.25, tolerance [2, 0.5] and 0.5, cables 2 and 3 on layers 1 and 3, phi range
/// [-0.5, 0.5] in 21 steps; pose (0.5, 0.25). It must keep opening, whatever later versions
/// add.
const FROZEN_V2: &str = "v2.ASWJwQmAMBAEd80REISg4D_pxGZShiBiA6YCL5X4tgs78TDLznxmFEG0AQiVleWnOR0xaWfPOYAOJ5XzKhc3qsc9vK48_c6p-EUtiSir_wA";

fn frozen_v2_state() -> LinkState {
    let mut d = presets::rigid_traditional();
    d.name.clear();
    d.forces = rigid_load().forces;
    if let Some(f) = &mut d.forces {
        f.tension.min = PerActuator::List(vec![5.0, 4.0, 2.5, 0.0]);
    }
    // the layers of the frozen link, whatever the preset's own
    for (c, layer) in d.cables.iter_mut().zip([0, 1, 3, 0]) {
        c.layer = layer;
    }
    d.workspace.phi_range = Some([-0.5, 0.5]);
    d.workspace.nphi = Some(21);
    LinkState {
        design: d,
        view: View {
            pose: Some([0.5, 0.25]),
            ..View::default()
        },
    }
}

#[test]
fn frozen_v2_link_still_opens() {
    let state = link::decode(FROZEN_V2).unwrap();
    assert_eq!(state, frozen_v2_state());
    // the fields, one by one, as a reader of the format would check them
    let f = state.design.forces.as_ref().unwrap();
    assert_eq!(f.tension.min, PerActuator::List(vec![5.0, 4.0, 2.5, 0.0]));
    assert_eq!(f.load.at, Some([0.04, -0.01]));
    let layers: Vec<u32> = state.design.cables.iter().map(|c| c.layer).collect();
    assert_eq!(layers, [0, 1, 3, 0]);
}

#[test]
fn the_encoder_still_writes_the_frozen_v2_body() {
    // The frozen link is deflated (rigid4x's repeated coordinates compress by 2 bytes), so
    // its text depends on the compressor's version; its body must not change.
    let text = link::encode(&frozen_v2_state());
    assert!(text.starts_with("v2."));
    assert_eq!(body_of(&text), body_of(FROZEN_V2));
    assert_eq!(body_of(FROZEN_V2).len(), 81);
}

#[test]
fn hostile_v2_extensions_are_refused() {
    let plain = v2_of_plain(&presets::rigid_parallelogram());
    let with = |ext: &[u8]| {
        let mut b = plain[..plain.len() - 1].to_vec();
        b.extend_from_slice(ext);
        link::decode(&stored_v2(&b)).unwrap_err().to_string()
    };
    // an extension flag from the future
    let e = with(&[16]);
    assert!(
        e.contains("does not know") && e.contains("ask the sender"),
        "{e}"
    );
    // forces: a forces flag from the future; 10^9 minimum tensions; a cut-short section
    let e = with(&[8, 128]);
    assert!(e.contains("does not know"), "{e}");
    let e = with(&[8, 1, 0x80, 0x94, 0xeb, 0xdc, 0x03]);
    assert!(
        e.contains("minimum tensions") && e.contains("cap of 32"),
        "{e}"
    );
    let e = with(&[8, 0, 0x50]);
    assert!(e.contains("ends too early"), "{e}");
    // 2^40 orientations; a layer of 2^40; a layer of 65 (above the cap: validation names it)
    let e = with(&[4, 0x80, 0x80, 0x80, 0x80, 0x80, 0x20]);
    assert!(e.contains("orientations") && e.contains("cap"), "{e}");
    let mut layers = vec![1u8];
    layers.extend_from_slice(&[0x80, 0x80, 0x80, 0x80, 0x80, 0x20]);
    layers.extend_from_slice(&[0; 7]);
    let e = with(&layers);
    assert!(e.contains("layer"), "{e}");
    let mut layers = vec![1u8, 65];
    layers.extend_from_slice(&[0; 7]);
    let e = with(&layers);
    assert!(e.contains("cables[0].layer"), "{e}");
    // a NaN tension bound (raw f64) reaches validation, which names the field
    let mut nan = vec![8u8, 0, 15];
    nan.extend_from_slice(&f64::NAN.to_le_bytes());
    nan.push(0x20);
    let e = with(&nan);
    assert!(e.contains("forces.tension.min"), "{e}");
    // load.at on a point platform: refused by validation, at the field
    let plain = v2_of_plain(&presets::fig3a());
    let mut b = plain[..plain.len() - 1].to_vec();
    // forces flags: load.at; min 5 (zigzag 10, exponent 0: varint 160), max 50, at [1, 1]
    b.extend_from_slice(&[8, 8, 0xa0, 0x01, 0xc0, 0x0c, 0x20, 0x20]);
    let e = link::decode(&stored_v2(&b)).unwrap_err().to_string();
    assert!(e.contains("forces.load.at"), "{e}");
}

#[test]
fn every_prefix_and_every_flipped_byte_of_a_v2_link_is_handled() {
    let state = LinkState {
        design: rigid_load(),
        view: View {
            compare: Some(Compare::Design(Box::new(layered_rigid()))),
            ..full_view()
        },
    };
    let text = link::encode(&state);
    assert!(text.starts_with("v2."));
    for n in 0..text.len() {
        let _ = link::decode(&text[..n]);
    }
    let body = body_of(&text);
    let (mut refused, mut accepted) = (0, 0);
    for i in 0..body.len() {
        for bit in 0..8 {
            let mut b = body.clone();
            b[i] ^= 1 << bit;
            match link::decode(&stored_v2(&b)) {
                Ok(s) => {
                    accepted += 1;
                    assert_eq!(link::decode(&link::encode(&s)).unwrap(), s);
                }
                Err(_) => refused += 1,
            }
        }
    }
    assert!(refused > 0 && accepted > 0, "{refused} {accepted}");
}

/// Raw material for a forces section, fitted to a design by [`fit_forces`].
type RawForces = (
    Vec<f64>,
    Vec<f64>,
    (bool, bool),
    (f64, f64),
    Option<(f64, f64)>,
    Option<f64>,
    Option<(f64, f64)>,
    Option<f64>,
);

fn arb_raw_forces() -> impl Strategy<Value = RawForces> {
    (
        prop::collection::vec(0.0f64..20.0, 16),
        prop::collection::vec(0.01f64..200.0, 16),
        (any::<bool>(), any::<bool>()),
        (arb_number(), arb_number()),
        prop::option::of((arb_number(), arb_number())),
        prop::option::of(arb_number()),
        prop::option::of((0.0f64..10.0, 0.0f64..10.0)),
        prop::option::of(0.0f64..5.0),
    )
}

/// A valid forces section for m actuators (at and moments only on a rigid platform).
fn fit_forces(raw: RawForces, m: usize, rigid: bool) -> Forces {
    let (mins, spans, lists, force, at, moment, tol, tol_moment) = raw;
    let min_of = |i: usize| mins[if lists.0 { i } else { 0 }];
    let top = (0..m).map(min_of).fold(0.0f64, f64::max);
    Forces {
        mass: None,
        gravity: None,
        tension: TensionBounds {
            min: if lists.0 {
                PerActuator::List(mins[..m].to_vec())
            } else {
                PerActuator::Uniform(mins[0])
            },
            max: if lists.1 {
                PerActuator::List((0..m).map(|i| min_of(i) + spans[i]).collect())
            } else {
                PerActuator::Uniform(top + spans[0])
            },
        },
        load: Load {
            force: [force.0, force.1],
            at: at.filter(|_| rigid).map(|(x, y)| [x / 1000.0, y / 1000.0]),
            moment: moment.filter(|_| rigid),
        },
        tolerance: Tolerance {
            force: tol.map_or([0.0, 0.0], |(x, y)| [x, y]),
            moment: tol_moment.filter(|_| rigid),
        },
    }
}

/// [`arb_design`] with, now and then, forces, layers and an orientation range.
fn arb_design_v2() -> impl Strategy<Value = Design> {
    (
        arb_design(),
        prop::option::of(arb_raw_forces()),
        prop::collection::vec(prop_oneof![3 => Just(0u32), 1 => 0u32..=64], 16),
        prop::option::of((-1.0f64..1.0, 0.01f64..3.0, 2usize..=21)),
    )
        .prop_map(|(mut d, forces, layers, range)| {
            let (m, rigid) = (d.transmission.len(), d.platform == Platform::Rigid);
            d.forces = forces.map(|raw| fit_forces(raw, m, rigid));
            for (c, l) in d.cables.iter_mut().zip(layers) {
                c.layer = l;
            }
            if let (true, Some((lo, span, n))) = (rigid, range) {
                d.workspace.phi_range = Some([lo, lo + span]);
                d.workspace.nphi = Some(n);
            }
            d
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn random_v2_designs_round_trip(design in arb_design_v2(), compare in prop::option::of(arb_design_v2())) {
        prop_assume!(design.validate().is_ok());
        let compare = compare.filter(|c| c.validate().is_ok());
        let state = LinkState {
            design,
            view: View {
                compare: compare.map(|c| Compare::Design(Box::new(c))),
                ..View::default()
            },
        };
        let text = link::encode(&state);
        prop_assert!(text.starts_with(version_of(&state)));
        prop_assert!(text.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_' || b == b'.'));
        let back = link::decode(&text).unwrap();
        prop_assert_eq!(back, state);
    }
}

#[test]
fn command_line_link_and_unlink() {
    let with_new_fields = [payload(presets::fig3b()), layered_rigid(), rigid_load()];
    let designs = presets::all().into_iter().map(|p| p.design);
    for design in designs.chain(with_new_fields) {
        let (code, out, err) = cdpr(&["link", "-"], design.to_json());
        assert_eq!((code, err.as_str()), (0, ""));
        let fragment = out.trim();
        let version = version_of(&LinkState::of(design.clone()));
        assert!(fragment.starts_with(&format!("#{version}")), "{fragment}");
        assert_eq!(
            fragment,
            format!("#{}", link::encode(&LinkState::of(design.clone())))
        );
        let (code, back, _) = cdpr(&["unlink", fragment], "");
        assert_eq!(code, 0);
        assert_eq!(Design::from_json(&back).unwrap(), design);
    }
    let (_, out, _) = cdpr(
        &["link", "-", "--url", "https://example.org/cdpr/"],
        presets::fig4a().to_json(),
    );
    assert!(out.starts_with("https://example.org/cdpr/#v1."), "{out}");
    let (_, state, _) = cdpr(&["unlink", out.trim(), "--state"], "");
    let state: LinkState = serde_json::from_str(&state).unwrap();
    assert_eq!(state, LinkState::of(presets::fig4a()));
    // a bad link: exit status 2 and the decoder's one line
    let (code, out, err) = cdpr(&["unlink", "#v1.@@@"], "");
    assert_eq!((code, out.as_str()), (2, ""));
    assert!(
        err.starts_with("cdpr: link: ") && err.contains("ask the sender"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1);
}
