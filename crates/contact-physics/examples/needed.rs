//! Exclusions of the analytical method on the labelled steps inside the
//! region (contact and dynamic) under unbalanced-wrench boxes of several
//! sizes: `needed TASK MOTIONS COUNT SEED`.

use contact_model::{Estimator, Task};
use contact_physics::{Mark, Motions, simulate};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    let task = Task::from_toml_str(&std::fs::read_to_string(&a[1])?, &a[1])?;
    let m = Motions::from_toml_str(&std::fs::read_to_string(&a[2])?, &a[2])?;
    let eps = simulate(&task, &m, a[3].parse()?, a[4].parse()?)?;
    let steps: Vec<_> = eps
        .iter()
        .flat_map(|e| e.steps.iter())
        .filter(|s| s.state.is_some() && matches!(s.mark, Mark::Contact | Mark::Dynamic))
        .collect();
    for (f, t) in [
        (0.2, 4.0),
        (1.0, 20.0),
        (2.0, 50.0),
        (5.0, 100.0),
        (10.0, 300.0),
        (20.0, 700.0),
        (40.0, 1500.0),
        (80.0, 2500.0),
        (1e4, 1e6),
    ] {
        let mut spec = task.spec().clone();
        spec.uncertainty.unbalanced_force = [f, f];
        spec.uncertainty.unbalanced_torque = t;
        let pen: f64 = std::env::var("PEN")
            .ok()
            .and_then(|p| p.parse().ok())
            .unwrap_or(m.labels.penetration);
        spec.uncertainty.penetration = spec.uncertainty.penetration.max(pen);
        let b = Task::from_spec(spec, "b")?;
        let est = contact_domains::AnalyticEstimator::new(&b);
        let (mut bad_c, mut bad_d, mut single_c, mut n_c, mut n_d, mut size) =
            (0, 0, 0, 0, 0, 0usize);
        for s in &steps {
            let st = s.state.unwrap_or_else(|| unreachable!());
            let c = est.estimate(&s.sensed)?.candidates;
            let ok = c.contains(st);
            if s.mark == Mark::Contact {
                n_c += 1;
                bad_c += usize::from(!ok);
                single_c += usize::from(c.len() == 1);
                size += c.len();
            } else {
                n_d += 1;
                bad_d += usize::from(!ok);
            }
        }
        println!(
            "box {f} N {t} N mm: excluded {bad_c} of {n_c} quasi-static, {bad_d} of {n_d} dynamic; single answers {:.1}% (mean size {:.2}) on quasi-static",
            100.0 * single_c as f64 / n_c as f64,
            size as f64 / n_c as f64
        );
    }
    Ok(())
}
