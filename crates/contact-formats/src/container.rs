//! The binary container of the workspace's files: the one place that
//! encodes binary data (bincode 2 over serde), so the format can change
//! here alone. Sample files ([`crate::sample_binary`]) and model files
//! (`contact_nn::model_file`) are two [`Format`]s of this container.
//!
//! # Layout
//!
//! ```text
//! offset  size  content
//! 0       8     magic number, naming the kind of file
//! 8       4     format version, u32 little-endian
//! 12      8     payload length L, u64 little-endian
//! 20      L     payload: the value in bincode 2's standard encoding
//! 20+L    32    with Integrity::Sha256 only: SHA-256 of bytes 0 .. 20+L
//! ```
//!
//! Reading checks, in order: the magic number (a foreign file; a file
//! shorter than the header that starts like the magic is truncated), the
//! header's length, the version (exactly the format's; older and newer
//! ones are named), the declared length against the format's limit, the
//! bytes present against the declared length (truncated, trailing bytes),
//! the checksum (corruption), and finally the bincode decoding under a
//! byte limit that follows the payload's own size ([`decode_payload`]), so
//! a corrupt length never makes the decoder allocate more than a small
//! multiple of the file. Every failure is a [`CodecError`], never a panic.
//!
//! Bytes in and bytes out, no file I/O; it knows no sample, task or net.

use serde::Serialize;
use serde::de::DeserializeOwned;
use sha2::{Digest, Sha256};

/// Bytes before the payload: magic, version, payload length.
pub const HEADER_LEN: usize = 8 + 4 + 8;
/// Bytes of the SHA-256 trailer of a [`Integrity::Sha256`] format.
pub const CHECKSUM_LEN: usize = 32;

/// What follows the payload.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrity {
    /// Nothing: the payload ends the file.
    None,
    /// The SHA-256 of everything before it (header and payload).
    Sha256,
}

impl Integrity {
    /// Bytes it adds after the payload.
    pub fn trailer_len(self) -> usize {
        match self {
            Integrity::None => 0,
            Integrity::Sha256 => CHECKSUM_LEN,
        }
    }
}

/// One kind of file in the container: its magic number, the one version
/// this program writes and reads, its payload limit and its trailer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Format {
    /// What the file is called in messages, e.g. `"sample file"`.
    pub kind: &'static str,
    /// First eight bytes of every file of this kind.
    pub magic: [u8; 8],
    /// The format version written, and the only one read.
    pub version: u32,
    /// Largest payload accepted, bytes.
    pub max_payload: usize,
    /// What follows the payload.
    pub integrity: Integrity,
}

/// A binary file that cannot be written or read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CodecError {
    /// Fewer bytes than the header, the declared payload or the checksum need.
    #[error("the {kind} is truncated: {needed} bytes are needed, {found} are there")]
    Truncated {
        /// The kind of file.
        kind: &'static str,
        /// Bytes needed.
        needed: u64,
        /// Bytes present.
        found: u64,
    },
    /// The magic number is not the expected one.
    #[error(
        "not a {kind}: it starts with {:?} where {:?} is expected",
        String::from_utf8_lossy(found),
        String::from_utf8_lossy(expected)
    )]
    Foreign {
        /// The kind of file expected.
        kind: &'static str,
        /// Magic number expected.
        expected: [u8; 8],
        /// First eight bytes found (zero-padded when the file is shorter).
        found: [u8; 8],
    },
    /// Written by a newer program.
    #[error(
        "{kind} format version {found} is newer than this program reads (version {supported}); use a newer program"
    )]
    Newer {
        /// The kind of file.
        kind: &'static str,
        /// Version in the file.
        found: u32,
        /// Version this program reads.
        supported: u32,
    },
    /// An older version that is no longer read (or version 0, which never
    /// existed).
    #[error(
        "{kind} format version {found} is older than this program reads (version {supported}); write the file again"
    )]
    Older {
        /// The kind of file.
        kind: &'static str,
        /// Version in the file.
        found: u32,
        /// Version this program reads.
        supported: u32,
    },
    /// The payload is larger than the format's limit.
    #[error("the {kind}'s payload of {declared} bytes is larger than the limit of {limit} bytes")]
    TooLarge {
        /// The kind of file.
        kind: &'static str,
        /// Declared (or, when writing, actual) payload length.
        declared: u64,
        /// The limit.
        limit: u64,
    },
    /// Bytes after the end the header declares.
    #[error("{extra} bytes follow the end of the {kind}; the file is damaged")]
    Trailing {
        /// The kind of file.
        kind: &'static str,
        /// Extra bytes.
        extra: u64,
    },
    /// The checksum does not match the content.
    #[error("the {kind} is corrupted (checksum mismatch)")]
    Checksum {
        /// The kind of file.
        kind: &'static str,
    },
    /// The payload does not decode.
    #[error("the {kind}'s payload is damaged: {message}")]
    Corrupt {
        /// The kind of file.
        kind: &'static str,
        /// The decoder's message.
        message: String,
    },
    /// The value could not be encoded.
    #[error("could not encode the {kind}: {message}")]
    Encode {
        /// The kind of file.
        kind: &'static str,
        /// The encoder's message.
        message: String,
    },
}

impl Format {
    /// The file of `value`: header, payload in bincode, trailer. A payload
    /// over [`Format::max_payload`] is refused (it could not be read back).
    pub fn encode<T: Serialize + ?Sized>(&self, value: &T) -> Result<Vec<u8>, CodecError> {
        let payload =
            bincode::serde::encode_to_vec(value, bincode::config::standard()).map_err(|e| {
                CodecError::Encode {
                    kind: self.kind,
                    message: e.to_string(),
                }
            })?;
        if payload.len() > self.max_payload {
            return Err(CodecError::TooLarge {
                kind: self.kind,
                declared: payload.len() as u64,
                limit: self.max_payload as u64,
            });
        }
        let mut out = Vec::with_capacity(HEADER_LEN + payload.len() + self.integrity.trailer_len());
        out.extend_from_slice(&self.magic);
        out.extend_from_slice(&self.version.to_le_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&payload);
        if self.integrity == Integrity::Sha256 {
            let digest = Sha256::digest(&out);
            out.extend_from_slice(&digest);
        }
        Ok(out)
    }

    /// Check everything but the payload's content (see the crate docs for
    /// the order) and return the payload: exactly the declared bytes.
    pub fn payload<'a>(&self, bytes: &'a [u8]) -> Result<&'a [u8], CodecError> {
        let kind = self.kind;
        let found_len = bytes.len() as u64;
        let mut found = [0u8; 8];
        let head = bytes.len().min(8);
        found[..head].copy_from_slice(&bytes[..head]);
        if found[..head] != self.magic[..head] {
            return Err(CodecError::Foreign {
                kind,
                expected: self.magic,
                found,
            });
        }
        let Some((header, rest)) = bytes.split_first_chunk::<HEADER_LEN>() else {
            return Err(CodecError::Truncated {
                kind,
                needed: HEADER_LEN as u64,
                found: found_len,
            });
        };
        let (version, declared) = split_header(header);
        if version > self.version {
            return Err(CodecError::Newer {
                kind,
                found: version,
                supported: self.version,
            });
        }
        if version < self.version {
            return Err(CodecError::Older {
                kind,
                found: version,
                supported: self.version,
            });
        }
        if declared > self.max_payload as u64 {
            return Err(CodecError::TooLarge {
                kind,
                declared,
                limit: self.max_payload as u64,
            });
        }
        // declared fits in usize: it is at most max_payload
        let trailer = self.integrity.trailer_len() as u64;
        let needed = HEADER_LEN as u64 + declared + trailer;
        if found_len < needed {
            return Err(CodecError::Truncated {
                kind,
                needed,
                found: found_len,
            });
        }
        if found_len > needed {
            return Err(CodecError::Trailing {
                kind,
                extra: found_len - needed,
            });
        }
        let (payload, sum) = rest.split_at(declared as usize);
        if self.integrity == Integrity::Sha256 {
            let content = &bytes[..HEADER_LEN + payload.len()];
            if Sha256::digest(content).as_slice() != sum {
                return Err(CodecError::Checksum { kind });
            }
        }
        Ok(payload)
    }

    /// Read a file written by [`Format::encode`] of this format.
    pub fn decode<T: DeserializeOwned>(&self, bytes: &[u8]) -> Result<T, CodecError> {
        let payload = self.payload(bytes)?;
        decode_payload(self.kind, payload, self.max_payload)
    }
}

/// Version and declared payload length of a header.
fn split_header(header: &[u8; HEADER_LEN]) -> (u32, u64) {
    let mut v = [0u8; 4];
    v.copy_from_slice(&header[8..12]);
    let mut n = [0u8; 8];
    n.copy_from_slice(&header[12..20]);
    (u32::from_le_bytes(v), u64::from_le_bytes(n))
}

/// Decode a payload with bincode, every length it reads capped before it
/// allocates: by the smallest power-of-two bucket (2^12, 2^16, 2^20, 2^24,
/// 2^28, 2^30, 2^32, 2^34, 2^36 bytes) that holds 4 times the payload's
/// size, or `limit` if that is smaller (rounded up to a bucket). A valid
/// payload never claims much more than it holds, while a corrupt length
/// must not make the decoder allocate gigabytes. The whole payload must be
/// used.
pub fn decode_payload<T: DeserializeOwned>(
    kind: &'static str,
    payload: &[u8],
    limit: usize,
) -> Result<T, CodecError> {
    let cap = payload.len().saturating_mul(4).min(limit);
    macro_rules! bucket {
        ($($b:expr),*) => {{
            $(
                if cap <= $b {
                    return decode_at::<T, { $b }>(kind, payload);
                }
            )*
        }};
    }
    bucket!(1 << 12, 1 << 16, 1 << 20, 1 << 24, 1 << 28, 1 << 30);
    #[cfg(target_pointer_width = "64")]
    {
        bucket!(1 << 32, 1 << 34);
        decode_at::<T, { 1 << 36 }>(kind, payload)
    }
    #[cfg(not(target_pointer_width = "64"))]
    decode_at::<T, { usize::MAX }>(kind, payload)
}

fn decode_at<T: DeserializeOwned, const BUCKET: usize>(
    kind: &'static str,
    payload: &[u8],
) -> Result<T, CodecError> {
    let config = bincode::config::standard().with_limit::<BUCKET>();
    let (value, used) =
        bincode::serde::decode_from_slice(payload, config).map_err(|e| CodecError::Corrupt {
            kind,
            message: e.to_string(),
        })?;
    if used != payload.len() {
        return Err(CodecError::Corrupt {
            kind,
            message: format!("the value ends after {used} of {} bytes", payload.len()),
        });
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    const PLAIN: Format = Format {
        kind: "test file",
        magic: *b"TESTFILE",
        version: 3,
        max_payload: 1024,
        integrity: Integrity::None,
    };
    const SEALED: Format = Format {
        integrity: Integrity::Sha256,
        ..PLAIN
    };

    #[test]
    fn the_layout_is_magic_version_length_payload_and_checksum() {
        // (1u8, "ab") in bincode's standard encoding: 01, varint 2, 'a' 'b'
        let payload = [0x01, 0x02, b'a', b'b'];
        let mut expected = b"TESTFILE".to_vec();
        expected.extend_from_slice(&[3, 0, 0, 0]);
        expected.extend_from_slice(&[4, 0, 0, 0, 0, 0, 0, 0]);
        expected.extend_from_slice(&payload);
        assert_eq!(PLAIN.encode(&(1u8, "ab")).unwrap(), expected);
        let sealed = SEALED.encode(&(1u8, "ab")).unwrap();
        assert_eq!(sealed[..expected.len()], expected[..]);
        assert_eq!(sealed[expected.len()..], Sha256::digest(&expected)[..]);
        for f in [PLAIN, SEALED] {
            let b = f.encode(&(1u8, "ab")).unwrap();
            assert_eq!(f.decode::<(u8, String)>(&b).unwrap(), (1, "ab".into()));
        }
    }

    #[test]
    fn every_truncation_is_a_typed_error_naming_the_lengths() {
        for f in [PLAIN, SEALED] {
            let b = f.encode(&vec![7u32; 20]).unwrap();
            for len in 0..b.len() {
                match f.decode::<Vec<u32>>(&b[..len]) {
                    Err(CodecError::Truncated { found, needed, .. }) => {
                        assert_eq!(found, len as u64);
                        assert!(needed > found);
                    }
                    other => panic!("{:?} cut at {len}: {other:?}", f.integrity),
                }
            }
        }
    }

    #[test]
    fn foreign_older_newer_trailing_and_too_large_are_named() {
        let b = SEALED.encode(&5u64).unwrap();
        let e = SEALED.decode::<u64>(b"PK\x03\x04 a zip").unwrap_err();
        assert!(matches!(e, CodecError::Foreign { found, .. } if &found[..4] == b"PK\x03\x04"));
        assert!(e.to_string().starts_with("not a test file"), "{e}");
        let with_version = |v: u32| {
            let mut c = b.clone();
            c[8..12].copy_from_slice(&v.to_le_bytes());
            c
        };
        let e = SEALED.decode::<u64>(&with_version(4)).unwrap_err();
        assert_eq!(
            e,
            CodecError::Newer {
                kind: "test file",
                found: 4,
                supported: 3
            }
        );
        for old in [0, 2] {
            let e = SEALED.decode::<u64>(&with_version(old)).unwrap_err();
            assert_eq!(
                e,
                CodecError::Older {
                    kind: "test file",
                    found: old,
                    supported: 3
                }
            );
            assert!(e.to_string().contains(&format!("version {old}")), "{e}");
        }
        let mut c = b.clone();
        c.push(0);
        assert!(matches!(
            SEALED.decode::<u64>(&c),
            Err(CodecError::Trailing { extra: 1, .. })
        ));
        let mut c = b[..HEADER_LEN].to_vec();
        c[12..20].copy_from_slice(&u64::MAX.to_le_bytes());
        assert!(matches!(
            SEALED.decode::<u64>(&c),
            Err(CodecError::TooLarge {
                declared: u64::MAX,
                limit: 1024,
                ..
            })
        ));
        // a payload over the limit is refused when writing too
        assert!(matches!(
            PLAIN.encode(&vec![0u8; 2000]),
            Err(CodecError::TooLarge { declared: 2003, .. }) // varint 2000 is 3 bytes
        ));
    }

    #[test]
    fn every_single_bit_flip_of_a_sealed_file_is_caught() {
        let b = SEALED.encode(&(1.5f64, "name", vec![1u16, 2, 3])).unwrap();
        for i in 0..b.len() {
            for bit in 0..8 {
                let mut c = b.clone();
                c[i] ^= 1 << bit;
                let r = SEALED.decode::<(f64, String, Vec<u16>)>(&c);
                assert!(r.is_err(), "flip at byte {i} bit {bit}: {r:?}");
            }
        }
    }

    #[test]
    fn a_huge_declared_sequence_length_does_not_allocate() {
        // payload: a Vec<u64> or String claiming 2^60 elements, then nothing
        let mut payload = vec![0xFF];
        payload.extend_from_slice(&(1u64 << 60).to_le_bytes());
        let mut bytes = PLAIN.magic.to_vec();
        bytes.extend_from_slice(&PLAIN.version.to_le_bytes());
        bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        bytes.extend_from_slice(&payload);
        let e = PLAIN.decode::<Vec<u64>>(&bytes).unwrap_err();
        assert!(matches!(e, CodecError::Corrupt { .. }), "{e}");
        let e = PLAIN.decode::<String>(&bytes).unwrap_err();
        assert!(matches!(e, CodecError::Corrupt { .. }), "{e}");
    }

    #[test]
    fn unused_payload_bytes_are_corruption() {
        // a u8 payload followed by one more byte the value does not use
        let mut bytes = PLAIN.magic.to_vec();
        bytes.extend_from_slice(&PLAIN.version.to_le_bytes());
        bytes.extend_from_slice(&2u64.to_le_bytes());
        bytes.extend_from_slice(&[7, 7]);
        assert!(matches!(
            PLAIN.decode::<u8>(&bytes),
            Err(CodecError::Corrupt { .. })
        ));
        assert_eq!(PLAIN.decode::<(u8, u8)>(&bytes).unwrap(), (7, 7));
    }
}
