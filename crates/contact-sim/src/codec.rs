//! Binary files: the one place in the workspace that encodes binary data
//! (bincode 2 over serde), so the format can change here alone.
//!
//! # Layout
//!
//! | bytes | content                                             |
//! |-------|-----------------------------------------------------|
//! | 8     | magic number, naming the kind of file               |
//! | 4     | format version, `u32` little endian                 |
//! | 8     | payload length in bytes, `u64` little endian         |
//! | n     | payload: the value in bincode's standard encoding    |
//!
//! Decoding checks the magic number (a foreign file), the version (a file
//! from a newer program), the declared length against the bytes there (a
//! truncated file) and against a byte limit; bincode then runs with that
//! limit, which caps every length it reads before it allocates.
//!
//! Sample files ([`encode_samples`], [`decode_samples`]) also carry the
//! task's fingerprint, so samples are never read against another task.

use crate::sample::Sample;
use contact_model::Task;
use serde::Serialize;
use serde::de::DeserializeOwned;

/// Bytes before the payload: magic, version, payload length.
pub const HEADER_LEN: usize = 8 + 4 + 8;

/// Magic number of sample files.
pub const SAMPLES_MAGIC: [u8; 8] = *b"CNTCTSMP";
/// Version of the sample file format this program writes and reads.
pub const SAMPLES_VERSION: u32 = 1;
/// Largest sample payload accepted, bytes (about 30 million samples).
#[cfg(target_pointer_width = "64")]
pub const SAMPLES_LIMIT: usize = 16 << 30;
/// Largest sample payload accepted, bytes.
#[cfg(not(target_pointer_width = "64"))]
pub const SAMPLES_LIMIT: usize = 1 << 30;

/// A binary file that cannot be written or read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CodecError {
    /// Fewer bytes than the header or the declared payload need.
    #[error("the file is truncated: {needed} bytes are needed, {found} are there")]
    Truncated {
        /// Bytes needed.
        needed: u64,
        /// Bytes present.
        found: u64,
    },
    /// The magic number is not the expected one.
    #[error(
        "not a file of this kind: it starts with {:?} where {:?} is expected",
        String::from_utf8_lossy(found),
        String::from_utf8_lossy(expected)
    )]
    Foreign {
        /// Magic number expected.
        expected: [u8; 8],
        /// First eight bytes found.
        found: [u8; 8],
    },
    /// Written by a newer program.
    #[error(
        "format version {found} is newer than this program reads (version {supported}); use a newer program"
    )]
    Newer {
        /// Version in the file.
        found: u32,
        /// Version this program reads.
        supported: u32,
    },
    /// An older version that is no longer read.
    #[error(
        "format version {found} is older than this program reads (version {supported}); write the file again"
    )]
    Older {
        /// Version in the file.
        found: u32,
        /// Version this program reads.
        supported: u32,
    },
    /// The declared payload is larger than the limit.
    #[error("the payload of {declared} bytes is larger than the limit of {limit} bytes")]
    TooLarge {
        /// Declared payload length.
        declared: u64,
        /// The limit.
        limit: u64,
    },
    /// Bytes after the payload.
    #[error("{extra} bytes follow the payload; the file is damaged")]
    Trailing {
        /// Extra bytes.
        extra: u64,
    },
    /// The payload does not decode.
    #[error("the payload is damaged: {message}")]
    Corrupt {
        /// The decoder's message.
        message: String,
    },
    /// The value could not be encoded.
    #[error("could not encode: {message}")]
    Encode {
        /// The encoder's message.
        message: String,
    },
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

/// `magic`, `version`, the payload length and `value` in bincode.
pub fn encode_with_header<T: Serialize>(
    magic: [u8; 8],
    version: u32,
    value: &T,
) -> Result<Vec<u8>, CodecError> {
    let payload =
        bincode::serde::encode_to_vec(value, bincode::config::standard()).map_err(|e| {
            CodecError::Encode {
                message: e.to_string(),
            }
        })?;
    let mut out = Vec::with_capacity(HEADER_LEN + payload.len());
    out.extend_from_slice(&magic);
    out.extend_from_slice(&version.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    Ok(out)
}

/// Check the header of `bytes` against `magic` and `LIMIT`; return the
/// file's version and its payload (exactly the declared length).
pub fn read_header<const LIMIT: usize>(
    magic: [u8; 8],
    bytes: &[u8],
) -> Result<(u32, &[u8]), CodecError> {
    let found_len = bytes.len() as u64;
    let mut found = [0u8; 8];
    let head = bytes.len().min(8);
    found[..head].copy_from_slice(&bytes[..head]);
    if found[..head] != magic[..head] {
        return Err(CodecError::Foreign {
            expected: magic,
            found,
        });
    }
    if bytes.len() < HEADER_LEN {
        return Err(CodecError::Truncated {
            needed: HEADER_LEN as u64,
            found: found_len,
        });
    }
    let mut v = [0u8; 4];
    v.copy_from_slice(&bytes[8..12]);
    let version = u32::from_le_bytes(v);
    let mut n = [0u8; 8];
    n.copy_from_slice(&bytes[12..20]);
    let declared = u64::from_le_bytes(n);
    if declared > LIMIT as u64 {
        return Err(CodecError::TooLarge {
            declared,
            limit: LIMIT as u64,
        });
    }
    let rest = &bytes[HEADER_LEN..];
    let have = rest.len() as u64;
    if have < declared {
        return Err(CodecError::Truncated {
            needed: HEADER_LEN as u64 + declared,
            found: found_len,
        });
    }
    if have > declared {
        return Err(CodecError::Trailing {
            extra: have - declared,
        });
    }
    Ok((version, rest))
}

/// Decode a payload with bincode, every length capped before allocation:
/// by `LIMIT` bytes, and by a small multiple of the payload's own size (a
/// valid payload never declares more than it holds, while a corrupt length
/// must not make the decoder allocate gigabytes).
pub fn decode_payload<T: DeserializeOwned, const LIMIT: usize>(
    payload: &[u8],
) -> Result<T, CodecError> {
    // bincode's limit is a type parameter: take the smallest bucket that
    // holds 4 times the payload, or LIMIT itself if that is smaller
    let want = payload.len().saturating_mul(4);
    macro_rules! bucket {
        ($($b:expr),*) => {{
            $(
                if $b < LIMIT && want <= $b {
                    return decode_at::<T, { $b }>(payload);
                }
            )*
            decode_at::<T, LIMIT>(payload)
        }};
    }
    bucket!(
        1 << 12,
        1 << 16,
        1 << 20,
        1 << 24,
        1 << 28,
        1 << 30,
        1 << 32
    )
}

fn decode_at<T: DeserializeOwned, const BUCKET: usize>(payload: &[u8]) -> Result<T, CodecError> {
    let config = bincode::config::standard().with_limit::<BUCKET>();
    let (value, used) =
        bincode::serde::decode_from_slice(payload, config).map_err(|e| CodecError::Corrupt {
            message: e.to_string(),
        })?;
    if used != payload.len() {
        return Err(CodecError::Corrupt {
            message: format!("the value ends after {used} of {} bytes", payload.len()),
        });
    }
    Ok(value)
}

/// Decode a file written by [`encode_with_header`] with this `magic` and
/// exactly this `version`, reading at most `LIMIT` payload bytes.
pub fn decode_with_header<T: DeserializeOwned, const LIMIT: usize>(
    magic: [u8; 8],
    version: u32,
    bytes: &[u8],
) -> Result<T, CodecError> {
    let (found, payload) = read_header::<LIMIT>(magic, bytes)?;
    if found > version {
        return Err(CodecError::Newer {
            found,
            supported: version,
        });
    }
    if found < version {
        return Err(CodecError::Older {
            found,
            supported: version,
        });
    }
    decode_payload::<T, LIMIT>(payload)
}

#[derive(Serialize, serde::Deserialize)]
struct SamplesPayload {
    task: String,
    fingerprint: String,
    samples: Vec<Sample>,
}

#[derive(Serialize)]
struct SamplesPayloadRef<'a> {
    task: &'a str,
    fingerprint: &'a str,
    samples: &'a [Sample],
}

/// A sample file: `samples` of `task`, with its name and fingerprint.
pub fn encode_samples(task: &Task, samples: &[Sample]) -> Result<Vec<u8>, CodecError> {
    let payload = SamplesPayloadRef {
        task: task.name(),
        fingerprint: task.fingerprint(),
        samples,
    };
    encode_with_header(SAMPLES_MAGIC, SAMPLES_VERSION, &payload)
}

/// Read a sample file of `task`: the fingerprint must be `task`'s, and
/// every sample must fit the task (state, vertex and edge indices).
pub fn decode_samples(bytes: &[u8], task: &Task) -> Result<Vec<Sample>, CodecError> {
    let p: SamplesPayload =
        decode_with_header::<_, SAMPLES_LIMIT>(SAMPLES_MAGIC, SAMPLES_VERSION, bytes)?;
    if p.fingerprint != task.fingerprint() {
        return Err(CodecError::OtherTask {
            file_task: p.task,
            file_fingerprint: p.fingerprint,
            task: task.name().to_string(),
            fingerprint: task.fingerprint().to_string(),
        });
    }
    let n_states = task.states().len();
    let n_vertices = task.n_vertices();
    for (index, s) in p.samples.iter().enumerate() {
        let bad = |message: String| CodecError::Invalid { index, message };
        if s.state.0 >= n_states {
            return Err(bad(format!(
                "state index {} (the task has {n_states} states)",
                s.state.0
            )));
        }
        if s.truth.deviations.vertex.len() != n_vertices {
            return Err(bad(format!(
                "{} vertex deviations (the block has {n_vertices} vertices)",
                s.truth.deviations.vertex.len()
            )));
        }
        let n_edges = task.environment().edges().len();
        if s.truth.deviations.edge_turn.len() != n_edges
            || s.truth.deviations.edge_offset.len() != n_edges
        {
            return Err(bad(format!(
                "edge deviations for {} and {} edges (the environment has {n_edges})",
                s.truth.deviations.edge_turn.len(),
                s.truth.deviations.edge_offset.len()
            )));
        }
        let n_contacts = task.contacts().len();
        let contacts_fit = s.truth.contacts.iter().all(|c| c.contact.0 < n_contacts)
            && s.truth.realization.iter().all(|c| c.0 < n_contacts);
        if !contacts_fit {
            return Err(bad(
                "a contact id the task's contact table does not have".to_string()
            ));
        }
    }
    Ok(p.samples)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Simulator;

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
            assert!(matches!(e, CodecError::Truncated { .. }), "cut {cut}: {e}");
        }
        // foreign
        let e = decode_samples(b"PK\x03\x04 this is a zip file", &t).unwrap_err();
        assert!(matches!(e, CodecError::Foreign { .. }), "{e}");
        // newer
        let mut newer = good.clone();
        newer[8..12].copy_from_slice(&7u32.to_le_bytes());
        assert_eq!(
            decode_samples(&newer, &t).unwrap_err(),
            CodecError::Newer {
                found: 7,
                supported: 1
            }
        );
        // trailing bytes
        let mut long = good.clone();
        long.push(0);
        assert!(matches!(
            decode_samples(&long, &t).unwrap_err(),
            CodecError::Trailing { extra: 1 }
        ));
        // a declared length beyond the limit is refused before anything is read
        let mut huge = good[..HEADER_LEN].to_vec();
        huge[12..20].copy_from_slice(&u64::MAX.to_le_bytes());
        assert!(matches!(
            decode_samples(&huge, &t).unwrap_err(),
            CodecError::TooLarge { .. }
        ));
        // another task
        let mut spec = t.spec().clone();
        spec.uncertainty.friction = [0.1, 0.3];
        let other = Task::from_spec(spec, "other.toml").expect("valid");
        assert!(matches!(
            decode_samples(&good, &other).unwrap_err(),
            CodecError::OtherTask { .. }
        ));
    }

    #[test]
    fn a_huge_declared_sequence_length_does_not_allocate() {
        // payload: a Vec<u64> claiming 2^60 elements, then nothing
        let mut payload = vec![0xFF];
        payload.extend_from_slice(&(1u64 << 60).to_le_bytes());
        let mut bytes = SAMPLES_MAGIC.to_vec();
        bytes.extend_from_slice(&1u32.to_le_bytes());
        bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        bytes.extend_from_slice(&payload);
        let e = decode_with_header::<Vec<u64>, 1024>(SAMPLES_MAGIC, 1, &bytes).unwrap_err();
        assert!(matches!(e, CodecError::Corrupt { .. }), "{e}");
        let e = decode_with_header::<String, 1024>(SAMPLES_MAGIC, 1, &bytes).unwrap_err();
        assert!(matches!(e, CodecError::Corrupt { .. }), "{e}");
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
            Err(CodecError::Corrupt { .. })
        ));
    }
}
