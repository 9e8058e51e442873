//! The paper's four designs (Figs. 3a, 3b, 4a, 4b with c = d = 1 m and the C matrices of
//! ERRATA.md), rigid-platform designs of ours, two of them carrying a load (issue 9), and the
//! paper's Table 1.
//!
//! Entry points: [`all`], [`requirements`], [`get`], [`TABLE1`].

use crate::design::{
    AxialStiffness, Cable, Design, Forces, Load, PerActuator, Platform, TensionBounds, Tolerance,
    Workspace,
};

/// A named preset.
#[derive(Debug, Clone)]
pub struct Preset {
    /// Short id used on the command line and in links, e.g. `fig3a`.
    pub id: &'static str,
    /// The design.
    pub design: Design,
}

/// One row of the paper's Table 1.
#[derive(Debug, Clone, Copy)]
pub struct Table1Row {
    /// Preset id.
    pub id: &'static str,
    /// "Fully-constrained" or "Redundant".
    pub category: &'static str,
    /// "Proposed" or "Traditional".
    pub design: &'static str,
    /// GDI, GSI, GSM, WCW as printed.
    pub values: [f64; 4],
}

/// Table 1 of the paper, as printed.
pub const TABLE1: [Table1Row; 4] = [
    Table1Row {
        id: "fig3a",
        category: "Fully-constrained",
        design: "Proposed",
        values: [0.76, 0.47, 4.50, 0.66],
    },
    Table1Row {
        id: "fig4a",
        category: "Fully-constrained",
        design: "Traditional",
        values: [0.68, 0.31, 1.31, 0.50],
    },
    Table1Row {
        id: "fig3b",
        category: "Redundant",
        design: "Proposed",
        values: [0.87, 0.83, 3.10, 1.00],
    },
    Table1Row {
        id: "fig4b",
        category: "Redundant",
        design: "Traditional",
        values: [0.82, 0.45, 2.80, 1.00],
    },
];

const C: f64 = 1.0;
const D: f64 = 1.0;

/// A design of unit axial stiffness on a 101 x 101 grid of `x` x `y` at phi = 0, without
/// orientation range, characteristic length or forces: what every preset starts from.
fn design(
    name: &str,
    platform: Platform,
    cables: Vec<Cable>,
    transmission: Vec<Vec<u8>>,
    [x, y]: [[f64; 2]; 2],
) -> Design {
    Design {
        name: name.to_string(),
        platform,
        cables,
        transmission,
        axial_stiffness: AxialStiffness::Uniform(1.0),
        workspace: Workspace {
            x,
            y,
            phi: 0.0,
            nx: 101,
            ny: 101,
            phi_range: None,
            nphi: None,
        },
        characteristic_length: None,
        forces: None,
        trajectory: None,
        synthesis: None,
    }
}

/// A point-platform preset over the whole frame.
fn point_design(name: &str, bases: &[[f64; 2]], transmission: Vec<Vec<u8>>) -> Design {
    let cables = bases
        .iter()
        .map(|&base| Cable {
            base,
            platform: None,
            layer: 0,
        })
        .collect();
    design(
        name,
        Platform::Point,
        cables,
        transmission,
        [[0.0, C], [0.0, D]],
    )
}

/// Fig. 3a: eight cables in parallelogram pairs, three actuators (eq. 6, ERRATA 1).
pub fn fig3a() -> Design {
    point_design(
        "Parallelogram, 3 actuators (Fig. 3a)",
        &PAIRED_ANCHORS,
        vec![
            vec![1, 1, 1, 0, 0, 0, 0, 0],
            vec![0, 0, 0, 1, 1, 1, 0, 0],
            vec![0, 0, 0, 0, 0, 0, 1, 1],
        ],
    )
}

/// Fig. 3b: the same eight cables, four actuators (eq. 7, ERRATA 2).
pub fn fig3b() -> Design {
    point_design(
        "Parallelogram, 4 actuators (Fig. 3b)",
        &PAIRED_ANCHORS,
        vec![
            vec![0, 1, 1, 0, 0, 0, 0, 0],
            vec![0, 0, 0, 1, 1, 0, 0, 0],
            vec![0, 0, 0, 0, 0, 1, 1, 0],
            vec![1, 0, 0, 0, 0, 0, 0, 1],
        ],
    )
}

/// ERRATA 5: cables 1, 2 at (0, d); 3, 4 at (c, d); 5, 6 at (c, 0); 7, 8 at (0, 0).
const PAIRED_ANCHORS: [[f64; 2]; 8] = [
    [0.0, D],
    [0.0, D],
    [C, D],
    [C, D],
    [C, 0.0],
    [C, 0.0],
    [0.0, 0.0],
    [0.0, 0.0],
];

fn identity(m: usize) -> Vec<Vec<u8>> {
    (0..m)
        .map(|i| (0..m).map(|j| (i == j) as u8).collect())
        .collect()
}

/// Fig. 4a: the traditional triangle, three cables, C = I.
pub fn fig4a() -> Design {
    point_design(
        "Traditional, 3 actuators (Fig. 4a)",
        &[[0.0, D], [C, D], [C / 2.0, 0.0]],
        identity(3),
    )
}

/// Fig. 4b: the traditional square, four cables, C = I.
pub fn fig4b() -> Design {
    point_design(
        "Traditional, 4 actuators (Fig. 4b)",
        &[[0.0, D], [C, D], [C, 0.0], [0.0, 0.0]],
        identity(4),
    )
}

/// Ours: a rigid platform held by four crossed parallelogram pairs, one actuator each, in a
/// 1 m square frame. Each pair leaves a top (bottom) corner of the frame and crosses to the
/// opposite side of the platform; its two base anchors are 0.1 m apart along the frame edge
/// and its two platform points 0.1 m apart the same way, so the pair stays a parallelogram.
pub fn rigid_parallelogram() -> Design {
    let h = 0.05;
    let s = 0.1;
    // (base anchor, platform point, offset of the pair's second cable)
    let pairs: [([f64; 2], [f64; 2], f64); 4] = [
        ([0.0, D], [h, h], s),
        ([C, D], [-h, h], -s),
        ([C, 0.0], [-h, -h], -s),
        ([0.0, 0.0], [h, -h], s),
    ];
    let mut cables = Vec::new();
    for (a, b, d) in pairs {
        cables.push(Cable {
            base: a,
            platform: Some(b),
            layer: 0,
        });
        cables.push(Cable {
            base: [a[0] + d, a[1]],
            platform: Some([b[0] + d, b[1]]),
            layer: 0,
        });
    }
    rigid_design(
        "Rigid platform, 4 crossed parallelogram pairs",
        cables,
        (0..4)
            .map(|i| (0..8).map(|j| (j / 2 == i) as u8).collect())
            .collect(),
    )
}

/// The traditional counterpart of [`rigid_parallelogram`]: four single crossed cables to the
/// corners of a 0.1 m square platform, C = I. Cables 1 and 2 cross above the platform and 3
/// and 4 below it, so 1 and 3 run on layer 1 (a plane in front of 2 and 4): then no two cables
/// touch anywhere in the workspace at phi = 0. Its maps carry an orientation range of
/// +-0.5 rad in 21 steps: wrench closure holds at some orientation everywhere, at all of them
/// on about nine tenths of the grid.
pub fn rigid_traditional() -> Design {
    let h = 0.05;
    let ends: [([f64; 2], [f64; 2]); 4] = [
        ([0.0, D], [h, h]),
        ([C, D], [-h, h]),
        ([C, 0.0], [-h, -h]),
        ([0.0, 0.0], [h, -h]),
    ];
    let mut d = rigid_design(
        "Rigid platform, 4 crossed cables",
        ends.iter()
            .enumerate()
            .map(|(j, &(base, b))| Cable {
                base,
                platform: Some(b),
                layer: (j % 2 == 0) as u32,
            })
            .collect(),
        identity(4),
    );
    d.workspace.phi_range = Some([-0.5, 0.5]);
    d.workspace.nphi = Some(21);
    d
}

/// A rigid-platform preset over the frame less a 0.1 m margin (where the platform fits).
fn rigid_design(name: &str, cables: Vec<Cable>, transmission: Vec<Vec<u8>>) -> Design {
    design(
        name,
        Platform::Rigid,
        cables,
        transmission,
        [[0.1, 0.9], [0.1, 0.9]],
    )
}

/// Standard gravity, m/s^2: a payload of m kg weighs [0, -G m] in a vertical plane.
const G: f64 = 9.81;

/// Fig. 3b's cables in a vertical plane carrying a 5 kg payload (49.05 N down) with motors
/// that hold each actuator's tension between 5 N (cables kept taut) and 80 N, and a
/// disturbance box of +-2 N each way. The robot cannot hold the load near the top edge (the
/// upper cables pull almost sideways there) nor near the sides: 65 % of the frame is
/// wrench-feasible (WFW 0.653 on its 101 x 101 grid, mean capacity margin 44.3 N).
pub fn payload_3b() -> Design {
    carrying_5kg(
        fig3b(),
        "Fig. 3b carrying 5 kg, tensions 5..80 N",
        80.0,
        None,
        None,
    )
}

/// [`rigid_parallelogram`] in a vertical plane carrying 5 kg whose centre of mass sits 0.04 m
/// to the right of the platform's reference point (so the weight also turns the platform:
/// -1.96 N m at phi = 0), tensions 5..50 N, a tolerance of +-2 N and +-0.5 N m. The
/// wrench-feasible workspace (WFW 0.697 on its 101 x 101 grid, mean capacity margin 30.9 N)
/// loses the top band, more of it on the right: the moment makes it lopsided.
pub fn rigid_parallelogram_load() -> Design {
    carrying_5kg(
        rigid_parallelogram(),
        "Rigid 4 parallelogram pairs carrying 5 kg off centre",
        50.0,
        Some([0.04, 0.0]),
        Some(0.5),
    )
}

/// `d` renamed `name`, in a vertical plane carrying 5 kg whose centre of mass sits at `at`
/// (platform frame; the reference point when `None`), each actuator's tension within
/// 5..`max` N, a tolerance of +-2 N each way and +-`moment` N m.
fn carrying_5kg(
    mut d: Design,
    name: &str,
    max: f64,
    at: Option<[f64; 2]>,
    moment: Option<f64>,
) -> Design {
    d.name = name.to_string();
    d.forces = Some(Forces {
        mass: None,
        gravity: None,
        tension: TensionBounds {
            min: PerActuator::Uniform(5.0),
            max: PerActuator::Uniform(max),
        },
        load: Load {
            force: [0.0, -G * 5.0],
            at,
            moment: None,
        },
        tolerance: Tolerance {
            force: [2.0, 2.0],
            moment,
        },
    });
    d
}

/// [`payload_3b`] with its 5 kg as a mass under gravity (issue 16; `forces.load` is then
/// empty: the weight is not entered twice) and a path over 2 s: from the lower left corner of
/// its workspace (0.15, 0.1) to the lower right (0.85, 0.1) in 1.6 s, then up the right side
/// to (0.85, 0.8) in 0.4 s, quintic, at rest at every waypoint, sampled every 10 ms. Lifting
/// the payload that fast needs up to 5 kg x 25 m/s^2 more from the cables: the path is not
/// wrench-feasible from t = 1.664 s to 1.770 s (the capacity margin falls to -19 N), where
/// the same path ten times slower keeps a margin of at least 8.2 N.
pub fn payload_3b_move() -> Design {
    use crate::design::Mass;
    use crate::motion::{Interpolation, Trajectory, Waypoint};
    let mut d = payload_3b();
    d.name = "Fig. 3b moving 5 kg, tensions 5..80 N".to_string();
    if let Some(f) = &mut d.forces {
        f.load = Load::default();
        f.mass = Some(Mass {
            mass: 5.0,
            inertia: None,
            com: None,
        });
        f.gravity = Some([0.0, -G]);
    }
    let point = |t: f64, pose: [f64; 2]| Waypoint {
        t,
        pose: pose.to_vec(),
        velocity: None,
        acceleration: None,
    };
    d.trajectory = Some(Trajectory {
        interpolation: Interpolation::Quintic,
        time_step: 0.01,
        points: vec![
            point(0.0, [0.15, 0.1]),
            point(1.6, [0.85, 0.1]),
            point(2.0, [0.85, 0.8]),
        ],
    });
    d
}

/// The requirement of issue 17 on Fig. 3b's frame: payload3b's motors (5..80 N per actuator)
/// and 5 kg load with its +-2 N tolerance, each of the eight anchors free along a frame edge
/// its Fig. 3b anchor sits on (cables 1, 3 along the top, 4, 6 the right, 5, 7 the bottom,
/// 2, 8 the left edge), any C with 4 actuators, anchors at least 0.02 m apart, and the
/// central region [0.3, 0.7] x [0.3, 0.7]. The design itself is payload3b, so that
/// `cdpr synth` starts from (and compares with) Fig. 3b.
pub fn synth_3b() -> Design {
    use crate::synthesis::spec::{
        Actuators, Box2, Budget, Objective, Region, Require, Synthesis, TransmissionChoice,
        TransmissionKind,
    };
    let mut d = payload_3b();
    d.name = "Synthesis on Fig. 3b's frame: 5 kg, 4 actuators".to_string();
    let top = Box2 {
        x: [0.0, C],
        y: [D, D],
    };
    let bottom = Box2 {
        x: [0.0, C],
        y: [0.0, 0.0],
    };
    let left = Box2 {
        x: [0.0, 0.0],
        y: [0.0, D],
    };
    let right = Box2 {
        x: [C, C],
        y: [0.0, D],
    };
    d.synthesis = Some(Synthesis {
        region: Region {
            x: [0.3, 0.7],
            y: [0.3, 0.7],
            phi_range: None,
        },
        anchors: vec![top, left, top, right, bottom, right, bottom, left],
        platform: None,
        actuators: Some(Actuators::Count(4)),
        transmission: TransmissionChoice::Kind(TransmissionKind::Any),
        objective: Some(Objective::Capacity),
        require: Require {
            interference_free: false,
            min_anchor_spacing: 0.02,
        },
        budget: Some(Budget {
            evaluations: 200_000,
        }),
        seed: 1,
    });
    d
}

/// Every preset, the paper's first.
pub fn all() -> Vec<Preset> {
    vec![
        Preset {
            id: "fig3a",
            design: fig3a(),
        },
        Preset {
            id: "fig3b",
            design: fig3b(),
        },
        Preset {
            id: "fig4a",
            design: fig4a(),
        },
        Preset {
            id: "fig4b",
            design: fig4b(),
        },
        Preset {
            id: "rigid8p",
            design: rigid_parallelogram(),
        },
        Preset {
            id: "rigid4x",
            design: rigid_traditional(),
        },
        Preset {
            id: "payload3b",
            design: payload_3b(),
        },
        Preset {
            id: "rigid8p-load",
            design: rigid_parallelogram_load(),
        },
        Preset {
            id: "payload3b-move",
            design: payload_3b_move(),
        },
    ]
}

/// The ids of the presets, comma separated.
pub fn ids() -> String {
    all().iter().map(|p| p.id).collect::<Vec<_>>().join(", ")
}

/// The requirements (designs with a `synthesis` section, issue 17), kept apart from [`all`]
/// (the designs the page lists and share links carry): `synth3b`.
pub fn requirements() -> Vec<Preset> {
    vec![Preset {
        id: "synth3b",
        design: synth_3b(),
    }]
}

/// A preset (or requirement) by id.
pub fn get(id: &str) -> Option<Design> {
    all()
        .into_iter()
        .chain(requirements())
        .find(|p| p.id == id)
        .map(|p| p.design)
}
