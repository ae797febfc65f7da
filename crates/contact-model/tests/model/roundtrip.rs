//! Task files written back out read in to equal values.

use contact_model::{Task, TaskSpec};
use proptest::prelude::*;

fn default_spec() -> TaskSpec {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/block-corner.toml"
    );
    toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, .. ProptestConfig::default() })]
    #[test]
    fn task_spec_toml_round_trip(
        w in 1.0..500.0f64, h in 1.0..500.0f64, k in 0.0..2.0f64, mu in 0.0..1.0f64,
        angle in 20.0..160.0f64, phi in 0.5..30.0f64,
    ) {
        let mut spec = default_spec();
        spec.part.vertices = vec![[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]];
        spec.part.grasp = [w / 2.0, h];
        let a = angle.to_radians();
        spec.obstacles[0].vertices[2] = [200.0 * a.cos(), 200.0 * a.sin()];
        spec.sampling.phi_deg = [-phi, phi];
        spec = spec.with_uncertainty_scaled(k);
        spec.uncertainty.friction = [mu / 2.0, mu];
        let text = toml::to_string(&spec).unwrap();
        let back: TaskSpec = toml::from_str(&text).unwrap();
        prop_assert_eq!(&back, &spec);
        // and the fingerprint survives the trip whenever the task is valid
        if let (Ok(a), Ok(b)) = (Task::from_spec(spec.clone(), "a"), Task::from_spec(back, "b")) {
            prop_assert_eq!(a.fingerprint(), b.fingerprint());
        }
    }
}

#[test]
fn fingerprint_ignores_layout_and_sees_values() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/block-corner.toml"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let a = Task::from_toml_str(&text, "a").unwrap();
    let stripped: String = text
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .collect::<Vec<_>>()
        .join("\n");
    let b = Task::from_toml_str(&stripped, "b").unwrap();
    assert_eq!(a.fingerprint(), b.fingerprint());
    let c = Task::from_toml_str(
        &text.replace("sensor_torque = 15.0", "sensor_torque = 16.0"),
        "c",
    )
    .unwrap();
    assert_ne!(a.fingerprint(), c.fingerprint());
}
