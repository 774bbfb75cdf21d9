//! The XML format (`.rexs`): `<model version=>` with `<relations>`, `<components>` and an
//! optional `<load_spectrum>` of `<load_case>`s (REXS 1.0–1.5). Parsed with roxmltree; this file
//! only maps elements to [`crate::document`].

use roxmltree::Node;

use crate::document::{Attribute, Component, Document, LoadCase, Ref, Relation, Value};
use crate::RexsError;

/// Parses the text of a `.rexs` file.
pub fn parse(text: &str) -> Result<Document, RexsError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| {
        RexsError::Format(format!(
            "not well-formed XML ({e}); a truncated file ends like this"
        ))
    })?;
    let model = doc.root_element();
    if model.tag_name().name() != "model" {
        return Err(RexsError::Format(format!(
            "the root element is <{}>, a REXS file starts with <model version=\"…\">",
            model.tag_name().name()
        )));
    }
    let version = model
        .attribute("version")
        .ok_or_else(|| RexsError::Format("<model> has no version attribute".into()))?
        .to_string();
    let application = [
        model.attribute("applicationId"),
        model.attribute("applicationVersion"),
    ]
    .into_iter()
    .flatten()
    .collect::<Vec<_>>()
    .join(" ");
    let mut relations = Vec::new();
    let mut components = Vec::new();
    let mut load_cases = Vec::new();
    for section in model.children().filter(Node::is_element) {
        match section.tag_name().name() {
            "relations" => {
                for r in elements(section, "relation") {
                    relations.push(relation(r)?);
                }
            }
            "components" => {
                for c in elements(section, "component") {
                    components.push(component(c)?);
                }
            }
            "load_spectrum" => {
                for case in elements(section, "load_case") {
                    load_cases.push(LoadCase {
                        id: id_of(case, "load_case")?,
                        components: elements(case, "component")
                            .map(component)
                            .collect::<Result<_, _>>()?,
                    });
                }
            }
            _ => {}
        }
    }
    Document::new(version, application, relations, components, load_cases)
}

fn elements<'a, 'i>(parent: Node<'a, 'i>, name: &'a str) -> impl Iterator<Item = Node<'a, 'i>> {
    parent
        .children()
        .filter(move |n| n.is_element() && n.tag_name().name() == name)
}

fn line(node: Node) -> u32 {
    node.document().text_pos_at(node.range().start).row
}

fn id_of(node: Node, what: &str) -> Result<u64, RexsError> {
    let raw = node.attribute("id").ok_or_else(|| {
        RexsError::Format(format!("<{what}> without an id (line {})", line(node)))
    })?;
    raw.trim().parse().map_err(|_| {
        RexsError::Format(format!(
            "<{what} id=\"{raw}\">: the id is not a whole number (line {})",
            line(node)
        ))
    })
}

fn relation(node: Node) -> Result<Relation, RexsError> {
    let kind = node.attribute("type").unwrap_or_default().to_string();
    let refs = elements(node, "ref")
        .map(|r| {
            Ok(Ref {
                id: id_of(r, "ref")?,
                role: r.attribute("role").unwrap_or_default().to_string(),
            })
        })
        .collect::<Result<_, RexsError>>()?;
    Ok(Relation { kind, refs })
}

fn component(node: Node) -> Result<Component, RexsError> {
    let id = id_of(node, "component")?;
    let attributes = elements(node, "attribute")
        .map(|a| Attribute {
            id: a.attribute("id").unwrap_or_default().to_string(),
            unit: a.attribute("unit").unwrap_or_default().to_string(),
            value: value(a),
        })
        .collect();
    Ok(Component {
        id,
        kind: node.attribute("type").unwrap_or_default().to_string(),
        name: node.attribute("name").unwrap_or_default().to_string(),
        attributes,
    })
}

/// The value of an `<attribute>`: its text, or the `<c>` entries of an `<array>` (a coded or
/// nested array is kept as [`Value::Other`]).
fn value(node: Node) -> Value {
    if let Some(array) = elements(node, "array").next() {
        let cells: Option<Vec<f64>> = elements(array, "c")
            .map(|c| c.text().and_then(|t| t.trim().parse().ok()))
            .collect();
        return match cells {
            Some(v) if !v.is_empty() => Value::Array(v),
            _ => Value::Other,
        };
    }
    if node.children().any(|n| n.is_element()) {
        return Value::Other;
    }
    Value::Text(node.text().unwrap_or_default().to_string())
}
