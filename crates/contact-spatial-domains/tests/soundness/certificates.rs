//! The wrench test's certificates (`certify`) against the cone program
//! they stand in for: on simulated samples of the cube, at every
//! formation within reach, a certificate's verdict, whenever it gives
//! one, is the program's; and they decide nearly every case (else the
//! estimate falls back to the program and is slow).

use contact_spatial::{Formations, Search, SpatialTask};
use contact_spatial_domains::certify::Verdict;
use contact_spatial_domains::certify_wrench::certify;
use contact_spatial_domains::{SpatialAnalytic, wrench};

#[test]
fn a_certificate_agrees_with_the_cone_program_whenever_it_decides() {
    let path = format!(
        "{}/../../data/tasks/cube-corner.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let t = SpatialTask::from_toml_str(&std::fs::read_to_string(&path).unwrap(), &path).unwrap();
    let f = Formations::derive(&t, Search::default());
    let est = SpatialAnalytic::new(&t, &f);
    let u = t.uncertainty();
    let b = [
        u.sensor_force.x,
        u.sensor_force.y,
        u.sensor_force.z,
        u.sensor_torque.x,
        u.sensor_torque.y,
        u.sensor_torque.z,
    ];
    let g = t.grasp();
    let (mut yes, mut no, mut undecided, mut wrong) = (0, 0, 0, Vec::new());
    // a sample of each formation, and every formation within reach of it
    let samples = contact_spatial_sim::simulate(&t, &f, 1, 17).unwrap();
    for s in &samples {
        let pose = s.sensed.pose(&g);
        for k in est.config_candidates(&pose).iter() {
            let gens = est.generators(k.0, &pose);
            let v = certify(&gens, &s.sensed.force(), &s.sensed.torque(), &b);
            if v == Verdict::Undecided {
                undecided += 1;
                continue;
            }
            let l = wrench::lambda(&gens, &s.sensed.force(), &s.sensed.torque(), &b);
            let program = l.is_none_or(|l| l <= 1.0 + wrench::LAMBDA_TOLERANCE);
            if program != (v == Verdict::Compatible) {
                wrong.push((k.0 + 1, v, l));
            }
            yes += usize::from(v == Verdict::Compatible);
            no += usize::from(v == Verdict::Incompatible);
        }
    }
    println!(
        "certificates on the cube: {yes} compatible, {no} incompatible, {undecided} undecided; {} disagree",
        wrong.len()
    );
    assert!(wrong.is_empty(), "{wrong:?}");
    assert!(yes > 100 && no > 100, "{yes} {no}");
    assert!(
        undecided * 50 < yes + no,
        "{undecided} of {}",
        yes + no + undecided
    );
}
