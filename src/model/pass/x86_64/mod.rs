//! Explicit x86-64 variants of the slip pass, one file per instruction set (the layout of
//! memchr's `arch/x86_64`). Each is a `#[target_feature]` function, so the callers in
//! `pass` reach them only through an [`Isa`](super::Isa) token.

pub(super) mod avx2;
pub(super) mod avx512;
