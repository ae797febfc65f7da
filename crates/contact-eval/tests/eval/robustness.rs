//! The robustness experiment's table on a few block-corner motions: one
//! row per held-out strategy and per changed setting, the seeds' spread,
//! through serde and back; a changed engine's rows pair the same motions.

use contact_domains::AnalyticEstimator;
use contact_eval::robustness::{
    FilterRecipe, RobustnessData, RobustnessSpec, RobustnessTable, Setting, issue_settings,
    labelled_steps, labelled_steps_every, learn_filter, robustness,
};
use contact_model::Task;
use contact_physics::{Motions, Perturbation, simulate};

fn data(path: &str) -> String {
    let p = format!("{}/../../data/{path}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{p}: {e}"))
}

#[test]
fn the_table_has_a_row_per_strategy_and_setting_and_the_seeds_spread() {
    let task = Task::from_toml_str(&data("tasks/block-corner.toml"), "block-corner.toml").unwrap();
    let motions =
        Motions::from_toml_str(&data("motions/block-corner.toml"), "block-corner.toml").unwrap();
    let train = simulate(&task, &motions, 4, 1).unwrap();
    let validation = simulate(&task, &motions, 4, 2).unwrap();
    let test_seed = 3;
    let test = simulate(&task, &motions, 4, test_seed).unwrap();
    let recipe = FilterRecipe {
        hidden: 4,
        candidates: 1,
        every: 1,
    };
    let t: Vec<_> = train.iter().collect();
    let v: Vec<_> = validation.iter().collect();
    let learned = learn_filter(&task, &t, &v, &recipe, 9).unwrap();
    let mask = AnalyticEstimator::new(&contact_physics::engine_task(&task, &motions).unwrap());
    let settings = vec![
        Setting {
            name: "unchanged".into(),
            perturbation: Perturbation::default(),
        },
        issue_settings(&task)[3].clone(),
    ];
    let spec = RobustnessSpec {
        recipe,
        seed: 9,
        seeds: 2,
        held_out: true,
        settings,
    };
    let d = RobustnessData {
        task: &task,
        motions: &motions,
        train: &train,
        validation: &validation,
        extra_train: &[],
        extra_validation: &[],
        test: &test,
        test_seed,
    };
    let table = robustness(&d, &learned, &mask, None, &spec).unwrap();
    // 4 test motions: one of each of the 4 strategies, then the 2 settings
    assert_eq!(table.rows.len(), motions.strategies.len() + 2);
    for (r, s) in table.rows.iter().zip(&motions.strategies) {
        assert_eq!(r.kind, "held-out strategy");
        assert_eq!(r.setting, s.name);
        assert_eq!(r.motions, 1);
    }
    // the unchanged engine is the baseline itself
    let same = &table.rows[motions.strategies.len()];
    assert_eq!(
        (same.error, same.rise_pp, same.failed),
        (same.baseline, 0.0, 0)
    );
    assert!(same.confusions.is_empty());
    assert_eq!(same.baseline, table.in_distribution);
    assert!(table.rows.iter().all(|r| r.confusions.len() <= 3));
    assert_eq!(table.seeds.errors.len(), 2);
    assert_eq!(table.seeds.seeds, vec![9, 10]);
    assert_eq!(table.seeds.errors[0], table.in_distribution);
    let m = table.seeds.mean;
    let sd = (table
        .seeds
        .errors
        .iter()
        .map(|e| (e - m).powi(2))
        .sum::<f64>())
    .sqrt();
    assert!((table.seeds.sd - sd).abs() < 1e-12);
    let json = serde_json::to_string(&table).unwrap();
    // through JSON (serde_json's float parsing may differ in the last bit)
    let back: RobustnessTable = serde_json::from_str(&json).unwrap();
    assert_eq!(back.rows.len(), table.rows.len());
    assert_eq!(back.seeds.seeds, table.seeds.seeds);
    for (a, b) in back.rows.iter().zip(&table.rows) {
        assert_eq!(
            (&a.setting, a.steps, &a.confusions.len()),
            (&b.setting, b.steps, &b.confusions.len())
        );
        assert!((a.error - b.error).abs() < 1e-12);
    }
}

#[test]
fn test_motions_of_another_seed_are_refused() {
    let task = Task::from_toml_str(&data("tasks/block-corner.toml"), "block-corner.toml").unwrap();
    let motions =
        Motions::from_toml_str(&data("motions/block-corner.toml"), "block-corner.toml").unwrap();
    let train = simulate(&task, &motions, 2, 1).unwrap();
    let test = simulate(&task, &motions, 2, 5).unwrap();
    let recipe = FilterRecipe {
        hidden: 3,
        candidates: 1,
        every: 1,
    };
    let t: Vec<_> = train.iter().collect();
    let learned = learn_filter(&task, &t, &t, &recipe, 1).unwrap();
    let mask = AnalyticEstimator::new(&task);
    let spec = RobustnessSpec {
        recipe,
        seed: 1,
        seeds: 1,
        held_out: false,
        settings: vec![Setting {
            name: "unchanged".into(),
            perturbation: Perturbation::default(),
        }],
    };
    let d = RobustnessData {
        task: &task,
        motions: &motions,
        train: &train,
        validation: &train,
        extra_train: &[],
        extra_validation: &[],
        test: &test,
        test_seed: 6,
    };
    assert!(robustness(&d, &learned, &mask, None, &spec).is_err());
}

#[test]
fn thinned_training_steps_are_every_kth_labelled_step_of_each_motion() {
    let task = Task::from_toml_str(&data("tasks/block-corner.toml"), "block-corner.toml").unwrap();
    let motions =
        Motions::from_toml_str(&data("motions/block-corner.toml"), "block-corner.toml").unwrap();
    let eps = simulate(&task, &motions, 2, 1).unwrap();
    let all = labelled_steps(&eps);
    assert_eq!(labelled_steps_every(&eps, 1), all);
    assert_eq!(labelled_steps_every(&eps, 0), all);
    // each motion starts its own count: its first labelled step, then every 4th
    let mut want = Vec::new();
    for e in &eps {
        let own = labelled_steps(std::slice::from_ref(e));
        want.extend(own.into_iter().step_by(4));
    }
    let thin = labelled_steps_every(&eps, 4);
    assert_eq!(thin, want);
    assert!(thin.len() * 4 >= all.len() && thin.len() * 4 < all.len() + 8);
}
