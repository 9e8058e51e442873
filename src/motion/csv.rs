//! The samples of a [`Path`] as CSV ([`Path::csv`]): what `cdpr motion --csv` writes and the
//! page's Motion panel exports.

use super::path::Path;

impl Path {
    /// One row a sample under the header of [`Path::columns`], numbers in Rust's shortest
    /// round-trip form (-0 written as 0), empty cells where undefined; every line ends with
    /// a newline.
    pub fn csv(&self) -> String {
        let cols = self.columns();
        let mut out = String::with_capacity((self.len() + 1) * cols.len() * 12);
        out.push_str(&cols.join(","));
        out.push('\n');
        let mut row = Vec::new();
        for i in 0..self.len() {
            self.row(i, &mut row);
            for (c, v) in row.iter().enumerate() {
                if c > 0 {
                    out.push(',');
                }
                if let Some(v) = v {
                    // + 0.0 turns -0 into 0
                    out.push_str(&(v + 0.0).to_string());
                }
            }
            out.push('\n');
        }
        out
    }
}
