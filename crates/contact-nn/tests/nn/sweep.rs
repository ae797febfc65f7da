//! Sweeps: balanced training subsets, one summary per configuration, and
//! results independent of the thread count.

use crate::common::{samples, task};

use contact_nn::Preset;
use contact_nn::sweep::{SweepData, SweepSpec, balanced_subset, run};
use contact_nn::train::Algorithm;

#[test]
fn balanced_subsets_are_balanced_and_seeded() {
    let task = task();
    let pool = samples(&task, 20, 1);
    let a = balanced_subset(&pool, 9, 58, 3).unwrap();
    assert_eq!(a.len(), 58);
    for st in 0..9 {
        let n = a.iter().filter(|s| s.state.0 == st).count();
        assert_eq!(n, 6 + usize::from(st < 4), "state index {st}");
    }
    assert_eq!(a, balanced_subset(&pool, 9, 58, 3).unwrap());
    assert_ne!(a, balanced_subset(&pool, 9, 58, 4).unwrap());
    assert!(balanced_subset(&pool, 9, 9 * 21, 3).is_err());
}

#[test]
fn a_small_sweep_summarizes_every_configuration_the_same_on_any_thread_count() {
    let task = task();
    let pool = samples(&task, 30, 1);
    let test = samples(&task, 10, 2);
    let mut config = Preset::Paper.config(&task, 15).unwrap();
    if let Algorithm::Gdx(g) = &mut config.algorithm {
        g.epochs = 40;
    }
    let spec = SweepSpec {
        config,
        preset: "paper".into(),
        hidden: vec![3, 8],
        train_sizes: vec![90, 180],
        seeds: vec![1, 2, 3],
    };
    let data = SweepData {
        pool: &pool,
        validation: None,
        test: &test,
    };
    let go = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run(&task, data, &spec).unwrap())
    };
    let one = go(1);
    assert_eq!(one, go(2));
    assert_eq!(one.runs.len(), 12);
    assert_eq!(one.points.len(), 4);
    let p = &one.points[3];
    assert_eq!((p.hidden, p.train_size, p.runs), (8, 180, 3));
    assert!(p.test_min <= p.test_mean && p.test_mean <= p.test_max);
    assert!(p.test_std >= 0.0);
    let json = serde_json::to_string(&one).unwrap();
    assert!(json.contains("\"test_mean\""));
}
