//! The closed loop runs `drive`: an engine that blows up is an error of
//! the insertion, not an insertion that ended (force limit, jam, ...).

use contact_eval::closed_loop::{Decider, insert};
use contact_model::Task;
use contact_physics::{EpisodeError, Motions};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn data(path: &str) -> String {
    let p = format!("{}/../../data/{path}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{p}: {e}"))
}

/// block-corner's plan with a 50 g part at one engine step per ms (5.2
/// times the coupling's limit): every insertion returns the blow-up; with
/// the steps left out the same insertions end as insertions.
#[test]
fn a_blow_up_in_the_closed_loop_is_an_error() {
    let task = Task::from_toml_str(&data("tasks/block-corner.toml"), "block-corner").unwrap();
    let text = data("motions/block-corner.toml").replace("mass_kg = 0.3 ", "mass_kg = 0.05");
    let one = Motions::from_toml_str(
        &text.replace("steps_per_ms = 3 ", "steps_per_ms = 1 "),
        "light-1.toml",
    )
    .unwrap();
    let auto = Motions::from_toml_str(
        &text.replace("steps_per_ms = 3 ", "# left out "),
        "light.toml",
    )
    .unwrap();
    for k in 0..3 {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        rng.set_stream(k);
        match insert(&task, &one, Decider::Oracle, &mut rng) {
            Err(EpisodeError::BlowUp(b)) => assert!(b.t < 0.1, "{b}"),
            other => panic!("insertion {k}: {other:?}"),
        }
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        rng.set_stream(k);
        assert!(insert(&task, &auto, Decider::Oracle, &mut rng).is_ok());
    }
}
