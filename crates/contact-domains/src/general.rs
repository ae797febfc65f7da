//! The on-line test for a task of any size, on sets: every realization as
//! a list of contacts, a contact set and its pair windows. The reference
//! that [`crate::compact`]'s flat form answers like bit for bit, and the
//! path of tasks too large for it (more than 64 basic contacts,
//! realizations or windows).

use crate::config::ConfigDomain;
use crate::force::{
    BoxBounds, ConeAt, ContactForce, PointRegion, STACK_CONTACTS, compatible_cones,
};
use crate::windows::PairWindow;
use contact_model::bitset::BitSet;
use contact_model::{ContactId, StateIndex, StateSet, Task};
use contact_simd::Isa;

/// One realization of a state: its contacts as indices into the
/// estimator's basic-contact table, and as a set over that table.
#[derive(Clone, Debug)]
pub struct Realization {
    pub contacts: Vec<usize>,
    pub mask: BitSet,
    /// Orientation windows of its pairs of contacts that fix `phi`.
    pub pairs: Vec<PairWindow>,
    /// The state's other realizations that hold all of its contacts and
    /// more (indices into the state's list). With non-negative weights a
    /// superset's wrench set contains this one's, so when a superset is
    /// admitted too, its force test decides for both.
    pub supersets: Vec<usize>,
}

impl Realization {
    /// Whether the configuration test admits this realization: all its
    /// contacts' domains hold the sample and its pairs' windows its angle.
    #[inline]
    pub fn admits(&self, mask: &BitSet, phi: f64) -> bool {
        self.mask.is_subset(mask) && self.pairs.iter().all(|w| w.contains(phi))
    }
}

/// Every state's realizations over the table `basic` of basic contacts.
pub fn realizations(task: &Task, basic: &[ContactId]) -> Vec<Vec<Realization>> {
    let index = |c: ContactId| basic.iter().position(|b| *b == c).unwrap_or(0);
    task.states()
        .iter()
        .map(|(_, s)| {
            s.realizations
                .iter()
                .map(|r| {
                    let contacts: Vec<usize> = r.iter().map(index).collect();
                    let mask: BitSet = contacts.iter().copied().collect();
                    let ids: Vec<ContactId> = r.iter().collect();
                    let mut pairs = Vec::new();
                    for (k, a) in ids.iter().enumerate() {
                        for b in &ids[k + 1..] {
                            let (ca, cb) = (task.contacts().get(*a), task.contacts().get(*b));
                            pairs.extend(PairWindow::new(task, ca, cb));
                        }
                    }
                    Realization {
                        contacts,
                        mask,
                        pairs,
                        supersets: Vec::new(),
                    }
                })
                .collect::<Vec<Realization>>()
        })
        .map(|mut rs: Vec<Realization>| {
            for a in 0..rs.len() {
                let sup: Vec<usize> = (0..rs.len())
                    .filter(|&b| b != a && rs[a].mask.is_proper_subset(&rs[b].mask))
                    .collect();
                rs[a].supersets = sup;
            }
            rs
        })
        .collect()
}

/// States compatible with the configuration alone, and the contact mask
/// behind them.
pub fn config_states(
    config: &[ConfigDomain],
    states: &[Vec<Realization>],
    x: f64,
    y: f64,
    phi: f64,
    sin: f64,
    cos: f64,
) -> (StateSet, BitSet) {
    let mut mask = BitSet::new();
    for (i, d) in config.iter().enumerate() {
        if d.contains(x, y, sin, cos) {
            mask.insert(i);
        }
    }
    let mut set = StateSet::EMPTY;
    for (k, rs) in states.iter().enumerate() {
        if rs.iter().any(|r| r.admits(&mask, phi)) {
            set.insert(StateIndex(k));
        }
    }
    (set, mask)
}

/// The cones of the contacts in `mask` (all for `None`) at the sensed
/// orientation.
pub fn cones_at(
    force: &[ContactForce],
    mask: Option<&BitSet>,
    sin: f64,
    cos: f64,
) -> Vec<Option<ConeAt>> {
    force
        .iter()
        .enumerate()
        .map(|(i, f)| mask.is_none_or(|m| m.contains(i)).then(|| f.at(sin, cos)))
        .collect()
}

/// Whether the wrench box is compatible with a state through one of its
/// realizations `rs` that `admit` lets through; the test on `isa`.
pub fn force_state(
    isa: Isa,
    force: &[ContactForce],
    rs: &[Realization],
    admit: impl Fn(&Realization) -> bool,
    b: &BoxBounds,
    cones: &[Option<ConeAt>],
) -> bool {
    rs.iter()
        .filter(|r| admit(r))
        // a realization whose admitted superset is tested anyway
        .filter(|r| !r.supersets.iter().any(|&s| admit(&rs[s])))
        .any(|r| realization_holds(isa, force, r, b, cones))
}

/// The exact wrench test of one realization, on the cones of the sample
/// (a contact whose cone was not evaluated answers soundly, true).
fn realization_holds(
    isa: Isa,
    force: &[ContactForce],
    r: &Realization,
    b: &BoxBounds,
    cones: &[Option<ConeAt>],
) -> bool {
    if r.contacts.len() > STACK_CONTACTS {
        let mut list: Vec<&ConeAt> = Vec::with_capacity(r.contacts.len());
        let mut regions: Vec<&PointRegion> = Vec::with_capacity(r.contacts.len());
        for &i in &r.contacts {
            let Some(c) = &cones[i] else { return true };
            list.push(c);
            regions.push(&force[i].region);
        }
        return compatible_cones(isa, &list, &regions, b);
    }
    let zero = ConeAt::default();
    let mut list: [&ConeAt; STACK_CONTACTS] = [&zero; STACK_CONTACTS];
    let none = PointRegion::default();
    let mut regions: [&PointRegion; STACK_CONTACTS] = [&none; STACK_CONTACTS];
    for ((slot, reg), &i) in list.iter_mut().zip(regions.iter_mut()).zip(&r.contacts) {
        let Some(c) = &cones[i] else { return true };
        *slot = c;
        *reg = &force[i].region;
    }
    let k = r.contacts.len();
    compatible_cones(isa, &list[..k], &regions[..k], b)
}

/// The candidates of a sample whose configuration candidates are
/// `config` (more than one) and contact mask `mask`; the force tests on
/// `isa`.
#[allow(clippy::too_many_arguments)]
pub fn force_states(
    isa: Isa,
    force: &[ContactForce],
    states: &[Vec<Realization>],
    config: &StateSet,
    mask: &BitSet,
    phi: f64,
    sin: f64,
    cos: f64,
    b: &BoxBounds,
) -> StateSet {
    // cones only of the contacts of the admitted realizations
    let mut needed = BitSet::new();
    for k in config.iter() {
        for r in states[k.0].iter().filter(|r| r.admits(mask, phi)) {
            for &i in &r.contacts {
                needed.insert(i);
            }
        }
    }
    let cones = cones_at(force, Some(&needed), sin, cos);
    // the admitted realizations without an admitted superset in their
    // state, fewest contacts first (then by state and place); one whose
    // contacts include a realization that held the box holds it too (its
    // wrench set contains the smaller one's: the extra contacts may push
    // with zero force), so it needs no test
    let admit = |r: &Realization| r.admits(mask, phi);
    let mut order: Vec<(usize, usize, usize)> = Vec::new();
    for k in config.iter() {
        let rs = &states[k.0];
        for (j, r) in rs.iter().enumerate() {
            if admit(r) && !r.supersets.iter().any(|&s| admit(&rs[s])) {
                order.push((r.contacts.len(), k.0, j));
            }
        }
    }
    order.sort_unstable();
    let mut out = StateSet::EMPTY;
    let mut held: Vec<&BitSet> = Vec::new();
    for (_, k, j) in order {
        if out.contains(StateIndex(k)) {
            continue;
        }
        let r = &states[k][j];
        if held.iter().any(|h| h.is_subset(&r.mask)) {
            out.insert(StateIndex(k));
        } else if realization_holds(isa, force, r, b, &cones) {
            out.insert(StateIndex(k));
            held.push(&r.mask);
        }
    }
    out
}
