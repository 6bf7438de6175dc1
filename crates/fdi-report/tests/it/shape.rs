//! The shape of a JSON value, for snapshots that should not churn when a number is re-measured.

use serde_json::Value;

/// Every key with the type of its value; arrays as their length and their first element's shape.
pub fn shape(value: &Value, indent: usize, out: &mut String) {
    let pad = "  ".repeat(indent);
    match value {
        Value::Object(map) => {
            for (key, v) in map {
                let kind = match v {
                    Value::Object(_) => "object".to_string(),
                    Value::Array(a) => format!("array of {}", a.len()),
                    Value::String(_) => "string".into(),
                    Value::Number(_) => "number".into(),
                    Value::Bool(_) => "bool".into(),
                    Value::Null => "null".into(),
                };
                out.push_str(&format!("{pad}{key}: {kind}\n"));
                shape(v, indent + 1, out);
            }
        }
        Value::Array(items) => {
            if let Some(first) = items.first()
                && (first.is_object() || first.is_array())
            {
                out.push_str(&format!("{pad}[0]:\n"));
                shape(first, indent + 1, out);
            }
        }
        _ => {}
    }
}
