//! Shared by the task parsers of every geometry crate (planar and
//! spatial): the dotted key (`uncertainty.sensor_torque`, `labels[2].state`) a TOML
//! error is about, found from the error's span in the document: the
//! deepest key or value whose span overlaps it, plus the field a "missing
//! field" message names.

use toml::de::{DeTable, DeValue};

/// The dotted key of `err`, an error of deserializing `text`, when the
/// text parses as TOML and the error has a place in it (or names a
/// missing field).
pub fn dotted_key(text: &str, err: &toml::de::Error) -> Option<String> {
    let mut path = String::new();
    if let (Some(span), Ok(doc)) = (err.span(), DeTable::parse(text)) {
        // an error of the document as a whole (a missing top-level key)
        // may span all of it
        let whole = span.start == 0 && span.end >= text.trim_end().len();
        if !whole {
            in_table(doc.get_ref(), &span, &mut path);
        }
    }
    if let Some(field) = missing_field(err.message()) {
        if !path.is_empty() {
            path.push('.');
        }
        path.push_str(field);
    }
    (!path.is_empty()).then_some(path)
}

/// `x` of serde's "missing field `x`".
fn missing_field(message: &str) -> Option<&str> {
    let rest = message.strip_prefix("missing field `")?;
    rest.split('`').next().filter(|f| !f.is_empty())
}

fn overlaps(a: &std::ops::Range<usize>, b: &std::ops::Range<usize>) -> bool {
    // an empty span (a point) overlaps the ranges it falls in
    a.start < b.end.max(b.start + 1) && b.start < a.end.max(a.start + 1)
}

/// Append to `path` the deepest key of `t` whose key or value overlaps
/// `span`; whether one did. A table's own span is its header only, so its
/// children are searched whether or not it overlaps.
fn in_table(t: &DeTable, span: &std::ops::Range<usize>, path: &mut String) -> bool {
    for (k, v) in t {
        let len = path.len();
        if !path.is_empty() {
            path.push('.');
        }
        path.push_str(k.get_ref());
        if in_value(v.get_ref(), span, path)
            || overlaps(&k.span(), span)
            || overlaps(&v.span(), span)
        {
            return true;
        }
        path.truncate(len);
    }
    false
}

/// [`in_table`] below a value: its elements or its keys.
fn in_value(v: &DeValue, span: &std::ops::Range<usize>, path: &mut String) -> bool {
    match v {
        DeValue::Table(t) => in_table(t, span, path),
        DeValue::Array(a) => {
            for (i, e) in a.iter().enumerate() {
                let len = path.len();
                path.push_str(&format!("[{i}]"));
                if in_value(e.get_ref(), span, path) || overlaps(&e.span(), span) {
                    return true;
                }
                path.truncate(len);
            }
            false
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key_of(text: &str) -> Option<String> {
        #[derive(serde::Deserialize, Debug)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct Doc {
            name: String,
            part: Part,
            #[serde(default)]
            labels: Vec<Label>,
        }
        #[derive(serde::Deserialize, Debug)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct Part {
            a: f64,
            b: Vec<[f64; 2]>,
        }
        #[derive(serde::Deserialize, Debug)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct Label {
            state: u32,
        }
        let e = toml::from_str::<Doc>(text).expect_err("an invalid document");
        dotted_key(text, &e)
    }

    #[test]
    fn the_key_of_a_bad_value_a_missing_and_an_unknown_field() {
        let ok_part = "[part]\na = 1.0\nb = [[1.0, 2.0]]\n";
        let doc = |head: &str, part: &str, tail: &str| format!("{head}\n{part}{tail}");
        let name = "name = \"x\"";
        assert_eq!(
            key_of(&doc(name, "[part]\na = \"one\"\nb = []\n", "")).as_deref(),
            Some("part.a")
        );
        assert_eq!(
            key_of(&doc(
                name,
                "[part]\na = 1.0\nb = [[1.0, 2.0], [3.0, \"x\"]]\n",
                ""
            ))
            .as_deref(),
            Some("part.b[1][1]")
        );
        assert_eq!(
            key_of(&doc(name, "[part]\nb = []\n", "")).as_deref(),
            Some("part.a")
        );
        assert_eq!(
            key_of(&doc(name, "[part]\na = 1.0\nb = []\nc = 2\n", "")).as_deref(),
            Some("part.c")
        );
        let labels = "[[labels]]\nstate = 1\n[[labels]]\nstate = \"two\"\n";
        assert_eq!(
            key_of(&doc(name, ok_part, labels)).as_deref(),
            Some("labels[1].state")
        );
        assert_eq!(key_of(&doc("", ok_part, "")).as_deref(), Some("name"));
    }
}
