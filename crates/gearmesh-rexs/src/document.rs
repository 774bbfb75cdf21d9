//! The REXS document as read: components with their attributes (value and unit as the file
//! states them), relations, and the load spectrum's load cases. The XML (`.rexs`) and JSON
//! (`.rexsj`) readers of [`crate::xml`] and [`crate::json`] both build this; nothing here knows
//! about gears.

use std::collections::BTreeMap;

use crate::RexsError;

/// An attribute value. The XML format carries text (parsed when read, so that a bad number is
/// reported with its component and attribute); the JSON format carries typed values.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Text of an XML attribute, or a JSON string or enum value.
    Text(String),
    /// A JSON number.
    Number(f64),
    /// A JSON boolean.
    Bool(bool),
    /// An array of numbers (`<array><c>…</c></array>` or a JSON `floating_point_array`).
    Array(Vec<f64>),
    /// Anything else (matrices, coded arrays, references): kept, never read as a number.
    Other,
}

/// One attribute of a component.
#[derive(Debug, Clone, PartialEq)]
pub struct Attribute {
    /// The REXS attribute id, e.g. `normal_module`.
    pub id: String,
    /// The unit as the file states it (`mm`, `deg`, `°`, `none`, ``).
    pub unit: String,
    /// The value.
    pub value: Value,
}

/// One component (`<component id= name= type=>`).
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// The REXS component id (unique in the file).
    pub id: u64,
    /// The component type, e.g. `cylindrical_gear`.
    pub kind: String,
    /// The component name (may be empty).
    pub name: String,
    /// The attributes in file order.
    pub attributes: Vec<Attribute>,
}

impl Component {
    /// The attribute `id`, if the component has it.
    pub fn attribute(&self, id: &str) -> Option<&Attribute> {
        self.attributes.iter().find(|a| a.id == id)
    }

    /// The attribute as a number in its file unit (`None` when absent). A value that is not a
    /// finite number is an error naming the component and attribute.
    pub fn number(&self, id: &str) -> Result<Option<(f64, &str)>, RexsError> {
        let Some(a) = self.attribute(id) else {
            return Ok(None);
        };
        let v = match &a.value {
            Value::Number(v) => Some(*v),
            Value::Text(t) => t.trim().parse::<f64>().ok(),
            _ => None,
        };
        match v {
            Some(v) if v.is_finite() => Ok(Some((v, a.unit.as_str()))),
            _ => Err(RexsError::attribute(
                self,
                id,
                format!("is not a finite number ({})", a.value.describe()),
            )),
        }
    }

    /// The attribute as text (an enum or string value), if present.
    pub fn text(&self, id: &str) -> Option<String> {
        match &self.attribute(id)?.value {
            Value::Text(t) => Some(t.trim().to_string()),
            Value::Bool(b) => Some(b.to_string()),
            Value::Number(v) => Some(v.to_string()),
            _ => None,
        }
    }

    /// The attribute as a boolean (`true`/`false` text or a JSON boolean), if present.
    pub fn flag(&self, id: &str) -> Option<bool> {
        match self.text(id)?.as_str() {
            "true" => Some(true),
            "false" => Some(false),
            _ => None,
        }
    }

    /// The attribute as an array of numbers (a support or axis vector), if present.
    pub fn array(&self, id: &str) -> Option<&[f64]> {
        match &self.attribute(id)?.value {
            Value::Array(v) => Some(v),
            _ => None,
        }
    }

    /// `type id "name"`, how notes and errors name the component.
    pub fn label(&self) -> String {
        if self.name.is_empty() {
            format!("{} {}", self.kind, self.id)
        } else {
            format!("{} {} \"{}\"", self.kind, self.id, self.name)
        }
    }
}

impl Value {
    fn describe(&self) -> String {
        match self {
            Value::Text(t) => format!("\"{}\"", t.trim()),
            Value::Number(v) => v.to_string(),
            Value::Bool(b) => b.to_string(),
            Value::Array(_) => "an array".into(),
            Value::Other => "not a scalar".into(),
        }
    }
}

/// One reference of a relation.
#[derive(Debug, Clone, PartialEq)]
pub struct Ref {
    /// The referenced component id.
    pub id: u64,
    /// Its role, e.g. `gear_1`, `stage`, `left`.
    pub role: String,
}

/// One relation (`<relation type=>` with its `<ref>`s).
#[derive(Debug, Clone, PartialEq)]
pub struct Relation {
    /// The relation type, e.g. `stage`, `flank`, `reference`.
    pub kind: String,
    /// The references.
    pub refs: Vec<Ref>,
}

impl Relation {
    /// The component id with `role`, if the relation has one.
    pub fn role(&self, role: &str) -> Option<u64> {
        self.refs.iter().find(|r| r.role == role).map(|r| r.id)
    }
}

/// One load case of the load spectrum: its components carry the load-dependent attributes
/// (speed of a shaft, torque of an external load, the duration fraction of the gear unit).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCase {
    /// The load case id.
    pub id: u64,
    /// Its components (ids of the model's components, with this case's attributes).
    pub components: Vec<Component>,
}

/// A whole REXS file.
#[derive(Debug, Clone, PartialEq)]
pub struct Document {
    /// The REXS version of the file (`model version=`).
    pub version: String,
    /// The application that wrote it (`applicationId` and `applicationVersion`).
    pub application: String,
    /// The relations in file order.
    pub relations: Vec<Relation>,
    /// The components by id.
    pub components: BTreeMap<u64, Component>,
    /// The load spectrum's load cases (empty without a spectrum).
    pub load_cases: Vec<LoadCase>,
}

impl Document {
    /// Builds the document, refusing duplicate component ids and relations that name a
    /// component the file does not have.
    pub fn new(
        version: String,
        application: String,
        relations: Vec<Relation>,
        list: Vec<Component>,
        load_cases: Vec<LoadCase>,
    ) -> Result<Self, RexsError> {
        let mut components = BTreeMap::new();
        for c in list {
            let id = c.id;
            if components.insert(id, c).is_some() {
                return Err(RexsError::Format(format!(
                    "component id {id} is used twice"
                )));
            }
        }
        for r in &relations {
            for x in &r.refs {
                if !components.contains_key(&x.id) {
                    return Err(RexsError::Format(format!(
                        "a `{}` relation refers to component {} (role `{}`), which the file does not have",
                        r.kind, x.id, x.role
                    )));
                }
            }
        }
        Ok(Self {
            version,
            application,
            relations,
            components,
            load_cases,
        })
    }

    /// The component `id` (every id in a relation exists, see [`Document::new`]).
    pub fn component(&self, id: u64) -> Option<&Component> {
        self.components.get(&id)
    }

    /// Relations of type `kind` in which `id` has role `role`.
    pub fn relations_with<'a>(
        &'a self,
        kind: &'a str,
        role: &'a str,
        id: u64,
    ) -> impl Iterator<Item = &'a Relation> + 'a {
        self.relations
            .iter()
            .filter(move |r| r.kind == kind && r.role(role) == Some(id))
    }

    /// The component referenced from `origin` by a `reference` (or `ordered_reference`)
    /// relation whose referenced component is of type `kind`.
    pub fn referenced(&self, origin: u64, kind: &str) -> Option<&Component> {
        self.relations
            .iter()
            .filter(|r| r.kind == "reference" || r.kind == "ordered_reference")
            .filter(|r| r.role("origin") == Some(origin))
            .filter_map(|r| r.role("referenced").and_then(|id| self.component(id)))
            .find(|c| c.kind == kind)
    }
}
