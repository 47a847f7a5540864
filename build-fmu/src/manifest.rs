//! The FMU manifest: the `[[workspace.metadata.fmu]]` rows of the workspace's Cargo.toml, read from
//! `cargo metadata` (which hands the table over as JSON), one row per FMU crate. It is the one list
//! of FMUs: the packager's defaults, `build-fmu --list` (what the scripts iterate) and, through
//! Python's tomllib, the tests.

use anyhow::{Result, anyhow, bail};

/// The FMI binary folders a row may name in `platforms`.
pub const KNOWN_PLATFORMS: [&str; 2] = ["linux64", "win64"];

/// The role flags of a row, each `false` when the row leaves it out.
pub const ROLES: [&str; 3] = ["system", "fuzz", "layer_tests"];

/// The fields `build-fmu --list --field` prints: the row's own, then what `cargo metadata` says of
/// the crate.
pub const FIELDS: [&str; 8] = [
    "package",
    "model_identifier",
    "platforms",
    "system",
    "fuzz",
    "layer_tests",
    "lib",
    "path",
];

/// One row of the manifest.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The crate (a workspace package with a cdylib and a `<package>-describe` binary).
    pub package: String,
    /// The FMU's modelIdentifier: `<model_identifier>.fmu`, and the name of the crate's `Model`
    /// type at its root.
    pub model_identifier: String,
    /// The FMI binary folders it is packaged for.
    pub platforms: Vec<String>,
    /// Part of the HAUV system: packaged when build-fmu is named no package.
    pub system: bool,
    /// Its C ABI is fuzzed by scripts/fuzz.sh.
    pub fuzz: bool,
    /// Its crate's tests are the export layer's C-ABI tests (run under wine and valgrind too).
    pub layer_tests: bool,
}

impl Row {
    /// The value of role flag `role` (one of [`ROLES`]).
    pub fn has_role(&self, role: &str) -> bool {
        match role {
            "system" => self.system,
            "fuzz" => self.fuzz,
            "layer_tests" => self.layer_tests,
            _ => false,
        }
    }
}

/// The rows of `cargo metadata`'s JSON (`metadata.fmu` of the workspace), checked: every field
/// known and of its type, a known platform, no package or model identifier twice.
pub fn read(meta: &serde_json::Value) -> Result<Vec<Row>> {
    let where_ = "[[workspace.metadata.fmu]] in the workspace's Cargo.toml";
    let rows = meta["metadata"]["fmu"]
        .as_array()
        .ok_or_else(|| anyhow!("no FMU manifest: {where_} is missing or not an array of tables"))?;
    let mut out: Vec<Row> = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        let row = parse_row(r).map_err(|e| anyhow!("{where_}, row {}: {e}", i + 1))?;
        if let Some(d) = out
            .iter()
            .find(|o| o.package == row.package || o.model_identifier == row.model_identifier)
        {
            bail!(
                "{where_}, row {}: \"{}\" ({}) repeats the package or model identifier of \"{}\" ({})",
                i + 1,
                row.package,
                row.model_identifier,
                d.package,
                d.model_identifier
            );
        }
        out.push(row);
    }
    if out.is_empty() {
        bail!("{where_} names no FMU");
    }
    Ok(out)
}

fn parse_row(r: &serde_json::Value) -> Result<Row> {
    let table = r.as_object().ok_or_else(|| anyhow!("not a table: {r}"))?;
    let own = &FIELDS[..6];
    if let Some(k) = table.keys().find(|k| !own.contains(&k.as_str())) {
        bail!("unknown field \"{k}\" (fields: {})", own.join(", "));
    }
    let text = |k: &str| -> Result<String> {
        match table.get(k) {
            Some(serde_json::Value::String(s)) if !s.is_empty() => Ok(s.clone()),
            Some(v) => bail!("\"{k}\" must be a non-empty string, not {v}"),
            None => bail!("\"{k}\" is missing"),
        }
    };
    let flag = |k: &str| -> Result<bool> {
        match table.get(k) {
            None => Ok(false),
            Some(serde_json::Value::Bool(b)) => Ok(*b),
            Some(v) => bail!("\"{k}\" must be true or false, not {v}"),
        }
    };
    let package = text("package")?;
    let model_identifier = text("model_identifier")?;
    let valid_id = model_identifier
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && model_identifier
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !valid_id {
        bail!("model_identifier \"{model_identifier}\" is not a C identifier");
    }
    let platforms: Vec<String> = match table.get("platforms") {
        Some(serde_json::Value::Array(a)) => a
            .iter()
            .map(|p| {
                p.as_str()
                    .filter(|p| KNOWN_PLATFORMS.contains(p))
                    .map(str::to_owned)
                    .ok_or_else(|| {
                        anyhow!(
                            "platform {p} of \"{package}\" is not one of {}",
                            KNOWN_PLATFORMS.join(", ")
                        )
                    })
            })
            .collect::<Result<_>>()?,
        Some(v) => bail!("\"platforms\" must be an array of folder names, not {v}"),
        None => bail!("\"platforms\" is missing"),
    };
    if platforms.is_empty() {
        bail!("\"{package}\" names no platform");
    }
    Ok(Row {
        package,
        model_identifier,
        platforms,
        system: flag("system")?,
        fuzz: flag("fuzz")?,
        layer_tests: flag("layer_tests")?,
    })
}

/// The value of a row's field `field` (one of [`FIELDS`]) as `--list` prints it; `lib` and `path`
/// are the crate's library name and directory (relative to the workspace root).
pub fn field(row: &Row, field: &str, lib: &str, path: &str) -> Result<String> {
    Ok(match field {
        "package" => row.package.clone(),
        "model_identifier" => row.model_identifier.clone(),
        "platforms" => row.platforms.join(","),
        "lib" => lib.to_owned(),
        "path" => path.to_owned(),
        r if ROLES.contains(&r) => row.has_role(r).to_string(),
        other => bail!(
            "--field: no field \"{other}\" (fields: {})",
            FIELDS.join(", ")
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn meta(rows: serde_json::Value) -> serde_json::Value {
        json!({ "metadata": { "fmu": rows } })
    }

    #[test]
    fn a_row_reads_with_its_flags_defaulting_to_false() {
        let rows = read(&meta(json!([
            { "package": "a", "model_identifier": "A", "platforms": ["linux64"], "fuzz": true }
        ])))
        .unwrap_or_default();
        assert_eq!(
            rows,
            vec![Row {
                package: "a".into(),
                model_identifier: "A".into(),
                platforms: vec!["linux64".into()],
                system: false,
                fuzz: true,
                layer_tests: false,
            }]
        );
        assert_eq!(
            field(&rows[0], "platforms", "a", "x").ok().as_deref(),
            Some("linux64")
        );
        assert_eq!(
            field(&rows[0], "fuzz", "a", "x").ok().as_deref(),
            Some("true")
        );
        assert!(field(&rows[0], "nope", "a", "x").is_err());
    }

    fn refused(rows: serde_json::Value, message: &str) {
        let e = read(&meta(rows)).err().map(|e| e.to_string());
        assert!(
            e.as_deref().is_some_and(|e| e.contains(message)),
            "expected \"{message}\" in {e:?}"
        );
    }

    #[test]
    fn a_bad_manifest_is_refused_with_the_row_and_the_reason() {
        let ok = json!({ "package": "a", "model_identifier": "A", "platforms": ["linux64"] });
        refused(json!([]), "names no FMU");
        refused(json!({}), "is missing or not an array");
        refused(
            json!([{ "package": "a", "model_identifier": "A", "platforms": ["linux64"], "fuz": true }]),
            "row 1: unknown field \"fuz\"",
        );
        refused(
            json!([{ "package": "a", "platforms": ["linux64"] }]),
            "\"model_identifier\" is missing",
        );
        refused(
            json!([{ "package": "a", "model_identifier": "A-1", "platforms": ["linux64"] }]),
            "is not a C identifier",
        );
        refused(
            json!([{ "package": "a", "model_identifier": "A", "platforms": ["darwin64"] }]),
            "is not one of linux64, win64",
        );
        refused(
            json!([{ "package": "a", "model_identifier": "A", "platforms": [] }]),
            "names no platform",
        );
        refused(
            json!([{ "package": "a", "model_identifier": "A", "platforms": ["linux64"], "fuzz": "yes" }]),
            "must be true or false",
        );
        refused(
            json!([ok, { "package": "b", "model_identifier": "A", "platforms": ["linux64"] }]),
            "row 2: \"b\" (A) repeats",
        );
    }
}
