//! Print the derived states of a task file:
//! `cargo run --release -p contact-model --example states -- data/tasks/peg-in-hole.toml`
use contact_model::Task;

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: states TASK.toml");
        std::process::exit(2);
    };
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("{path}: {e}");
            std::process::exit(1);
        }
    };
    let t0 = std::time::Instant::now();
    let task = match Task::from_toml_str(&text, &path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let dt = t0.elapsed();
    println!(
        "{}: {} candidate contacts, {} states (validated and derived in {:.1} ms)",
        task.name(),
        task.contacts().len(),
        task.states().len(),
        dt.as_secs_f64() * 1e3
    );
    for (_, s) in task.states().iter() {
        let r: Vec<String> = s
            .realizations
            .iter()
            .map(|r| task.contacts().set_name(r))
            .collect();
        println!(
            "{:>3} {:<8} {}{}{}",
            s.number,
            s.kind.to_string(),
            s.name,
            match s.occurrence {
                contact_model::Occurrence::Nominal => "",
                contact_model::Occurrence::UnderDeviations => "  (marginal: under deviations)",
                contact_model::Occurrence::AtExtremes => "  (marginal: at the extremes only)",
            },
            if r.len() > 1 || r[0] != s.name {
                format!("  realized by: {}", r.join(" | "))
            } else {
                String::new()
            }
        );
    }
}
