//! The per-cell check that the lane-kernel tests share, natively (tests/core.rs) and in the
//! browser (tests/wasm.rs): one cell of the four index maps against the per-pose indices, to
//! the bit. A file of its own, as tests/common/mod.rs does not build for wasm32.

use cdpr::{LocalIndices, Maps};

/// Cell `q` of `maps` holds the f32 bits of `li` (NaN where undefined) and its wrench
/// closure; `at` names the cell in a failure.
pub fn assert_cell_bits(maps: &Maps, q: usize, li: &LocalIndices, at: &str) {
    let f = |v: Option<f64>| v.map_or(f32::NAN, |v| v as f32).to_bits();
    assert_eq!(maps.dexterity[q].to_bits(), f(li.dexterity), "{at}");
    assert_eq!(
        maps.stiffness_index[q].to_bits(),
        f(li.stiffness_index),
        "{at}"
    );
    assert_eq!(
        maps.stiffness_magnitude[q].to_bits(),
        f(li.stiffness_magnitude),
        "{at}"
    );
    assert_eq!(maps.wrench_closure[q], li.wrench_closure as u8, "{at}");
}
