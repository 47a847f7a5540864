//! OSP-IS, the Open Simulation Platform's interface specification, as libcosim reads it: a system
//! structure (`OspSystemStructure.xml`: simulators with their initial values, the base step,
//! connections) and, per FMU, an OSP model description (`<modelName>_OspModelDescription.xml`
//! beside the FMU) whose variable groups (position, velocity, force, …) let tools connect whole
//! groups instead of scalars and check that the two ends are of the same kind.
//!
//! Facts used (from libcosim's parser and schema, and the OSP-IS 1.0 model-description schema):
//! the system structure's namespace is `http://opensimulationplatform.com/MSMI/OSPSystemStructure`,
//! version `0.1`, children in the order StartTime, BaseStepSize, Algorithm, Simulators,
//! Connections; an initial value is `<InitialValue variable=".."><Real value=".."/></InitialValue>`
//! (Real, Integer, Boolean or String); a group connection names a group of each simulator and
//! connects their variables in the order listed. The model description's namespace is
//! `https://open-simulation-platform.com/OspModelDescription/1.0.0`, version `1.0`, and its groups
//! appear in the schema's order of group types ([`GROUP_KINDS`]).

use crate::Error;
use crate::ssp::esc;
use crate::system::{Connection, System, Value};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

const NS_SYSTEM: &str = "http://opensimulationplatform.com/MSMI/OSPSystemStructure";
const NS_MODEL: &str = "https://open-simulation-platform.com/OspModelDescription/1.0.0";

/// The OSP-IS group types this crate writes, in the order the schema's sequence wants them.
pub const GROUP_KINDS: [&str; 9] = [
    "Generic",
    "Force",
    "Torque",
    "LinearVelocity",
    "AngularVelocity",
    "LinearDisplacement",
    "AngularDisplacement",
    "LinearAcceleration",
    "AngularAcceleration",
];

/// A variable group: an OSP-IS type (one of [`GROUP_KINDS`]), a name, and its variables in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// OSP-IS group type, e.g. "LinearDisplacement".
    pub kind: String,
    /// The group's name, unique in its model.
    pub name: String,
    /// Variable names, in the group's order (x, y, z for vectors).
    pub variables: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GroupFile {
    #[serde(rename = "group", default)]
    groups: Vec<FileGroup>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileGroup {
    model: String,
    #[serde(rename = "type")]
    kind: String,
    name: String,
    variables: Vec<String>,
}

/// Read a TOML file of `[[group]]` entries (`model`, `type`, `name`, `variables`): the groups of
/// each model (by modelIdentifier). Unknown types and repeated names within a model are refused.
pub fn read_groups(path: &Path) -> Result<BTreeMap<String, Vec<Group>>, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let f: GroupFile = toml::from_str(&text).map_err(|source| Error::Toml {
        file: Some(path.to_path_buf()),
        source,
    })?;
    let mut out: BTreeMap<String, Vec<Group>> = BTreeMap::new();
    for g in f.groups {
        let err =
            |m: String| Error::System(format!("{}: group \"{}\": {m}", path.display(), g.name));
        if !GROUP_KINDS.contains(&g.kind.as_str()) {
            return Err(err(format!(
                "unknown OSP-IS type \"{}\" (known: {})",
                g.kind,
                GROUP_KINDS.join(", ")
            )));
        }
        if g.variables.is_empty() {
            return Err(err("no variables".into()));
        }
        let list = out.entry(g.model.clone()).or_default();
        if list.iter().any(|h| h.name == g.name) {
            return Err(err(format!("named twice for {}", g.model)));
        }
        list.push(Group {
            kind: g.kind,
            name: g.name,
            variables: g.variables,
        });
    }
    Ok(out)
}

/// `<modelName>_OspModelDescription.xml` for the given groups (sorted into the schema's order of
/// types; an unknown type is an error).
pub fn model_description_xml(groups: &[Group]) -> Result<String, String> {
    let rank = |g: &Group| {
        GROUP_KINDS
            .iter()
            .position(|k| *k == g.kind)
            .ok_or_else(|| format!("group \"{}\": unknown OSP-IS type \"{}\"", g.name, g.kind))
    };
    let mut sorted: Vec<(usize, &Group)> = groups
        .iter()
        .map(|g| rank(g).map(|r| (r, g)))
        .collect::<Result<_, _>>()?;
    sorted.sort_by_key(|(r, _)| *r);
    let mut xml = format!(
        "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<OspModelDescription xmlns=\"{NS_MODEL}\" version=\"1.0\">\n  <VariableGroups>\n"
    );
    for (_, g) in sorted {
        xml.push_str(&format!("    <{} name=\"{}\">\n", g.kind, esc(&g.name)));
        for v in &g.variables {
            xml.push_str(&format!("      <Variable ref=\"{}\"/>\n", esc(v)));
        }
        xml.push_str(&format!("    </{}>\n", g.kind));
    }
    xml.push_str("  </VariableGroups>\n</OspModelDescription>\n");
    Ok(xml)
}

/// The FMI type of a variable, as OSP-IS names its initial values ("Real", "Integer", "Boolean",
/// "String"; an Enumeration is set as an Integer).
pub type TypeOf<'a> = dyn Fn(&str, &str) -> Option<&'static str> + 'a;

/// `OspSystemStructure.xml` for a system: every instance as a simulator (`source` the FMU's file
/// name, so the FMUs sit beside the file), its parameters as initial values (typed by `type_of`
/// (instance, variable)), and its connections: a group of the source and the group of the same
/// name of the destination whose variables the system connects one to one, in order, become one
/// `VariableGroupConnection`; every other connection a `VariableConnection`.
pub fn system_structure_xml(
    sys: &System,
    groups: &BTreeMap<String, Vec<Group>>,
    type_of: &TypeOf,
) -> Result<String, String> {
    // OSP-IS expresses transformations as functions between simulators, which this writer
    // does not write: refuse rather than drop one.
    if let Some(c) = sys.connections.iter().find(|c| c.transformation.is_some()) {
        return Err(format!(
            "connection {} -> {} has a transformation, which this OSP-IS writer does not write \
             (an SSP carries it)",
            c.from, c.to
        ));
    }
    let mut xml = format!(
        "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<OspSystemStructure xmlns=\"{NS_SYSTEM}\" version=\"0.1\">\n  <StartTime>{}</StartTime>\n  <BaseStepSize>{}</BaseStepSize>\n  <Algorithm>fixedStep</Algorithm>\n  <Simulators>\n",
        sys.start, sys.step
    );
    for inst in &sys.instances {
        let file = inst
            .fmu
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .ok_or_else(|| format!("instance \"{}\" names no FMU file", inst.name))?;
        xml.push_str(&format!(
            "    <Simulator name=\"{}\" source=\"{}\">\n",
            esc(&inst.name),
            esc(&file)
        ));
        if !inst.parameters.is_empty() {
            xml.push_str("      <InitialValues>\n");
            for (name, value) in &inst.parameters {
                let ty = type_of(&inst.name, name)
                    .ok_or_else(|| format!("{}.{name}: no such variable in its FMU", inst.name))?;
                let text = match (ty, value) {
                    ("Real", Value::Real(x)) => format!("{x:?}"),
                    ("Real", Value::Integer(i)) => format!("{:?}", *i as f64),
                    ("Integer", Value::Integer(i)) => i.to_string(),
                    ("Boolean", Value::Boolean(b)) => b.to_string(),
                    ("String", Value::String(s)) => esc(s),
                    _ => return Err(format!("{}.{name} = {value}: not a {ty}", inst.name)),
                };
                xml.push_str(&format!(
                    "        <InitialValue variable=\"{}\"><{ty} value=\"{text}\"/></InitialValue>\n",
                    esc(name)
                ));
            }
            xml.push_str("      </InitialValues>\n");
        }
        xml.push_str("    </Simulator>\n");
    }
    xml.push_str("  </Simulators>\n  <Connections>\n");
    let (grouped, scalar) = group_connections(&sys.connections, groups);
    for (from, to, name) in grouped {
        xml.push_str(&format!(
            "    <VariableGroupConnection>\n      <VariableGroup simulator=\"{}\" name=\"{n}\"/>\n      <VariableGroup simulator=\"{}\" name=\"{n}\"/>\n    </VariableGroupConnection>\n",
            esc(&from),
            esc(&to),
            n = esc(&name)
        ));
    }
    for c in scalar {
        xml.push_str(&format!(
            "    <VariableConnection>\n      <Variable simulator=\"{}\" name=\"{}\"/>\n      <Variable simulator=\"{}\" name=\"{}\"/>\n    </VariableConnection>\n",
            esc(&c.from.instance),
            esc(&c.from.variable),
            esc(&c.to.instance),
            esc(&c.to.variable)
        ));
    }
    xml.push_str("  </Connections>\n</OspSystemStructure>\n");
    Ok(xml)
}

/// Split connections into group connections (source instance, destination instance, group name)
/// and the scalar rest. A group of the source is connected as a whole when the destination has a
/// group of the same name and type and every variable of the source's group is connected to the
/// variable at the same place in the destination's.
#[allow(clippy::type_complexity)]
fn group_connections<'a>(
    connections: &'a [Connection],
    groups: &BTreeMap<String, Vec<Group>>,
) -> (Vec<(String, String, String)>, Vec<&'a Connection>) {
    let mut used = vec![false; connections.len()];
    let mut grouped = Vec::new();
    let pairs: std::collections::BTreeSet<(&str, &str)> = connections
        .iter()
        .map(|c| (c.from.instance.as_str(), c.to.instance.as_str()))
        .collect();
    for (a, b) in pairs {
        let (Some(ga), Some(gb)) = (groups.get(a), groups.get(b)) else {
            continue;
        };
        for g in ga {
            let Some(h) = gb.iter().find(|h| {
                h.name == g.name && h.kind == g.kind && h.variables.len() == g.variables.len()
            }) else {
                continue;
            };
            let found: Option<Vec<usize>> = g
                .variables
                .iter()
                .zip(&h.variables)
                .map(|(va, vb)| {
                    connections.iter().position(|c| {
                        c.from.instance == a
                            && c.to.instance == b
                            && c.from.variable == *va
                            && c.to.variable == *vb
                    })
                })
                .collect();
            if let Some(idx) = found {
                for i in idx {
                    used[i] = true;
                }
                grouped.push((a.to_owned(), b.to_owned(), g.name.clone()));
            }
        }
    }
    let scalar = connections
        .iter()
        .zip(&used)
        .filter(|(_, u)| !**u)
        .map(|(c, _)| c)
        .collect();
    (grouped, scalar)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::Port;

    fn group(kind: &str, name: &str, vars: &[&str]) -> Group {
        Group {
            kind: kind.into(),
            name: name.into(),
            variables: vars.iter().map(|v| v.to_string()).collect(),
        }
    }

    fn conn(a: &str, va: &str, b: &str, vb: &str) -> Connection {
        Connection {
            from: Port {
                instance: a.into(),
                variable: va.into(),
            },
            to: Port {
                instance: b.into(),
                variable: vb.into(),
            },
            transformation: None,
        }
    }

    #[test]
    fn groups_are_written_in_the_schemas_order_of_types() {
        let xml = model_description_xml(&[
            group("LinearVelocity", "velocity", &["vx", "vy", "vz"]),
            group("Generic", "orientation", &["q0", "q1", "q2", "q3"]),
            group("Force", "thrust", &["thrust"]),
        ])
        .unwrap();
        let (g, f, v) = (
            xml.find("<Generic name=\"orientation\">").unwrap(),
            xml.find("<Force name=\"thrust\">").unwrap(),
            xml.find("<LinearVelocity name=\"velocity\">").unwrap(),
        );
        assert!(g < f && f < v, "{xml}");
        assert!(xml.contains("<Variable ref=\"q3\"/>"));
        let e = model_description_xml(&[group("Quaternion", "q", &["q0"])]).unwrap_err();
        assert!(e.contains("unknown OSP-IS type \"Quaternion\""), "{e}");
    }

    #[test]
    fn a_fully_connected_group_becomes_one_group_connection() {
        let mut groups = BTreeMap::new();
        let pos = group("LinearDisplacement", "position", &["x", "y", "z"]);
        groups.insert("plant".to_string(), vec![pos.clone()]);
        groups.insert("ctl".to_string(), vec![pos]);
        let mut connections: Vec<Connection> = ["x", "y", "z"]
            .iter()
            .map(|v| conn("plant", v, "ctl", v))
            .collect();
        connections.push(conn("plant", "w", "ctl", "w"));
        let (g, s) = group_connections(&connections, &groups);
        assert_eq!(g, [("plant".into(), "ctl".into(), "position".into())]);
        assert_eq!(s, [&connections[3]]);
        // One variable of the group not connected (or connected to another place): all scalar.
        let partial = vec![
            conn("plant", "x", "ctl", "x"),
            conn("plant", "y", "ctl", "z"),
            conn("plant", "z", "ctl", "y"),
        ];
        let (g, s) = group_connections(&partial, &groups);
        assert!(g.is_empty());
        assert_eq!(s.len(), 3);
    }
}
