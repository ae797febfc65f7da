//! The net reads the sensed orientation as an angle: a turn more or less
//! is the same pose and gets the same answer.

use contact_model::{Estimator, SensedSample, Task};
use contact_nn::{NetEstimator, NetModel, OutputKind, Scaling, Shape, StateLabel};
use rand::SeedableRng;

#[test]
fn orientations_a_full_turn_apart_get_the_same_estimate() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/block-corner.toml"
    );
    let task =
        Task::from_toml_str(&std::fs::read_to_string(path).unwrap(), "block-corner.toml").unwrap();
    let shape = Shape {
        n_in: 6,
        n_hidden: 15,
        n_out: task.states().len(),
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let net = contact_nn::init::init_net(
        shape,
        OutputKind::Linear,
        &[true; 6],
        &Default::default(),
        &mut rng,
    )
    .unwrap();
    let model = NetModel {
        net,
        scaling: Scaling::from_ranges(
            vec![-1.0, -1.0, -0.1, -30.0, -30.0, -900.0],
            vec![10.0, 10.0, 0.1, 30.0, 30.0, 900.0],
        )
        .unwrap(),
        states: task
            .states()
            .iter()
            .map(|(_, s)| StateLabel {
                number: s.number,
                name: s.name.clone(),
            })
            .collect(),
        task_name: task.name.clone(),
        task_fingerprint: task.fingerprint().to_string(),
        preset: "paper".into(),
    };
    let est = NetEstimator::new(model, &task).unwrap();
    let tau = std::f64::consts::TAU;
    for k in 0..200 {
        let phi = -0.09 + 0.18 * k as f64 / 199.0;
        let s = SensedSample {
            x: 3.0,
            y: 0.5,
            phi,
            fx: 1.0,
            fy: 12.0,
            tau: -300.0 + 3.0 * k as f64,
        };
        let e = est.estimate(&s).unwrap();
        for turns in [-3.0, -1.0, 1.0, 5.0] {
            let t = SensedSample {
                phi: phi + turns * tau,
                ..s
            };
            assert_eq!(
                est.estimate(&t).unwrap(),
                e,
                "phi {phi} and {} turns",
                turns
            );
        }
    }
}
