//! The on-line test compiled into tables of bits: one bit per basic
//! contact, realization and distinct pair window, in a machine word for
//! tables of at most 64 entries (every shipped task) or in a set of any
//! size ([`crate::bits`]).
//!
//! Per sample:
//!
//! 1. `C`, the contacts whose configuration domain holds the sample
//!    ([`crate::config`]);
//! 2. `P`, the windows that hold the sensed orientation, each distinct
//!    window tested once (realizations share them);
//! 3. `A`, the admitted realizations: `contacts(r)` within `C` and
//!    `windows(r)` within `P`; a state is configuration-compatible when
//!    one of its realizations is in `A`;
//! 4. when more than one state remains, the remaining states' admitted
//!    realizations that have no admitted superset in their state,
//!    fewest contacts first (then in table order: by state, then by
//!    place), through the exact wrench test of [`crate::force`] (each
//!    contact's cone computed once, when a test first needs it), until one
//!    of each state holds the box (for [`Want::Decision`], until two
//!    states hold: the sample is then undecided); a realization whose
//!    contacts include one that held it holds it too (the extra contacts
//!    may push with zero force), untested.
//!
//! Both kinds of sets run the same steps on the same floating-point values:
//! the same answers bit for bit (`tests/domains/golden.rs` pins them, and compares
//! the word tables with the sets of [`crate::AnalyticEstimator::general`]).

use crate::bits::Bits;
use crate::config::ConfigDomain;
use crate::force::{BoxBounds, ConeAt, ContactForce, compatible_listed};
use crate::realizations::Realization;
use crate::windows::PairWindow;
use contact_model::{StateIndex, StateSet};
use contact_simd::Isa;

/// A realization as bits: its contacts, its windows, its supersets in its
/// state, and its contacts in their order (a range of
/// [`BitTables::order`]).
#[derive(Clone, Debug)]
struct Real<B> {
    /// The state it realizes.
    state: usize,
    contacts: B,
    windows: B,
    supersets: B,
    /// The realizations (of any state) whose contacts are all among this
    /// one's, itself included.
    within: B,
    start: usize,
    len: usize,
}

/// A contact's cone: fixed in the gripper frame (computed off-line), or
/// turned by the sensed orientation (computed per sample).
#[derive(Clone, Copy, Debug)]
enum Cone {
    Fixed(ConeAt),
    Turned,
}

/// The compiled test, its sets of kind `B`; see the module docs.
#[derive(Clone, Debug)]
pub struct BitTables<B> {
    /// The instruction set the force tests run on.
    isa: Isa,
    windows: Vec<PairWindow>,
    reals: Vec<Real<B>>,
    /// Per state, its realizations.
    states: Vec<B>,
    /// Every realization, fewest contacts first (then in table order):
    /// the order of the force stage, so that a small realization that
    /// holds the box settles its supersets untested.
    by_size: Vec<usize>,
    order: Vec<usize>,
    cones: Vec<Cone>,
}

/// How far a sample's answer goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Want {
    /// The configuration stage alone.
    Config,
    /// Every state compatible with configuration and force.
    Candidates,
    /// Enough to name the single compatible state, or to know there is
    /// none: the force stage stops at the second state that holds the box
    /// (the other states' tests could not make the answer single again).
    Decision,
}

/// One sample's answer.
#[derive(Clone, Debug)]
pub struct Answer<B> {
    /// The contacts whose configuration domain holds the sample.
    pub contacts: B,
    /// The states compatible with the configuration.
    pub config: StateSet,
    /// The states compatible with configuration and force (the
    /// configuration's when not asked for; for [`Want::Decision`], the
    /// candidates when there are at most one, else two of them).
    pub candidates: StateSet,
}

/// What a sample's test takes besides the tables: the estimator's
/// domains and the sample's configuration, `phi` wrapped.
pub struct Sample<'a> {
    pub config: &'a [ConfigDomain],
    pub force: &'a [ContactForce],
    pub x: f64,
    pub y: f64,
    pub phi: f64,
    pub sin: f64,
    pub cos: f64,
}

impl<B: Bits> BitTables<B> {
    /// The compiled form of the domains and realizations, its force tests
    /// to run on `isa`, or `None` when a table is too large for `B`.
    pub fn new(force: &[ContactForce], states: &[Vec<Realization>], isa: Isa) -> Option<Self> {
        let n_reals = states.iter().map(Vec::len).sum::<usize>();
        if !B::fits(force.len()) || !B::fits(n_reals) {
            return None;
        }
        let mut windows: Vec<PairWindow> = Vec::new();
        let mut reals = Vec::new();
        let mut order = Vec::new();
        let mut state_bits = Vec::with_capacity(states.len());
        for rs in states {
            let first = reals.len();
            let mut bits = B::default();
            for r in rs {
                let mut w = B::default();
                for p in &r.pairs {
                    let at = windows
                        .iter()
                        .position(|q| {
                            q.phi0.to_bits() == p.phi0.to_bits()
                                && q.half.to_bits() == p.half.to_bits()
                        })
                        .unwrap_or_else(|| {
                            windows.push(*p);
                            windows.len() - 1
                        });
                    if !B::fits(at + 1) {
                        return None;
                    }
                    w.put(at, true);
                }
                bits.put(reals.len(), true);
                reals.push(Real {
                    state: state_bits.len(),
                    contacts: B::of(r.contacts.iter().copied()),
                    windows: w,
                    supersets: B::of(r.supersets.iter().map(|&s| first + s)),
                    within: B::default(),
                    start: order.len(),
                    len: r.contacts.len(),
                });
                order.extend(&r.contacts);
            }
            state_bits.push(bits);
        }
        for i in 0..reals.len() {
            reals[i].within =
                B::of((0..reals.len()).filter(|&j| reals[j].contacts.within(&reals[i].contacts)));
        }
        let mut by_size: Vec<usize> = (0..reals.len()).collect();
        by_size.sort_by_key(|&i| reals[i].len);
        Some(BitTables {
            isa,
            windows,
            by_size,
            reals,
            states: state_bits,
            order,
            cones: force
                .iter()
                .map(|f| f.fixed_cone().map_or(Cone::Turned, Cone::Fixed))
                .collect(),
        })
    }

    /// The admitted realizations of a sample of contacts `contacts` at
    /// (wrapped) orientation `phi`.
    #[inline]
    fn admitted(&self, contacts: &B, phi: f64) -> B {
        let mut ok = B::default();
        for (i, w) in self.windows.iter().enumerate() {
            ok.put(i, w.contains_fast(phi));
        }
        let mut a = B::default();
        for (i, r) in self.reals.iter().enumerate() {
            a.put(i, r.contacts.within(contacts) & r.windows.within(&ok));
        }
        a
    }

    /// The answer of sample `s`, as far as `want` asks; the force stage
    /// (on the box `bounds` gives) only when more than one state remains.
    #[inline]
    pub fn answer(&self, s: &Sample, want: Want, bounds: impl FnOnce() -> BoxBounds) -> Answer<B> {
        let mut contacts = B::default();
        for (i, d) in s.config.iter().enumerate() {
            contacts.put(i, d.contains(s.x, s.y, s.sin, s.cos));
        }
        let admitted = self.admitted(&contacts, s.phi);
        let mut config = StateSet::EMPTY;
        let mut n = 0;
        for (k, rs) in self.states.iter().enumerate() {
            if rs.meets(&admitted) {
                config.insert(StateIndex(k));
                n += 1;
            }
        }
        let candidates = if n <= 1 || want == Want::Config {
            config.clone()
        } else {
            // at most two states held, or no limit
            let most = if want == Want::Decision {
                2
            } else {
                usize::MAX
            };
            let stage =
                |cones: &mut [ConeAt]| self.force_stage(s, &admitted, cones, &bounds(), most);
            match self.cones.len() {
                0..=8 => stage(&mut [ConeAt::default(); 8]),
                9..=16 => stage(&mut [ConeAt::default(); 16]),
                17..=64 => stage(&mut [ConeAt::default(); 64]),
                n => stage(&mut vec![ConeAt::default(); n]),
            }
        };
        debug_assert!(candidates.iter().all(|k| config.contains(k)));
        Answer {
            contacts,
            config,
            candidates,
        }
    }

    /// The states compatible with the box, through their admitted
    /// realizations, until `most` of them hold; `cones` has a place for
    /// every contact.
    fn force_stage(
        &self,
        s: &Sample,
        admitted: &B,
        cones: &mut [ConeAt],
        b: &BoxBounds,
        most: usize,
    ) -> StateSet {
        // each contact's cone once, when a test first needs it
        let mut have = B::default();
        // realizations in order of size; one whose contacts include a
        // realization that held the box holds it too (its wrench set
        // contains the smaller one's: the extra contacts may push with
        // zero force), so it needs no test
        let mut out = StateSet::EMPTY;
        let mut held = B::default();
        let mut found = 0;
        for &i in &self.by_size {
            let r = &self.reals[i];
            let k = StateIndex(r.state);
            // not admitted, settled by an admitted superset of its state's
            // (tested anyway), or its state already holds
            if !admitted.has(i) || r.supersets.meets(admitted) || out.contains(k) {
                continue;
            }
            let holds = r.within.meets(&held) || {
                for c in r.contacts.members_not_in(&have) {
                    cones[c] = match self.cones[c] {
                        Cone::Fixed(k) => k,
                        Cone::Turned => s.force[c].at(s.sin, s.cos),
                    };
                }
                have.add(&r.contacts);
                let list = &self.order[r.start..r.start + r.len];
                let tested = compatible_listed(self.isa, cones, s.force, list, b);
                held.put(i, tested);
                tested
            };
            if holds {
                out.insert(k);
                found += 1;
                if found == most {
                    break;
                }
            }
        }
        out
    }
}
