//! Compact storage of many configurations: an arena of branch offsets and a hash index.
//!
//! A graph of 10⁵ nodes at 16×16 holds 2.6·10⁷ branch indices. They are kept as offsets from a
//! base configuration (the start state) in one flat `i16` arena (about 50 MB at that size), which
//! widens to `i32` the first time an offset does not fit. Lookup goes through the engine's 64-bit
//! configuration hash and is always confirmed by a full comparison, so a hash collision can never
//! merge two states.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// The flat storage, narrow until an offset needs more than 16 bits.
#[derive(Debug, Clone)]
enum Data {
    Narrow(Vec<i16>),
    Wide(Vec<i32>),
}

/// Configurations of `cells` cells, numbered 0, 1, … in insertion order.
#[derive(Debug, Clone)]
pub struct ConfigArena {
    cells: usize,
    base: Vec<i32>,
    data: Data,
    len: usize,
}

impl ConfigArena {
    /// An empty arena storing offsets from `base`.
    pub fn new(base: &[i32]) -> ConfigArena {
        ConfigArena {
            cells: base.len(),
            base: base.to_vec(),
            data: Data::Narrow(Vec::new()),
            len: 0,
        }
    }

    /// Number of configurations stored.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Cells per configuration.
    pub fn cells(&self) -> usize {
        self.cells
    }

    /// The base configuration offsets are taken from.
    pub fn base(&self) -> &[i32] {
        &self.base
    }

    /// Bytes held by the arena proper.
    pub fn bytes(&self) -> usize {
        match &self.data {
            Data::Narrow(v) => v.len() * 2,
            Data::Wide(v) => v.len() * 4,
        }
    }

    /// Appends a configuration and returns its number.
    pub fn push(&mut self, ell: &[i32]) -> usize {
        assert_eq!(
            ell.len(),
            self.cells,
            "configuration has the wrong number of cells"
        );
        let fits = ell
            .iter()
            .zip(&self.base)
            .all(|(&l, &b)| i16::try_from(l as i64 - b as i64).is_ok());
        if !fits && let Data::Narrow(v) = &self.data {
            self.data = Data::Wide(v.iter().map(|&x| x as i32).collect());
        }
        match &mut self.data {
            Data::Narrow(v) => v.extend(ell.iter().zip(&self.base).map(|(&l, &b)| (l - b) as i16)),
            Data::Wide(v) => v.extend(ell.iter().zip(&self.base).map(|(&l, &b)| l.wrapping_sub(b))),
        }
        self.len += 1;
        self.len - 1
    }

    /// Branch index of `cell` in configuration `id`.
    #[inline]
    pub fn value(&self, id: usize, cell: usize) -> i32 {
        let k = id * self.cells + cell;
        let off = match &self.data {
            Data::Narrow(v) => v[k] as i32,
            Data::Wide(v) => v[k],
        };
        self.base[cell].wrapping_add(off)
    }

    /// Writes configuration `id` into `out`.
    pub fn load(&self, id: usize, out: &mut [i32]) {
        assert_eq!(out.len(), self.cells);
        let r = id * self.cells..(id + 1) * self.cells;
        match &self.data {
            Data::Narrow(v) => {
                for ((o, &d), &b) in out.iter_mut().zip(&v[r]).zip(&self.base) {
                    *o = b.wrapping_add(d as i32);
                }
            }
            Data::Wide(v) => {
                for ((o, &d), &b) in out.iter_mut().zip(&v[r]).zip(&self.base) {
                    *o = b.wrapping_add(d);
                }
            }
        }
    }

    /// Configuration `id` as a new vector.
    pub fn get(&self, id: usize) -> Vec<i32> {
        let mut v = vec![0; self.cells];
        self.load(id, &mut v);
        v
    }

    /// Whether configuration `id` equals `ell`.
    pub fn equals(&self, id: usize, ell: &[i32]) -> bool {
        let r = id * self.cells..(id + 1) * self.cells;
        match &self.data {
            Data::Narrow(v) => v[r]
                .iter()
                .zip(&self.base)
                .zip(ell)
                .all(|((&d, &b), &l)| b.wrapping_add(d as i32) == l),
            Data::Wide(v) => v[r]
                .iter()
                .zip(&self.base)
                .zip(ell)
                .all(|((&d, &b), &l)| b.wrapping_add(d) == l),
        }
    }

    /// The cells where configuration `id` differs from `ell`, with the offset ℓ_id − ℓ.
    pub fn diff(&self, id: usize, ell: &[i32], out: &mut Vec<(usize, i32)>) {
        out.clear();
        for (i, &l) in ell.iter().enumerate() {
            let v = self.value(id, i);
            if v != l {
                out.push((i, v.wrapping_sub(l)));
            }
        }
    }

    /// The cells where configuration `id` differs from the base, with the offset.
    pub fn delta_from_base(&self, id: usize) -> Vec<(usize, i32)> {
        (0..self.cells)
            .filter_map(|i| {
                let d = self.value(id, i).wrapping_sub(self.base[i]);
                (d != 0).then_some((i, d))
            })
            .collect()
    }

    /// Number of cells on different branches in configurations `a` and `b`.
    pub fn hamming(&self, a: usize, b: usize) -> usize {
        (0..self.cells)
            .filter(|&i| self.value(a, i) != self.value(b, i))
            .count()
    }
}

/// A hasher for keys that are already well-mixed 64-bit hashes: passes them through.
#[derive(Debug, Default, Clone, Copy)]
pub(super) struct PassThrough(u64);

impl Hasher for PassThrough {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = self.0.rotate_left(8) ^ b as u64;
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = v;
    }
}

/// Node numbers by configuration hash; nodes sharing a hash are chained.
#[derive(Debug, Clone, Default)]
pub(super) struct HashIndex {
    first: HashMap<u64, u32, BuildHasherDefault<PassThrough>>,
    next: Vec<u32>,
}

/// End of a hash chain.
const NONE: u32 = u32::MAX;

impl HashIndex {
    /// An empty index.
    pub(super) fn new() -> HashIndex {
        HashIndex::default()
    }

    /// The node with hash `h` for which `same` holds, if any. Nodes are tried newest first.
    pub(super) fn find(&self, h: u64, mut same: impl FnMut(u32) -> bool) -> Option<u32> {
        let mut id = *self.first.get(&h)?;
        while id != NONE {
            if same(id) {
                return Some(id);
            }
            id = self.next[id as usize];
        }
        None
    }

    /// Records node `id` (which must be the next number) under hash `h`.
    pub(super) fn insert(&mut self, h: u64, id: u32) {
        assert_eq!(
            id as usize,
            self.next.len(),
            "nodes must be inserted in order"
        );
        let prev = self.first.insert(h, id).unwrap_or(NONE);
        self.next.push(prev);
    }

    /// Number of nodes indexed.
    #[cfg(test)]
    pub(super) fn len(&self) -> usize {
        self.next.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arena_round_trips_and_widens() {
        let base = vec![0, 5, -3];
        let mut a = ConfigArena::new(&base);
        assert_eq!(a.push(&[1, 5, -4]), 0);
        assert_eq!(a.bytes(), 6);
        assert_eq!(a.push(&[0, 40_000, -3]), 1);
        assert_eq!(a.bytes(), 24, "widened to i32");
        assert_eq!(a.get(0), vec![1, 5, -4]);
        assert_eq!(a.get(1), vec![0, 40_000, -3]);
        assert!(a.equals(1, &[0, 40_000, -3]));
        assert!(!a.equals(1, &[0, 40_001, -3]));
        let mut d = Vec::new();
        a.diff(0, &[1, 7, -4], &mut d);
        assert_eq!(d, vec![(1, -2)]);
        assert_eq!(a.delta_from_base(0), vec![(0, 1), (2, -1)]);
        assert_eq!(a.hamming(0, 1), 3);
    }

    #[test]
    fn index_confirms_by_comparison_across_collisions() {
        let mut ix = HashIndex::new();
        // Three nodes, two of which share a hash (a forced collision).
        ix.insert(7, 0);
        ix.insert(7, 1);
        ix.insert(9, 2);
        let stored = [10, 11, 12];
        assert_eq!(ix.find(7, |id| stored[id as usize] == 10), Some(0));
        assert_eq!(ix.find(7, |id| stored[id as usize] == 11), Some(1));
        assert_eq!(ix.find(7, |id| stored[id as usize] == 12), None);
        assert_eq!(ix.find(9, |id| stored[id as usize] == 12), Some(2));
        assert_eq!(ix.find(8, |_| true), None);
        assert_eq!(ix.len(), 3);
    }
}
