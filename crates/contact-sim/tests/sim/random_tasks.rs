//! Property test over random valid task files: block size, tolerances,
//! friction and force range vary; every task must derive its states and
//! simulate physically consistent samples of each.

use crate::common::{check_sample, default_task};
use contact_model::Task;
use contact_sim::Simulator;
use proptest::prelude::*;

/// A task text like the default one, with the given numbers.
#[allow(clippy::too_many_arguments)]
fn task_text(
    width: f64,
    height: f64,
    tol: f64,
    angle_tol_deg: f64,
    friction: (f64, f64),
    force: (f64, f64),
    sensor: f64,
) -> String {
    format!(
        r#"
name = "random"
[part]
vertices = [[0.0, 0.0], [{width}, 0.0], [{width}, {height}], [0.0, {height}]]
names = ["A", "B", "C", "D"]
grasp = [{gx}, {height}]
[[obstacle]]
name = "corner"
vertices = [[200.0, 0.0], [0.0, 0.0], [0.0, 200.0]]
names = ["floor_end", "O", "wall_top"]
edge_names = ["floor", "wall"]
free_side = "right"
turn_about = "O"
[uncertainty]
vertex_radius = {tol}
edge_offset = {tol}
edge_turn_deg = {angle_tol_deg}
position = [{tol}, {tol}]
position_turn_deg = {angle_tol_deg}
slip = [{slip}, {slip}]
slip_turn_deg = {slip_turn}
friction = [{f0}, {f1}]
force_magnitude = [{m0}, {m1}]
sensor_force = [{sensor}, {sensor}]
sensor_torque = {torque}
[sampling]
phi_deg = [-5.0, 5.0]
near_edges = ["floor", "wall"]
max_distance = 10.0
"#,
        gx = width / 2.0,
        slip = 2.0 * tol,
        slip_turn = 2.0 * angle_tol_deg,
        f0 = friction.0,
        f1 = friction.1,
        m0 = force.0,
        m1 = force.1,
        torque = 30.0 * sensor,
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn random_tasks_derive_states_and_simulate_consistent_samples(
        width in 40.0..120.0f64,
        height in 30.0..90.0f64,
        tol in 0.0..0.5f64,
        angle_tol_deg in 0.0..0.5f64,
        mu0 in 0.0..0.6f64,
        dmu in 0.0..0.3f64,
        m0 in 1.0..20.0f64,
        dm in 0.0..30.0f64,
        sensor in 0.0..1.0f64,
        seed in any::<u64>(),
    ) {
        let text = task_text(width, height, tol, angle_tol_deg, (mu0, mu0 + dmu), (m0, m0 + dm), sensor);
        let task = Task::from_toml_str(&text, "random.toml").map_err(|e| TestCaseError::fail(e.to_string()))?;
        // a rectangle in a right-angled corner: the nine states of the paper
        prop_assert_eq!(task.states().len(), 9);
        let samples = Simulator::new(&task).balanced(20, seed).map_err(|e| TestCaseError::fail(e.to_string()))?;
        for s in &samples {
            if let Err(why) = check_sample(&task, s) {
                return Err(TestCaseError::fail(format!("state {}: {why}", task.states().get(s.state).number)));
            }
        }
    }
}

#[test]
fn the_generated_text_of_the_default_numbers_is_the_default_task() {
    // the generator writes what the default task file says
    let t = Task::from_toml_str(
        &task_text(80.0, 50.0, 0.1, 0.1, (0.15, 0.25), (5.0, 30.0), 0.5),
        "x",
    )
    .expect("valid");
    let d = default_task();
    assert_eq!(t.uncertainty(), d.uncertainty());
    assert_eq!(t.part(), d.part());
    assert_eq!(t.environment(), d.environment());
    assert_eq!(t.sampling(), d.sampling());
    assert_eq!(t.states().len(), d.states().len());
    // the same states, without the labels' numbering
    let names = |t: &Task| {
        let mut v: Vec<String> = t.states().iter().map(|(_, s)| s.name.clone()).collect();
        v.sort();
        v
    };
    assert_eq!(names(&t), names(&d));
}

/// A state whose cell is a sliver of the sampling region (A alone against a
/// wall leaning 5 degrees, reachable only for tilts within 0.09 degrees of
/// the range's end and heights within 0.4 mm of its top): found by the
/// analytical estimator's soundness proptest, where the simulator gave up.
#[test]
fn a_state_with_a_sliver_of_a_cell_is_still_simulated() {
    let mut spec = default_task().spec().clone();
    spec.labels.clear();
    let (w, h) = (111.07089802507797, 30.0);
    spec.part.vertices = vec![[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]];
    spec.part.grasp = [w / 2.0, h];
    let a = 85.08955070629953f64.to_radians();
    // the wall's far end of the corner chain [floor_end, O, wall_top]
    spec.obstacles[0].vertices[2] = [200.0 * a.cos(), 200.0 * a.sin()];
    let mut spec = spec.with_uncertainty_scaled(0.2);
    spec.uncertainty.friction = [0.0, 0.0];
    let task = Task::from_spec(spec, "sliver").expect("valid");
    let state = task
        .states()
        .iter()
        .find(|(_, s)| s.name == "A-wall")
        .map(|(i, _)| i)
        .expect("A alone against the wall is a derived state");
    let samples = Simulator::new(&task)
        .of_state(state, 20, 0)
        .expect("the sliver is reached");
    for s in &samples {
        check_sample(&task, s).expect("consistent");
    }
}
