//! `motus new`, `motus completions`, `motus man`: the templates derive the equations written
//! out by hand below and simulate; the generated shell and man files name every subcommand.

use std::path::Path;
use std::process::{Command, Output};

fn motus(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_motus")).args(args).current_dir(dir).output().unwrap()
}

fn stdout(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The equations each template derives, written out from its forces by hand: a projectile
/// with linear drag, m a = -m g j - c v; the simple pendulum of (6.67b),
/// phi'' = -(g/l) sin(phi) with T = m (l phi'^2 + g cos(phi)) (6.67c); the spherical pendulum,
/// (6.5) with r = l; the bead on a circular wire, s'' = -g sin(s/l) in s = l theta.
const EXPECTED: [(&str, &[&str]); 4] = [
    ("cartesian", &["x'' = -c*x'/m", "y'' = -c*y'/m - g"]),
    ("cylindrical", &["phi'' = -g*sin(phi)/l", "T = m*(l*phi'^2 + g*cos(phi))"]),
    (
        "spherical",
        &[
            "theta'' = (phi'^2*cos(theta) - g/l)*sin(theta)",
            "phi'' = -2*phi'*theta'*cos(theta)/sin(theta)",
            "T = m*(l*(theta'^2 + phi'^2*sin(theta)^2) + g*cos(theta))",
        ],
    ),
    ("intrinsic", &["s'' = -g*sin(s/l)", "N = m*(s'^2/l + g*cos(s/l))"]),
];

/// The last row of a CSV trajectory.
fn last_row(csv: &str) -> Vec<f64> {
    csv.lines().last().unwrap().split(',').map(|v| v.parse().unwrap()).collect()
}

#[test]
fn every_template_derives_and_simulates() {
    let dir = tempfile::tempdir().unwrap();
    let mut ends = Vec::new();
    for (system, equations) in EXPECTED {
        let name = format!("my_{system}-model");
        let said = stdout(&motus(&["new", &name, "--system", system], dir.path()));
        let file = format!("{name}.toml");
        assert_eq!(said.trim(), format!("wrote {file}"));
        let text = std::fs::read_to_string(dir.path().join(&file)).unwrap();
        assert!(text.contains(&format!("name = \"my {system} model\"")), "{text}");
        assert!(text.lines().filter(|l| l.trim_start().starts_with('#')).count() >= 5, "commented: {text}");
        let derived = stdout(&motus(&["derive", &file], dir.path()));
        for e in equations {
            assert!(derived.lines().any(|l| l.trim() == *e), "{system}: `{e}` not in\n{derived}");
        }
        let csv = stdout(&motus(&["simulate", &file], dir.path()));
        let row = last_row(&csv);
        assert!(row.iter().all(|v| v.is_finite()), "{system}: {row:?}");
        ends.push(row);
    }
    // the projectile (columns t, x, x', y, y') stops on landing (stop_when = "y < 0") before
    // t_end = 3, where x has its closed form under linear drag: x = (m x0'/c)(1 - e^(-c t/m))
    // with m = 1, c = 0.1, x0' = 10
    let p = &ends[0];
    assert!(p[0] < 3.0 && p[3].abs() < 1e-9, "{p:?}");
    let x = 100.0 * (1.0 - (-0.1 * p[0]).exp());
    assert!((p[1] - x).abs() < 1e-6, "x = {} at t = {}, closed form {x}", p[1], p[0]);
    // the pendulum on a rod (cylindrical, phi) and the bead on a circular wire (intrinsic,
    // s = l phi, l = 1) start alike: the same motion
    let (pendulum, bead) = (&ends[1], &ends[3]);
    assert_eq!(pendulum[0], 10.0);
    for k in 0..4 {
        assert!((pendulum[k] - bead[k]).abs() < 1e-6, "column {k}: {pendulum:?} against {bead:?}");
    }
    // the report runs on a template too
    stdout(&motus(&["report", "my_cylindrical-model.toml", "-o", "r.html"], dir.path()));
}

#[test]
fn new_never_overwrites() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("mine.toml"), "kept").unwrap();
    let o = motus(&["new", "mine"], dir.path());
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("exists already"));
    assert_eq!(std::fs::read_to_string(dir.path().join("mine.toml")).unwrap(), "kept");
    let o = motus(&["new", "x", "--system", "polar"], dir.path());
    assert_eq!(o.status.code(), Some(2), "an unknown system is a usage error");
}

const SUBCOMMANDS: [&str; 10] =
    ["derive", "simplify", "simulate", "codegen", "analyze", "report", "new", "schema", "completions", "man"];

#[test]
fn completions_name_every_subcommand() {
    let dir = tempfile::tempdir().unwrap();
    for shell in ["bash", "zsh", "fish"] {
        let script = stdout(&motus(&["completions", shell], dir.path()));
        for sub in SUBCOMMANDS {
            assert!(script.contains(sub), "{shell}: no `{sub}`");
        }
        assert!(script.contains("--plot-vars"), "{shell}: the flags of simulate");
    }
    let bash = stdout(&motus(&["completions", "bash"], dir.path()));
    // the script is valid bash
    let path = dir.path().join("motus.bash");
    std::fs::write(&path, &bash).unwrap();
    let check = Command::new("bash").arg("-n").arg(&path).output().expect("bash runs");
    assert!(check.status.success(), "{}", String::from_utf8_lossy(&check.stderr));
}

#[test]
fn man_page_has_every_subcommand() {
    let dir = tempfile::tempdir().unwrap();
    let man = stdout(&motus(&["man"], dir.path()));
    assert!(man.starts_with(".ie") || man.contains(".TH motus 1"), "roff");
    for sub in SUBCOMMANDS {
        assert!(man.contains(&format!(".TH motus-{sub} ")), "no page for {sub}");
    }
}
