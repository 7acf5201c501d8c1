//! Temporary files left by a killed writer (session 12, `folds` item 6): `motus simulate --out`
//! writes into `.NAME.motus-XXXXXX.tmp` beside `NAME` and renames it when complete
//! (src/cli/atomic.rs), so a `kill -9` during a long run leaves that file. The next write into
//! the directory removes such a file when it is unlocked (its writer is gone) and untouched for
//! ten seconds; any other name, a file a live writer holds, and a fresh one stay.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant, SystemTime};

use common::temp_dir::TempDir;
use common::{example, motus};

/// The name of a motus temporary file in `dir`, if there is one.
fn temporary_in(dir: &Path) -> Option<String> {
    std::fs::read_dir(dir)
        .ok()?
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .find(|n| n.starts_with(".run.csv.motus-") && n.ends_with(".tmp"))
}

/// `path`'s modification time set an hour back (a leftover of an earlier session).
fn backdate(path: &Path) {
    let file = std::fs::File::options().write(true).open(path).expect("open");
    file.set_modified(SystemTime::now() - Duration::from_secs(3600)).expect("set_modified");
}

/// A short run writing `dir/run.csv`: exit code 0.
fn short_run(dir: &TempDir) {
    let out = dir.path("run.csv");
    let (code, _, err) =
        motus(&["simulate", &example("damped-oscillator.toml"), "--t-end", "0.1", "--quiet", "--out", &out]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn a_killed_writers_temporary_is_removed_by_the_next_write() {
    let dir = TempDir::new("atomic-leftovers", "killed");
    let out = dir.path("run.csv");
    // 9e7 rows (under the limit of 1e8): tens of seconds, far longer than the test waits
    let mut child = Command::new(env!("CARGO_BIN_EXE_motus"))
        .args(["simulate", &example("damped-oscillator.toml"), "--t-end", "9000", "--dt", "1e-4", "--quiet"])
        .args(["--interpreter", "--out", &out])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the motus binary");
    let start = Instant::now();
    let leftover = loop {
        if let Some(name) = temporary_in(&dir.0) {
            break name;
        }
        assert!(start.elapsed() < Duration::from_secs(120), "no temporary file: {:?}", dir.names());
        assert!(child.try_wait().expect("wait").is_none(), "motus ended before it was killed");
        std::thread::sleep(Duration::from_millis(20));
    };
    child.kill().expect("SIGKILL");
    child.wait().expect("wait");
    // what a killed run leaves: its temporary file, no half-written run.csv
    assert_eq!(dir.names(), vec![leftover.clone()]);
    // untouched for less than ten seconds: it may be a writer's that has not locked it yet
    short_run(&dir);
    assert_eq!(dir.names(), vec![leftover.clone(), "run.csv".to_string()]);
    backdate(&dir.0.join(&leftover));
    short_run(&dir);
    assert_eq!(dir.names(), vec!["run.csv".to_string()]);
}

#[test]
fn only_unlocked_stale_motus_temporaries_are_removed() {
    let dir = TempDir::new("atomic-leftovers", "names");
    let removed = [".run.csv.motus-Ab3dE9.tmp", ".other.csv.motus-000000.tmp", ".a.motus-zzzzzz.tmp"];
    // a user's files: not the pattern (no dot, no name, 5 or 7 random characters, another
    // character, another ending, another mark)
    let kept = [
        "run.csv.motus-Ab3dE9.tmp",
        ".motus-Ab3dE9.tmp",
        ".run.csv.motus-Ab3dE.tmp",
        ".run.csv.motus-Ab3dE9x.tmp",
        ".run.csv.motus-Ab_dE9.tmp",
        ".run.csv.motus-Ab3dE9.tmp.bak",
        ".run.csv.motus-Ab3dE9.TMP",
        ".run.csv.motis-Ab3dE9.tmp",
        "notes.tmp",
    ];
    for name in removed.iter().chain(&kept) {
        dir.write(name, "a user's text\n");
        backdate(&dir.0.join(name));
    }
    // a live writer's file (it holds the lock), and one just created (not locked yet)
    let live = dir.write(".live.csv.motus-L1ve00.tmp", "");
    backdate(Path::new(&live));
    let held = std::fs::File::open(&live).expect("open");
    held.try_lock().expect("lock");
    dir.write(".fresh.csv.motus-Fresh1.tmp", "");
    short_run(&dir);
    let mut want: Vec<String> = kept.iter().map(|n| n.to_string()).collect();
    want.extend([".live.csv.motus-L1ve00.tmp", ".fresh.csv.motus-Fresh1.tmp", "run.csv"].map(String::from));
    want.sort();
    assert_eq!(dir.names(), want);
    for name in kept {
        assert_eq!(std::fs::read_to_string(dir.0.join(name)).expect("kept"), "a user's text\n", "{name}");
    }
    drop(held);
    // once its writer is gone, the backdated one goes too
    short_run(&dir);
    want.retain(|n| n != ".live.csv.motus-L1ve00.tmp");
    assert_eq!(dir.names(), want);
}
