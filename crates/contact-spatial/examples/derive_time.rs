//! Times `Formations::derive` on a shipped spatial task:
//! `cargo run --profile ci -p contact-spatial --example derive_time -- cube-corner 64 24 48`
//! (task, starts, witnesses, deviated scenes; a fifth argument writes the
//! formations' names and contiguous pairs to that file; with
//! `LIST_MARGINAL` set, it lists the marginal formations and the deviated
//! realizations).

use contact_spatial::{Formations, Search, SpatialTask};
use std::hash::{Hash, Hasher};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("cube-corner", String::as_str);
    let starts = args.get(2).map_or(Ok(64), |s| s.parse())?;
    let witnesses = args.get(3).map_or(Ok(24), |s| s.parse())?;
    let deviations = args
        .get(4)
        .map_or(Ok(contact_spatial::marginal::DEVIATION_DRAWS), |s| {
            s.parse()
        })?;
    let path = format!(
        "{}/../../data/tasks/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let task = SpatialTask::from_toml_str(&std::fs::read_to_string(&path)?, &path)?;
    let t = Instant::now();
    let f = Formations::derive(
        &task,
        Search {
            starts,
            witnesses,
            deviations,
        },
    );
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for x in &f.list {
        x.contacts.hash(&mut h);
    }
    f.contiguous.hash(&mut h);
    let by: Vec<String> = f
        .by_count()
        .iter()
        .map(|(k, n)| format!("{k}:{n}"))
        .collect();
    let mut marginal: std::collections::BTreeMap<(usize, contact_spatial::Occurrence), usize> =
        Default::default();
    let mut deviated = 0;
    for x in &f.list {
        if x.marginal() {
            *marginal
                .entry((x.contacts.len(), x.occurrence))
                .or_default() += 1;
        }
        deviated += x.deviated_realizations.len();
    }
    println!(
        "{name} starts {starts} witnesses {witnesses} deviations {deviations}: {} formations ({}), {} marginal {:?}, {} deviated realizations, {} contiguous pairs, digest {:016x}, {:.3} s",
        f.list.len(),
        by.join(" "),
        f.marginal_count(),
        marginal,
        deviated,
        f.contiguous.len(),
        h.finish(),
        t.elapsed().as_secs_f64()
    );
    if std::env::var_os("LIST_MARGINAL").is_some() {
        for (k, x) in f.list.iter().enumerate() {
            if x.marginal() {
                println!(
                    "{} {} {:?} draws {:?}",
                    k + 1,
                    f.name(&task, k),
                    x.occurrence,
                    x.draws
                );
            }
            for (r, o) in &x.deviated_realizations {
                let n: Vec<&str> = r.iter().map(|&c| task.contacts().name(c)).collect();
                println!("  {} <- {} {:?}", k + 1, n.join("+"), o);
            }
        }
    }
    if let Some(out) = args.get(5) {
        let mut text = String::new();
        for k in 0..f.list.len() {
            text += &format!("{} {}\n", k + 1, f.name(&task, k));
        }
        for (a, b) in &f.contiguous {
            text += &format!("{} {}\n", f.name(&task, *a), f.name(&task, *b));
        }
        std::fs::write(out, text)?;
    }
    Ok(())
}
