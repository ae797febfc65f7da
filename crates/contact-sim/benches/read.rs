//! Rows per second of the sample reader (`contact_formats::sample_csv`)
//! alone, on planar samples, on one core: `cargo bench -p contact-sim --bench read`.
//!
//! Two in-memory files of block-corner's simulated samples: a sample file
//! (`state,x,y,phi,fx,fy,tau`, as `contact simulate` writes it) and the
//! same samples in the 26 columns of a trajectory file (`contact motions`:
//! episode, time, the sample, six command columns, then strategy, mark and
//! eleven truth columns that the reader counts but does not parse).
//! Criterion reports elements (rows) per second.

use contact_formats::numbers;
use contact_model::Task;
use contact_sim::Simulator;
use contact_sim::format::{sample_reader, write_samples};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

const TASK: &str = include_str!("../../../data/tasks/block-corner.toml");

/// Every record of `bytes`, checked, summed so nothing is optimized away.
fn read_all(bytes: &[u8], task: &Task) -> f64 {
    let mut sum = 0.0;
    for r in sample_reader(bytes, task).expect("header") {
        sum += r.expect("a good line").sensed.x;
    }
    sum
}

fn bench(c: &mut Criterion) {
    let task = Task::from_toml_str(TASK, "block-corner.toml").expect("the default task is valid");
    let samples = Simulator::new(&task)
        .balanced(11_112, 5)
        .expect("simulates");
    let n = samples.len() as u64;
    let csv = write_samples(Vec::new(), &task, &samples, false).expect("writes");

    // the trajectory layout, with the sensed sample of each simulated one
    let mut traj = b"episode,t,state,x,y,phi,fx,fy,tau,cmd_vx,cmd_vy,cmd_w,cmd_fx,cmd_fy,cmd_tau,\
strategy,mark,true_x,true_y,true_phi,true_fx,true_fy,true_tau,friction,contacts,penetration\n"
        .to_vec();
    for (k, s) in samples.iter().enumerate() {
        numbers::push_u64(&mut traj, (k / 2000) as u64);
        traj.push(b',');
        numbers::push_f64(&mut traj, (k % 2000) as f64 * 0.001 + 0.001);
        traj.push(b',');
        numbers::push_u64(&mut traj, u64::from(task.states().get(s.state).number));
        for v in s.sensed.to_array() {
            traj.push(b',');
            numbers::push_f64(&mut traj, v);
        }
        traj.extend_from_slice(b",0,-5,0,0,16.47160138070702,0,floor-first,contact");
        for v in s.truth.wrench.iter().chain(&s.sensed.to_array()[..3]) {
            traj.push(b',');
            numbers::push_f64(&mut traj, *v);
        }
        traj.push(b',');
        numbers::push_f64(&mut traj, s.truth.deviations.friction);
        traj.push(b',');
        traj.extend_from_slice(task.contacts().set_name(&s.truth.realization).as_bytes());
        traj.extend_from_slice(b",0.0001\n");
    }
    assert_eq!(read_all(&traj, &task), read_all(&csv, &task));

    let mut g = c.benchmark_group("read");
    g.throughput(Throughput::Elements(n));
    g.sample_size(20);
    g.bench_function("sample_csv_100k_rows", |b| {
        b.iter(|| read_all(black_box(&csv), &task))
    });
    g.bench_function("trajectory_csv_100k_rows", |b| {
        b.iter(|| read_all(black_box(&traj), &task))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
