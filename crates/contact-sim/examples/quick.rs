use contact_model::Task;
use contact_sim::Simulator;
fn main() {
    let text = std::fs::read_to_string("data/tasks/block-corner.toml").unwrap();
    let task = Task::from_toml_str(&text, "block-corner.toml").unwrap();
    let sim = Simulator::new(&task);
    let t = std::time::Instant::now();
    let s = sim.balanced(20000, 7).unwrap();
    println!("{} samples in {:?}", s.len(), t.elapsed());
    for k in 0..9 { let x = &s[k]; println!("{} {:?} {:?}", task.states().get(x.state).number, x.sensed, x.truth.realization); }
}
