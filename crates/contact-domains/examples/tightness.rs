//! Tightness of the analytical domains on simulated samples of a task:
//! per state, the fraction classified unambiguously and the mean size of
//! the candidate set, with configuration alone and with force.
//!
//! `cargo run --release -p contact-domains --example tightness -- [TASK] [PER_STATE] [SEED]`

use contact_domains::AnalyticEstimator;
use contact_model::Task;
use contact_sim::{SimError, Simulator};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .map(String::as_str)
        .unwrap_or("data/tasks/block-corner.toml");
    let per_state: usize = args
        .get(2)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(20_000);
    let seed: u64 = args.get(3).map(|s| s.parse()).transpose()?.unwrap_or(1);
    let task = Task::from_toml_str(&std::fs::read_to_string(path)?, path)?;
    let est = AnalyticEstimator::new(&task);
    let sim = Simulator::new(&task);
    let samples = match sim.balanced(per_state, seed) {
        Ok(s) => s,
        // a marginal state the simulator cannot reach (as on peg-in-hole):
        // sample state by state and leave it out
        Err(SimError::Unreachable { .. }) => {
            let mut all = Vec::new();
            for (k, st) in task.states().iter() {
                match sim.of_state(k, per_state, seed.wrapping_add(k.0 as u64)) {
                    Ok(v) => all.extend(v),
                    Err(e @ SimError::Unreachable { .. }) if st.marginal => {
                        eprintln!("skipped: {e}")
                    }
                    Err(e) => return Err(e.into()),
                }
            }
            all
        }
        Err(e) => return Err(e.into()),
    };
    let n = task.states().len();
    let mut rows = vec![[0usize; 5]; n]; // count, unamb_cfg, size_cfg, unamb, size
    let mut violations = 0;
    let t = std::time::Instant::now();
    for s in &samples {
        let d = est.estimate_detailed(&s.sensed)?;
        let e = &d.estimate;
        let r = &mut rows[s.state.0];
        r[0] += 1;
        r[1] += (d.config_candidates.len() == 1) as usize;
        r[2] += d.config_candidates.len();
        r[3] += (e.candidates.len() == 1) as usize;
        r[4] += e.candidates.len();
        violations += (!e.candidates.contains(s.state)) as usize;
    }
    let dt = t.elapsed();
    println!(
        "state  contacts                                   unamb(config) size(config) unamb(force) size(force)"
    );
    let mut tot = [0usize; 5];
    for (k, r) in rows.iter().enumerate() {
        let st = task.states().get(contact_model::StateIndex(k));
        if r[0] == 0 {
            println!("{:>5}  {:<42} (not simulated)", st.number, st.name);
            continue;
        }
        let c = r[0] as f64;
        println!(
            "{:>5}  {:<42} {:>13.3} {:>12.3} {:>12.3} {:>11.3}",
            st.number,
            st.name,
            r[1] as f64 / c,
            r[2] as f64 / c,
            r[3] as f64 / c,
            r[4] as f64 / c
        );
        for i in 0..5 {
            tot[i] += r[i];
        }
    }
    let c = tot[0] as f64;
    println!(
        "{:>5}  {:<42} {:>13.3} {:>12.3} {:>12.3} {:>11.3}",
        "all",
        "",
        tot[1] as f64 / c,
        tot[2] as f64 / c,
        tot[3] as f64 / c,
        tot[4] as f64 / c
    );
    println!(
        "soundness violations: {violations} of {}; {:.0} ns per estimate",
        samples.len(),
        dt.as_nanos() as f64 / c
    );
    Ok(())
}
