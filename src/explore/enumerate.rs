//! The candidates: every transmission matrix C for k cables and m actuators, numbered in
//! lexicographic order of their restricted growth strings ([`Enumeration`]), and the
//! conversions between a candidate and its C ([`transmission_of`], [`canonical`]).

use crate::design::limits;
use crate::error::{Error, Result};
use std::ops::Range;

/// Marks a cable left out of a candidate (with `allow_unused`).
pub const UNUSED: u8 = u8::MAX;
/// Most candidates an enumeration may have: 2^53, so that every index is exact in JSON and JS.
pub const MAX_CANDIDATES: u64 = 1 << 53;

/// The candidates for k cables and m actuators.
#[derive(Debug, Clone, PartialEq)]
pub struct Enumeration {
    k: usize,
    m: usize,
    allow_unused: bool,
    /// `ways[j * (m + 1) + b]`: completions of positions j.. with b actuators used so far.
    ways: Vec<u64>,
}

impl Enumeration {
    /// The candidates for `k` cables and `m` actuators; `allow_unused` lets cables be left out.
    pub fn new(k: usize, m: usize, allow_unused: bool) -> Result<Enumeration> {
        if k == 0 || k > limits::MAX_CABLES {
            return Err(Error::Usage(format!(
                "explore: {k} cables: give between 1 and {} cables",
                limits::MAX_CABLES
            )));
        }
        if m == 0 || m > k.min(limits::MAX_ACTUATORS) {
            return Err(Error::Usage(format!(
                "actuators: m = {m} for {k} cables: give m from 1 to {} (every actuator drives \
                 at least one cable)",
                k.min(limits::MAX_ACTUATORS)
            )));
        }
        let w = m + 1;
        let mut ways = vec![0u64; (k + 1) * w];
        ways[k * w + m] = 1;
        for j in (0..k).rev() {
            for b in 0..=m.min(j) {
                let same = ways[(j + 1) * w + b];
                let mut total = (b as u64).checked_mul(same);
                if b < m {
                    total = total.and_then(|t| t.checked_add(ways[(j + 1) * w + b + 1]));
                }
                if allow_unused {
                    total = total.and_then(|t| t.checked_add(same));
                }
                match total {
                    Some(t) if t <= MAX_CANDIDATES => ways[j * w + b] = t,
                    _ => {
                        return Err(Error::Usage(format!(
                            "explore: {k} cables and {m} actuators give more than 2^53 \
                             candidates: use fewer cables or actuators"
                        )));
                    }
                }
            }
        }
        Ok(Enumeration {
            k,
            m,
            allow_unused,
            ways,
        })
    }

    /// Cables k.
    pub fn cables(&self) -> usize {
        self.k
    }

    /// Actuators m.
    pub fn actuators(&self) -> usize {
        self.m
    }

    /// Whether cables may be left out.
    pub fn allow_unused(&self) -> bool {
        self.allow_unused
    }

    /// Number of candidates.
    pub fn count(&self) -> u64 {
        self.ways[0]
    }

    fn ways(&self, j: usize, b: usize) -> u64 {
        self.ways[j * (self.m + 1) + b]
    }

    /// The choices at a position with `b` actuators used, in enumeration order: existing
    /// actuators 0..b, a new one (b), then "unused".
    fn choices(&self, b: usize) -> impl Iterator<Item = (u8, usize)> + '_ {
        let existing = (0..b).map(move |i| (i as u8, b));
        let new = (b < self.m).then_some((b as u8, b + 1));
        let unused = self.allow_unused.then_some((UNUSED, b));
        existing.chain(new).chain(unused)
    }

    /// Candidate `index` as an actuator per cable (or [`UNUSED`]); `None` past the end.
    pub fn unrank(&self, index: u64) -> Option<Vec<u8>> {
        if index >= self.count() {
            return None;
        }
        let mut rest = index;
        let mut b = 0;
        let mut a = Vec::with_capacity(self.k);
        for j in 0..self.k {
            let mut chosen = None;
            for (v, nb) in self.choices(b) {
                let n = self.ways(j + 1, nb);
                if rest < n {
                    chosen = Some((v, nb));
                    break;
                }
                rest -= n;
            }
            let (v, nb) = chosen?;
            a.push(v);
            b = nb;
        }
        Some(a)
    }

    /// The index of a candidate given as an actuator per cable in canonical form (see
    /// [`canonical`]); `None` if it is not one of the candidates.
    pub fn rank(&self, a: &[u8]) -> Option<u64> {
        if a.len() != self.k {
            return None;
        }
        let mut index = 0u64;
        let mut b = 0;
        for (j, &v) in a.iter().enumerate() {
            let mut found = false;
            for (c, nb) in self.choices(b) {
                if c == v {
                    b = nb;
                    found = true;
                    break;
                }
                index += self.ways(j + 1, nb);
            }
            if !found {
                return None;
            }
        }
        (b == self.m).then_some(index)
    }

    /// The `i`-th (from 0) of `n` contiguous slices of the indices; the slices of 0..n
    /// partition 0..count.
    pub fn shard(&self, i: u64, n: u64) -> Range<u64> {
        let t = self.count() as u128;
        let (i, n) = (i as u128, n.max(1) as u128);
        let at = |s: u128| (s.min(n) * t / n) as u64;
        at(i)..at(i + 1)
    }

    /// Every candidate, in order.
    pub fn iter(&self) -> impl Iterator<Item = Vec<u8>> + '_ {
        (0..self.count()).filter_map(|i| self.unrank(i))
    }
}

/// C (m x k) of a candidate; a left-out cable has a zero column.
pub fn transmission_of(a: &[u8], m: usize) -> Vec<Vec<u8>> {
    (0..m)
        .map(|i| a.iter().map(|&v| (v as usize == i) as u8).collect())
        .collect()
}

/// The canonical actuator-per-cable string of a C in which each cable is driven by at most one
/// actuator: actuators relabelled in order of their first cable. `None` if a cable is driven by
/// two actuators, an actuator drives nothing, or the rows have different lengths.
pub fn canonical(transmission: &[Vec<u8>]) -> Option<Vec<u8>> {
    let k = transmission.first()?.len();
    if transmission.iter().any(|r| r.len() != k) || transmission.len() > limits::MAX_ACTUATORS {
        return None;
    }
    let mut label = vec![UNUSED; transmission.len()];
    let mut next = 0u8;
    let mut a = Vec::with_capacity(k);
    for j in 0..k {
        let mut drivers = (0..transmission.len()).filter(|&i| transmission[i][j] != 0);
        let v = match (drivers.next(), drivers.next()) {
            (None, _) => UNUSED,
            (Some(i), None) => {
                if label[i] == UNUSED {
                    label[i] = next;
                    next += 1;
                }
                label[i]
            }
            _ => return None,
        };
        a.push(v);
    }
    (next as usize == transmission.len()).then_some(a)
}
