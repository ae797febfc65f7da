//! The on-line test compiled into flat tables of bits, for a task of at
//! most 64 basic contacts, 64 realizations and 64 distinct pair windows
//! (every shipped task; larger ones take [`crate::general`]).
//!
//! Per sample, with one bit per basic contact, realization and window:
//!
//! 1. `C`, the contacts whose configuration domain holds the sample
//!    ([`crate::config_flat`]: straight-line arithmetic, SIMD across the
//!    samples of a batch);
//! 2. `P`, the windows that hold the sensed orientation, each distinct
//!    window tested once (realizations share them);
//! 3. `A`, the admitted realizations: `contacts(r) & !C == 0` and
//!    `windows(r) & !P == 0`; a state is configuration-compatible when
//!    `realizations(k) & A != 0`;
//! 4. when more than one state remains, the remaining states' admitted
//!    realizations that have no admitted superset in their state
//!    (`supersets(r) & A == 0`), fewest contacts first, through the exact
//!    wrench test of [`crate::force`] (each contact's cone computed once,
//!    when a test first needs it), until one of each state holds the box
//!    (for [`Want::Decision`], until two states hold: the sample is then
//!    undecided);
//!    a realization whose contacts include one that held it holds it too
//!    (the extra contacts may push with zero force), untested.
//!
//! The same sets, realizations, windows and force tests, in the same
//! order, as [`crate::general`], on the same floating-point values: the
//! same answers bit for bit (`tests/golden.rs`, and the comparison of both
//! paths below).

use crate::config::ConfigDomain;
use crate::force::{BoxBounds, ConeAt, ContactForce, compatible_listed};
use crate::general::Realization;
use crate::windows::PairWindow;
use contact_model::bitset::BitSet;
use contact_model::{StateIndex, StateSet};
use contact_simd::Isa;

/// A realization as bits: its contacts, its windows, its admitted
/// supersets' realizations, and its contacts in their order (a range of
/// [`Compact::order`]).
#[derive(Clone, Copy, Debug)]
struct Real {
    /// The state it realizes.
    state: u32,
    contacts: u64,
    windows: u64,
    supersets: u64,
    /// The realizations (of any state) whose contacts are all among this
    /// one's, itself included.
    within: u64,
    start: u32,
    len: u32,
}

/// A contact's cone: fixed in the gripper frame (computed off-line), or
/// turned by the sensed orientation (computed per sample).
#[derive(Clone, Copy, Debug)]
enum Cone {
    Fixed(ConeAt),
    Turned,
}

/// The compiled test; see the module docs.
#[derive(Clone, Debug)]
pub struct Compact {
    /// The instruction set the configuration and force tests run on.
    isa: Isa,
    windows: Vec<PairWindow>,
    reals: Vec<Real>,
    /// Per state, its realizations' bits.
    states: Vec<u64>,
    /// Every realization, fewest contacts first (then in table order):
    /// the order of the force stage, so that a small realization that
    /// holds the box settles its supersets untested.
    by_size: Vec<u8>,
    order: Vec<u8>,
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

/// One sample's answer, as bits and sets.
#[derive(Clone, Debug)]
pub struct Answer {
    /// The contacts whose configuration domain holds the sample.
    pub contacts: u64,
    /// The states compatible with the configuration.
    pub config: StateSet,
    /// The states compatible with configuration and force (the
    /// configuration's when not asked for; for [`Want::Decision`], the
    /// candidates when there are at most one, else two of them).
    pub candidates: StateSet,
}

/// The members of `bits`, ascending.
#[inline]
fn members(mut bits: u64) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (bits != 0).then(|| {
            let i = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            i
        })
    })
}

/// A set over the table from its bits.
pub fn bitset_of(bits: u64) -> BitSet {
    let mut s = BitSet::new();
    for i in members(bits) {
        s.insert(i);
    }
    s
}

impl Compact {
    /// The compiled form of the domains and realizations, its tests to run
    /// on `isa`, or `None` when the task has more than 64 basic contacts,
    /// realizations or windows.
    pub fn new(
        config: &[ConfigDomain],
        force: &[ContactForce],
        states: &[Vec<Realization>],
        isa: Isa,
    ) -> Option<Self> {
        if config.len() > 64 || states.iter().map(Vec::len).sum::<usize>() > 64 {
            return None;
        }
        let mut windows: Vec<PairWindow> = Vec::new();
        let mut reals = Vec::new();
        let mut order = Vec::new();
        let mut state_bits = Vec::with_capacity(states.len());
        for rs in states {
            let first = reals.len();
            let mut bits = 0u64;
            for r in rs {
                let mut w = 0u64;
                for p in &r.pairs {
                    let at = match windows.iter().position(|q| {
                        q.phi0.to_bits() == p.phi0.to_bits() && q.half.to_bits() == p.half.to_bits()
                    }) {
                        Some(at) => at,
                        None => {
                            windows.push(*p);
                            windows.len() - 1
                        }
                    };
                    if at >= 64 {
                        return None;
                    }
                    w |= 1 << at;
                }
                bits |= 1 << reals.len();
                reals.push(Real {
                    state: state_bits.len() as u32,
                    contacts: r.contacts.iter().fold(0, |m, &i| m | 1 << i),
                    windows: w,
                    supersets: r.supersets.iter().fold(0, |m, &s| m | 1 << (first + s)),
                    within: 0,
                    start: order.len() as u32,
                    len: r.contacts.len() as u32,
                });
                order.extend(r.contacts.iter().map(|&i| i as u8));
            }
            state_bits.push(bits);
        }
        for i in 0..reals.len() {
            let c = reals[i].contacts;
            reals[i].within = (0..reals.len())
                .filter(|&j| reals[j].contacts & !c == 0)
                .fold(0, |m, j| m | 1 << j);
        }
        let mut by_size: Vec<u8> = (0..reals.len() as u8).collect();
        by_size.sort_by_key(|&i| reals[i as usize].len);
        Some(Compact {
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

    /// The contacts (bits) of `config` whose domain holds one sample.
    #[inline]
    pub fn mask(config: &[ConfigDomain], x: f64, y: f64, sin: f64, cos: f64) -> u64 {
        let mut m = 0;
        for (i, d) in config.iter().enumerate() {
            m |= u64::from(d.contains(x, y, sin, cos)) << i;
        }
        m
    }

    /// The admitted realizations (bits) of a sample of contact mask
    /// `contacts` at (wrapped) orientation `phi`.
    #[inline]
    fn admitted(&self, contacts: u64, phi: f64) -> u64 {
        let mut ok = 0u64;
        for (i, w) in self.windows.iter().enumerate() {
            ok |= u64::from(w.contains_fast(phi)) << i;
        }
        let mut a = 0u64;
        for (i, r) in self.reals.iter().enumerate() {
            let fits = (r.contacts & !contacts == 0) & (r.windows & !ok == 0);
            a |= u64::from(fits) << i;
        }
        a
    }

    /// The answer of a sample of contact mask `contacts` at (wrapped)
    /// orientation `phi`, as far as `want` asks; the force stage (on the
    /// box `bounds` gives) only when more than one state remains.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub fn answer(
        &self,
        force: &[ContactForce],
        contacts: u64,
        phi: f64,
        sin: f64,
        cos: f64,
        want: Want,
        bounds: impl FnOnce() -> BoxBounds,
    ) -> Answer {
        let admitted = self.admitted(contacts, phi);
        let mut config = StateSet::EMPTY;
        let mut n = 0;
        for (k, &rs) in self.states.iter().enumerate() {
            if rs & admitted != 0 {
                config.insert(StateIndex(k));
                n += 1;
            }
        }
        let candidates = if n <= 1 || want == Want::Config {
            config.clone()
        } else {
            let b = bounds();
            // at most two states held, or no limit
            let most = if want == Want::Decision {
                2
            } else {
                usize::MAX
            };
            match self.cones.len() {
                0..=8 => self.force_stage::<8>(force, admitted, &config, sin, cos, &b, most),
                9..=16 => self.force_stage::<16>(force, admitted, &config, sin, cos, &b, most),
                _ => self.force_stage::<64>(force, admitted, &config, sin, cos, &b, most),
            }
        };
        Answer {
            contacts,
            config,
            candidates,
        }
    }

    /// The states of `config` compatible with the box, through their
    /// admitted realizations, until `most` of them hold; `N` is at least
    /// the number of contacts.
    #[allow(clippy::too_many_arguments)]
    fn force_stage<const N: usize>(
        &self,
        force: &[ContactForce],
        admitted: u64,
        config: &StateSet,
        sin: f64,
        cos: f64,
        b: &BoxBounds,
        most: usize,
    ) -> StateSet {
        // each contact's cone once, when a test first needs it
        let mut cones = [ConeAt::default(); N];
        let mut have = 0u64;
        // realizations in order of size; one whose contacts include a
        // realization that held the box holds it too (its wrench set
        // contains the smaller one's: the extra contacts may push with
        // zero force), so it needs no test
        let mut out = StateSet::EMPTY;
        let mut held = 0u64;
        let mut found = 0;
        for &i in &self.by_size {
            let r = &self.reals[i as usize];
            let k = StateIndex(r.state as usize);
            // not admitted, settled by an admitted superset of its state's
            // (tested anyway), or its state already holds
            if admitted >> i & 1 == 0 || r.supersets & admitted != 0 || out.contains(k) {
                continue;
            }
            if r.within & held != 0 {
                out.insert(k);
                found += 1;
                if found == most {
                    break;
                }
                continue;
            }
            for c in members(r.contacts & !have) {
                cones[c] = match self.cones[c] {
                    Cone::Fixed(k) => k,
                    Cone::Turned => force[c].at(sin, cos),
                };
            }
            have |= r.contacts;
            if self.realization_holds(r, &cones, force, b) {
                out.insert(k);
                held |= 1 << i;
                found += 1;
                if found == most {
                    break;
                }
            }
        }
        debug_assert!(out.iter().all(|k| config.contains(k)));
        out
    }

    /// The wrench test of one realization on the cones of the sample.
    #[inline]
    fn realization_holds(
        &self,
        r: &Real,
        cones: &[ConeAt],
        force: &[ContactForce],
        b: &BoxBounds,
    ) -> bool {
        let list = &self.order[r.start as usize..(r.start + r.len) as usize];
        compatible_listed(self.isa, cones, force, list, b)
    }
}
