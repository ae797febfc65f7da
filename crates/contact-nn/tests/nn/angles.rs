//! The net reads the sensed orientation as an angle: a turn more or less
//! is the same pose and gets the same answer.

use crate::common;

use contact_model::{Estimator, SensedSample};
use contact_nn::{NetEstimator, OutputKind};
use rand::SeedableRng;

#[test]
fn orientations_a_full_turn_apart_get_the_same_estimate() {
    let task = common::task();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let net = contact_nn::init::init_net(
        common::shape(&task, 15),
        OutputKind::Linear,
        &[true; 6],
        &Default::default(),
        &mut rng,
    )
    .unwrap();
    let est = NetEstimator::new(common::model(&task, net), &task).unwrap();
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
            assert_eq!(est.estimate(&t).unwrap(), e, "phi {phi} and {turns} turns");
        }
    }
}
