//! The boundary of the wrench-closure workspace by marching squares on the cell centres at
//! level 1/2: [`wcw_boundary`] (segments in metres) and [`wcw_polylines`] (the same segments
//! chained into closed polylines by [`chain_segments`], which the map overlay also uses).
//!
//! The map is padded with one ring of "outside" cells, so the boundary of a WCW that reaches
//! the edge of the workspace runs along that edge and every curve closes. For a 0/1 map the
//! level-1/2 crossing of an edge between two centres is its midpoint, which lies on the
//! boundary between the two cells: the contour follows the cell edges, cutting corners
//! diagonally. Ambiguous squares (two diagonal corners inside) join the inside corners.
//! Both functions are O(cells).

use crate::grid::Grid;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// An edge between two neighbouring (padded) centres: `(kind, i, j)` with kind 0 for the edge
/// from centre (i, j) to (i + 1, j) and 1 for (i, j) to (i, j + 1); indices start at -1.
type Edge = (u8, i64, i64);

/// Row `j` of the map padded with one outside cell at each end, as 0/1 (outside for rows
/// beyond the map), into `buf`.
fn padded_row(wc: &[u8], nx: usize, ny: usize, j: i64, buf: &mut Vec<u8>) {
    buf.clear();
    buf.push(0);
    match usize::try_from(j) {
        Ok(j) if j < ny => buf.extend(wc[j * nx..(j + 1) * nx].iter().map(|&v| (v != 0) as u8)),
        _ => buf.resize(nx + 1, 0),
    }
    buf.push(0);
}

/// The segments of marching squares as pairs of edges, in one pass over the padded squares
/// (two padded rows at a time; squares all inside or all outside cost one comparison).
fn march(wc: &[u8], nx: usize, ny: usize, mut emit: impl FnMut(Edge, Edge)) {
    if nx == 0 || ny == 0 || wc.len() < nx * ny {
        return;
    }
    let (mut below, mut above) = (Vec::with_capacity(nx + 2), Vec::with_capacity(nx + 2));
    padded_row(wc, nx, ny, -1, &mut below);
    for j in -1..ny as i64 {
        padded_row(wc, nx, ny, j + 1, &mut above);
        let mut k = 0;
        while k + 1 < below.len() {
            // eight squares at once where both rows hold nine equal cells (inside or out):
            // cells k + 1 .. k + 9 of each row read as one word (a byte-slice comparison is a
            // memcmp call in WebAssembly)
            if let (Some(lo), Some(hi)) = (below.get(k..k + 9), above.get(k..k + 9)) {
                let word =
                    |r: &[u8]| u64::from_le_bytes([r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8]]);
                let same = u64::from(lo[0]) * 0x0101_0101_0101_0101;
                if hi[0] == lo[0] && word(lo) == same && word(hi) == same {
                    k += 8;
                    continue;
                }
            }
            let (lo, hi) = (&below[k..k + 2], &above[k..k + 2]);
            k += 1;
            let code = lo[0] | lo[1] << 1 | hi[1] << 2 | hi[0] << 3;
            if code == 0 || code == 15 {
                continue;
            }
            let k = k - 1;
            let i = k as i64 - 1;
            let b = (0, i, j);
            let r = (1, i + 1, j);
            let t = (0, i, j + 1);
            let l = (1, i, j);
            match code {
                1 | 14 => emit(l, b),
                2 | 13 => emit(b, r),
                3 | 12 => emit(l, r),
                4 | 11 => emit(r, t),
                6 | 9 => emit(b, t),
                7 | 8 => emit(l, t),
                5 => {
                    // bl and tr inside, joined: cut off br and tl.
                    emit(b, r);
                    emit(l, t);
                }
                10 => {
                    // br and tl inside, joined: cut off bl and tr.
                    emit(l, b);
                    emit(r, t);
                }
                _ => {}
            }
        }
        std::mem::swap(&mut below, &mut above);
    }
}

/// The point of an edge, metres: the midpoint of its two centres.
fn point(e: Edge, g: &Grid) -> [f64; 2] {
    let dx = (g.x[1] - g.x[0]) / g.nx as f64;
    let dy = (g.y[1] - g.y[0]) / g.ny as f64;
    let (i, j) = (e.1 as f64, e.2 as f64);
    match e.0 {
        0 => [g.x[0] + (i + 1.0) * dx, g.y[0] + (j + 0.5) * dy],
        _ => [g.x[0] + (i + 0.5) * dx, g.y[0] + (j + 1.0) * dy],
    }
}

/// The WCW boundary as segments `[[x0, y0], [x1, y1]]` in metres. `wrench_closure` is the map
/// (nx * ny, rows from y_min, non-zero = inside) of `grid`.
pub fn wcw_boundary(wrench_closure: &[u8], grid: &Grid) -> Vec<[[f64; 2]; 2]> {
    let mut out = Vec::new();
    march(wrench_closure, grid.nx, grid.ny, |a, b| {
        out.push([point(a, grid), point(b, grid)]);
    });
    out
}

/// The boundary of the usable workspace (wrench closure and interference-free,
/// [`crate::interference::usable_map`]) as segments in metres, for a dashed outline.
pub fn usable_boundary(
    wrench_closure: &[u8],
    interference_free: &[u8],
    grid: &Grid,
) -> Vec<[[f64; 2]; 2]> {
    let usable = crate::interference::usable_map(wrench_closure, interference_free);
    wcw_boundary(&usable, grid)
}

/// The WCW boundary chained into polylines (metres); each closed curve ends on its first point.
pub fn wcw_polylines(wrench_closure: &[u8], grid: &Grid) -> Vec<Vec<[f64; 2]>> {
    chain_segments(&wcw_boundary(wrench_closure, grid))
}

/// Hashes an end point's two bit patterns with a multiply and a rotation a word: the standard
/// map's SipHash cost more than the chaining itself (the boundaries are redrawn with every
/// new map), and the keys are no one's input to collide on purpose.
#[derive(Default)]
struct PointHasher(u64);

impl Hasher for PointHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(26) ^ v).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
}

/// Chains segments that share end points into polylines (end points compared exactly, as
/// [`wcw_boundary`] computes a shared point the same way for both segments).
pub fn chain_segments(segments: &[[[f64; 2]; 2]]) -> Vec<Vec<[f64; 2]>> {
    let key = |p: [f64; 2]| (p[0].to_bits(), p[1].to_bits());
    let mut at: HashMap<(u64, u64), Vec<usize>, BuildHasherDefault<PointHasher>> =
        HashMap::with_capacity_and_hasher(segments.len() * 2, BuildHasherDefault::default());
    for (i, s) in segments.iter().enumerate() {
        at.entry(key(s[0])).or_default().push(i);
        at.entry(key(s[1])).or_default().push(i);
    }
    let mut used = vec![false; segments.len()];
    let mut lines = Vec::new();
    for start in 0..segments.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let mut line = vec![segments[start][0], segments[start][1]];
        // Extend forward from the last point, then backward from the first.
        for backward in [false, true] {
            loop {
                let end = if backward {
                    line[0]
                } else {
                    line[line.len() - 1]
                };
                let next = at
                    .get(&key(end))
                    .and_then(|v| v.iter().copied().find(|&i| !used[i]));
                let Some(i) = next else { break };
                used[i] = true;
                let s = segments[i];
                let other = if key(s[0]) == key(end) { s[1] } else { s[0] };
                if backward {
                    line.insert(0, other);
                } else {
                    line.push(other);
                }
            }
        }
        lines.push(line);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(nx: usize, ny: usize) -> Grid {
        Grid {
            x: [0.0, nx as f64],
            y: [0.0, ny as f64],
            nx,
            ny,
            phi: 0.0,
            sample_of: None,
        }
    }

    #[test]
    fn one_cell_gives_a_diamond_round_its_centre() {
        // 3 x 3 cells of 1 m, only the middle one inside: centre (1.5, 1.5).
        let g = grid(3, 3);
        let mut wc = vec![0u8; 9];
        wc[4] = 1;
        let segs = wcw_boundary(&wc, &g);
        assert_eq!(segs.len(), 4);
        let mut pts: Vec<[f64; 2]> = segs.iter().flat_map(|s| s.iter().copied()).collect();
        pts.sort_by(|a, b| a.partial_cmp(b).unwrap());
        pts.dedup();
        assert_eq!(pts, vec![[1.0, 1.5], [1.5, 1.0], [1.5, 2.0], [2.0, 1.5]]);
        let lines = wcw_polylines(&wc, &g);
        assert_eq!(lines.len(), 1);
        assert_eq!(lines[0].len(), 5);
        assert_eq!(lines[0][0], lines[0][4]);
    }

    #[test]
    fn a_full_map_is_bounded_by_the_workspace_edge() {
        let g = grid(4, 2);
        let segs = wcw_boundary(&[1u8; 8], &g);
        for s in &segs {
            for p in s {
                let on_edge = p[0] == 0.0 || p[0] == 4.0 || p[1] == 0.0 || p[1] == 2.0;
                // Corners are cut by half a cell.
                let near_corner = (p[0] - 0.5).abs() < 1e-12 || (p[0] - 3.5).abs() < 1e-12;
                assert!(on_edge || near_corner, "{p:?}");
            }
        }
        assert_eq!(wcw_polylines(&[1u8; 8], &g).len(), 1);
        assert!(wcw_boundary(&[0u8; 8], &g).is_empty());
    }

    #[test]
    fn diagonal_cells_are_joined() {
        // Two cells touching at a corner make one curve, not two.
        let g = grid(2, 2);
        let lines = wcw_polylines(&[1, 0, 0, 1], &g);
        assert_eq!(lines.len(), 1);
    }

    /// The boundary's defining property, checked without marching squares' table: the
    /// segments' ends are the midpoints of exactly the edges between a centre inside and one
    /// outside (the padding outside), each twice (once from each of the edge's two squares).
    #[test]
    fn random_maps_cross_exactly_the_edges_between_inside_and_outside() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for case in 0..200 {
            let (nx, ny) = (1 + (next() % 40) as usize, 1 + (next() % 7) as usize);
            let density = next() % 4;
            let wc: Vec<u8> = (0..nx * ny)
                .map(|_| (next() % 4 < density) as u8 * (1 + (case % 3) as u8))
                .collect();
            let g = grid(nx, ny);
            let inside = |i: i64, j: i64| {
                (i >= 0 && j >= 0 && i < nx as i64 && j < ny as i64)
                    && wc[j as usize * nx + i as usize] != 0
            };
            // edges between padded centres whose sides differ, by their midpoints (x2, exact)
            let mut want = Vec::new();
            for j in -1..=ny as i64 {
                for i in -1..=nx as i64 {
                    if inside(i, j) != inside(i + 1, j) {
                        want.push((2 * i + 2, 2 * j + 1));
                    }
                    if inside(i, j) != inside(i, j + 1) {
                        want.push((2 * i + 1, 2 * j + 2));
                    }
                }
            }
            let mut got: Vec<(i64, i64)> = wcw_boundary(&wc, &g)
                .iter()
                .flat_map(|s| s.iter().map(|p| ((2.0 * p[0]) as i64, (2.0 * p[1]) as i64)))
                .collect();
            got.sort_unstable();
            want.sort_unstable();
            // each crossed edge is the end of exactly two segments (its two squares)
            let mut twice: Vec<(i64, i64)> = want.iter().flat_map(|&e| [e, e]).collect();
            twice.sort_unstable();
            assert_eq!(got, twice, "case {case}: {nx} x {ny} {wc:?}");
        }
    }
}
