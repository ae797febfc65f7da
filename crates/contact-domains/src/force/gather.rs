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
pub const STACK_CONTACTS: usize = 4;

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
    let refs: Vec<&ConeAt> = cones.iter().collect();
    let regions: Vec<&PointRegion> = contacts.iter().map(|c| &c.region).collect();
    compatible_cones(isa, &refs, &regions, &BoxBounds::new(b))
}

/// [`compatible`] on cones already evaluated at the sensed orientation,
/// with their contacts' point regions, against the bounds of the box.
/// Any number of contacts: the polytope's vertices have at most two
/// non-zero weights whatever the number of generators.
pub fn compatible_cones(
    isa: Isa,
    cones: &[&ConeAt],
    regions: &[&PointRegion],
    b: &BoxBounds,
) -> bool {
    const FIRST: [u8; STACK_CONTACTS] = [0, 1, 2, 3];
    match cones.len() {
        k @ 0..=STACK_CONTACTS => compatible_each(isa, cones, regions, &FIRST[..k], b),
        k => on_heap(cones, regions, 0..k, b),
    }
}

/// [`compatible_cones`] of the contacts `list` (indices into `cones` and
/// `force`), gathered straight into the test's arrays: the same test on
/// the same values.
pub fn compatible_listed(
    isa: Isa,
    cones: &[ConeAt],
    force: &[ContactForce],
    list: &[u8],
    b: &BoxBounds,
) -> bool {
    match list.len() {
        0..=STACK_CONTACTS => compatible_each(isa, cones, force, list, b),
        _ => on_heap(cones, force, list.iter().map(|&i| i as usize), b),
    }
}

/// A contact's cone, as the test finds it in its list of cones.
trait AsCone {
    fn cone(&self) -> &ConeAt;
}

impl AsCone for ConeAt {
    #[inline(always)]
    fn cone(&self) -> &ConeAt {
        self
    }
}

impl AsCone for &ConeAt {
    #[inline(always)]
    fn cone(&self) -> &ConeAt {
        self
    }
}

/// A contact's point region, as the test finds it in its list of regions.
trait AsRegion {
    fn region(&self) -> &PointRegion;
}

impl AsRegion for ContactForce {
    #[inline(always)]
    fn region(&self) -> &PointRegion {
        &self.region
    }
}

impl AsRegion for &PointRegion {
    #[inline(always)]
    fn region(&self) -> &PointRegion {
        self
    }
}

/// The test of the contacts `list` (at most [`STACK_CONTACTS`] indices into
/// `cones` and `regions`) on arrays of a constant length, so that the
/// test's loops unroll and lose their bounds checks (the same operations).
/// Slices, not a struct, so that the arguments pass in registers.
#[inline(always)]
fn compatible_each<C: AsCone, R: AsRegion>(
    isa: Isa,
    cones: &[C],
    regions: &[R],
    list: &[u8],
    b: &BoxBounds,
) -> bool {
    match list.len() {
        // no contact exerts no force
        0 => false,
        1 => on_stack::<2, C, R>(isa, cones, regions, list, b),
        2 => on_stack::<4, C, R>(isa, cones, regions, list, b),
        3 => on_stack::<6, C, R>(isa, cones, regions, list, b),
        _ => on_stack::<8, C, R>(isa, cones, regions, list, b),
    }
}

/// The test of any number of contacts (indices into `cones` and
/// `regions`), on the heap (out of line: no shipped task has one, and the
/// common sizes' callers stay small).
#[cold]
#[inline(never)]
fn on_heap<C: AsCone, R: AsRegion>(
    cones: &[C],
    regions: &[R],
    list: impl ExactSizeIterator<Item = usize>,
    b: &BoxBounds,
) -> bool {
    let n = 2 * list.len();
    let mut gens = vec![Vector2::zeros(); n];
    let mut owner = vec![0usize; n];
    let mut hi = vec![0.0; n];
    let mut lo = vec![0.0; n];
    let mut listed: Vec<&PointRegion> = Vec::with_capacity(list.len());
    for (c, i) in list.enumerate() {
        listed.push(regions[i].region());
        put(c, cones[i].cone(), &mut gens, &mut owner, &mut hi, &mut lo);
    }
    test(&gens, &owner, &hi, &lo, &listed, b)
}

/// [`test`] of the `N / 2` (at least one, at most [`STACK_CONTACTS`])
/// contacts `list` on arrays of `N` generators, in AVX2 where `isa` has
/// it (the same operations on the same values: the same bits).
#[inline]
fn on_stack<const N: usize, C: AsCone, R: AsRegion>(
    isa: Isa,
    cones: &[C],
    regions: &[R],
    list: &[u8],
    b: &BoxBounds,
) -> bool {
    #[cfg(target_arch = "x86_64")]
    if isa.has_avx2() {
        // SAFETY: an `Isa` that has AVX2 exists only where the processor
        // runs it (`contact_simd`'s contract).
        return unsafe { on_stack_avx2::<N, C, R>(cones, regions, list, b) };
    }
    on_stack_impl::<N, C, R>(cones, regions, list, b)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn on_stack_avx2<const N: usize, C: AsCone, R: AsRegion>(
    cones: &[C],
    regions: &[R],
    list: &[u8],
    b: &BoxBounds,
) -> bool {
    on_stack_impl::<N, C, R>(cones, regions, list, b)
}

#[inline(always)]
fn on_stack_impl<const N: usize, C: AsCone, R: AsRegion>(
    cones: &[C],
    regions: &[R],
    list: &[u8],
    b: &BoxBounds,
) -> bool {
    let mut gens = [Vector2::zeros(); N];
    let mut owner = [0usize; N];
    let mut hi = [0.0; N];
    let mut lo = [0.0; N];
    // the first region fills the places past the list (never read)
    let mut listed: [&PointRegion; STACK_CONTACTS] =
        [regions[list[0] as usize].region(); STACK_CONTACTS];
    for (c, &i) in list.iter().enumerate() {
        let i = i as usize;
        listed[c] = regions[i].region();
        put(c, cones[i].cone(), &mut gens, &mut owner, &mut hi, &mut lo);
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
        /// Both entry points gather the same generators, supports and
        /// regions as the test's plain arrays, for every list size (on the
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
            let list: Vec<u8> = picks.iter().map(|&p| (p % force.len()) as u8).collect();
            let (sin, cos) = phi.sin_cos();
            let cones: Vec<ConeAt> = force.iter().map(|f| f.at(sin, cos)).collect();
            let b = BoxBounds::new(&WrenchBox {
                force: Vector2::new(fx, fy),
                torque: tau,
                force_err: Vector2::new(ef, ef),
                torque_err: etau,
            });
            let mut gens = Vec::new();
            let mut owner = Vec::new();
            let (mut hi, mut lo) = (Vec::new(), Vec::new());
            for (c, &i) in list.iter().enumerate() {
                let k = &cones[i as usize];
                gens.extend(k.gens);
                owner.extend([c, c]);
                hi.extend(k.hi);
                lo.extend(k.lo);
            }
            let refs: Vec<&ConeAt> = list.iter().map(|&i| &cones[i as usize]).collect();
            let regions: Vec<&PointRegion> =
                list.iter().map(|&i| &force[i as usize].region).collect();
            let plain = test(&gens, &owner, &hi, &lo, &regions, &b);
            for isa in Isa::available() {
                prop_assert_eq!(compatible_listed(isa, &cones, force, &list, &b), plain);
                prop_assert_eq!(compatible_cones(isa, &refs, &regions, &b), plain);
            }
        }
    }
}
