//! The checks every key of a motions file goes through: [`Check`] holds
//! the file's name and turns a value out of its range into a
//! [`MotionsError::Invalid`] naming the file, the dotted key and what is
//! allowed.

use serde::de::DeserializeOwned;

/// A range `[lo, hi]`, drawn uniformly once per motion.
pub type Range = [f64; 2];

/// A motions file that cannot be used. Messages name the file and the key.
#[derive(Debug, thiserror::Error)]
pub enum MotionsError {
    /// Not valid TOML for a motions file (a missing or unknown key).
    #[error("{file}: {message}")]
    Syntax {
        /// File name.
        file: String,
        /// Parser message (line and key).
        message: String,
    },
    /// A value out of its allowed range.
    #[error("{file}: `{key}` {message}")]
    Invalid {
        /// File name.
        file: String,
        /// Dotted key.
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
}

/// The file a check's messages name.
#[derive(Clone, Copy, Debug)]
pub struct Check<'a> {
    file: &'a str,
}

impl<'a> Check<'a> {
    /// Checks whose messages name `file`.
    pub fn new(file: &'a str) -> Check<'a> {
        Check { file }
    }

    /// Parse `text` as the TOML of `T` (a file's spec), a failure a
    /// [`MotionsError::Syntax`] naming the file.
    pub fn parse<T: DeserializeOwned>(&self, text: &str) -> Result<T, MotionsError> {
        toml::from_str(text).map_err(|e| MotionsError::Syntax {
            file: self.file.to_string(),
            message: e.to_string(),
        })
    }

    /// The error that `key` is wrong, with `message` saying why.
    pub fn err(&self, key: &str, message: impl Into<String>) -> MotionsError {
        MotionsError::Invalid {
            file: self.file.to_string(),
            key: key.to_string(),
            message: message.into(),
        }
    }

    /// `v` when finite and in `(0, max]` (in `unit`).
    pub fn positive(&self, key: &str, v: f64, max: f64, unit: &str) -> Result<f64, MotionsError> {
        if v.is_finite() && v > 0.0 && v <= max {
            Ok(v)
        } else {
            Err(self.err(
                key,
                format!("is {v}; a number in (0, {max}] {unit} is required"),
            ))
        }
    }

    /// `v` when finite and in `[0, max]` (in `unit`).
    pub fn non_negative(
        &self,
        key: &str,
        v: f64,
        max: f64,
        unit: &str,
    ) -> Result<f64, MotionsError> {
        if v.is_finite() && (0.0..=max).contains(&v) {
            Ok(v)
        } else {
            Err(self.err(
                key,
                format!("is {v}; a number in [0, {max}] {unit} is required"),
            ))
        }
    }

    /// `v` when in `[1, max]`.
    pub fn count(&self, key: &str, v: usize, max: usize) -> Result<usize, MotionsError> {
        if (1..=max).contains(&v) {
            Ok(v)
        } else {
            Err(self.err(
                key,
                format!("is {v}; a whole number in [1, {max}] is required"),
            ))
        }
    }

    /// `r` when `lo <= hi` and both are finite and within `+-limit` (in
    /// `unit`).
    pub fn range(
        &self,
        key: &str,
        r: Range,
        limit: f64,
        unit: &str,
    ) -> Result<Range, MotionsError> {
        if r.iter().all(|x| x.is_finite() && x.abs() <= limit) && r[0] <= r[1] {
            Ok(r)
        } else {
            Err(self.err(
                key,
                format!(
                    "is [{}, {}]; a range [lo, hi] with lo <= hi within +-{limit} {unit} is required",
                    r[0], r[1]
                ),
            ))
        }
    }

    /// `N` ranges, one per axis, each as [`Check::range`] (`key[0]`,
    /// `key[1]`, ... in messages).
    pub fn ranges<const N: usize>(
        &self,
        key: &str,
        r: &[Range; N],
        limit: f64,
        unit: &str,
    ) -> Result<[Range; N], MotionsError> {
        let mut out = [[0.0; 2]; N];
        for (k, (o, x)) in out.iter_mut().zip(r).enumerate() {
            *o = self.range(&format!("{key}[{k}]"), *x, limit, unit)?;
        }
        Ok(out)
    }

    /// A positive duration range in `(0, 60]` s.
    pub fn duration(&self, key: &str, r: Range) -> Result<Range, MotionsError> {
        let d = self.range(key, r, 60.0, "s")?;
        if d[0] <= 0.0 {
            return Err(self.err(
                key,
                format!(
                    "is [{}, {}]; a positive duration in (0, 60] s is required",
                    d[0], d[1]
                ),
            ));
        }
        Ok(d)
    }

    /// A file's `[[strategy]]` list, given as each strategy's name and
    /// number of segments: at least one strategy, each named (non-empty,
    /// without commas: the trajectory file's `strategy` column) unlike the
    /// others, each with at least one `[[strategy.segment]]`.
    pub fn strategy_list<'n>(
        &self,
        list: impl IntoIterator<Item = (&'n str, usize)>,
    ) -> Result<(), MotionsError> {
        let mut seen: Vec<&str> = Vec::new();
        for (k, (name, segments)) in list.into_iter().enumerate() {
            if name.trim().is_empty() || name.contains(',') {
                return Err(self.err(
                    &format!("strategy[{k}].name"),
                    "must be non-empty and without commas",
                ));
            }
            if seen.contains(&name) {
                return Err(self.err(&format!("strategy[{k}].name"), "repeats another strategy's"));
            }
            if segments == 0 {
                return Err(self.err(
                    &format!("strategy[{k}].segment"),
                    "is empty; at least one [[strategy.segment]] is required",
                ));
            }
            seen.push(name);
        }
        if seen.is_empty() {
            return Err(self.err(
                "strategy",
                "is empty; at least one [[strategy]] is required",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_check_names_the_file_the_key_and_the_allowed_range() {
        let c = Check::new("f.toml");
        let e = c.positive("a.b", 0.0, 5.0, "mm").unwrap_err().to_string();
        assert_eq!(e, "f.toml: `a.b` is 0; a number in (0, 5] mm is required");
        assert!(c.positive("a.b", 5.0, 5.0, "mm").is_ok());
        assert!(c.non_negative("a.b", 0.0, 5.0, "mm").is_ok());
        assert!(c.non_negative("a.b", f64::NAN, 5.0, "mm").is_err());
        assert!(c.count("n", 0, 3).is_err());
        assert!(c.count("n", 3, 3).is_ok());
        assert!(c.range("r", [1.0, 0.0], 5.0, "s").is_err());
        let e = c
            .ranges("v", &[[0.0, 1.0], [0.0, 9.0]], 5.0, "mm/s")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`v[1]` is [0, 9]"), "{e}");
        assert!(c.duration("d", [0.0, 1.0]).is_err());
        assert!(c.duration("d", [0.5, 1.0]).is_ok());
    }

    #[test]
    fn strategies_are_named_uniquely_without_commas_and_have_segments() {
        let c = Check::new("f.toml");
        assert!(c.strategy_list([("a", 1), ("b", 2)]).is_ok());
        let e = c
            .strategy_list([("a", 1), ("a", 1)])
            .unwrap_err()
            .to_string();
        assert_eq!(e, "f.toml: `strategy[1].name` repeats another strategy's");
        assert!(c.strategy_list([("a,b", 1)]).is_err());
        assert!(c.strategy_list([(" ", 1)]).is_err());
        assert!(c.strategy_list([("a", 1), ("b", 0)]).is_err());
        assert!(c.strategy_list([]).is_err());
    }

    #[test]
    fn bad_toml_is_a_syntax_error_naming_the_file() {
        let e = Check::new("f.toml")
            .parse::<crate::LabelSpec>("x = ")
            .unwrap_err();
        assert!(matches!(e, MotionsError::Syntax { ref file, .. } if file == "f.toml"));
    }
}
