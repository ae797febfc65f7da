//! The processor's vector instruction sets, detected once: the one way the
//! workspace chooses SIMD code (`contact-nn`'s kernels, `contact-domains`'
//! configuration and force tests).
//!
//! An [`Isa`] is a token: it is made only by [`Isa::detect`],
//! [`Isa::available`] and [`Isa::baseline`], which ask the processor (its
//! field is private), so holding one is the proof that the processor runs
//! the instruction set it names. An estimator, a packed net or a training
//! run detects once, when it is built, keeps its `Isa` and hands it down;
//! a kernel then dispatches on [`Isa::kind`] to a copy of its portable
//! code compiled with `#[target_feature(enable = ...)]`, the same
//! operations on the same values (no fused multiply-add is enabled), so
//! every instruction set gives the same bits.
//!
//! # Safety contract
//!
//! This is the argument every `unsafe` call of `#[target_feature]` code in
//! the workspace rests on, stated once here:
//!
//! * an `Isa` of kind [`IsaKind::Avx2`] exists only where
//!   `is_x86_feature_detected!("avx2")` was true: code compiled with
//!   `#[target_feature(enable = "avx2")]` (which implies AVX) may run;
//! * an `Isa` of kind [`IsaKind::Avx512`] exists only where both
//!   `is_x86_feature_detected!("avx512f")` and `("avx2")` were true: code
//!   compiled for `avx512f` or for `avx2` may run;
//! * [`IsaKind::Baseline`] promises nothing beyond what the build targets.
//!
//! So a dispatch may call AVX2 code for [`Isa::has_avx2`] (both x86 kinds)
//! and AVX-512F code for [`IsaKind::Avx512`] alone. A detected instruction
//! set does not go away while the program runs, so a token may be kept
//! for the life of the value that holds it and copied between threads.

/// The instruction sets the kernels are compiled for (the same bits on
/// each).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum IsaKind {
    /// Whatever the build targets (SSE2 on plain x86-64).
    Baseline,
    /// AVX2.
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// AVX-512F, with AVX2.
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

/// An instruction set this processor has (see the crate docs: holding
/// one is the proof that the processor runs it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Isa(IsaKind);

impl Isa {
    /// The widest the processor has: AVX-512F (with AVX2), AVX2, or the
    /// baseline.
    pub fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            let avx2 = std::is_x86_feature_detected!("avx2");
            if avx2 && std::is_x86_feature_detected!("avx512f") {
                return Isa(IsaKind::Avx512);
            }
            if avx2 {
                return Isa(IsaKind::Avx2);
            }
        }
        Isa(IsaKind::Baseline)
    }

    /// Every one the processor has, the baseline first and the widest
    /// last: for the tests that compare every instruction set present bit
    /// for bit.
    pub fn available() -> Vec<Isa> {
        let mut v = vec![Isa(IsaKind::Baseline)];
        #[cfg(target_arch = "x86_64")]
        {
            let avx2 = std::is_x86_feature_detected!("avx2");
            if avx2 {
                v.push(Isa(IsaKind::Avx2));
            }
            if avx2 && std::is_x86_feature_detected!("avx512f") {
                v.push(Isa(IsaKind::Avx512));
            }
        }
        v
    }

    /// The portable code alone (every processor runs it).
    pub const fn baseline() -> Isa {
        Isa(IsaKind::Baseline)
    }

    /// Which instruction set it is.
    #[inline]
    pub const fn kind(self) -> IsaKind {
        self.0
    }

    /// Whether code compiled for AVX2 may run: AVX2 or AVX-512F (which
    /// [`Isa::detect`] takes only with AVX2).
    #[inline]
    pub const fn has_avx2(self) -> bool {
        match self.0 {
            IsaKind::Baseline => false,
            #[cfg(target_arch = "x86_64")]
            IsaKind::Avx2 | IsaKind::Avx512 => true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_detected_set_is_the_widest_available_one() {
        let all = Isa::available();
        assert_eq!(all[0], Isa::baseline());
        assert_eq!(all.last(), Some(&Isa::detect()));
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn a_token_claims_only_what_the_processor_reports() {
        for isa in Isa::available() {
            let avx2 = std::is_x86_feature_detected!("avx2");
            assert_eq!(isa.has_avx2(), isa.kind() != IsaKind::Baseline);
            assert!(!isa.has_avx2() || avx2, "{isa:?} without AVX2");
            if isa.kind() == IsaKind::Avx512 {
                assert!(std::is_x86_feature_detected!("avx512f"));
            }
        }
    }
}
