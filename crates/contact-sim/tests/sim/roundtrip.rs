//! Sample files written and read back give equal values: CSV (the sensed
//! values and states, bit for bit) and the binary format (whole samples).

use contact_model::Task;
use contact_sim::{Simulator, codec, format};
use proptest::prelude::*;

fn task() -> Task {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/block-corner.toml"
    );
    Task::from_toml_str(&std::fs::read_to_string(path).unwrap(), "block-corner.toml").unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]
    #[test]
    fn sample_files_round_trip(per_state in 1usize..12, seed in any::<u64>(), truth in any::<bool>()) {
        let task = task();
        let samples = Simulator::new(&task).balanced(per_state, seed).unwrap();
        // CSV
        let mut bytes = Vec::new();
        format::write_samples(&mut bytes, &task, &samples, truth).unwrap();
        let back = format::read_labelled(&bytes[..], &task).unwrap();
        prop_assert_eq!(back.len(), samples.len());
        for (a, b) in samples.iter().zip(&back) {
            prop_assert_eq!(a.state, b.state);
            prop_assert_eq!(a.sensed.to_array().map(f64::to_bits), b.sensed.to_array().map(f64::to_bits));
        }
        // binary
        let bin = codec::encode_samples(&task, &samples).unwrap();
        prop_assert_eq!(codec::decode_samples(&bin, &task).unwrap(), samples);
    }
}
