//! `motus sweep --record-when` (issue 15, item 5): the run flags simulate and sweep share
//! include the recorded conditions, and each sweep row carries every recorded condition's
//! count of crossings and its first and last time: against the closed forms of
//! tests/data/conditions/uniform-push.toml (x(t) = x'(0)*t + t^2, so x = c at
//! t = (-x'(0) + sqrt(x'(0)^2 + 4c))/2), the same bytes whatever --jobs and for the shards
//! concatenated.

use std::path::PathBuf;

mod common;
use common::temp_dir::TempDir;

const PUSH: &str = "tests/data/conditions/uniform-push.toml";

fn motus_ok(args: &[&str]) {
    let (code, _, err) = common::motus(args);
    assert_eq!(code, 0, "motus {args:?}: {err}");
}

fn read(path: &PathBuf) -> String {
    std::fs::read_to_string(path).expect("the sweep's output")
}

/// The recorded conditions: one crossed once (x = 6), one never (x < -1), one three times
/// before t_end = 5 (cos(3t) < 0 from t = pi/6 + 2*pi*k/3: pi/6, 5*pi/6, 3*pi/2).
const RECORDED: [&str; 3] = ["x > 6", "x < -1", "cos(3*t) < 0"];

fn sweep(dir: &TempDir, name: &str, extra: &[&str]) -> PathBuf {
    let out = PathBuf::from(dir.path(name));
    let mut args = vec!["sweep", PUSH, "--grid", "x'=0.5:3:6", "--out", out.to_str().unwrap()];
    for c in RECORDED {
        args.extend(["--record-when", c]);
    }
    args.extend(extra);
    motus_ok(&args);
    out
}

#[test]
fn rows_carry_each_recorded_conditions_crossings() {
    let dir = TempDir::new("sweep_record_when", "rows");
    let text = read(&sweep(&dir, "rows.csv", &["--jobs", "2"]));
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some(
            "run,x',stop,t,final_x,final_x',crossings_1,first_crossing_1,last_crossing_1,crossings_2,first_crossing_2,last_crossing_2,crossings_3,first_crossing_3,last_crossing_3,steps,error"
        )
    );
    let pi = std::f64::consts::PI;
    let mut compared = 0;
    for (i, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), 17, "{line}");
        let v0: f64 = cells[1].parse().unwrap();
        assert!((v0 - (0.5 + 0.5 * i as f64)).abs() < 1e-15, "{line}");
        assert_eq!(cells[2], "t_end", "recording does not stop: {line}");
        let num = |k: usize| cells[k].parse::<f64>().unwrap_or_else(|_| panic!("cell {k} of {line}"));
        let at_six = (-v0 + (v0 * v0 + 24.0).sqrt()) / 2.0;
        assert_eq!(cells[6], "1", "{line}");
        assert!((num(7) - at_six).abs() < 1e-9 && num(8) == num(7), "x = 6 at {at_six}: {line}");
        assert_eq!(&cells[9..12], ["0", "", ""], "never crossed: {line}");
        assert_eq!(cells[12], "3", "{line}");
        assert!((num(13) - pi / 6.0).abs() < 1e-9, "{line}");
        assert!((num(14) - 1.5 * pi).abs() < 1e-9, "{line}");
        compared += 1;
    }
    assert_eq!(compared, 6);
    // JSON Lines: the same, by condition
    let jsonl = read(&sweep(&dir, "rows.jsonl", &[]));
    let first: serde_json::Value = serde_json::from_str(jsonl.lines().next().unwrap()).unwrap();
    let crossings = first["crossings"].as_array().expect("crossings");
    assert_eq!(crossings.len(), 3);
    assert_eq!(
        crossings[1],
        serde_json::json!({"condition": "x < -1", "count": 0, "first": null, "last": null})
    );
    assert_eq!(crossings[2]["condition"], "cos(3*t) < 0");
    assert_eq!(crossings[2]["count"], 3);
}

#[test]
fn crossings_are_the_same_bytes_across_jobs_and_shards() {
    let dir = TempDir::new("sweep_record_when", "bytes");
    for ext in ["csv", "jsonl"] {
        let one = read(&sweep(&dir, &format!("one.{ext}"), &["--jobs", "1"]));
        let two = read(&sweep(&dir, &format!("two.{ext}"), &["--jobs", "2"]));
        assert_eq!(one, two, "{ext}: --jobs 1 and 2");
        let shards: String = (1..=3)
            .map(|i| read(&sweep(&dir, &format!("part{i}.{ext}"), &["--shard", &format!("{i}/3")])))
            .collect();
        assert_eq!(shards, one, "{ext}: the shards concatenated");
        assert!(one.contains("cos(3*t) < 0") || ext == "csv", "{ext}");
    }
}

/// A recorded condition that is not one is an error before any run, as in simulate.
#[test]
fn a_bad_recorded_condition_is_refused_before_any_run() {
    let dir = TempDir::new("sweep_record_when", "bad");
    let out = dir.path("bad.csv");
    let (code, _, err) =
        common::motus(&["sweep", PUSH, "--grid", "x'=1,2", "--record-when", "xx > 1", "--out", &out]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("--record-when \"xx > 1\": `xx` is not a name of this model; did you mean `x`?"),
        "{err}"
    );
    assert!(!std::path::Path::new(&out).exists());
}
