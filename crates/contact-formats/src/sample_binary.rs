//! Binary sample files: the [`SAMPLES`] format of the workspace's binary
//! container ([`crate::container`], which owns the header, the byte limits
//! and the one place that encodes bincode), for any serializable sample.
//!
//! # Layout (version 1)
//!
//! | bytes | content                                             |
//! |-------|-----------------------------------------------------|
//! | 8     | magic number `CNTCTSMP`                              |
//! | 4     | format version, `u32` little endian                 |
//! | 8     | payload length in bytes, `u64` little endian         |
//! | n     | payload: task name, task fingerprint, the samples, in bincode's standard encoding |
//!
//! No checksum follows ([`Integrity::None`]): a damaged file is caught by
//! the container's checks, the decoding and the checks against the task.
//! Decoding checks the magic number (a foreign file), the version (exactly
//! version 1), the declared length against the bytes there (a truncated
//! file) and against [`SAMPLES_LIMIT`]; bincode then runs with a limit that
//! follows the payload's size, which caps every length it reads before it
//! allocates.
//!
//! A file also carries the task's fingerprint, so samples are never read
//! against another task ([`decode_samples`] checks it), and
//! [`decode_samples`] hands each sample to the caller's check against the
//! task (planar: `contact_sim::codec`, which checks the state, vertex, edge
//! and contact indices).

pub use crate::container::CodecError;
use crate::container::{Format, Integrity};
use serde::Serialize;
use serde::de::DeserializeOwned;

/// Largest sample payload accepted, bytes (about 30 million planar
/// samples).
#[cfg(target_pointer_width = "64")]
pub const SAMPLES_LIMIT: usize = 16 << 30;
/// Largest sample payload accepted, bytes.
#[cfg(not(target_pointer_width = "64"))]
pub const SAMPLES_LIMIT: usize = 1 << 30;

/// The sample file format: magic `CNTCTSMP`, version 1, no checksum.
pub const SAMPLES: Format = Format {
    kind: "sample file",
    magic: *b"CNTCTSMP",
    version: 1,
    max_payload: SAMPLES_LIMIT,
    integrity: Integrity::None,
};

/// A sample file that cannot be written or read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SampleFileError {
    /// The container is damaged, foreign, of another version or too large.
    #[error(transparent)]
    Container(#[from] CodecError),
    /// A sample file of another task.
    #[error(
        "the samples were drawn for task {file_task:?} (fingerprint {file_fingerprint}), not for {task:?} (fingerprint {fingerprint})"
    )]
    OtherTask {
        /// Task name in the file.
        file_task: String,
        /// Fingerprint in the file.
        file_fingerprint: String,
        /// The task given.
        task: String,
        /// Its fingerprint.
        fingerprint: String,
    },
    /// A sample that does not fit its task.
    #[error("sample {index}: {message}")]
    Invalid {
        /// 0-based sample index.
        index: usize,
        /// What does not fit.
        message: String,
    },
}

/// The task a sample file is of: its name and fingerprint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TaskId<'a> {
    /// The task's name.
    pub name: &'a str,
    /// The task's fingerprint (of its validated content).
    pub fingerprint: &'a str,
}

#[derive(serde::Deserialize)]
struct SamplesPayload<T> {
    task: String,
    fingerprint: String,
    samples: Vec<T>,
}

#[derive(Serialize)]
struct SamplesPayloadRef<'a, T> {
    task: &'a str,
    fingerprint: &'a str,
    samples: &'a [T],
}

/// A sample file: `samples` of the task `task`, with its name and
/// fingerprint.
pub fn encode_samples<T: Serialize>(
    task: TaskId<'_>,
    samples: &[T],
) -> Result<Vec<u8>, SampleFileError> {
    let payload = SamplesPayloadRef {
        task: task.name,
        fingerprint: task.fingerprint,
        samples,
    };
    Ok(SAMPLES.encode(&payload)?)
}

/// Read a sample file of `task`: the fingerprint must be `task`'s, and
/// `check` must accept every sample (it says what does not fit the task;
/// the error names the sample's 0-based index).
pub fn decode_samples<T: DeserializeOwned>(
    bytes: &[u8],
    task: TaskId<'_>,
    check: impl Fn(&T) -> Result<(), String>,
) -> Result<Vec<T>, SampleFileError> {
    let p: SamplesPayload<T> = SAMPLES.decode(bytes)?;
    if p.fingerprint != task.fingerprint {
        return Err(SampleFileError::OtherTask {
            file_task: p.task,
            file_fingerprint: p.fingerprint,
            task: task.name.to_string(),
            fingerprint: task.fingerprint.to_string(),
        });
    }
    for (index, s) in p.samples.iter().enumerate() {
        check(s).map_err(|message| SampleFileError::Invalid { index, message })?;
    }
    Ok(p.samples)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::container::HEADER_LEN;

    const TASK: TaskId<'static> = TaskId {
        name: "chain",
        fingerprint: "f00d",
    };

    /// A toy sample with its truth: a state, a gap and a force.
    type Toy = (usize, f64, f64);

    fn fits(s: &Toy) -> Result<(), String> {
        if s.0 < 3 {
            Ok(())
        } else {
            Err(format!("state index {} (the task has 3 states)", s.0))
        }
    }

    #[test]
    fn samples_round_trip_in_the_layout_of_version_1() {
        let s: Vec<Toy> = vec![(0, 1.5, 0.0), (2, -0.25, 3.0)];
        let bytes = encode_samples(TASK, &s).expect("encodes");
        assert_eq!(&bytes[..8], b"CNTCTSMP");
        assert_eq!(bytes[8..12], 1u32.to_le_bytes());
        let declared = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
        assert_eq!(declared as usize, bytes.len() - HEADER_LEN, "no trailer");
        let body =
            bincode::serde::encode_to_vec(("chain", "f00d", &s), bincode::config::standard())
                .expect("encodes");
        assert_eq!(bytes[HEADER_LEN..], body[..]);
        assert_eq!(decode_samples(&bytes, TASK, fits).expect("decodes"), s);
    }

    #[test]
    fn another_task_and_a_sample_that_does_not_fit_are_named() {
        let bytes = encode_samples(TASK, &[(0usize, 1.0f64, 2.0f64)]).expect("encodes");
        let other = TaskId {
            name: "other",
            fingerprint: "beef",
        };
        let e = decode_samples(&bytes, other, fits).unwrap_err();
        assert!(matches!(e, SampleFileError::OtherTask { .. }), "{e}");
        assert!(
            e.to_string().contains("\"chain\" (fingerprint f00d)"),
            "{e}"
        );
        let bytes =
            encode_samples(TASK, &[(0usize, 1.0f64, 2.0f64), (7, 0.0, 0.0)]).expect("encodes");
        let e = decode_samples(&bytes, TASK, fits).unwrap_err();
        assert_eq!(
            e.to_string(),
            "sample 1: state index 7 (the task has 3 states)"
        );
        let e = decode_samples::<Toy>(b"PK\x03\x04 a zip file", TASK, fits).unwrap_err();
        assert!(e.to_string().starts_with("not a sample file"), "{e}");
    }
}
