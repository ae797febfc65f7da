//! The default task, for the metrics tests (the report's tests, with a
//! synthetic `Results`, are contact-report's).

use contact_model::Task;

pub fn task() -> Task {
    let text = include_str!("../../../../data/tasks/block-corner.toml");
    Task::from_toml_str(text, "block-corner.toml").unwrap()
}
