//! The default task, parsed once per fuzz process.
use contact_model::Task;
use std::sync::OnceLock;

static TASK: OnceLock<Task> = OnceLock::new();

pub fn task() -> &'static Task {
    TASK.get_or_init(|| {
        let text = include_str!("../../data/tasks/block-corner.toml");
        Task::from_toml_str(text, "block-corner.toml").expect("default task is valid")
    })
}
