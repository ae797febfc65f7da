//! Runs of the shipped strategies: every labelled step is a derived
//! formation's (its contacts the formation's, or one of its realizations:
//! a subset of it), no step is unmapped, the penetration stays below a
//! stated bound, and the cube ends seated in the corner.

use crate::common::{formations, labeller, motions, task};
use contact_spatial_physics::{Mark, MotionStats, simulate};

/// The deepest penetration allowed on a quasi-static step (marked
/// contact) of the shipped strategies, mm: ten times
/// `engine.allowed_error` (0.001 mm), the overlap the solver leaves;
/// measured 0.0049 mm on 64 motions of seed 5.
const PENETRATION_BOUND: f64 = 0.01;
/// The same on any step, impacts included (marked dynamic), mm: a tenth of
/// `engine.max_penetration`; measured 0.034 mm on 64 motions of seed 5
/// (one step, the cube tipping onto the floor).
const IMPACT_BOUND: f64 = 0.05;

fn check(count: usize, seed: u64) -> MotionStats {
    let f = formations();
    let episodes = simulate(task(), labeller(), motions(), count, seed).expect("no blow-up");
    for (k, e) in episodes.iter().enumerate() {
        for s in &e.steps {
            if let Some(i) = s.formation {
                let of = &f.list[i].contacts;
                assert!(
                    s.contacts.iter().all(|c| of.contains(c)),
                    "motion {k} at {} s: {:?} labelled {}",
                    s.t,
                    s.contacts,
                    f.name(task(), i)
                );
            }
        }
    }
    let quasi_static = episodes
        .iter()
        .flat_map(|e| &e.steps)
        .filter(|s| s.mark == Mark::Contact)
        .map(|s| s.penetration)
        .fold(0.0, f64::max);
    assert!(
        quasi_static < PENETRATION_BOUND,
        "deepest penetration on a quasi-static step {quasi_static} mm"
    );
    let stats = MotionStats::of(&episodes);
    assert_eq!(
        stats.count(Mark::Unmapped),
        0,
        "unmapped sets: {:?}",
        stats.unmapped_sets
    );
    assert!(
        stats.deepest < IMPACT_BOUND,
        "deepest penetration {} mm",
        stats.deepest
    );
    // seated: three faces flush in the corner, twelve contacts
    let seated = crate::common::formation_named(
        "A-floor+A-wall_x+A-wall_y+B-floor+B-wall_y+C-floor+D-floor+D-wall_x+E-wall_x+E-wall_y+F-wall_y+H-wall_x",
    );
    let ends = episodes
        .iter()
        .filter(|e| e.steps.last().and_then(|s| s.formation) == Some(seated))
        .count();
    println!(
        "{count} motions, seed {seed}: {} steps, marks {:?}, {} formations, {ends} seated, deepest {:.6} mm",
        stats.steps,
        stats.marks,
        stats.formations.len(),
        stats.deepest
    );
    assert!(2 * ends >= count, "{ends} of {count} motions end seated");
    stats
}

#[test]
fn four_motions_are_labelled_derived_formations_without_unmapped_steps() {
    let s = check(4, 3);
    assert!(s.formations.len() >= 4, "{:?}", s.formations);
    assert!(s.count(Mark::Contact) > s.steps / 2);
}

/// 64 motions (32 per strategy): 21 CPU-s on the ci profile (the
/// formations' derivation included), measured with `/usr/bin/time` on
/// the test binary with `--ignored` (the default tests: 8 CPU-s).
#[test]
#[ignore = "heavy: 64 motions"]
fn sixty_four_motions_are_labelled_derived_formations_without_unmapped_steps() {
    check(64, 5);
}

/// Two engine steps per millisecond are past the explicit wrist's limit
/// on the cube: the motion blows up, and the run is an error naming it,
/// never a trajectory.
#[test]
fn a_wrist_step_past_its_limit_is_a_blow_up_error() {
    use contact_spatial_physics::{BlowUp, EpisodeError};
    let mut m = motions().clone();
    m.steps_per_ms = 2;
    let e = simulate(task(), labeller(), &m, 2, 5).expect_err("unstable");
    let EpisodeError::Motion {
        motion,
        failed,
        source,
        ..
    } = e
    else {
        panic!("{e:?}")
    };
    assert_eq!((motion, failed), (0, 2));
    assert!(
        matches!(
            *source,
            EpisodeError::BlowUp {
                why: BlowUp::Force { .. },
                ..
            }
        ),
        "{source:?}"
    );
}
