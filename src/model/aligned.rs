//! A vector whose storage starts on a 64-byte boundary, for the arrays the slip pass sweeps.
//!
//! The pass loads and stores 64 bytes per 16 cells (see `pass`). A `Vec<i32>` is only 4-byte
//! aligned (in practice 16 with glibc), so almost every one of those accesses would straddle two
//! cache lines, which costs an extra cache access each: measured with the bare pass, aligned
//! leads and widths make a pass about 12 % faster at N = 64 and 128. The contents, and so every
//! result, are the same; only the addresses change.

use std::ops::{Deref, DerefMut};

/// Sixteen values on one cache line.
#[repr(C, align(64))]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Line<T>([T; 16]);

/// A fixed-length vector of `len` values stored in whole 64-byte lines (the values past `len`
/// in the last line are padding, never read through the slice). Reads and writes as a slice.
#[derive(Clone, Debug)]
pub struct Aligned<T> {
    lines: Vec<Line<T>>,
    len: usize,
}

impl<T: Copy + Default> Aligned<T> {
    /// `len` copies of `v`.
    pub fn filled(v: T, len: usize) -> Aligned<T> {
        // No padding inside a line: the lines are consecutive values (see `deref`).
        const { assert!(std::mem::size_of::<Line<T>>() == 16 * std::mem::size_of::<T>()) };
        Aligned {
            lines: vec![Line([v; 16]); len.div_ceil(16)],
            len,
        }
    }

    /// A copy of `values`.
    pub fn from_slice(values: &[T]) -> Aligned<T> {
        let mut a = Aligned::filled(T::default(), values.len());
        a.copy_from_slice(values);
        a
    }
}

impl<T> Deref for Aligned<T> {
    type Target = [T];

    #[inline(always)]
    fn deref(&self) -> &[T] {
        // SAFETY: `Line<T>` is `repr(C)` around `[T; 16]` without padding (asserted in
        // `filled`, the only constructor), so the lines hold `16 · lines.len() ≥ len`
        // consecutive, initialized values of type T; the slice borrows `self`.
        unsafe { std::slice::from_raw_parts(self.lines.as_ptr() as *const T, self.len) }
    }
}

impl<T> DerefMut for Aligned<T> {
    #[inline(always)]
    fn deref_mut(&mut self) -> &mut [T] {
        // SAFETY: as in `deref`, borrowed mutably through `self`.
        unsafe { std::slice::from_raw_parts_mut(self.lines.as_mut_ptr() as *mut T, self.len) }
    }
}

impl<'a, T> IntoIterator for &'a Aligned<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl<'a, T> IntoIterator for &'a mut Aligned<T> {
    type Item = &'a mut T;
    type IntoIter = std::slice::IterMut<'a, T>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter_mut()
    }
}

impl<T: PartialEq> PartialEq for Aligned<T> {
    fn eq(&self, other: &Aligned<T>) -> bool {
        **self == **other
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn starts_on_a_cache_line_and_reads_like_a_vec() {
        for len in [0usize, 1, 15, 16, 17, 256, 289] {
            let v: Vec<i32> = (0..len as i32).map(|i| i * 3 - 7).collect();
            let mut a = Aligned::from_slice(&v);
            assert_eq!(a.as_ptr() as usize % 64, 0);
            assert_eq!(&*a, &v[..]);
            a[len.saturating_sub(1)..].iter_mut().for_each(|x| *x = 9);
            let b = a.clone();
            assert_eq!(a, b);
            assert_eq!(b.len(), len);
            let f = Aligned::filled(0.5f32, len);
            assert!(f.iter().all(|&x| x == 0.5) && f.len() == len);
        }
    }
}
