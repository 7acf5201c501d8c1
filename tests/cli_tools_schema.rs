//! `motus schema`: the JSON Schema of the model format against the reader. Its key sets are
//! those of the reader's key tables (read from motus-model's source), every bundled example
//! validates, and a misspelt key or a wrong type is rejected by the schema and by the reader
//! alike. The validator is a small one here, for the keywords the schema uses.

use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn schema() -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_motus")).arg("schema").output().unwrap();
    assert!(out.status.success());
    serde_json::from_slice(&out.stdout).expect("motus schema prints JSON")
}

/// `errors` gets a line for each place where `v` breaks `s` (the keywords the schema uses:
/// type, enum, properties, additionalProperties, items, anyOf, $ref into $defs).
fn validate(root_schema: &Value, s: &Value, v: &Value, at: &str, errors: &mut Vec<String>) {
    if let Some(r) = s.get("$ref").and_then(Value::as_str) {
        let name = r.strip_prefix("#/$defs/").expect("refs into $defs");
        validate(root_schema, &root_schema["$defs"][name], v, at, errors);
    }
    if let Some(t) = s.get("type") {
        let types: Vec<&str> = match t {
            Value::String(t) => vec![t.as_str()],
            Value::Array(ts) => ts.iter().filter_map(Value::as_str).collect(),
            _ => panic!("type"),
        };
        let ok = types.iter().any(|t| match *t {
            "string" => v.is_string(),
            "number" => v.is_number(),
            "integer" => v.is_i64() || v.is_u64(),
            "boolean" => v.is_boolean(),
            "object" => v.is_object(),
            "array" => v.is_array(),
            other => panic!("type {other}"),
        });
        if !ok {
            errors.push(format!("{at}: {v} is not {types:?}"));
            return;
        }
    }
    if let Some(options) = s.get("enum").and_then(Value::as_array)
        && !options.contains(v)
    {
        errors.push(format!("{at}: {v} is not one of {options:?}"));
    }
    if let Some(any) = s.get("anyOf").and_then(Value::as_array) {
        let fits = any.iter().any(|option| {
            let mut e = Vec::new();
            validate(root_schema, option, v, at, &mut e);
            e.is_empty()
        });
        if !fits {
            errors.push(format!("{at}: {v} fits none of anyOf"));
        }
    }
    if let Some(object) = v.as_object() {
        let properties = s.get("properties").and_then(Value::as_object);
        for (k, item) in object {
            let here = format!("{at}.{k}");
            match (properties.and_then(|p| p.get(k)), s.get("additionalProperties")) {
                (Some(p), _) => validate(root_schema, p, item, &here, errors),
                (None, Some(Value::Bool(false))) => errors.push(format!("{here}: unknown key")),
                (None, Some(extra)) if extra.is_object() => validate(root_schema, extra, item, &here, errors),
                _ => {}
            }
        }
    }
    if let (Some(items), Some(array)) = (s.get("items"), v.as_array()) {
        for (i, item) in array.iter().enumerate() {
            validate(root_schema, items, item, &format!("{at}[{i}]"), errors);
        }
    }
}

fn errors_of(schema: &Value, model: &Value) -> Vec<String> {
    let mut errors = Vec::new();
    validate(schema, schema, model, "model", &mut errors);
    errors
}

fn toml_as_json(text: &str) -> Value {
    serde_json::to_value(toml::from_str::<toml::Table>(text).unwrap()).unwrap()
}

/// The strings of `const NAME: [&str; N] = [...]` in a source file of the reader.
fn key_table(file: &str, name: &str) -> BTreeSet<String> {
    let text = std::fs::read_to_string(root().join("crates/motus-model/src").join(file)).unwrap();
    let start = text.find(&format!("const {name}: [&str;")).unwrap_or_else(|| panic!("{name} in {file}"));
    let body = &text[start..];
    let eq = body.find('=').unwrap();
    let open = eq + body[eq..].find('[').unwrap() + 1;
    let close = open + body[open..].find(']').unwrap();
    let keys: BTreeSet<String> = body[open..close]
        .split(',')
        .map(|k| k.trim().trim_matches('"').to_owned())
        .filter(|k| !k.is_empty())
        .collect();
    assert!(!keys.is_empty(), "{name}");
    keys
}

fn keys_of(v: &Value) -> BTreeSet<String> {
    v.as_object().expect("an object of properties").keys().cloned().collect()
}

#[test]
fn schema_keys_are_the_readers() {
    let s = schema();
    let p = &s["properties"];
    let pairs = [
        ("read.rs", "TOP_KEYS", keys_of(p)),
        ("read.rs", "COORDINATE_KEYS", keys_of(&s["$defs"]["coordinates"]["properties"])),
        ("read.rs", "PARTICLE_KEYS", keys_of(&p["particles"]["additionalProperties"]["properties"])),
        ("read.rs", "SIMULATE_KEYS", keys_of(&p["simulate"]["properties"])),
        ("read.rs", "FRAME_KEYS", keys_of(&p["frame"]["properties"])),
        ("read.rs", "PARAMETER_KEYS", keys_of(&s["$defs"]["parameter"]["anyOf"][1]["properties"])),
        (
            "read/constraints.rs",
            "CONSTRAINT_KEYS",
            keys_of(&p["constraints"]["additionalProperties"]["anyOf"][1]["properties"]),
        ),
        ("read/frames.rs", "FRAMES_KEYS", keys_of(&p["frames"]["additionalProperties"]["properties"])),
        (
            "read/outputs.rs",
            "OUTPUT_KEYS",
            keys_of(&p["outputs"]["additionalProperties"]["anyOf"][1]["properties"]),
        ),
    ];
    for (file, table, in_schema) in pairs {
        assert_eq!(in_schema, key_table(file, table), "{table} of {file} against the schema");
    }
    let fictitious: BTreeSet<String> = p["frame"]["properties"]["fictitious"]["items"]["enum"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_owned())
        .collect();
    assert_eq!(fictitious, key_table("read.rs", "FICTITIOUS"));
    // the systems are those the reader knows: a model of each derives (motus new's templates
    // are tested in cli_tools.rs); here, the names against SystemKind's
    let systems = std::fs::read_to_string(root().join("crates/motus-mechanics/src/system.rs")).unwrap();
    for system in s["$defs"]["coordinates"]["properties"]["system"]["enum"].as_array().unwrap() {
        assert!(systems.contains(&format!("=> \"{}\"", system.as_str().unwrap())), "{system}");
    }
}

fn examples() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("examples"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_bundled_example_validates() {
    let s = schema();
    let files = examples();
    assert!(files.len() >= 30, "{} examples", files.len());
    for file in &files {
        let model = toml_as_json(&std::fs::read_to_string(file).unwrap());
        let errors = errors_of(&s, &model);
        assert!(errors.is_empty(), "{}: {errors:?}", file.display());
    }
}

/// `motus derive` on the text: whether the reader accepts it.
fn reader_accepts(text: &str, dir: &Path) -> bool {
    let path = dir.join("m.toml");
    std::fs::write(&path, text).unwrap();
    Command::new(env!("CARGO_BIN_EXE_motus")).arg("derive").arg(&path).output().unwrap().status.success()
}

#[test]
fn misspelt_keys_and_wrong_types_are_rejected_by_both() {
    let s = schema();
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(root().join("examples/pendulum-cylindrical.toml")).unwrap();
    assert!(reader_accepts(&base, dir.path()) && errors_of(&s, &toml_as_json(&base)).is_empty());
    let broken = [
        ("[parameters]", "[paramters]"),
        ("t_end = 10.0", "t_ned = 10.0"),
        ("unit = \"kg\"", "unti = \"kg\""),
        ("system = \"cylindrical\"", "sytem = \"cylindrical\""),
        ("system = \"cylindrical\"", "system = \"cylindric\""),
        ("t_end = 10.0", "t_end = \"ten\""),
        ("[unknowns]\nT = \"rod tension (pulls the bob toward the pin)\"", "[unknowns]\nT = 1"),
    ];
    for (from, to) in broken {
        assert!(base.contains(from), "{from}");
        let text = base.replacen(from, to, 1);
        let errors = errors_of(&s, &toml_as_json(&text));
        assert!(!errors.is_empty(), "the schema accepts `{to}`");
        assert!(!reader_accepts(&text, dir.path()), "the reader accepts `{to}`");
    }
}
