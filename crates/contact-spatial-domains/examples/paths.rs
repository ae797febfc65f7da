//! How the analytical estimate's wrench stage decides on cube-corner: by
//! the subset rule, a certificate, or the cone program (the slow path),
//! on the bench's samples (one per formation, seed 5) and on five per
//! formation (seed 21): `cargo run --profile ci -p contact-spatial-domains
//! --example paths`.

use contact_spatial::{Formations, Search, SpatialTask};
use contact_spatial_domains::{SpatialAnalytic, Tally};

fn main() {
    let path = format!(
        "{}/../../data/tasks/cube-corner.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect("the task file");
    let t = SpatialTask::from_toml_str(&text, &path).expect("the task is valid");
    let f = Formations::derive(&t, Search::default());
    let est = SpatialAnalytic::new(&t, &f);
    for (per, seed) in [(1, 5), (5, 21)] {
        let samples = contact_spatial_sim::simulate(&t, &f, per, seed).expect("samples");
        let (mut total, mut slow) = (Tally::default(), 0);
        for s in &samples {
            let tally = est.tally(&s.sensed).expect("finite");
            slow += usize::from(tally.program > 0);
            total += tally;
        }
        println!(
            "{} samples (seed {seed}): {} by the subset rule, {} compatible by a feasible wrench, {} incompatible by the force rows and {} by the wrench, {} by the program ({slow} estimates need it)",
            samples.len(),
            total.subset,
            total.compatible,
            total.incompatible,
            total.by_torque,
            total.program
        );
    }
}
