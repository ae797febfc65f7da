//! The model file: self-describing, checked, and the only place in the
//! crate that encodes bytes (bincode 2, so the format can change here
//! alone).
//!
//! # Layout (version 1)
//!
//! ```text
//! offset  size  content
//! 0       8     magic  89 'C' 'N' 'E' 'T' 0D 0A 1A
//! 8       4     format version, u32 little-endian
//! 12      8     payload length L, u64 little-endian
//! 20      L     payload: bincode 2 (standard config) of the v1 payload
//! 20+L    32    SHA-256 of bytes 0 .. 20+L
//! ```
//!
//! The payload holds the layer shapes, the output kind, the flat parameter
//! vector, the input names and ranges, the state numbers and labels, the
//! task's name and fingerprint, and the preset's name. The magic's first
//! byte is not ASCII and its tail is `\r\n\x1a` (as PNG's), so a text file
//! or a line-ending conversion is caught at once.
//!
//! Reading checks, in order: magic (a foreign file), version (a newer
//! one), length (truncated, trailing bytes, over the size cap), checksum
//! (corruption), the bincode decoding under a size limit (lengths are capped
//! before anything is allocated), the shapes against the data lengths and
//! the finiteness of every number, and finally the task fingerprint. Any
//! failure is a [`ModelFileError`], never a panic and never a model that
//! answers differently from the one written.

use crate::estimator::{N_INPUTS, NetModel, StateLabel};
use crate::mlp::{Mlp, OutputKind, Shape};
use crate::scaling::Scaling;
use contact_model::Task;
use contact_model::sample::FIELDS;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// First bytes of every model file.
pub const MAGIC: [u8; 8] = [0x89, b'C', b'N', b'E', b'T', 0x0D, 0x0A, 0x1A];
/// The format version this code writes and reads.
pub const VERSION: u32 = 1;
/// Largest payload accepted, bytes (a 6-1000-32 net is about 300 kB).
pub const MAX_PAYLOAD: usize = 16 << 20;
/// Largest hidden layer accepted in a file.
pub const MAX_HIDDEN: usize = 100_000;

const HEADER: usize = 20;
const CHECKSUM: usize = 32;

/// Why a model file could not be read or written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ModelFileError {
    /// The file does not start with the model magic.
    #[error("not a contact-nn model file (no model magic number at the start)")]
    Foreign,
    /// The file ends before its declared end.
    #[error("the model file is truncated: {got} bytes, expected {expected}")]
    Truncated {
        /// Bytes present.
        got: usize,
        /// Bytes needed.
        expected: usize,
    },
    /// Bytes after the declared end.
    #[error("the model file has {0} unexpected bytes after its end")]
    TrailingBytes(usize),
    /// A format version this code does not read.
    #[error(
        "model file format version {found} is newer than this program reads (up to {supported}); use a newer contact-nn"
    )]
    NewerVersion {
        /// Version in the file.
        found: u32,
        /// Newest version supported.
        supported: u32,
    },
    /// An impossible (zero) version.
    #[error("model file format version {0} does not exist")]
    BadVersion(u32),
    /// The declared payload is larger than allowed.
    #[error("the model file declares a payload of {0} bytes, more than the {MAX_PAYLOAD} allowed")]
    TooLarge(u64),
    /// The checksum does not match the content.
    #[error("the model file is corrupted (checksum mismatch)")]
    Checksum,
    /// The payload does not decode.
    #[error("the model file is corrupted: {0}")]
    Decode(String),
    /// The payload decodes but is inconsistent.
    #[error("the model file is invalid: {0}")]
    Invalid(String),
    /// The model was trained for another task.
    #[error(
        "the model was trained for task `{model_task}` (fingerprint {model_fingerprint}), but the task given is `{task}` (fingerprint {task_fingerprint}); retrain for this task"
    )]
    WrongTask {
        /// The model's task.
        model_task: String,
        /// The model's fingerprint.
        model_fingerprint: String,
        /// The given task.
        task: String,
        /// Its fingerprint.
        task_fingerprint: String,
    },
    /// The model could not be encoded.
    #[error("could not encode the model: {0}")]
    Encode(String),
}

/// The version-1 payload, exactly as encoded.
#[derive(Serialize, Deserialize)]
struct PayloadV1 {
    n_in: u32,
    n_hidden: u32,
    n_out: u32,
    output: OutputKind,
    params: Vec<f64>,
    input_names: Vec<String>,
    input_min: Vec<f64>,
    input_max: Vec<f64>,
    states: Vec<StateLabel>,
    task_name: String,
    task_fingerprint: String,
    preset: String,
}

fn config() -> impl bincode::config::Config {
    bincode::config::standard()
        .with_little_endian()
        .with_limit::<MAX_PAYLOAD>()
}

/// Decode the payload with every length bincode reads capped before it
/// allocates: by the smallest limit that holds 4 times the payload (a valid
/// payload never declares more than it holds), at most [`MAX_PAYLOAD`].
/// Only a crafted file (one with a valid checksum) gets this far.
fn decode_payload(body: &[u8]) -> Result<(PayloadV1, usize), ModelFileError> {
    fn at<const LIMIT: usize>(body: &[u8]) -> Result<(PayloadV1, usize), ModelFileError> {
        let cfg = bincode::config::standard()
            .with_little_endian()
            .with_limit::<LIMIT>();
        bincode::serde::decode_from_slice(body, cfg)
            .map_err(|e| ModelFileError::Decode(e.to_string()))
    }
    let want = body.len().saturating_mul(4);
    if want <= 1 << 12 {
        at::<{ 1 << 12 }>(body)
    } else if want <= 1 << 16 {
        at::<{ 1 << 16 }>(body)
    } else if want <= 1 << 20 {
        at::<{ 1 << 20 }>(body)
    } else {
        at::<MAX_PAYLOAD>(body)
    }
}

/// Encode a model as the bytes of a model file.
pub fn to_bytes(model: &NetModel) -> Result<Vec<u8>, ModelFileError> {
    let s = model.net.shape();
    let to_u32 = |v: usize| {
        u32::try_from(v).map_err(|_| ModelFileError::Encode(format!("layer size {v} too large")))
    };
    let payload = PayloadV1 {
        n_in: to_u32(s.n_in)?,
        n_hidden: to_u32(s.n_hidden)?,
        n_out: to_u32(s.n_out)?,
        output: model.net.output(),
        params: model.net.params().to_vec(),
        input_names: FIELDS.iter().take(s.n_in).map(|f| f.to_string()).collect(),
        input_min: model.scaling.min().to_vec(),
        input_max: model.scaling.max().to_vec(),
        states: model.states.clone(),
        task_name: model.task_name.clone(),
        task_fingerprint: model.task_fingerprint.clone(),
        preset: model.preset.clone(),
    };
    let body = bincode::serde::encode_to_vec(&payload, config())
        .map_err(|e| ModelFileError::Encode(e.to_string()))?;
    let mut out = Vec::with_capacity(HEADER + body.len() + CHECKSUM);
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(&body);
    let digest = Sha256::digest(&out);
    out.extend_from_slice(&digest);
    Ok(out)
}

/// Decode a model file without checking which task it is for (to inspect
/// it); [`from_bytes`] is what estimation uses.
pub fn decode(bytes: &[u8]) -> Result<NetModel, ModelFileError> {
    let n = bytes.len();
    if n < MAGIC.len() {
        return Err(if MAGIC.starts_with(bytes) && n > 0 {
            ModelFileError::Truncated {
                got: n,
                expected: HEADER,
            }
        } else {
            ModelFileError::Foreign
        });
    }
    if bytes[..MAGIC.len()] != MAGIC {
        return Err(ModelFileError::Foreign);
    }
    if n < HEADER {
        return Err(ModelFileError::Truncated {
            got: n,
            expected: HEADER,
        });
    }
    let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
    if version > VERSION {
        return Err(ModelFileError::NewerVersion {
            found: version,
            supported: VERSION,
        });
    }
    if version == 0 {
        return Err(ModelFileError::BadVersion(version));
    }
    let mut len8 = [0u8; 8];
    len8.copy_from_slice(&bytes[12..20]);
    let declared = u64::from_le_bytes(len8);
    if declared > MAX_PAYLOAD as u64 {
        return Err(ModelFileError::TooLarge(declared));
    }
    let len = declared as usize;
    let expected = HEADER + len + CHECKSUM;
    if n < expected {
        return Err(ModelFileError::Truncated { got: n, expected });
    }
    if n > expected {
        return Err(ModelFileError::TrailingBytes(n - expected));
    }
    let (content, sum) = bytes.split_at(HEADER + len);
    if Sha256::digest(content).as_slice() != sum {
        return Err(ModelFileError::Checksum);
    }
    let (payload, used) = decode_payload(&content[HEADER..])?;
    if used != len {
        return Err(ModelFileError::Decode(format!(
            "payload has {} unused bytes",
            len - used
        )));
    }
    validate(payload)
}

/// Decode a model file and check that it was trained for `task`.
pub fn from_bytes(bytes: &[u8], task: &Task) -> Result<NetModel, ModelFileError> {
    let model = decode(bytes)?;
    if model.task_fingerprint != task.fingerprint() {
        return Err(ModelFileError::WrongTask {
            model_task: model.task_name,
            model_fingerprint: model.task_fingerprint,
            task: task.name().to_string(),
            task_fingerprint: task.fingerprint().to_string(),
        });
    }
    Ok(model)
}

fn validate(p: PayloadV1) -> Result<NetModel, ModelFileError> {
    let bad = |m: String| Err(ModelFileError::Invalid(m));
    let (n_in, n_hidden, n_out) = (p.n_in as usize, p.n_hidden as usize, p.n_out as usize);
    if n_in != N_INPUTS {
        return bad(format!("{n_in} inputs; a contact net has {N_INPUTS}"));
    }
    if n_hidden == 0 || n_hidden > MAX_HIDDEN {
        return bad(format!(
            "{n_hidden} hidden neurons; 1 to {MAX_HIDDEN} are allowed"
        ));
    }
    if n_out == 0 || n_out > crate::estimator::MAX_STATES {
        return bad(format!(
            "{n_out} outputs; 1 to {} are allowed",
            crate::estimator::MAX_STATES
        ));
    }
    let shape = Shape {
        n_in,
        n_hidden,
        n_out,
    };
    if p.params.len() != shape.n_params() {
        return bad(format!(
            "a {n_in}-{n_hidden}-{n_out} net has {} parameters, the file holds {}",
            shape.n_params(),
            p.params.len()
        ));
    }
    if p.input_names.len() != n_in || p.input_names.iter().zip(FIELDS).any(|(a, b)| a != b) {
        return bad(format!("inputs {:?}, expected {:?}", p.input_names, FIELDS));
    }
    if p.input_min.len() != n_in || p.input_max.len() != n_in {
        return bad(format!(
            "{} and {} input ranges for {n_in} inputs",
            p.input_min.len(),
            p.input_max.len()
        ));
    }
    if p.states.len() != n_out {
        return bad(format!(
            "{} state labels for {n_out} outputs",
            p.states.len()
        ));
    }
    let fp_ok =
        p.task_fingerprint.len() == 64 && p.task_fingerprint.bytes().all(|b| b.is_ascii_hexdigit());
    if !fp_ok {
        return bad(format!(
            "task fingerprint {:?} is not 64 hex digits",
            p.task_fingerprint
        ));
    }
    let net = Mlp::from_params(shape, p.output, p.params)
        .map_err(|e| ModelFileError::Invalid(e.to_string()))?;
    let scaling = Scaling::from_ranges(p.input_min, p.input_max)
        .map_err(|e| ModelFileError::Invalid(e.to_string()))?;
    Ok(NetModel {
        net,
        scaling,
        states: p.states,
        task_name: p.task_name,
        task_fingerprint: p.task_fingerprint,
        preset: p.preset,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::init::{InitConfig, init_net};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn model(hidden: usize) -> NetModel {
        let shape = Shape {
            n_in: 6,
            n_hidden: hidden,
            n_out: 3,
        };
        let net = init_net(
            shape,
            OutputKind::Softmax,
            &[true; 6],
            &InitConfig::default(),
            &mut ChaCha8Rng::seed_from_u64(1),
        )
        .unwrap();
        NetModel {
            net,
            scaling: Scaling::from_ranges(
                vec![-1.0, 0.0, -0.1, -30.0, -30.0, -900.0],
                vec![10.0, 10.0, 0.1, 30.0, 30.0, 900.0],
            )
            .unwrap(),
            states: (1..=3)
                .map(|k| StateLabel {
                    number: k,
                    name: format!("S{k}"),
                })
                .collect(),
            task_name: "toy".into(),
            task_fingerprint: "ab".repeat(32),
            preset: "modern".into(),
        }
    }

    /// Rewrite the checksum after tampering with the content.
    fn reseal(b: &mut Vec<u8>) {
        let n = b.len() - CHECKSUM;
        b.truncate(n);
        let d = Sha256::digest(&b[..]);
        b.extend_from_slice(&d);
    }

    #[test]
    fn round_trip_is_exact() {
        let m = model(4);
        let b = to_bytes(&m).unwrap();
        assert_eq!(&b[..8], &MAGIC);
        assert_eq!(decode(&b).unwrap(), m);
    }

    #[test]
    fn every_truncation_is_a_typed_error() {
        let b = to_bytes(&model(1)).unwrap();
        for len in 0..b.len() {
            match decode(&b[..len]) {
                Err(ModelFileError::Truncated { got, .. }) => assert_eq!(got, len),
                Err(ModelFileError::Foreign) => assert_eq!(len, 0),
                other => panic!("truncated at {len}: {other:?}"),
            }
        }
    }

    #[test]
    fn every_single_bit_flip_is_caught() {
        let b = to_bytes(&model(1)).unwrap();
        let m = model(1);
        for i in 0..b.len() {
            for bit in 0..8 {
                let mut c = b.clone();
                c[i] ^= 1 << bit;
                if let Ok(got) = decode(&c) {
                    panic!(
                        "flip at byte {i} bit {bit} gave a model (same: {})",
                        got == m
                    );
                }
            }
        }
    }

    #[test]
    fn a_model_for_another_task_is_refused() {
        let text = include_str!("../../../data/tasks/block-corner.toml");
        let task = Task::from_toml_str(text, "block-corner.toml").unwrap();
        let mut m = model(2);
        m.task_fingerprint = task.fingerprint().to_string();
        let b = to_bytes(&m).unwrap();
        assert_eq!(from_bytes(&b, &task).unwrap(), m);
        let other = task.with_uncertainty_scaled(0.5).unwrap();
        match from_bytes(&b, &other) {
            Err(ModelFileError::WrongTask {
                model_fingerprint,
                task_fingerprint,
                ..
            }) => {
                assert_eq!(model_fingerprint, task.fingerprint());
                assert_eq!(task_fingerprint, other.fingerprint());
            }
            r => panic!("expected WrongTask, got {r:?}"),
        }
    }

    #[test]
    fn foreign_newer_and_trailing_files_are_named() {
        let b = to_bytes(&model(2)).unwrap();
        let mut c = b.clone();
        c[0] = b'{';
        assert_eq!(decode(&c), Err(ModelFileError::Foreign));
        assert_eq!(
            decode(b"state,x,y,phi,fx,fy,tau\n1,0,0,0,0,0,0\n"),
            Err(ModelFileError::Foreign)
        );
        let mut c = b.clone();
        c[8..12].copy_from_slice(&2u32.to_le_bytes());
        assert_eq!(
            decode(&c),
            Err(ModelFileError::NewerVersion {
                found: 2,
                supported: 1
            })
        );
        let mut c = b.clone();
        c.push(0);
        assert_eq!(decode(&c), Err(ModelFileError::TrailingBytes(1)));
        let mut c = b.clone();
        c[12..20].copy_from_slice(&u64::MAX.to_le_bytes());
        assert_eq!(decode(&c), Err(ModelFileError::TooLarge(u64::MAX)));
    }

    #[test]
    fn a_crafted_huge_length_is_refused_without_allocating_it() {
        // a valid checksum over a payload whose first vector claims 2^40
        // parameters: bincode must refuse before allocating
        let b = to_bytes(&model(1)).unwrap();
        let mut body = b[HEADER..b.len() - CHECKSUM].to_vec();
        // n_in, n_hidden, n_out (varints), output kind, then the params length
        body[4] = 253; // varint marker for a u64 length
        body.splice(5..5, [0u8; 8]);
        body[5..13].copy_from_slice(&(1u64 << 40).to_le_bytes());
        let mut c = MAGIC.to_vec();
        c.extend_from_slice(&VERSION.to_le_bytes());
        c.extend_from_slice(&(body.len() as u64).to_le_bytes());
        c.extend_from_slice(&body);
        c.extend_from_slice(&Sha256::digest(&c));
        assert!(
            matches!(decode(&c), Err(ModelFileError::Decode(_))),
            "{:?}",
            decode(&c)
        );
    }

    #[test]
    fn resealed_garbage_is_still_rejected() {
        // a payload altered with a valid checksum (a buggy or hostile
        // writer) must fail validation or decoding, never allocate wildly
        let b = to_bytes(&model(2)).unwrap();
        for i in HEADER..b.len() - CHECKSUM {
            let mut c = b.clone();
            c[i] = 0xff;
            reseal(&mut c);
            if let Ok(m) = decode(&c) {
                // a change inside a float or a name can still decode: then
                // it must be a valid model, different from the original
                assert_ne!(m, model(2), "byte {i}");
            }
        }
        // shapes that do not match the data length
        let mut m = model(2);
        let p = m.net.params().to_vec();
        m.net = Mlp::from_params(
            Shape {
                n_in: 6,
                n_hidden: 2,
                n_out: 3,
            },
            OutputKind::Linear,
            p,
        )
        .unwrap();
        let mut body = PayloadV1 {
            n_in: 6,
            n_hidden: 3,
            n_out: 3,
            output: OutputKind::Linear,
            params: m.net.params().to_vec(),
            input_names: FIELDS.iter().map(|s| s.to_string()).collect(),
            input_min: vec![0.0; 6],
            input_max: vec![1.0; 6],
            states: m.states.clone(),
            task_name: "toy".into(),
            task_fingerprint: "ab".repeat(32),
            preset: "paper".into(),
        };
        let enc = |p: &PayloadV1| {
            let body = bincode::serde::encode_to_vec(p, config()).unwrap();
            let mut out = MAGIC.to_vec();
            out.extend_from_slice(&VERSION.to_le_bytes());
            out.extend_from_slice(&(body.len() as u64).to_le_bytes());
            out.extend_from_slice(&body);
            out.extend_from_slice(&Sha256::digest(&out));
            out
        };
        assert!(matches!(
            decode(&enc(&body)),
            Err(ModelFileError::Invalid(_))
        ));
        body.n_hidden = 2;
        assert!(decode(&enc(&body)).is_ok());
        body.params[0] = f64::NAN;
        assert!(matches!(
            decode(&enc(&body)),
            Err(ModelFileError::Invalid(_))
        ));
        body.params[0] = 0.0;
        body.input_min[2] = 2.0;
        assert!(matches!(
            decode(&enc(&body)),
            Err(ModelFileError::Invalid(_))
        ));
    }
}
