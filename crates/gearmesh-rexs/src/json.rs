//! The JSON format (`.rexsj`): `{"model": {"version", "relations": [{"type", "refs": [{"id",
//! "role"}]}], "components": [{"id", "type", "name", "attributes": [{"id", "unit", <type>:
//! value}]}], "load_spectrum": {"load_cases": [{"id", "components"}]}}}`, each attribute value
//! under the key of its value type (`floating_point`, `integer`, `boolean`, `string`, `enum`,
//! `floating_point_array`, …). Parsed with serde_json; this file only maps it to
//! [`crate::document`].

use serde_json::Value as Json;

use crate::document::{Attribute, Component, Document, LoadCase, Ref, Relation, Value};
use crate::RexsError;

/// Parses the text of a `.rexsj` file.
pub fn parse(text: &str) -> Result<Document, RexsError> {
    let root: Json = serde_json::from_str(text).map_err(|e| {
        RexsError::Format(format!(
            "not valid JSON ({e}); a truncated file ends like this"
        ))
    })?;
    let model = root
        .get("model")
        .ok_or_else(|| RexsError::Format("no \"model\" object at the top level".into()))?;
    let version = match model.get("version") {
        Some(Json::String(s)) => s.clone(),
        Some(Json::Number(n)) => n.to_string(),
        _ => return Err(RexsError::Format("\"model\" has no \"version\"".into())),
    };
    let application = ["applicationId", "applicationVersion"]
        .iter()
        .filter_map(|k| model.get(*k).and_then(Json::as_str))
        .collect::<Vec<_>>()
        .join(" ");
    let relations = list(model, "relations")
        .iter()
        .map(relation)
        .collect::<Result<_, _>>()?;
    let components = list(model, "components")
        .iter()
        .map(component)
        .collect::<Result<_, _>>()?;
    let load_cases = model
        .get("load_spectrum")
        .map(|s| {
            list(s, "load_cases")
                .iter()
                .map(|case| {
                    Ok(LoadCase {
                        id: id_of(case, "load case")?,
                        components: list(case, "components")
                            .iter()
                            .map(component)
                            .collect::<Result<_, RexsError>>()?,
                    })
                })
                .collect::<Result<Vec<_>, RexsError>>()
        })
        .transpose()?
        .unwrap_or_default();
    Document::new(version, application, relations, components, load_cases)
}

fn list<'a>(v: &'a Json, key: &str) -> &'a [Json] {
    v.get(key)
        .and_then(Json::as_array)
        .map(Vec::as_slice)
        .unwrap_or_default()
}

fn id_of(v: &Json, what: &str) -> Result<u64, RexsError> {
    v.get("id")
        .and_then(Json::as_u64)
        .ok_or_else(|| RexsError::Format(format!("a {what} without a whole-number \"id\": {v}")))
}

fn text(v: &Json, key: &str) -> String {
    v.get(key)
        .and_then(Json::as_str)
        .unwrap_or_default()
        .to_string()
}

fn relation(v: &Json) -> Result<Relation, RexsError> {
    let refs = list(v, "refs")
        .iter()
        .map(|r| {
            Ok(Ref {
                id: id_of(r, "relation reference")?,
                role: text(r, "role"),
            })
        })
        .collect::<Result<_, RexsError>>()?;
    Ok(Relation {
        kind: text(v, "type"),
        refs,
    })
}

fn component(v: &Json) -> Result<Component, RexsError> {
    let attributes = list(v, "attributes")
        .iter()
        .map(|a| Attribute {
            id: text(a, "id"),
            unit: text(a, "unit"),
            value: value(a),
        })
        .collect();
    Ok(Component {
        id: id_of(v, "component")?,
        kind: text(v, "type"),
        name: text(v, "name"),
        attributes,
    })
}

/// The value under its value-type key; a number stored as text stays text (and is parsed, with
/// its error, where it is read).
fn value(a: &Json) -> Value {
    for key in ["floating_point", "integer"] {
        match a.get(key) {
            Some(Json::Number(n)) => return n.as_f64().map_or(Value::Other, Value::Number),
            Some(Json::String(s)) => return Value::Text(s.clone()),
            Some(_) => return Value::Other,
            None => {}
        }
    }
    if let Some(b) = a.get("boolean").and_then(Json::as_bool) {
        return Value::Bool(b);
    }
    for key in ["string", "enum", "file_reference", "date_time"] {
        if let Some(s) = a.get(key).and_then(Json::as_str) {
            return Value::Text(s.to_string());
        }
    }
    if let Some(arr) = a.get("floating_point_array").and_then(Json::as_array) {
        let v: Option<Vec<f64>> = arr.iter().map(Json::as_f64).collect();
        return v.map_or(Value::Other, Value::Array);
    }
    Value::Other
}
