//! The shipped cube-corner task, its motions file, formations and
//! labeller, built once per test binary.

use contact_spatial::{Formations, Search, SpatialTask};
use contact_spatial_physics::{Labeller, Motions};
use std::sync::OnceLock;

pub fn data(rel: &str) -> String {
    format!("{}/../../data/{rel}", env!("CARGO_MANIFEST_DIR"))
}

pub fn task() -> &'static SpatialTask {
    static T: OnceLock<SpatialTask> = OnceLock::new();
    T.get_or_init(|| {
        let p = data("tasks/cube-corner.toml");
        SpatialTask::from_toml_str(&std::fs::read_to_string(&p).expect("reads"), &p)
            .expect("the shipped task validates")
    })
}

pub fn motions_text() -> String {
    std::fs::read_to_string(data("motions/cube-corner.toml")).expect("reads")
}

pub fn motions() -> &'static Motions {
    static M: OnceLock<Motions> = OnceLock::new();
    M.get_or_init(|| {
        Motions::from_toml_str(&motions_text(), "cube-corner.toml")
            .expect("the shipped motions file validates")
    })
}

/// The formations as the CLI derives them (`Search::default()`).
pub fn formations() -> &'static Formations {
    static F: OnceLock<Formations> = OnceLock::new();
    F.get_or_init(|| Formations::derive(task(), Search::default()))
}

pub fn labeller() -> &'static Labeller {
    static L: OnceLock<Labeller> = OnceLock::new();
    L.get_or_init(|| Labeller::new(task(), formations()))
}

/// The formation whose contacts are named `names` (joined by `+` in the
/// formation's name).
pub fn formation_named(names: &str) -> usize {
    let f = formations();
    (0..f.list.len())
        .find(|&k| f.name(task(), k) == names)
        .unwrap_or_else(|| panic!("no formation {names}"))
}

/// The shipped square-peg task and its motions file, built once per test
/// binary (as cube-corner's above), and the formations of the quick
/// nominal search (4 starts, 4 witnesses: 333 formations; the default
/// search's 2,538 take minutes to derive).
pub mod square {
    use super::data;
    use contact_spatial::{Formations, Search, SpatialTask};
    use contact_spatial_physics::{Labeller, Motions};
    use std::sync::OnceLock;

    pub fn task() -> &'static SpatialTask {
        static T: OnceLock<SpatialTask> = OnceLock::new();
        T.get_or_init(|| {
            let p = data("tasks/square-peg.toml");
            SpatialTask::from_toml_str(&std::fs::read_to_string(&p).expect("reads"), &p)
                .expect("the shipped task validates")
        })
    }

    pub fn motions() -> &'static Motions {
        static M: OnceLock<Motions> = OnceLock::new();
        M.get_or_init(|| {
            let p = data("motions/square-peg.toml");
            Motions::from_toml_str(&std::fs::read_to_string(&p).expect("reads"), &p)
                .expect("the shipped motions file validates")
        })
    }

    pub fn quick_formations() -> &'static Formations {
        static F: OnceLock<Formations> = OnceLock::new();
        F.get_or_init(|| Formations::derive(task(), Search::nominal(4, 4)))
    }

    pub fn quick_labeller() -> &'static Labeller {
        static L: OnceLock<Labeller> = OnceLock::new();
        L.get_or_init(|| Labeller::new(task(), quick_formations()))
    }
}
