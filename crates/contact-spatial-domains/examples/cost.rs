//! Rough cost of one estimate on cube-corner (the criterion bench is the
//! measurement; this prints the stages for a quick look).
use contact_core::Estimator;
use contact_spatial::{Formations, Search, SpatialSample, SpatialTask};
use contact_spatial_domains::SpatialAnalytic;
fn main() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/cube-corner.toml"
    );
    let t = SpatialTask::from_toml_str(&std::fs::read_to_string(path).unwrap(), path).unwrap();
    let f = Formations::derive(&t, Search::default());
    let est = SpatialAnalytic::new(&t, &f);
    let g = t.grasp();
    let x = f.list.last().unwrap();
    let s = SpatialSample::new(x.witness(), &g, [1.0, 2.0, -10.0, 20.0, -30.0, 5.0]);
    let pose = s.pose(&g);
    let c = est.config_candidates(&pose);
    let t0 = std::time::Instant::now();
    let n = 200;
    for _ in 0..n {
        std::hint::black_box(est.estimate(&s).unwrap());
    }
    let dt = t0.elapsed() / n;
    let e = est.estimate(&s).unwrap();
    println!(
        "config candidates {} final {} per estimate {:?}",
        c.len(),
        e.candidates.len(),
        dt
    );
    let t0 = std::time::Instant::now();
    for _ in 0..n {
        std::hint::black_box(est.config_candidates(&pose));
    }
    println!("config stage {:?}", t0.elapsed() / n);
}
