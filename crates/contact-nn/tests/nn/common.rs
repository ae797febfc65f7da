//! What the integration tests of contact-nn share: the default task,
//! simulated samples of it, and an untrained model of it.

#![allow(dead_code)]

use contact_model::{LabelledSample, Task};
use contact_nn::{Mlp, NetModel, OutputKind, Scaling, Shape, StateLabel};
use contact_sim::Simulator;

/// The default block-in-corner task.
pub fn task() -> Task {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/block-corner.toml"
    );
    Task::from_toml_str(&std::fs::read_to_string(path).unwrap(), "block-corner.toml").unwrap()
}

/// A balanced labelled set of `task`.
pub fn samples(task: &Task, per_state: usize, seed: u64) -> Vec<LabelledSample> {
    Simulator::new(task)
        .balanced(per_state, seed)
        .unwrap()
        .iter()
        .map(|s| s.labelled())
        .collect()
}

/// The shape of a net for `task` with `hidden` neurons.
pub fn shape(task: &Task, hidden: usize) -> Shape {
    Shape {
        n_in: 6,
        n_hidden: hidden,
        n_out: task.states().len(),
    }
}

/// A model of `task` holding `net`, with input ranges like the simulator's.
pub fn model(task: &Task, net: Mlp) -> NetModel {
    NetModel {
        net,
        inputs: contact_model::sample::FIELDS
            .iter()
            .map(|f| f.to_string())
            .collect(),
        scaling: Scaling::from_ranges(
            vec![-1.0, -1.0, -0.1, -30.0, -30.0, -900.0],
            vec![10.0, 10.0, 0.1, 30.0, 30.0, 900.0],
        )
        .unwrap(),
        states: task
            .states()
            .iter()
            .map(|(_, s)| StateLabel {
                number: s.number,
                name: s.name.clone(),
            })
            .collect(),
        task_name: task.name().to_string(),
        task_fingerprint: task.fingerprint().to_string(),
        preset: "paper".into(),
    }
}

/// `OutputKind` by flag.
pub fn output(softmax: bool) -> OutputKind {
    if softmax {
        OutputKind::Softmax
    } else {
        OutputKind::Linear
    }
}
