//! The model file: self-describing, checked, and the [`MODEL`] format of
//! the workspace's binary container ([`contact_formats::container`], the one place that
//! encodes bincode, so the format can change there alone).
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
//! Reading checks, in order: the container (magic, version, length,
//! checksum, then the bincode decoding under a size limit, every length
//! capped before anything is allocated; see [`contact_formats::container`]), the shapes
//! against the data lengths and the finiteness of every number, and
//! finally the task fingerprint and the task's sensed columns (the input
//! names, e.g. `x,y,phi,fx,fy,tau` for a planar task). Any failure is a [`ModelFileError`],
//! never a panic and never a model that answers differently from the one
//! written.

use crate::estimator::{MAX_INPUTS, NetModel, StateLabel};
use crate::mlp::{Mlp, OutputKind, Shape};
use crate::scaling::Scaling;
use contact_core::{Record, TaskSchema};
pub use contact_formats::container::CodecError;
use contact_formats::container::{Format, Integrity};
use serde::{Deserialize, Serialize};

/// First bytes of every model file.
pub const MAGIC: [u8; 8] = [0x89, b'C', b'N', b'E', b'T', 0x0D, 0x0A, 0x1A];
/// The format version this code writes and reads.
pub const VERSION: u32 = 1;
/// Largest payload accepted, bytes (a 6-1000-32 net is about 300 kB).
pub const MAX_PAYLOAD: usize = 16 << 20;
/// Largest hidden layer accepted in a file: the crate's one bound.
pub use crate::mlp::MAX_HIDDEN;

/// The model file format: [`MAGIC`], [`VERSION`], at most [`MAX_PAYLOAD`]
/// bytes of payload, a SHA-256 trailer.
pub const MODEL: Format = Format {
    kind: "model file",
    magic: MAGIC,
    version: VERSION,
    max_payload: MAX_PAYLOAD,
    integrity: Integrity::Sha256,
};

/// Why a model file could not be read or written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ModelFileError {
    /// The container is foreign, truncated, of another version, too large,
    /// corrupted (checksum) or does not decode.
    #[error(transparent)]
    Container(#[from] CodecError),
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

/// Encode a model as the bytes of a model file.
pub fn to_bytes(model: &NetModel) -> Result<Vec<u8>, ModelFileError> {
    let s = model.net.shape();
    let to_u32 = |v: usize| {
        u32::try_from(v).map_err(|_| CodecError::Encode {
            kind: MODEL.kind,
            message: format!("layer size {v} too large"),
        })
    };
    let payload = PayloadV1 {
        n_in: to_u32(s.n_in)?,
        n_hidden: to_u32(s.n_hidden)?,
        n_out: to_u32(s.n_out)?,
        output: model.net.output(),
        params: model.net.params().to_vec(),
        input_names: model.inputs.clone(),
        input_min: model.scaling.min().to_vec(),
        input_max: model.scaling.max().to_vec(),
        states: model.states.clone(),
        task_name: model.task_name.clone(),
        task_fingerprint: model.task_fingerprint.clone(),
        preset: model.preset.clone(),
    };
    Ok(MODEL.encode(&payload)?)
}

/// Decode a model file without checking which task it is for (to inspect
/// it); [`from_bytes`] is what estimation uses.
pub fn decode(bytes: &[u8]) -> Result<NetModel, ModelFileError> {
    let payload: PayloadV1 = MODEL.decode(bytes)?;
    validate(payload)
}

/// Decode a model file and check that it was trained for `task`: its
/// fingerprint, then its inputs against the columns of the task's sensed
/// sample.
pub fn from_bytes<T: TaskSchema + ?Sized>(
    bytes: &[u8],
    task: &T,
) -> Result<NetModel, ModelFileError> {
    let model = decode(bytes)?;
    if model.task_fingerprint != task.fingerprint() {
        return Err(ModelFileError::WrongTask {
            model_task: model.task_name,
            model_fingerprint: model.task_fingerprint,
            task: task.name().to_string(),
            task_fingerprint: task.fingerprint().to_string(),
        });
    }
    let columns = <T::Sample as Record>::COLUMNS;
    if model
        .inputs
        .iter()
        .map(String::as_str)
        .ne(columns.iter().copied())
    {
        return Err(ModelFileError::Invalid(format!(
            "inputs {:?}; the task's sensed sample has the columns {columns:?}",
            model.inputs
        )));
    }
    Ok(model)
}

fn validate(p: PayloadV1) -> Result<NetModel, ModelFileError> {
    let bad = |m: String| Err(ModelFileError::Invalid(m));
    let (n_in, n_hidden, n_out) = (p.n_in as usize, p.n_hidden as usize, p.n_out as usize);
    if n_in == 0 || n_in > MAX_INPUTS {
        return bad(format!("{n_in} inputs; 1 to {MAX_INPUTS} are allowed"));
    }
    if n_hidden == 0 || n_hidden > MAX_HIDDEN {
        return bad(format!(
            "{n_hidden} hidden neurons; 1 to {MAX_HIDDEN} are allowed"
        ));
    }
    if n_out == 0 || n_out > crate::confusion::MAX_STATES {
        return bad(format!(
            "{n_out} outputs; 1 to {} are allowed",
            crate::confusion::MAX_STATES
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
    if p.input_names.len() != n_in || p.input_names.iter().any(|n| n.is_empty()) {
        return bad(format!("input names {:?} for {n_in} inputs", p.input_names));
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
        inputs: p.input_names,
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
    use contact_formats::container::{CHECKSUM_LEN as CHECKSUM, HEADER_LEN as HEADER};
    use contact_model::Task;
    use contact_model::sample::FIELDS;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use sha2::{Digest, Sha256};

    /// A model file laid out by hand as version 1 describes it.
    fn by_hand(p: &PayloadV1) -> Vec<u8> {
        let body = bincode::serde::encode_to_vec(p, bincode::config::standard()).unwrap();
        let mut out = MAGIC.to_vec();
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(&(body.len() as u64).to_le_bytes());
        out.extend_from_slice(&body);
        out.extend_from_slice(&Sha256::digest(&out));
        out
    }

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
            inputs: FIELDS.iter().map(|f| f.to_string()).collect(),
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
    fn the_bytes_are_the_version_1_layout() {
        // what a version-1 writer laid out by hand gives, byte for byte
        let m = model(3);
        let s = m.net.shape();
        let p = PayloadV1 {
            n_in: s.n_in as u32,
            n_hidden: s.n_hidden as u32,
            n_out: s.n_out as u32,
            output: m.net.output(),
            params: m.net.params().to_vec(),
            input_names: FIELDS.iter().map(|f| f.to_string()).collect(),
            input_min: m.scaling.min().to_vec(),
            input_max: m.scaling.max().to_vec(),
            states: m.states.clone(),
            task_name: m.task_name.clone(),
            task_fingerprint: m.task_fingerprint.clone(),
            preset: m.preset.clone(),
        };
        assert_eq!(to_bytes(&m).unwrap(), by_hand(&p));
    }

    #[test]
    fn every_truncation_is_a_typed_error() {
        let b = to_bytes(&model(1)).unwrap();
        for len in 0..b.len() {
            match decode(&b[..len]) {
                Err(ModelFileError::Container(CodecError::Truncated { found, .. })) => {
                    assert_eq!(found, len as u64)
                }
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

    /// A file records the columns it was trained on: the toy task's net
    /// (two inputs, `gap,force`) reads back for the toy task, and a net
    /// with the planar columns is refused for it even under the toy's
    /// fingerprint.
    #[test]
    fn the_inputs_must_be_the_task_samples_columns() {
        use contact_core::TaskSchema;
        use contact_core::toy::Chain;
        let shape = Shape {
            n_in: 2,
            n_hidden: 3,
            n_out: 3,
        };
        let net = init_net(
            shape,
            OutputKind::Softmax,
            &[true; 2],
            &InitConfig::default(),
            &mut ChaCha8Rng::seed_from_u64(2),
        )
        .unwrap();
        let toy = NetModel {
            net,
            inputs: vec!["gap".into(), "force".into()],
            scaling: Scaling::from_ranges(vec![-1.0, 0.0], vec![1.0, 20.0]).unwrap(),
            states: (0..3)
                .map(|k| StateLabel {
                    number: 10 * (k + 1),
                    name: Chain
                        .state_name(contact_core::StateIndex(k as usize))
                        .into(),
                })
                .collect(),
            task_name: Chain.name().into(),
            task_fingerprint: Chain.fingerprint().into(),
            preset: "modern".into(),
        };
        let b = to_bytes(&toy).unwrap();
        assert_eq!(from_bytes(&b, &Chain).unwrap(), toy);
        let mut planar = model(2);
        planar.task_fingerprint = Chain.fingerprint().into();
        match from_bytes(&to_bytes(&planar).unwrap(), &Chain) {
            Err(ModelFileError::Invalid(m)) => assert!(m.contains("gap"), "{m}"),
            r => panic!("expected the inputs refused, got {r:?}"),
        }
    }

    #[test]
    fn foreign_newer_and_trailing_files_are_named() {
        let b = to_bytes(&model(2)).unwrap();
        let foreign = |r: Result<NetModel, ModelFileError>| {
            matches!(
                r,
                Err(ModelFileError::Container(CodecError::Foreign {
                    kind: "model file",
                    ..
                }))
            )
        };
        let mut c = b.clone();
        c[0] = b'{';
        assert!(foreign(decode(&c)));
        assert!(foreign(decode(b"state,x,y,phi,fx,fy,tau\n1,0,0,0,0,0,0\n")));
        let mut c = b.clone();
        c[8..12].copy_from_slice(&2u32.to_le_bytes());
        let e = decode(&c).unwrap_err();
        assert_eq!(
            e,
            ModelFileError::Container(CodecError::Newer {
                kind: "model file",
                found: 2,
                supported: 1
            })
        );
        assert!(e.to_string().contains("model file format version 2"), "{e}");
        let mut c = b.clone();
        c[8..12].copy_from_slice(&0u32.to_le_bytes());
        assert_eq!(
            decode(&c),
            Err(ModelFileError::Container(CodecError::Older {
                kind: "model file",
                found: 0,
                supported: 1
            }))
        );
        let mut c = b.clone();
        c.push(0);
        assert_eq!(
            decode(&c),
            Err(ModelFileError::Container(CodecError::Trailing {
                kind: "model file",
                extra: 1
            }))
        );
        let mut c = b.clone();
        c[12..20].copy_from_slice(&u64::MAX.to_le_bytes());
        assert_eq!(
            decode(&c),
            Err(ModelFileError::Container(CodecError::TooLarge {
                kind: "model file",
                declared: u64::MAX,
                limit: MAX_PAYLOAD as u64
            }))
        );
        let mut c = b.clone();
        let last = c.len() - 1;
        c[last] ^= 1;
        assert_eq!(
            decode(&c),
            Err(ModelFileError::Container(CodecError::Checksum {
                kind: "model file"
            }))
        );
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
            matches!(
                decode(&c),
                Err(ModelFileError::Container(CodecError::Corrupt { .. }))
            ),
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
        let enc = by_hand;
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
