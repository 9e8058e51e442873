//! The texts shown about a design, the same for the page and any other front end:
//!
//! - [`GlobalView`]: the global indices (and the ratios of two designs) as the page prints them.
//! - [`hover`]: the readout of one map cell (pose and the four local values).
//! - [`inspect`]: every quantity at one pose (l, l_T = C l, A, J, K, the local indices).
//! - [`csv`]: the maps as CSV, one line per pose.
//! - [`Summary`]: what the page shows beside the maps (built by [`crate::session::Session`]).

use crate::design::Platform;
use crate::grid::{GlobalIndices, MapKind, Maps};
use crate::robot::Robot;
use serde::Serialize;

/// A value with four decimals, or "—" where it is undefined.
pub fn fmt4(v: Option<f64>) -> String {
    v.map_or_else(|| "—".into(), |v| format!("{v:.4}"))
}

/// `n` with a comma between groups of three digits: 10201 -> "10,201".
pub fn group_thousands(n: usize) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// Global indices as the page shows them (four decimals, "—" where undefined).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GlobalView {
    /// GDI.
    pub gdi: String,
    /// GSI.
    pub gsi: String,
    /// GSM, N/m.
    pub gsm: String,
    /// WCW ratio.
    pub wcw: String,
    /// WFW ratio ("—" without forces).
    pub wfw: String,
    /// Mean capacity margin over the WFW, N ("—" without forces or without a WFW).
    pub capacity: String,
    /// Total-orientation workspace ratio ("—" without a phi range; filled by the session).
    pub orientation_total: String,
    /// Maximal workspace ratio ("—" without a phi range; filled by the session).
    pub orientation_maximal: String,
    /// Total-orientation ratio of wrench feasibility ("—" without a phi range and forces).
    pub orientation_wfw_total: String,
    /// Maximal workspace ratio of wrench feasibility ("—" without a phi range and forces).
    pub orientation_wfw_maximal: String,
    /// Interference-free ratio ("—" when not computed; filled by the session).
    pub interference_free: String,
    /// Grid poses (0 for a ratio).
    pub poses: usize,
    /// Wrench-closure poses (0 for a ratio).
    pub wrench_closure_poses: usize,
}

impl GlobalView {
    /// The indices of one design.
    pub fn of(g: &GlobalIndices) -> GlobalView {
        GlobalView {
            gdi: fmt4(g.gdi),
            gsi: fmt4(g.gsi),
            gsm: fmt4(g.gsm),
            wcw: fmt4(Some(g.wcw)),
            wfw: fmt4(g.wfw),
            capacity: fmt4(g.capacity),
            orientation_total: fmt4(None),
            orientation_maximal: fmt4(None),
            orientation_wfw_total: fmt4(None),
            orientation_wfw_maximal: fmt4(None),
            interference_free: fmt4(None),
            poses: g.poses,
            wrench_closure_poses: g.wrench_closure_poses,
        }
    }

    /// The ratios a / b, index by index ("—" where either is undefined or b is 0).
    pub fn ratio(a: &GlobalIndices, b: &GlobalIndices) -> GlobalView {
        let r = |x: Option<f64>, y: Option<f64>| match (x, y) {
            (Some(x), Some(y)) if y != 0.0 => Some(x / y),
            _ => None,
        };
        GlobalView {
            gdi: fmt4(r(a.gdi, b.gdi)),
            gsi: fmt4(r(a.gsi, b.gsi)),
            gsm: fmt4(r(a.gsm, b.gsm)),
            wcw: fmt4(r(Some(a.wcw), Some(b.wcw))),
            wfw: fmt4(r(a.wfw, b.wfw)),
            capacity: fmt4(r(a.capacity, b.capacity)),
            orientation_total: fmt4(None),
            orientation_maximal: fmt4(None),
            orientation_wfw_total: fmt4(None),
            orientation_wfw_maximal: fmt4(None),
            interference_free: fmt4(None),
            poses: 0,
            wrench_closure_poses: 0,
        }
    }
}

/// What the page shows as text beside the maps.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The edited design's name.
    pub name: String,
    /// The compare partner's name, when comparing.
    pub partner_name: Option<String>,
    /// The edited design's global indices.
    pub global: GlobalView,
    /// The partner's, when comparing.
    pub partner: Option<GlobalView>,
    /// Edited / partner, when comparing.
    pub ratio: Option<GlobalView>,
    /// The M that the M maps are divided by, three decimals.
    pub m_max: String,
    /// The status line: poses, grid, timings.
    pub status: String,
    /// Milliseconds of the last evaluation of the edited design.
    pub compute_ms: f64,
    /// Milliseconds of the last drawing.
    pub draw_ms: f64,
    /// Both.
    pub total_ms: f64,
    /// Whether undo has something to do.
    pub can_undo: bool,
    /// Whether redo has something to do.
    pub can_redo: bool,
    /// Whether the edit is a valid design.
    pub valid: bool,
    /// Whether the global indices shown are those of an earlier design: during a drag or a
    /// key-move (the maps are a preview) or while the workers compute the maps.
    pub updating: bool,
}

/// The readout of the map cell holding pose (x, y): the pose and the four local values, M also
/// as a share of `norm`; `label` goes in front ("top: " in compare mode). "" outside the grid.
pub fn hover(maps: &Maps, x: f64, y: f64, norm: f64, label: &str) -> String {
    let g = &maps.grid;
    let Some((i, r)) = g.cell_of(x, y) else {
        return String::new();
    };
    let p = r * g.nx + i;
    let v = |k: MapKind| maps.get(k, p);
    let f3 = |o: Option<f64>| o.map_or_else(|| "undefined".to_string(), |v| format!("{v:.3}"));
    let mag = match v(MapKind::StiffnessMagnitude) {
        Some(mv) if norm > 0.0 => format!("{mv:.3} N/m ({:.3} of max)", mv / norm),
        other => f3(other),
    };
    let mut out = format!(
        "{label}x = {x:.3} m, y = {y:.3} m · 1/κ(J) = {} · 1/κ(K) = {} · M = {mag} · {}",
        f3(v(MapKind::Dexterity)),
        f3(v(MapKind::StiffnessIndex)),
        if maps.wrench_closure[p] == 1 {
            "wrench closure"
        } else {
            "not wrench closure"
        }
    );
    if let (Some(&w), Some(&s)) = (maps.wrench_feasible.get(p), maps.capacity_margin.get(p)) {
        let s = if s.is_nan() { None } else { Some(f64::from(s)) };
        out.push_str(&format!(
            " · {} · capacity margin {} N",
            if w == 1 {
                "wrench-feasible"
            } else {
                "NOT wrench-feasible"
            },
            f3(s)
        ));
    }
    out
}

fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:.4}"))
        .collect::<Vec<_>>()
        .join("  ")
}

fn matrix(name: &str, m: &nalgebra::DMatrix<f64>) -> String {
    let mut s = format!("{name} ({} x {}):\n", m.nrows(), m.ncols());
    for r in 0..m.nrows() {
        let row: Vec<String> = (0..m.ncols())
            .map(|c| format!("{:>9.4}", m[(r, c)]))
            .collect();
        s.push_str(&format!("  [{} ]\n", row.join("")));
    }
    s
}

/// Every quantity at pose (x, y) and the design's phi, as plain text: cable lengths, l_T = C l,
/// A (eq. 8), J (eq. 9), K (eq. 13) and the four local indices; the core's message where the
/// pose has none.
pub fn inspect(robot: &Robot, x: f64, y: f64) -> String {
    inspect_at(robot, x, y, robot.design().workspace.phi)
}

/// [`inspect`] at the orientation `phi` (a rigid platform's; ignored for a point platform),
/// e.g. a path's sample's.
pub fn inspect_at(robot: &Robot, x: f64, y: f64, phi: f64) -> String {
    let d = robot.design();
    let a = match robot.analyse(x, y, phi) {
        Ok(a) => a,
        Err(e) => return e.to_string(),
    };
    let mut out = format!("pose x = {x:.4} m, y = {y:.4} m");
    if d.platform == Platform::Rigid {
        out.push_str(&format!(", φ = {:.2}°", phi.to_degrees()));
    }
    out.push('\n');
    out.push_str(&format!(
        "cable lengths l (m):       {}\n",
        list(&a.lengths)
    ));
    out.push_str(&format!(
        "total lengths l_T = C l (m): {}\n",
        list(&a.total_lengths)
    ));
    out.push_str(&matrix("A = U Cᵀ, eq. 8", &a.wrench_matrix));
    out.push_str(&matrix("J = -Aᵀ, eq. 9", &a.jacobian));
    out.push_str(&matrix("K = Jᵀ Ω J (N/m), eq. 13", &a.stiffness_matrix));
    let f = |v: Option<f64>| v.map_or_else(|| "undefined".to_string(), |v| format!("{v:.4}"));
    let li = a.indices;
    out.push_str(&format!(
        "1/κ(J) = {}   1/κ(K) = {}   M = {} N/m   wrench closure: {}",
        f(li.dexterity),
        f(li.stiffness_index),
        f(li.stiffness_magnitude),
        if li.wrench_closure { "yes" } else { "no" }
    ));
    if let Some(l) = a.characteristic_length {
        out.push_str(&format!(
            "\n(rotation scaled by L = {l:.4} m for the indices)"
        ));
    }
    out
}

/// The maps as CSV: a header, then x, y and every index, one line per pose (rows of y from
/// y_min, x fastest); an undefined value is an empty cell. With a force analysis two more
/// columns: wrench_feasible (0/1) and capacity_margin (N).
pub fn csv(maps: &Maps) -> String {
    let g = &maps.grid;
    let mut out = String::with_capacity(g.poses() * 48);
    let forces = maps.wrench_feasible.len() == g.poses() && maps.capacity_margin.len() == g.poses();
    out.push_str("x,y,dexterity,stiffness_index,stiffness_magnitude,wrench_closure");
    out.push_str(if forces {
        ",wrench_feasible,capacity_margin\n"
    } else {
        "\n"
    });
    let cell = |v: f32| {
        if v.is_nan() {
            String::new()
        } else {
            format!("{v}")
        }
    };
    for r in 0..g.ny {
        for i in 0..g.nx {
            let p = r * g.nx + i;
            out.push_str(&format!(
                "{},{},{},{},{},{}",
                g.x_at(i),
                g.y_at(r),
                cell(maps.dexterity[p]),
                cell(maps.stiffness_index[p]),
                cell(maps.stiffness_magnitude[p]),
                maps.wrench_closure[p]
            ));
            if forces {
                let (w, s) = (maps.wrench_feasible[p], cell(maps.capacity_margin[p]));
                out.push_str(&format!(",{w},{s}"));
            }
            out.push('\n');
        }
    }
    out
}

/// The four local indices at a pose, for JSON (`null` where undefined).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Local {
    /// 1/kappa(J).
    pub dexterity: Option<f64>,
    /// 1/kappa(K).
    pub stiffness_index: Option<f64>,
    /// M, N/m.
    pub stiffness_magnitude: Option<f64>,
    /// Whether the pose is in wrench closure.
    pub wrench_closure: bool,
}

impl From<crate::robot::LocalIndices> for Local {
    fn from(l: crate::robot::LocalIndices) -> Local {
        Local {
            dexterity: l.dexterity,
            stiffness_index: l.stiffness_index,
            stiffness_magnitude: l.stiffness_magnitude,
            wrench_closure: l.wrench_closure,
        }
    }
}

/// The forces at one pose as plain text: feasibility and margin, the tensions against their
/// bounds (or that none hold the load) and their margin.
pub fn forces_text(v: &crate::render::forces::ForceView) -> String {
    let f = &v.forces;
    let mut out = match f.capacity_margin {
        Some(m) if f.wrench_feasible => format!("wrench-feasible: capacity margin {m:.3} N\n"),
        Some(m) => format!(
            "NOT wrench-feasible: the required box sticks out of W by {:.3} N\n",
            -m
        ),
        None => "NOT wrench-feasible: W is flat here (rank A < n)\n".to_string(),
    };
    match (&f.tensions, f.tension_margin) {
        (Some(t), Some(tm)) => {
            for (i, t) in t.iter().enumerate() {
                out.push_str(&format!(
                    "τ{} = {t:.3} N in [{}, {}]\n",
                    i + 1,
                    v.tmin[i],
                    v.tmax[i]
                ));
            }
            out.push_str(&format!("tension margin {tm:.3} N"));
        }
        _ => out.push_str("infeasible: no tensions within the bounds hold the load"),
    }
    out
}
