//! The CSV layer of the sample reader: the input split into records and
//! fields, each field trimmed of ASCII whitespace.
//!
//! The rules are exactly those of the `csv` crate's reader with flexible
//! records and `Trim::All` (what the reader used before): `,` separates
//! fields; `\n`, `\r` and `\r\n` each end a record; empty records (blank
//! lines) are skipped; a UTF-8 byte order mark at the start of the input
//! is dropped; a field may be quoted with `"` (a doubled `""`
//! inside is one quote, and a quoted field may hold separators and line
//! ends); bytes are bytes (no UTF-8 check at this level). A record without
//! a quote, which is every record that `contact` writes, is split in place
//! in the read buffer; a record with one is handed to `csv-core`, the
//! `csv` crate's own parser, so quoting follows its rules to the byte. The
//! tests compare both against the `csv` crate on random inputs.

use std::io::{self, Read};

/// Bytes asked of the input at a time (the buffer grows for longer
/// records).
const CHUNK: usize = 64 * 1024;

/// Records of a CSV input, one at a time; the fields of the current one
/// are [`Records::field`].
pub(crate) struct Records<R> {
    input: R,
    /// Input bytes; `buf[start..end]` is read and not yet consumed.
    buf: Vec<u8>,
    start: usize,
    end: usize,
    eof: bool,
    /// Nothing read yet (a byte order mark may come).
    at_start: bool,
    /// The parser of records with quotes, fed from the start of each such
    /// record, in the state its previous record left it in (as the `csv`
    /// crate feeds it every record).
    core: csv_core::Reader,
    /// The current record's first `keep` fields (trimmed) as ranges of
    /// `buf`, or of `unquoted` when `quoted`.
    bounds: Vec<(usize, usize)>,
    /// Fields of the current record.
    count: usize,
    /// Fields whose bounds are kept (the others are only counted).
    keep: usize,
    quoted: bool,
    /// The fields of a quoted record, unquoted, one after the other.
    unquoted: Vec<u8>,
    /// Ends of the fields in `unquoted`.
    ends: Vec<usize>,
}

/// The high bit of every byte of `w` (little-endian) that is a comma, and
/// no other bit: exact, no carry crosses a byte.
fn commas(w: u64) -> u64 {
    const LOW7: u64 = 0x7f7f_7f7f_7f7f_7f7f;
    let x = w ^ 0x2c2c_2c2c_2c2c_2c2c; // a comma becomes 0
    // the high bit of each byte of `y` is set where that byte of `x` is not 0
    let y = ((x & LOW7) + LOW7) | x;
    !y & !LOW7
}

/// Commas in `bytes` (memchr counts with vector compares).
fn count_commas(bytes: &[u8]) -> usize {
    memchr::memchr_iter(b',', bytes).count()
}

fn trim(buf: &[u8], mut s: usize, mut e: usize) -> (usize, usize) {
    while s < e && buf[s].is_ascii_whitespace() {
        s += 1;
    }
    while e > s && buf[e - 1].is_ascii_whitespace() {
        e -= 1;
    }
    (s, e)
}

impl<R: Read> Records<R> {
    pub(crate) fn new(input: R) -> Self {
        let mut core = csv_core::Reader::new();
        // csv-core drops a byte order mark on its first read, but this
        // reader drops the one at the start of the input itself, and a
        // quoted record later on keeps its bytes: a blank line marks the
        // parser as having read (and leaves it at the start of a record)
        let _ = core.read_record(b"\n", &mut [], &mut []);
        Records {
            input,
            buf: vec![0; CHUNK],
            start: 0,
            end: 0,
            eof: false,
            at_start: true,
            core,
            bounds: Vec::with_capacity(32),
            count: 0,
            keep: usize::MAX,
            quoted: false,
            unquoted: vec![0; 256],
            ends: vec![0; 32],
        }
    }

    /// Number of fields of the current record.
    pub(crate) fn len(&self) -> usize {
        self.count
    }

    /// From the next record on, give only the first `keep` fields (at
    /// least 1); the others are counted, not split (a trajectory file's
    /// truth columns, which no reader needs).
    pub(crate) fn keep_fields(&mut self, keep: usize) {
        self.keep = keep.max(1);
    }

    /// Field `i` of the current record, trimmed.
    ///
    /// # Panics
    /// If `i` is not below [`Records::len`] and below the number of fields
    /// kept.
    pub(crate) fn field(&self, i: usize) -> &[u8] {
        let (s, e) = self.bounds[i];
        if self.quoted {
            &self.unquoted[s..e]
        } else {
            &self.buf[s..e]
        }
    }

    /// Read more input behind the unconsumed bytes (moved to the front;
    /// the buffer doubles when they fill it). Sets `eof` at the end.
    fn fill(&mut self) -> io::Result<()> {
        if self.start > 0 {
            self.buf.copy_within(self.start..self.end, 0);
            self.end -= self.start;
            self.start = 0;
        }
        if self.end == self.buf.len() {
            let len = self.buf.len();
            self.buf.resize(2 * len, 0);
        }
        loop {
            match self.input.read(&mut self.buf[self.end..]) {
                Ok(0) => {
                    self.eof = true;
                    return Ok(());
                }
                Ok(n) => {
                    self.end += n;
                    return Ok(());
                }
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) => return Err(e),
            }
        }
    }

    /// Move to the next record; `false` at the end of the input.
    pub(crate) fn next_record(&mut self) -> io::Result<bool> {
        if self.at_start {
            self.at_start = false;
            while self.end - self.start < 3 && !self.eof {
                self.fill()?;
            }
            if self.buf[self.start..self.end].starts_with(b"\xef\xbb\xbf") {
                self.start += 3;
            }
        }
        // bytes from `start` on already known to hold no line end or quote
        let mut scanned = 0;
        loop {
            let rest = &self.buf[self.start + scanned..self.end];
            match memchr::memchr3(b'\n', b'\r', b'"', rest) {
                Some(i) => {
                    let at = self.start + scanned + i;
                    if self.buf[at] == b'"' {
                        return self.quoted_record();
                    }
                    if at == self.start {
                        // a blank line, or the `\n` of a `\r\n`
                        self.start += 1;
                        scanned = 0;
                        continue;
                    }
                    self.split(self.start, at);
                    self.start = at + 1;
                    return Ok(true);
                }
                None if self.eof => {
                    if self.start == self.end {
                        return Ok(false);
                    }
                    self.split(self.start, self.end);
                    self.start = self.end;
                    return Ok(true);
                }
                None => {
                    scanned = self.end - self.start;
                    self.fill()?;
                }
            }
        }
    }

    /// The record `buf[s..e]` (no line end, no quote) split at commas:
    /// the bounds of the first `keep` fields, the count of all.
    fn split(&mut self, s: usize, e: usize) {
        self.quoted = false;
        self.bounds.clear();
        let keep = self.keep;
        let line = &self.buf[s..e];
        let mut from = 0;
        // eight bytes at a time: a bit per comma (fields are short, so a
        // search call per comma would cost more than the scan)
        let mut base = 0;
        while let Some(w) = line.get(base..base + 8) {
            let mut m = commas(u64::from_le_bytes([
                w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7],
            ]));
            while m != 0 {
                let c = base + (m.trailing_zeros() / 8) as usize;
                self.bounds.push(trim(&self.buf, s + from, s + c));
                from = c + 1;
                m &= m - 1;
                if self.bounds.len() == keep {
                    let rest = m.count_ones() as usize + count_commas(&line[base + 8..]);
                    self.count = keep + rest + 1;
                    return;
                }
            }
            base += 8;
        }
        for c in base..line.len() {
            if line[c] == b',' {
                self.bounds.push(trim(&self.buf, s + from, s + c));
                from = c + 1;
                if self.bounds.len() == keep {
                    self.count = keep + count_commas(&line[c + 1..]) + 1;
                    return;
                }
            }
        }
        self.bounds.push(trim(&self.buf, s + from, e));
        self.count = self.bounds.len();
    }

    /// The record from `start` on, which holds a quote: parsed by
    /// `csv-core`, reading more input as it needs.
    fn quoted_record(&mut self) -> io::Result<bool> {
        use csv_core::ReadRecordResult as Res;
        let (mut out, mut nends) = (0, 0);
        loop {
            let input = &self.buf[self.start..self.end];
            let (res, nin, nout, nend) =
                self.core
                    .read_record(input, &mut self.unquoted[out..], &mut self.ends[nends..]);
            self.start += nin;
            out += nout;
            nends += nend;
            match res {
                Res::InputEmpty => self.fill()?,
                Res::OutputFull => {
                    let len = self.unquoted.len();
                    self.unquoted.resize(2 * len, 0);
                }
                Res::OutputEndsFull => {
                    let len = self.ends.len();
                    self.ends.resize(2 * len, 0);
                }
                Res::Record => {
                    self.quoted = true;
                    self.bounds.clear();
                    let mut from = 0;
                    for &e in &self.ends[..nends] {
                        self.bounds.push(trim(&self.unquoted, from, e));
                        from = e;
                    }
                    self.count = self.bounds.len();
                    return Ok(true);
                }
                Res::End => return Ok(false),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Every record of `bytes` as the `csv` crate reads it (flexible,
    /// trimmed, no header).
    fn by_csv(bytes: &[u8]) -> Vec<Vec<Vec<u8>>> {
        let mut r = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(bytes);
        let mut out = Vec::new();
        let mut rec = csv::ByteRecord::new();
        while r.read_byte_record(&mut rec).expect("in memory") {
            out.push(rec.iter().map(<[u8]>::to_vec).collect());
        }
        out
    }

    /// The same through [`Records`], reading `step` bytes at a time.
    fn by_records(bytes: &[u8], step: usize) -> Vec<Vec<Vec<u8>>> {
        by_records_keeping(bytes, step, usize::MAX)
            .into_iter()
            .map(|(_, fields)| fields)
            .collect()
    }

    /// Each record's field count and first `keep` fields, through
    /// [`Records`] keeping `keep`, or through the `csv` crate.
    fn by_records_keeping(bytes: &[u8], step: usize, keep: usize) -> Vec<(usize, Vec<Vec<u8>>)> {
        struct Slow<'a>(&'a [u8], usize);
        impl Read for Slow<'_> {
            fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
                let n = self.1.min(buf.len()).min(self.0.len());
                buf[..n].copy_from_slice(&self.0[..n]);
                self.0 = &self.0[n..];
                Ok(n)
            }
        }
        let mut r = Records::new(Slow(bytes, step));
        r.keep_fields(keep);
        let mut out = Vec::new();
        while r.next_record().expect("in memory") {
            let n = r.len();
            out.push((n, (0..n.min(keep)).map(|i| r.field(i).to_vec()).collect()));
        }
        out
    }

    fn by_csv_keeping(bytes: &[u8], keep: usize) -> Vec<(usize, Vec<Vec<u8>>)> {
        by_csv(bytes)
            .into_iter()
            .map(|mut r| {
                let n = r.len();
                r.truncate(keep);
                (n, r)
            })
            .collect()
    }

    #[test]
    fn lines_fields_quotes_and_blank_lines() {
        let text = b"a, b ,c\r\n\n\r1,\"2,x\"\"y\",3\n\"multi\nline\",4\r\"x\"y,\"\n \t\n5";
        let want = by_csv(text);
        assert_eq!(want.len(), 4, "{want:?}");
        for step in [1, 2, 3, 7, 100] {
            assert_eq!(by_records(text, step), want, "step {step}");
        }
        assert_eq!(by_records(b"", 1), by_csv(b""));
        assert!(by_records(b"\n\r\n", 1).is_empty());
    }

    #[test]
    fn the_comma_mask_is_exact() {
        for b in 0..=255u8 {
            for at in 0..8 {
                for fill in [0u8, b',', 0xac, 0x2d, 0x2b, 0xff, b'1'] {
                    let mut w = [fill; 8];
                    w[at] = b;
                    let want = w
                        .iter()
                        .enumerate()
                        .filter(|(_, c)| **c == b',')
                        .fold(0u64, |m, (i, _)| m | 0x80 << (8 * i));
                    assert_eq!(commas(u64::from_le_bytes(w)), want, "{w:?}");
                }
            }
        }
    }

    #[test]
    fn a_byte_order_mark_only_at_the_start() {
        for text in [
            &b"\xef\xbb\xbfa,b\n\xef\xbb\xbfc\n\xef\xbb\xbf\"d\",e\n"[..],
            b"\xef\xbb\xbf\"a\",b\n\xef\xbb\xbf\"c\"\r\n\"x\"\r\xef\xbb\xbf\"d\"\n",
            b"\xef\xbb",
            b"\xef\xbb\xbf",
        ] {
            let want = by_csv(text);
            for step in [1, 2, 3, 100] {
                assert_eq!(by_records(text, step), want, "step {step}: {text:?}");
            }
        }
        assert_eq!(by_records(b"\xef\xbb\xbfa", 100), vec![vec![b"a".to_vec()]]);
    }

    #[test]
    fn a_record_longer_than_the_buffer() {
        let mut text = vec![b'1'; 3 * CHUNK + 5];
        text[CHUNK] = b',';
        text.extend_from_slice(b"\n\"");
        text.extend(vec![b'q'; 2 * CHUNK]);
        text.extend_from_slice(b"\",2\n");
        assert_eq!(by_records(&text, CHUNK / 3), by_csv(&text));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        /// On any bytes drawn from CSV's special characters and a few
        /// others, the records are the `csv` crate's.
        #[test]
        fn the_same_records_as_the_csv_crate(
            bytes in proptest::collection::vec(
                prop_oneof![
                    Just(b','), Just(b'"'), Just(b'\n'), Just(b'\r'), Just(b' '),
                    Just(b'\t'), Just(b'1'), Just(b'x'), Just(0xC3u8), Just(0x0B),
                    Just(0xACu8), Just(b'-'), Just(0u8),
                ],
                0..80,
            ),
            step in 1usize..9,
            keep in 1usize..6,
        ) {
            prop_assert_eq!(by_records(&bytes, step), by_csv(&bytes));
            prop_assert_eq!(by_records_keeping(&bytes, step, keep), by_csv_keeping(&bytes, keep));
        }

        /// Long lines (the eight-byte scan): the same fields.
        #[test]
        fn long_lines_split_as_by_the_csv_crate(
            bytes in proptest::collection::vec(
                prop_oneof![
                    4 => Just(b'1'), 2 => Just(b','), 1 => Just(b' '), 1 => Just(0xACu8),
                    1 => Just(b'.'), 1 => Just(b'-'),
                ],
                0..300,
            ),
            newline_every in 40usize..400,
            step in 1usize..64,
            keep in 1usize..40,
        ) {
            let mut text = Vec::new();
            for (k, b) in bytes.iter().enumerate() {
                if k > 0 && k % newline_every == 0 {
                    text.push(b'\n');
                }
                text.push(*b);
            }
            prop_assert_eq!(by_records(&text, step), by_csv(&text));
            prop_assert_eq!(by_records_keeping(&text, step, keep), by_csv_keeping(&text, keep));
        }
    }
}
