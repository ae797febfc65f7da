//! The sampler's screen (`Sampler::screen`: a draw of six contacts placed
//! from its witness first, and dropped when that placement is rejected)
//! changes no sample: with and without it, the same samples, bit for bit,
//! from the same streams. It fails if the screen ever drops a draw that
//! the placement from the start accepts (the set would then take another
//! draw, and differ from there on), or keeps one it rejects.

use crate::common;

use contact_core::StateIndex;
use contact_spatial_sim::{Sampler, stream};

/// Sampler `s` with the screen on or off.
fn with_screen<'a>(s: &Sampler<'a>, on: bool) -> Sampler<'a> {
    let mut s = s.clone();
    s.screen = on;
    s
}

#[test]
fn the_screen_changes_no_sample_of_the_balanced_set() {
    let (task, f) = common::cube();
    let s = Sampler::new(task, f);
    assert!(s.screen, "on by default");
    // 3 * 206 samples: every formation, the seated cube's among them
    let on = with_screen(&s, true).balanced(3, 21).expect("simulates");
    let off = with_screen(&s, false).balanced(3, 21).expect("simulates");
    assert_eq!(on, off);
    // (equal samples have equal truths, their draws counted: the same
    // rejected draws before each)
    let six = (0..f.list.len())
        .filter(|&k| s.realizations(StateIndex(k)).iter().any(|r| r.len() == 6))
        .count();
    assert!(six > 0, "the cube has formations realized by six contacts");
}

#[test]
fn the_screen_changes_no_sample_of_the_seated_cube() {
    let (task, f) = common::cube();
    let s = Sampler::new(task, f);
    let k = StateIndex(f.list.len() - 1);
    assert!(s.realizations(k).iter().all(|r| r.len() == 6));
    let (on, off) = (with_screen(&s, true), with_screen(&s, false));
    for i in 0..40 {
        let a = on.sample(k, &mut stream(5, i)).expect("simulates");
        let b = off.sample(k, &mut stream(5, i)).expect("simulates");
        assert_eq!(a, b, "sample {i}");
    }
}
