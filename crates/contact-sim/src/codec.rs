//! Binary sample files of a task's simulated samples: the format of
//! [`contact_formats::sample_binary`] (magic `CNTCTSMP`, version 1, the
//! task's name and fingerprint, the samples with their truth, in the
//! workspace's binary container) with the planar checks of every sample
//! against the task: its state, vertex, edge and contact indices.

use crate::sample::Sample;
use contact_formats::sample_binary::{self, TaskId};
pub use contact_formats::sample_binary::{CodecError, SAMPLES, SAMPLES_LIMIT, SampleFileError};
use contact_model::Task;

fn task_id(task: &Task) -> TaskId<'_> {
    TaskId {
        name: task.name(),
        fingerprint: task.fingerprint(),
    }
}

/// A sample file: `samples` of `task`, with its name and fingerprint.
pub fn encode_samples(task: &Task, samples: &[Sample]) -> Result<Vec<u8>, SampleFileError> {
    sample_binary::encode_samples(task_id(task), samples)
}

/// Read a sample file of `task`: the fingerprint must be `task`'s, and
/// every sample must fit the task (state, vertex and edge indices).
pub fn decode_samples(bytes: &[u8], task: &Task) -> Result<Vec<Sample>, SampleFileError> {
    sample_binary::decode_samples(bytes, task_id(task), |s| fits(s, task))
}

/// Why `s` does not fit `task`, if it does not.
fn fits(s: &Sample, task: &Task) -> Result<(), String> {
    let n_states = task.states().len();
    if s.state.0 >= n_states {
        return Err(format!(
            "state index {} (the task has {n_states} states)",
            s.state.0
        ));
    }
    let n_vertices = task.n_vertices();
    if s.truth.deviations.vertex.len() != n_vertices {
        return Err(format!(
            "{} vertex deviations (the block has {n_vertices} vertices)",
            s.truth.deviations.vertex.len()
        ));
    }
    let n_edges = task.environment().edges().len();
    if s.truth.deviations.edge_turn.len() != n_edges
        || s.truth.deviations.edge_offset.len() != n_edges
    {
        return Err(format!(
            "edge deviations for {} and {} edges (the environment has {n_edges})",
            s.truth.deviations.edge_turn.len(),
            s.truth.deviations.edge_offset.len()
        ));
    }
    let n_contacts = task.contacts().len();
    let contacts_fit = s.truth.contacts.iter().all(|c| c.contact.0 < n_contacts)
        && s.truth.realization.iter().all(|c| c.0 < n_contacts);
    if !contacts_fit {
        return Err("a contact id the task's contact table does not have".to_string());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Simulator;
    use contact_formats::container::HEADER_LEN;

    fn task() -> Task {
        let text = include_str!("../../../data/tasks/block-corner.toml");
        Task::from_toml_str(text, "block-corner.toml").expect("default task")
    }

    #[test]
    fn samples_round_trip() {
        let t = task();
        let s = Simulator::new(&t).balanced(4, 2).expect("simulates");
        let bytes = encode_samples(&t, &s).expect("encodes");
        assert_eq!(&bytes[..8], b"CNTCTSMP");
        assert_eq!(decode_samples(&bytes, &t).expect("decodes"), s);
    }

    #[test]
    fn damaged_files_give_typed_errors() {
        let t = task();
        let s = Simulator::new(&t).balanced(1, 2).expect("simulates");
        let good = encode_samples(&t, &s).expect("encodes");
        // truncated anywhere
        for cut in [0, 5, 12, HEADER_LEN, good.len() - 1] {
            let e = decode_samples(&good[..cut], &t).unwrap_err();
            assert!(
                matches!(e, SampleFileError::Container(CodecError::Truncated { .. })),
                "cut {cut}: {e}"
            );
        }
        // foreign
        let e = decode_samples(b"PK\x03\x04 this is a zip file", &t).unwrap_err();
        assert!(
            matches!(e, SampleFileError::Container(CodecError::Foreign { .. })),
            "{e}"
        );
        assert!(e.to_string().starts_with("not a sample file"), "{e}");
        // newer, older
        for (v, e) in [
            (
                7,
                CodecError::Newer {
                    kind: "sample file",
                    found: 7,
                    supported: 1,
                },
            ),
            (
                0,
                CodecError::Older {
                    kind: "sample file",
                    found: 0,
                    supported: 1,
                },
            ),
        ] {
            let mut other = good.clone();
            other[8..12].copy_from_slice(&(v as u32).to_le_bytes());
            assert_eq!(
                decode_samples(&other, &t).unwrap_err(),
                SampleFileError::Container(e)
            );
        }
        // trailing bytes
        let mut long = good.clone();
        long.push(0);
        assert!(matches!(
            decode_samples(&long, &t).unwrap_err(),
            SampleFileError::Container(CodecError::Trailing { extra: 1, .. })
        ));
        // a declared length beyond the limit is refused before anything is read
        let mut huge = good[..HEADER_LEN].to_vec();
        huge[12..20].copy_from_slice(&u64::MAX.to_le_bytes());
        assert!(matches!(
            decode_samples(&huge, &t).unwrap_err(),
            SampleFileError::Container(CodecError::TooLarge { .. })
        ));
        // another task
        let mut spec = t.spec().clone();
        spec.uncertainty.friction = [0.1, 0.3];
        let other = Task::from_spec(spec, "other.toml").expect("valid");
        assert!(matches!(
            decode_samples(&good, &other).unwrap_err(),
            SampleFileError::OtherTask { .. }
        ));
    }

    #[test]
    fn the_layout_is_the_containers_with_the_sample_magic_and_version_1() {
        let t = task();
        let s = Simulator::new(&t).balanced(1, 2).expect("simulates");
        let bytes = encode_samples(&t, &s).expect("encodes");
        assert_eq!(&bytes[..8], b"CNTCTSMP");
        assert_eq!(bytes[8..12], 1u32.to_le_bytes());
        let declared = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
        assert_eq!(declared as usize, bytes.len() - HEADER_LEN, "no trailer");
        let payload = (t.name(), t.fingerprint(), &s);
        let body =
            bincode::serde::encode_to_vec(payload, bincode::config::standard()).expect("encodes");
        assert_eq!(bytes[HEADER_LEN..], body[..]);
    }

    #[test]
    fn every_single_byte_flip_is_an_error_or_a_valid_file() {
        let t = task();
        let s = Simulator::new(&t).balanced(1, 3).expect("simulates");
        let good = encode_samples(&t, &s).expect("encodes");
        for i in 0..good.len() {
            let mut b = good.clone();
            b[i] ^= 0x5A;
            // must not panic; either an error or samples that fit the task
            if let Ok(v) = decode_samples(&b, &t) {
                assert_eq!(v.len(), s.len());
            }
        }
    }

    /// Fuzz finding (cargo fuzz, samples_bincode): a string length of
    /// gigabytes in a 21-byte payload made bincode allocate it before
    /// reading. The limit now follows the payload's size.
    #[test]
    fn huge_declared_string_length_is_refused_without_allocating() {
        let bytes = [
            0x43, 0x4e, 0x54, 0x43, 0x54, 0x53, 0x4d, 0x50, 0x01, 0x00, 0x00, 0x00, 0x15, 0x00,
            0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xfc, 0xff, 0xff, 0xd6, 0xb2, 0xaf, 0xfe, 0xff,
            0xff, 0xff, 0xff, 0xd5, 0x00, 0xff, 0xd5, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
        ];
        let text = include_str!("../../../data/tasks/block-corner.toml");
        let task = contact_model::Task::from_toml_str(text, "block-corner.toml").unwrap();
        assert!(matches!(
            decode_samples(&bytes, &task),
            Err(SampleFileError::Container(CodecError::Corrupt { .. }))
        ));
    }
}
