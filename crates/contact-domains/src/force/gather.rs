//! The wrench test's entry points: the contacts' cones and point regions
//! gathered into the arrays of [`super::vertices`]'s test, on the stack for
//! the common sizes, in AVX2 where the caller's [`Isa`] has it (the
//! estimator's, detected when it is built).

use super::vertices::test;
use super::{BoxBounds, ConeAt, ContactForce, PointRegion, WrenchBox};
use contact_simd::Isa;
use nalgebra::Vector2;

/// Contacts of one realization whose generators live on the stack;
/// larger realizations take the heap (the test itself has no limit).
const STACK_CONTACTS: usize = 4;

/// Whether some wrench of the sum of the given contacts' sets lies in the
/// box, at sensed orientation `(sin_phi, cos_phi)`; on `isa` (the same
/// answer on each).
pub fn compatible(
    isa: Isa,
    contacts: &[&ContactForce],
    b: &WrenchBox,
    sin_phi: f64,
    cos_phi: f64,
) -> bool {
    let cones: Vec<ConeAt> = contacts.iter().map(|c| c.at(sin_phi, cos_phi)).collect();
    let list: Vec<usize> = (0..contacts.len()).collect();
    compatible_listed(isa, &cones, contacts, &list, &BoxBounds::new(b))
}

/// [`compatible`] of the contacts `list` (indices into `cones`, evaluated
/// at the sensed orientation, and into `regions`, the contacts), against
/// the bounds of the box. Any number of contacts: the polytope's vertices
/// have at most two non-zero weights whatever the number of generators.
pub fn compatible_listed<R: AsRegion>(
    isa: Isa,
    cones: &[ConeAt],
    regions: &[R],
    list: &[usize],
    b: &BoxBounds,
) -> bool {
    match list.len() {
        0..=STACK_CONTACTS => compatible_each(isa, cones, regions, list, b),
        _ => on_heap(cones, regions, list, b),
    }
}

/// A contact's point region, as the test finds it in its list of contacts.
pub trait AsRegion {
    fn region(&self) -> &PointRegion;
}

impl AsRegion for ContactForce {
    #[inline(always)]
    fn region(&self) -> &PointRegion {
        &self.region
    }
}

impl AsRegion for &ContactForce {
    #[inline(always)]
    fn region(&self) -> &PointRegion {
        &self.region
    }
}

/// The test of the contacts `list` (at most [`STACK_CONTACTS`] indices into
/// `cones` and `regions`) on arrays of a constant length, so that the
/// test's loops unroll and lose their bounds checks (the same operations).
/// Slices, not a struct, so that the arguments pass in registers.
#[inline(always)]
fn compatible_each<R: AsRegion>(
    isa: Isa,
    cones: &[ConeAt],
    regions: &[R],
    list: &[usize],
    b: &BoxBounds,
) -> bool {
    match list.len() {
        // no contact exerts no force
        0 => false,
        1 => on_stack::<2, R>(isa, cones, regions, list, b),
        2 => on_stack::<4, R>(isa, cones, regions, list, b),
        3 => on_stack::<6, R>(isa, cones, regions, list, b),
        _ => on_stack::<8, R>(isa, cones, regions, list, b),
    }
}

/// The test of any number of contacts (indices into `cones` and
/// `regions`), on the heap (out of line: no shipped task has one, and the
/// common sizes' callers stay small).
#[cold]
#[inline(never)]
fn on_heap<R: AsRegion>(cones: &[ConeAt], regions: &[R], list: &[usize], b: &BoxBounds) -> bool {
    let n = 2 * list.len();
    let mut gens = vec![Vector2::zeros(); n];
    let mut owner = vec![0usize; n];
    let mut hi = vec![0.0; n];
    let mut lo = vec![0.0; n];
    let mut listed: Vec<&PointRegion> = Vec::with_capacity(list.len());
    for (c, &i) in list.iter().enumerate() {
        listed.push(regions[i].region());
        put(c, &cones[i], &mut gens, &mut owner, &mut hi, &mut lo);
    }
    test(&gens, &owner, &hi, &lo, &listed, b)
}

/// [`test`] of the `N / 2` (at least one, at most [`STACK_CONTACTS`])
/// contacts `list` on arrays of `N` generators, in AVX2 where `isa` has
/// it (the same operations on the same values: the same bits).
#[inline]
fn on_stack<const N: usize, R: AsRegion>(
    isa: Isa,
    cones: &[ConeAt],
    regions: &[R],
    list: &[usize],
    b: &BoxBounds,
) -> bool {
    #[cfg(target_arch = "x86_64")]
    if isa.has_avx2() {
        // SAFETY: an `Isa` that has AVX2 exists only where the processor
        // runs it (`contact_simd`'s contract).
        return unsafe { on_stack_avx2::<N, R>(cones, regions, list, b) };
    }
    on_stack_impl::<N, R>(cones, regions, list, b)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn on_stack_avx2<const N: usize, R: AsRegion>(
    cones: &[ConeAt],
    regions: &[R],
    list: &[usize],
    b: &BoxBounds,
) -> bool {
    on_stack_impl::<N, R>(cones, regions, list, b)
}

#[inline(always)]
fn on_stack_impl<const N: usize, R: AsRegion>(
    cones: &[ConeAt],
    regions: &[R],
    list: &[usize],
    b: &BoxBounds,
) -> bool {
    let mut gens = [Vector2::zeros(); N];
    let mut owner = [0usize; N];
    let mut hi = [0.0; N];
    let mut lo = [0.0; N];
    // the first region fills the places past the list (never read)
    let mut listed: [&PointRegion; STACK_CONTACTS] = [regions[list[0]].region(); STACK_CONTACTS];
    for (c, &i) in list.iter().enumerate() {
        listed[c] = regions[i].region();
        put(c, &cones[i], &mut gens, &mut owner, &mut hi, &mut lo);
    }
    test(&gens, &owner, &hi, &lo, &listed[..list.len()], b)
}

/// Cone `c`'s generators (places `2c`, `2c + 1`), owner and torque
/// supports into the test's arrays.
#[inline(always)]
fn put(
    c: usize,
    cone: &ConeAt,
    gens: &mut [Vector2<f64>],
    owner: &mut [usize],
    hi: &mut [f64],
    lo: &mut [f64],
) {
    for s in 0..2 {
        let m = 2 * c + s;
        gens[m] = cone.gens[s];
        owner[m] = c;
        hi[m] = cone.hi[s];
        lo[m] = cone.lo[s];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use contact_model::Task;
    use proptest::prelude::*;

    /// The force models of every basic contact of the peg-in-hole task
    /// (built once: the task derives its states).
    fn peg_contacts() -> &'static [ContactForce] {
        static FORCE: std::sync::OnceLock<Vec<ContactForce>> = std::sync::OnceLock::new();
        FORCE.get_or_init(|| {
            let path = concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../data/tasks/peg-in-hole.toml"
            );
            let text = std::fs::read_to_string(path).expect("task file");
            let task = Task::from_toml_str(&text, path).expect("task");
            task.states()
                .basic_contacts()
                .into_iter()
                .map(|c| ContactForce::new(&task, c))
                .collect()
        })
    }

    proptest! {
        /// Both entry points (the cones evaluated here, or by the caller)
        /// gather the same generators, supports and regions as the test's
        /// plain arrays, for every list size (on the
        /// stack up to four contacts, on the heap past them), on every
        /// instruction set the processor has.
        #[test]
        fn listed_and_referenced_cones_test_as_the_plain_arrays(
            picks in proptest::collection::vec(0..64usize, 1..7),
            phi in -0.5..0.5f64,
            fx in -30.0..30.0f64, fy in -30.0..30.0f64, tau in -800.0..800.0f64,
            ef in 0.01..2.0f64, etau in 0.1..40.0f64,
        ) {
            let force = peg_contacts();
            let list: Vec<usize> = picks.iter().map(|&p| p % force.len()).collect();
            let (sin, cos) = phi.sin_cos();
            let cones: Vec<ConeAt> = force.iter().map(|f| f.at(sin, cos)).collect();
            let wrench = WrenchBox {
                force: Vector2::new(fx, fy),
                torque: tau,
                force_err: Vector2::new(ef, ef),
                torque_err: etau,
            };
            let b = BoxBounds::new(&wrench);
            let mut gens = Vec::new();
            let mut owner = Vec::new();
            let (mut hi, mut lo) = (Vec::new(), Vec::new());
            for (c, &i) in list.iter().enumerate() {
                let k = &cones[i];
                gens.extend(k.gens);
                owner.extend([c, c]);
                hi.extend(k.hi);
                lo.extend(k.lo);
            }
            let listed: Vec<&ContactForce> = list.iter().map(|&i| &force[i]).collect();
            let regions: Vec<&PointRegion> = listed.iter().map(|f| &f.region).collect();
            let plain = test(&gens, &owner, &hi, &lo, &regions, &b);
            for isa in Isa::available() {
                prop_assert_eq!(compatible_listed(isa, &cones, force, &list, &b), plain);
                prop_assert_eq!(compatible(isa, &listed, &wrench, sin, cos), plain);
            }
        }
    }
}
