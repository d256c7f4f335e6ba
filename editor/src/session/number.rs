//! Numbers and strings as the session and state writers put them: every `f32` in its shortest
//! decimal form that reads back to the same value, so equal values give byte-identical files.

use std::fmt::Write as _;

/// Appends `v` in its shortest round-trip form: plain decimals from 1e-5 to 1e16, exponent form
/// (`1.5e-7`, `3e20`) outside; `-0` is written `0`; a non-finite value is written `null` (which
/// the readers refuse).
pub(crate) fn push_f32(out: &mut String, v: f32) {
    if !v.is_finite() {
        out.push_str("null");
    } else if v == 0.0 {
        out.push('0');
    } else if (1e-5..1e16).contains(&v.abs()) {
        let _ = write!(out, "{v}");
    } else {
        let _ = write!(out, "{v:e}");
    }
}

/// Appends `[a, b, ...]`.
pub(crate) fn push_floats(out: &mut String, values: &[f32]) {
    out.push('[');
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        push_f32(out, *v);
    }
    out.push(']');
}

/// Appends `s` as a JSON string.
pub(crate) fn push_str(out: &mut String, s: &str) {
    out.push_str(&serde_json::Value::from(s).to_string());
}

/// Appends `["a", "b"]`.
pub(crate) fn push_strings<S: AsRef<str>>(out: &mut String, values: &[S]) {
    out.push('[');
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        push_str(out, v.as_ref());
    }
    out.push(']');
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shown(v: f32) -> String {
        let mut s = String::new();
        push_f32(&mut s, v);
        s
    }

    #[test]
    fn floats_are_shortest_and_read_back_exactly() {
        assert_eq!(shown(2.0), "2");
        assert_eq!(shown(-0.0), "0");
        assert_eq!(shown(1.6), "1.6");
        assert_eq!(shown(1.5e-7), "1.5e-7");
        assert_eq!(shown(3e20), "3e20");
        assert_eq!(shown(f32::NAN), "null");
        for v in [
            f32::MAX,
            f32::MIN_POSITIVE,
            1e-45,
            0.1,
            123_456.79,
            -7.25e-6,
        ] {
            assert_eq!(shown(v).parse::<f32>().unwrap(), v, "{v}");
        }
        let mut s = String::new();
        push_str(&mut s, "a\"b\n");
        assert_eq!(s, "\"a\\\"b\\n\"");
    }
}
