//! Which compiled variant of the slip pass runs: a token that safe code cannot forge.
//!
//! The AVX2 and AVX-512 passes are `#[target_feature]` functions; calling them on a processor
//! without those instructions is undefined behaviour. [`Isa`] is the proof that the processor
//! has them: its field is private, and the only safe ways to get one run the detection
//! ([`Isa::detect`], [`Isa::get`]). [`Isa::new_unchecked`] is the `unsafe` form for a caller
//! that knows better.

/// The instruction sets the slip pass has a variant for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum IsaKind {
    /// Baseline x86-64 (SSE2) or any other architecture: plain Rust, auto-vectorized.
    Portable,
    /// AVX2.
    Avx2,
    /// AVX-512 F.
    Avx512,
}

impl IsaKind {
    /// Every kind, slowest first.
    pub const ALL: [IsaKind; 3] = [IsaKind::Portable, IsaKind::Avx2, IsaKind::Avx512];

    /// Name for reports and the `--isa` flag.
    pub fn name(self) -> &'static str {
        match self {
            IsaKind::Portable => "portable",
            IsaKind::Avx2 => "avx2",
            IsaKind::Avx512 => "avx512",
        }
    }

    /// The kind with this name.
    pub fn from_name(name: &str) -> Option<IsaKind> {
        IsaKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// Whether this processor can run the variant.
    pub fn supported(self) -> bool {
        match self {
            IsaKind::Portable => true,
            #[cfg(target_arch = "x86_64")]
            IsaKind::Avx2 => std::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            IsaKind::Avx512 => std::is_x86_feature_detected!("avx512f"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }
}

/// A variant of the slip pass this processor can run (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Isa(IsaKind);

impl Isa {
    /// The portable variant, which runs everywhere.
    pub const PORTABLE: Isa = Isa(IsaKind::Portable);

    /// The best variant this processor supports.
    pub fn detect() -> Isa {
        [IsaKind::Avx512, IsaKind::Avx2]
            .into_iter()
            .find_map(Isa::get)
            .unwrap_or(Isa::PORTABLE)
    }

    /// The variant `kind`, if this processor supports it.
    pub fn get(kind: IsaKind) -> Option<Isa> {
        kind.supported().then_some(Isa(kind))
    }

    /// Every variant this processor supports, slowest first (for tests and benchmarks).
    pub fn all_supported() -> Vec<Isa> {
        IsaKind::ALL.into_iter().filter_map(Isa::get).collect()
    }

    /// The variant `kind` without checking the processor.
    ///
    /// # Safety
    /// The processor must support `kind` (see [`IsaKind::supported`]): the passes of that
    /// variant use its instructions unconditionally.
    pub unsafe fn new_unchecked(kind: IsaKind) -> Isa {
        Isa(kind)
    }

    /// Which variant it is.
    pub fn kind(self) -> IsaKind {
        self.0
    }

    /// Name for reports.
    pub fn name(self) -> &'static str {
        self.0.name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn detection_gives_a_supported_variant() {
        let best = Isa::detect();
        assert!(best.kind().supported());
        assert_eq!(Isa::get(IsaKind::Portable), Some(Isa::PORTABLE));
        assert!(Isa::all_supported().contains(&best));
        for k in IsaKind::ALL {
            assert_eq!(IsaKind::from_name(k.name()), Some(k));
            assert_eq!(Isa::get(k).is_some(), k.supported());
        }
        assert_eq!(IsaKind::from_name("sse9"), None);
    }
}
