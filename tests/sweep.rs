//! Sweeps (`motus::sweep`, `motus sweep`): grid rows against closed forms, the reuse of a
//! compiled model against fresh runs bit for bit, the same bytes whatever `--jobs`, shards
//! concatenated equal to the whole, seeded random draws, and located errors.

use motus::sweep::{Grid, Plan, Random};
use motus::{Model, Settings};
use std::path::PathBuf;

fn path(relative: &str) -> String {
    format!("{}/{relative}", env!("CARGO_MANIFEST_DIR"))
}

/// `motus ARGS…` in-process: (exit code, stderr).
fn motus(args: &[&str]) -> (u8, String) {
    let mut args: Vec<std::ffi::OsString> = args.iter().map(Into::into).collect();
    args.insert(0, "motus".into());
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = motus::cli::run(args, &mut out, &mut err);
    (code, String::from_utf8_lossy(&err).into_owned())
}

fn temp_dir() -> tempfile::TempDir {
    tempfile::tempdir().expect("a temporary directory")
}

fn out_path(dir: &tempfile::TempDir, name: &str) -> String {
    let p: PathBuf = dir.path().join(name);
    p.to_string_lossy().into_owned()
}

#[test]
fn compiled_is_send_and_sync() {
    fn shared<T: Send + Sync>() {}
    shared::<motus::Compiled>();
    shared::<Plan>();
}

/// The projectile of tests/data/sweep/projectile.toml, (6.35) with R = 0: x'' = 0, y'' = -g,
/// so it lands at t* = 2*v0*sin(alpha)/g, x(t*) = r = v0^2*sin(2*alpha)/g, with the apex
/// v0^2*sin(alpha)^2/(2*g): each row of a grid over alpha and v0 against those.
#[test]
fn projectile_range_at_each_launch_angle_is_the_closed_form() {
    let compiled = Model::load(path("tests/data/sweep/projectile.toml")).unwrap().compile().unwrap();
    let grids = vec![Grid::parse("v0=10,25").unwrap(), Grid::parse("alpha=0.2:1.4:7").unwrap()];
    let plan = Plan::new(&compiled, Settings::default().dt(0.001), grids, vec![], 0).unwrap();
    assert_eq!(plan.len(), 14);
    assert_eq!(plan.states(), ["x", "x'", "y", "y'"]);
    let rows = plan.run_range(0..plan.len(), 2).unwrap();
    let g = 9.81;
    let mut compared = 0;
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row.index, i);
        let (v0, alpha) = (row.values[0], row.values[1]);
        assert_eq!(v0, [10.0, 25.0][i / 7]);
        assert!((alpha - (0.2 + 0.2 * (i % 7) as f64)).abs() < 1e-15);
        let o = row.outcome.as_ref().expect("every launch lands");
        assert_eq!(o.stop.as_ref().unwrap().condition, "y < 0");
        let t_star = 2.0 * v0 * alpha.sin() / g;
        let range = v0 * v0 * (2.0 * alpha).sin() / g;
        let apex = v0 * v0 * alpha.sin().powi(2) / (2.0 * g);
        assert!((o.t - t_star).abs() < 1e-9 * t_star, "t* {} vs {t_star}", o.t);
        assert!((o.state[0] - range).abs() < 1e-9 * range, "range {} vs {range}", o.state[0]);
        assert!(o.state[2].abs() < 1e-9, "lands at y = 0");
        // the rows are 1 ms apart: the apex between two rows is at most g*(0.5 ms)^2/2 higher
        assert!(o.max[0] <= apex + 1e-12 && apex - o.max[0] < 2e-6, "apex {} vs {apex}", o.max[0]);
        assert!(o.min[0] <= 0.0 && o.min[0] > -1e-9, "the launch and landing rows: {}", o.min[0]);
        compared += 1;
    }
    assert_eq!(compared, 14);
}

/// (6.67g): the small-amplitude period of the simple pendulum is tau = 2*pi*sqrt(l/g); from
/// rest at phi0 it first swings back (phi' > 0 again) after tau/2, longer by the factor
/// 1 + phi0^2/16 + 11*phi0^4/3072 + … at a finite amplitude (phi0 = 0.01: 6e-6).
#[test]
fn pendulum_half_period_at_each_length_is_the_small_angle_closed_form() {
    let compiled = Model::load(path("examples/pendulum-cylindrical.toml")).unwrap().compile().unwrap();
    let base = Settings::default().stop_when("phi' > 0").set("phi", 0.01).set("phi'", 0.0);
    let plan = Plan::new(&compiled, base, vec![Grid::parse("l=0.5,1,2,4,8").unwrap()], vec![], 0).unwrap();
    let rows = plan.run_range(0..5, 1).unwrap();
    let (g, phi0) = (9.81f64, 0.01f64);
    for row in &rows {
        let l = row.values[0];
        let half =
            std::f64::consts::PI * (l / g).sqrt() * (1.0 + phi0 * phi0 / 16.0 + 11.0 * phi0.powi(4) / 3072.0);
        let o = row.outcome.as_ref().unwrap();
        assert_eq!(o.stop.as_ref().unwrap().condition, "phi' > 0");
        assert!((o.t - half).abs() < 1e-9 * half, "l = {l}: {} vs {half}", o.t);
        assert!((o.state[0] + phi0).abs() < 1e-9, "at -phi0: {}", o.state[0]);
    }
}

/// A compiled model reused (its tapes and native code kept, the parameters rebound) gives the
/// rows of a fresh derivation and compilation bit for bit, on both engines, also after runs
/// at other values (the parameters are inputs of the tapes, never folded).
#[test]
fn a_reused_compiled_model_gives_the_bits_of_a_fresh_one() {
    let model = Model::load(path("tests/data/sweep/projectile.toml")).unwrap();
    let compiled = model.compile().unwrap();
    let mut compared = 0;
    for native in [true, false] {
        if native && !cfg!(feature = "jit") {
            continue;
        }
        for (v0, alpha, c) in [(20.0, 0.5, 9.81), (7.0, 1.1, 1.62), (20.0, 0.5, 9.81), (3.0, 0.1, 30.0)] {
            let s = Settings::default().native(native).dt(0.01).set("v0", v0).set("alpha", alpha).set("g", c);
            let reused = compiled.simulate(&s).unwrap();
            let fresh = model.simulate(&s).unwrap();
            assert_eq!(reused.names(), fresh.names());
            assert_eq!(reused.names().len(), 6, "t, x, x', y, y', height");
            for name in reused.names() {
                let (a, b) = (reused.column(name).unwrap(), fresh.column(name).unwrap());
                assert_eq!(a.len(), b.len());
                assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()));
            }
            assert_eq!(
                reused.stop.as_ref().map(|s| s.t.to_bits()),
                fresh.stop.as_ref().map(|s| s.t.to_bits())
            );
            compared += 1;
        }
    }
    assert_eq!(compared, if cfg!(feature = "jit") { 8 } else { 4 });
}

fn sweep_args<'a>(out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let model = Box::leak(path("examples/pendulum-cylindrical.toml").into_boxed_str());
    let mut args = vec!["sweep", model, "--grid", "phi=0.1:1.5:5", "--grid", "l=1,2"];
    args.extend(["--random", "m=0.5:2:3", "--seed", "11", "--t-end", "3", "--out", out]);
    args.extend_from_slice(extra);
    args
}

#[test]
fn the_same_bytes_whatever_the_number_of_jobs() {
    let dir = temp_dir();
    for ext in ["csv", "jsonl"] {
        let (one, two) = (out_path(&dir, &format!("one.{ext}")), out_path(&dir, &format!("two.{ext}")));
        assert_eq!(motus(&sweep_args(&one, &["--jobs", "1"])).0, 0);
        assert_eq!(motus(&sweep_args(&two, &["--jobs", "2"])).0, 0);
        let (a, b) = (std::fs::read(&one).unwrap(), std::fs::read(&two).unwrap());
        assert_eq!(a, b, "{ext}");
        let lines = String::from_utf8(a).unwrap().lines().count();
        assert_eq!(lines, 5 * 2 * 3 + usize::from(ext == "csv"));
    }
}

#[test]
fn shards_concatenated_are_the_whole_sweep() {
    let dir = temp_dir();
    for ext in ["csv", "jsonl"] {
        let whole = out_path(&dir, &format!("whole.{ext}"));
        assert_eq!(motus(&sweep_args(&whole, &[])).0, 0);
        // 30 runs in 4 parts: 8, 8, 7, 7
        let mut joined = Vec::new();
        for i in 1..=4 {
            let part = out_path(&dir, &format!("part{i}.{ext}"));
            let shard = format!("{i}/4");
            assert_eq!(motus(&sweep_args(&part, &["--shard", &shard, "--jobs", "2"])).0, 0);
            let bytes = std::fs::read(&part).unwrap();
            let runs = String::from_utf8_lossy(&bytes).lines().count() - usize::from(ext == "csv" && i == 1);
            assert_eq!(runs, if i <= 2 { 8 } else { 7 }, "part {i}");
            joined.extend(bytes);
        }
        assert_eq!(joined, std::fs::read(&whole).unwrap(), "{ext}");
    }
}

#[test]
fn random_draws_are_reproducible_with_the_seed_and_differ_without() {
    let compiled = Model::load(path("examples/pendulum-cylindrical.toml")).unwrap().compile().unwrap();
    let plan = |seed| {
        let randoms = vec![Random::parse("m=0.5:2:200").unwrap(), Random::parse("phi=-1:1:200").unwrap()];
        Plan::new(&compiled, Settings::default().t_end(0.1), vec![], randoms, seed).unwrap()
    };
    let (a, b, c) = (plan(5), plan(5), plan(6));
    let values = |p: &Plan| (0..p.len()).map(|i| p.values(i)).collect::<Vec<_>>();
    assert_eq!(values(&a), values(&b));
    let (va, vc) = (values(&a), values(&c));
    assert!(va.iter().zip(&vc).all(|(x, y)| x[0] != y[0] && x[1] != y[1]), "another seed, other draws");
    assert!(va.iter().all(|v| (0.5..2.0).contains(&v[0]) && (-1.0..1.0).contains(&v[1])));
    // the two variables are independent streams: not the same uniform scaled
    let u0: Vec<f64> = va.iter().map(|v| (v[0] - 0.5) / 1.5).collect();
    let u1: Vec<f64> = va.iter().map(|v| (v[1] + 1.0) / 2.0).collect();
    assert!(u0.iter().zip(&u1).filter(|(x, y)| (*x - *y).abs() < 1e-12).count() == 0);
    let mean = u0.iter().sum::<f64>() / 200.0;
    assert!((mean - 0.5).abs() < 0.1, "uniform draws: mean {mean}");
    // the rows run the drawn values
    let rows = a.run_range(0..3, 2).unwrap();
    for row in &rows {
        assert_eq!(row.values, a.values(row.index));
        assert!(row.outcome.is_ok());
    }
}

#[test]
fn mistakes_are_located_and_a_failing_run_is_a_row() {
    // the axis' text, with a caret under the column of the mistake
    let e = Grid::parse("phi=0.1:x:3").unwrap_err();
    assert_eq!(e.column, 8);
    assert!(e.to_string().contains("column 9: `x` is not a finite number"), "{e}");
    assert!(e.to_string().ends_with("  phi=0.1:x:3\n          ^"), "{e}");
    assert_eq!(Grid::parse("phi=0:1:0").unwrap_err().column, 8);
    assert!(Grid::parse("phi=0:1:0").unwrap_err().message.contains("at least 1"));
    assert_eq!(Grid::parse("phi").unwrap_err().column, 0);
    assert!(Grid::parse("phi=0:1").unwrap_err().message.contains("FROM:TO:COUNT"));
    assert_eq!(Random::parse("c=2:1:10").unwrap_err().column, 4);

    let dir = temp_dir();
    let out = out_path(&dir, "s.csv");
    let model = path("examples/pendulum-cylindrical.toml");
    let (code, err) = motus(&["sweep", &model, "--grid", "lenght=1,2", "--out", &out]);
    assert_eq!(code, 1);
    assert!(
        err.contains("`lenght` is neither a parameter") && err.contains("the names are m, g, l, phi, phi'"),
        "{err}"
    );
    let (code, err) = motus(&["sweep", &model, "--grid", "l=1:2:0", "--out", &out]);
    assert_eq!(code, 1);
    assert!(err.contains("--grid l=1:2:0: column 7: the number of values must be at least 1"), "{err}");
    let (code, err) = motus(&["sweep", &model, "--grid", "l=1,2", "--shard", "3/2", "--out", &out]);
    assert_eq!(code, 1);
    assert!(err.contains("--shard 3/2: part 3 of 2 does not exist"), "{err}");
    let (code, err) = motus(&["sweep", &model, "--grid", "l=1,2", "--out", &out_path(&dir, "s.txt")]);
    assert_eq!(code, 2);
    assert!(err.contains("must end in .csv or .jsonl"), "{err}");
    let (code, err) = motus(&["sweep", &model, "--random", "m=1:2:3", "--random", "g=1:2:4", "--out", &out]);
    assert_eq!(code, 1);
    assert!(err.contains("--random g=1:2:4: column 7: 4 draws, but the first --random has 3"), "{err}");
    assert!(!std::path::Path::new(&out).exists(), "nothing written on a mistake");

    // l = 0 divides by zero: that run's row says why, the others run
    let (code, err) = motus(&["sweep", &model, "--grid", "l=1,0,2", "--t-end", "1", "--out", &out]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("1 of 3 runs failed"), "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "run,l,stop,t,final_phi,final_phi',steps,error");
    assert!(lines[1].starts_with("0,1.0,t_end,1.0,") && lines[1].ends_with(','), "{}", lines[1]);
    assert!(lines[2].starts_with("1,0.0,failed,,,,,") && lines[2].split(",").count() == 8, "{}", lines[2]);
    assert!(lines[2].contains("the right-hand side is not finite at t = 0"), "{}", lines[2]);
    assert!(lines[3].starts_with("2,2.0,t_end,1.0,"), "{}", lines[3]);
}
