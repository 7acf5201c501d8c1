//! No bundled result gets longer (issue 12): the operation count (`Expr::operation_count`) of
//! every equation and reaction of every bundled example (`examples/*.toml`) is at most the
//! count recorded in `tests/data/readability/bundled_counts.txt`, which was written before the
//! presentation work of issue 12 landed.
//!
//! A line of the file is `FILE RESULT COUNT`, e.g. `pendulum-cartesian.toml x'' 21` (an
//! equation is named by its `q''`, a reaction by its name). To record a new example or result
//! (or a count that got smaller), run
//!
//! ```text
//! MOTUS_WRITE_COUNTS=1 cargo test --test bundled_counts
//! ```
//!
//! which rewrites the file with the current counts, and refuses to raise a recorded one.

use std::collections::BTreeMap;

use motus_model::{derive_model, load};

mod common;
use common::bundled_models;

const RECORDED: &str = "tests/data/readability/bundled_counts.txt";

/// `(file, result) -> count` of every equation and reaction of every bundled example, now.
fn current_counts() -> BTreeMap<(String, String), usize> {
    let mut counts = BTreeMap::new();
    for path in bundled_models() {
        let file = path.file_name().expect("a file name").to_string_lossy().into_owned();
        let model = load(&path).unwrap_or_else(|e| panic!("{file}: {e:?}"));
        let eom = derive_model(&model).unwrap_or_else(|e| panic!("{file}: {e:?}"));
        for e in &eom.equations {
            let name = e.coordinate.derivative().derivative().to_string();
            counts.insert((file.clone(), name), e.rhs.operation_count());
        }
        for r in &eom.reactions {
            counts.insert((file.clone(), r.name.to_string()), r.expr.operation_count());
        }
    }
    counts
}

fn recorded_counts() -> BTreeMap<(String, String), usize> {
    let text = std::fs::read_to_string(RECORDED).unwrap_or_else(|e| panic!("{RECORDED}: {e}"));
    let mut counts = BTreeMap::new();
    for (i, line) in text.lines().enumerate() {
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split_whitespace().collect();
        let [file, result, count] = fields[..] else {
            panic!("{RECORDED}:{}: want `FILE RESULT COUNT`, found {line:?}", i + 1)
        };
        let count =
            count.parse().unwrap_or_else(|_| panic!("{RECORDED}:{}: {count:?} is not a count", i + 1));
        counts.insert((file.to_owned(), result.to_owned()), count);
    }
    counts
}

fn write_counts(counts: &BTreeMap<(String, String), usize>) {
    let mut text = String::from(
        "# Operation counts of the bundled examples' results (tests/bundled_counts.rs);\n\
         # written by `MOTUS_WRITE_COUNTS=1 cargo test --test bundled_counts`.\n",
    );
    for ((file, result), count) in counts {
        text.push_str(&format!("{file} {result} {count}\n"));
    }
    std::fs::write(RECORDED, text).unwrap_or_else(|e| panic!("{RECORDED}: {e}"));
}

#[test]
fn no_bundled_result_gets_longer() {
    let now = current_counts();
    assert!(now.len() >= 30, "only {} results derived from examples/", now.len());
    let recorded = recorded_counts();
    let longer: Vec<String> = now
        .iter()
        .filter_map(|(key, &count)| {
            let &was = recorded.get(key)?;
            (count > was).then(|| format!("{} {}: {count} operations, recorded {was}", key.0, key.1))
        })
        .collect();
    assert!(longer.is_empty(), "results got longer:\n{}", longer.join("\n"));
    if std::env::var_os("MOTUS_WRITE_COUNTS").is_some() {
        write_counts(&now);
        return;
    }
    let missing: Vec<String> =
        now.keys().filter(|k| !recorded.contains_key(*k)).map(|(f, r)| format!("{f} {r}")).collect();
    assert!(
        missing.is_empty(),
        "not recorded in {RECORDED}:\n{}\nrecord them with `MOTUS_WRITE_COUNTS=1 cargo test --test bundled_counts`",
        missing.join("\n")
    );
    let gone: Vec<String> =
        recorded.keys().filter(|k| !now.contains_key(*k)).map(|(f, r)| format!("{f} {r}")).collect();
    assert!(
        gone.is_empty(),
        "recorded in {RECORDED} but no longer derived:\n{}\nrewrite the file with `MOTUS_WRITE_COUNTS=1 cargo test --test bundled_counts`",
        gone.join("\n")
    );
}
