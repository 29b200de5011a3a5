//! The truncated propagator: the approximation that makes a slip cost O(r_c·N) instead of O(N²).
//!
//! Only the kernel entries within the cutoff radius are applied cell by cell; the rest of the
//! kernel is replaced by one uniform term (so the sum rule, hence the macroscopic stress drop,
//! stays exact), which the lattice keeps as a single shift of the stress origin. The weakest
//! cell is found from per-row minima: a slip rescans only the 2r_c+1 rows it touched. The
//! self term is stabilized (see `Kernel::truncated`), or a sharp cutoff would let avalanches
//! run away.

use super::fixed::{piece_limit, pieces, term};
use super::kernel::Kernel;
use super::pass::Minima;

/// The truncated kernel of one lattice, ready to apply.
#[derive(Debug, Clone)]
pub struct LocalLayout {
    n: usize,
    /// Per row offset dy, the (dx, G) entries inside the cutoff.
    rows: Vec<(usize, Vec<(usize, f32)>)>,
    /// Uniform term per unit slip.
    uniform: f32,
    /// The full windowed table (zeros outside), for from-scratch evaluation.
    table: Vec<f32>,
    /// The largest increment one piece of a slip carries (`fixed::piece_limit`).
    limit: i64,
}

impl LocalLayout {
    /// The truncation of `kernel` at radius `rc` cells.
    pub fn new(kernel: &Kernel, rc: f64) -> LocalLayout {
        let n = kernel.n();
        let (table, uniform) = kernel.truncated(rc);
        let mut rows = Vec::new();
        for dy in 0..n {
            let entries: Vec<(usize, f32)> = (0..n)
                .filter(|&dx| kernel.within(dx, dy, rc))
                .map(|dx| (dx, table[dy * n + dx]))
                .collect();
            if !entries.is_empty() {
                rows.push((dy, entries));
            }
        }
        let max = table.iter().fold(uniform.abs(), |m, g| m.max(g.abs()));
        LocalLayout {
            n,
            rows,
            uniform,
            table,
            limit: piece_limit(max),
        }
    }

    /// The uniform term per unit slip.
    pub fn uniform(&self) -> f32 {
        self.uniform
    }

    /// The windowed table (index dy·N + dx), zeros outside the cutoff.
    pub fn table(&self) -> &[f32] {
        &self.table
    }

    /// The largest increment one piece of a slip carries.
    pub fn limit(&self) -> i64 {
        self.limit
    }

    /// The uniform stress a slip of amplitude `d` adds to every cell: the sum of the rounded
    /// uniform terms of its pieces.
    pub fn uniform_term(&self, d: i64) -> i64 {
        pieces(d, self.limit)
            .map(|p| term(self.uniform, p) as i64)
            .sum()
    }

    /// Entries applied per slip.
    pub fn entries(&self) -> usize {
        self.rows.iter().map(|r| r.1.len()).sum()
    }

    /// Applies the local part of a slip of amplitude `d` at cell `j` (the uniform part is the
    /// caller's shift, [`LocalLayout::uniform_term`]), piece by piece as the full pass does,
    /// refreshes the touched rows' minima and returns the global minima.
    pub fn apply(
        &self,
        a: &mut [i32],
        w: &[i32],
        row_min: &mut [Minima],
        j: usize,
        d: i64,
    ) -> Minima {
        let n = self.n;
        let (jx, jy) = (j % n, j / n);
        for (dy, entries) in &self.rows {
            let mut iy = jy + dy;
            if iy >= n {
                iy -= n;
            }
            let base = iy * n;
            for &(dx, g) in entries {
                let mut ix = jx + dx;
                if ix >= n {
                    ix -= n;
                }
                for p in pieces(d, self.limit) {
                    a[base + ix] = a[base + ix].wrapping_sub(term(g, p));
                }
            }
            row_min[iy] = row_minima(&a[base..base + n], &w[base..base + n], base);
        }
        global(row_min)
    }

    /// As [`LocalLayout::apply`] on 64-bit values, without minima (the engine's path for
    /// increments of several pieces).
    pub fn apply_i64(&self, a: &mut [i64], j: usize, d: i64) {
        let n = self.n;
        let (jx, jy) = (j % n, j / n);
        for (dy, entries) in &self.rows {
            let iy = (jy + dy) % n;
            for &(dx, g) in entries {
                let i = iy * n + (jx + dx) % n;
                for p in pieces(d, self.limit) {
                    a[i] = a[i].wrapping_sub(term(g, p) as i64);
                }
            }
        }
    }

    /// Rebuilds every row's minima from scratch and returns the global minima.
    pub fn rebuild(&self, a: &[i32], w: &[i32], row_min: &mut Vec<Minima>) -> Minima {
        let n = self.n;
        row_min.clear();
        for iy in 0..n {
            let base = iy * n;
            row_min.push(row_minima(&a[base..base + n], &w[base..base + n], base));
        }
        global(row_min)
    }
}

fn row_minima(a: &[i32], w: &[i32], offset: usize) -> Minima {
    let mut m = super::pass::scan(a, w);
    m.a_idx += offset;
    m.b_idx += offset;
    m
}

fn global(rows: &[Minima]) -> Minima {
    let mut m = rows[0];
    for r in &rows[1..] {
        if r.a < m.a {
            m.a = r.a;
            m.a_idx = r.a_idx;
        }
        if r.b < m.b {
            m.b = r.b;
            m.b_idx = r.b_idx;
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::kernel::KernelParams;

    #[test]
    fn keeps_the_sum_rule_and_the_near_field() {
        let k = Kernel::new(32, &KernelParams::default());
        let l = LocalLayout::new(&k, 4.0);
        let sum = l.table().iter().map(|&g| g as f64).sum::<f64>() + 1024.0 * l.uniform() as f64;
        assert!((sum + 2.0).abs() < 1e-5, "sum {sum}");
        // Entries inside the radius are the exact ones (the self term is stabilized).
        assert!(l.table()[0] < k.table32()[0]);
        assert_eq!(l.table()[4], k.table32()[4]);
        assert_eq!(l.table()[5], 0.0);
        // A disc of radius 4 holds 49 cells.
        assert_eq!(l.entries(), 49);
    }

    #[test]
    fn rows_minima_agree_with_a_full_scan() {
        let k = Kernel::new(16, &KernelParams::default());
        let l = LocalLayout::new(&k, 3.0);
        let mut a: Vec<i32> = (0..256).map(|i| i * 7919 % 613).collect();
        let w: Vec<i32> = (0..256).map(|i| i * 104729 % 419).collect();
        let mut rows = Vec::new();
        l.rebuild(&a, &w, &mut rows);
        for step in 0..50 {
            let j = step * 37 % 256;
            let m = l.apply(&mut a, &w, &mut rows, j, 1000 - 40 * step as i64);
            assert_eq!(m, crate::model::pass::scan(&a, &w));
        }
    }
}
