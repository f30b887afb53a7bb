//! The naming rule at the JavaScript boundary: the API's JSON fields are snake_case
//! (`err_pos`), the JavaScript module's the same words in camelCase (`errPos`). Symbols keep
//! their case (`T`, `T0`, `M`, `jacob0`); a design file inside a reply (`design`) keeps the
//! design file's own names.

use serde_json::{Map, Value};

/// `err_pos` → `errPos`.
pub fn camel(snake: &str) -> String {
    let mut out = String::with_capacity(snake.len());
    let mut upper = false;
    for c in snake.chars() {
        if c == '_' && !out.is_empty() {
            upper = true;
        } else if upper {
            out.extend(c.to_uppercase());
            upper = false;
        } else {
            out.push(c);
        }
    }
    out
}

/// `errPos` → `err_pos` (a capital after a lowercase letter starts a word; `T0` stays).
pub fn snake(camel: &str) -> String {
    let mut out = String::with_capacity(camel.len() + 4);
    let mut after_lower = false;
    for c in camel.chars() {
        if c.is_ascii_uppercase() && after_lower {
            out.push('_');
            out.push(c.to_ascii_lowercase());
        } else {
            out.push(c);
        }
        after_lower = c.is_ascii_lowercase() || c.is_ascii_digit() && after_lower;
    }
    out
}

/// `value` with every object key renamed by `rename`, but inside a `design` (a design file).
pub fn rename_keys(value: Value, rename: fn(&str) -> String) -> Value {
    match value {
        Value::Object(map) => Value::Object(
            map.into_iter()
                .map(|(k, v)| {
                    let v = if k == "design" {
                        v
                    } else {
                        rename_keys(v, rename)
                    };
                    (rename(&k), v)
                })
                .collect::<Map<_, _>>(),
        ),
        Value::Array(items) => {
            Value::Array(items.into_iter().map(|v| rename_keys(v, rename)).collect())
        }
        other => other,
    }
}

/// An issue's field path in JavaScript's names: `controller.gravity_compensation` →
/// `controller.gravityCompensation` (indices kept).
pub fn camel_path(path: &str) -> String {
    path.split('.').map(camel).collect::<Vec<_>>().join(".")
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn the_same_words_in_both_cases_and_symbols_unchanged() {
        for (s, c) in [
            ("err_pos", "errPos"),
            ("gravity_compensation", "gravityCompensation"),
            ("coulomb_smoothing", "coulombSmoothing"),
            ("q0", "q0"),
            ("qd0", "qd0"),
            ("T", "T"),
            ("T0", "T0"),
            ("Tf", "Tf"),
            ("M", "M"),
            ("jacob0", "jacob0"),
            ("max_vertices", "maxVertices"),
        ] {
            assert_eq!(camel(s), c);
            assert_eq!(snake(c), s);
        }
        assert_eq!(
            camel_path("controller.gravity_compensation"),
            "controller.gravityCompensation"
        );
        assert_eq!(camel_path("q[2]"), "q[2]");
    }

    #[test]
    fn a_design_inside_a_reply_keeps_its_names() {
        let reply = json!({ "err_pos": 1, "samples": [{ "model_error": 2 }], "design": { "motor_inertia": 3 } });
        assert_eq!(
            rename_keys(reply, camel),
            json!({ "errPos": 1, "samples": [{ "modelError": 2 }], "design": { "motor_inertia": 3 } })
        );
    }
}
