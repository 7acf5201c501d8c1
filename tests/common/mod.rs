//! Helpers shared by the command-line tests.

// each test crate uses its own subset
#![allow(dead_code)]

pub mod solver_counts;
pub mod temp_dir;
pub mod xorshift;

use motus::expr::{Assumptions, Expr, Symbol, parse};

/// Run the command line in-process; returns (exit code, stdout, stderr).
pub fn motus(args: &[&str]) -> (u8, String, String) {
    let mut argv: Vec<std::ffi::OsString> = vec!["motus".into()];
    argv.extend(args.iter().map(Into::into));
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = motus::cli::run(argv, &mut out, &mut err);
    (code, String::from_utf8(out).expect("utf-8"), String::from_utf8(err).expect("utf-8"))
}

/// Every bundled model file (`examples/*.toml`), sorted, relative to the package root.
pub fn bundled_models() -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir("examples")
        .expect("examples/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

/// An example's path relative to the package root (the tests' working directory), so that
/// outputs do not depend on where the repository is.
pub fn example(name: &str) -> String {
    format!("examples/{name}")
}

pub fn p(s: &str) -> Expr {
    parse(s).unwrap_or_else(|e| panic!("{s}: {e:?}"))
}

/// A chapter equation written in the chapter's symbols, then `subs` applied (`theta` → `phi`,
/// `p` → `sqrt(g/l)`, …).
pub fn chapter(s: &str, subs: &[(&str, &str)]) -> Expr {
    let mut e = p(s);
    for (name, by) in subs {
        let sym = parse(name).ok().and_then(|x| x.symbols().first().copied()).expect("a symbol");
        e = e.subs(sym, &p(by));
    }
    e
}

/// The derivation of one example, from the JSON output: parameters, equations by coordinate,
/// reactions by name.
pub struct Derived {
    pub positive: Assumptions,
    pub equations: Vec<(String, Expr)>,
    pub reactions: Vec<(String, Expr)>,
}

impl Derived {
    pub fn eq(&self, coordinate: &str) -> &Expr {
        &self.equations.iter().find(|(c, _)| c == coordinate).unwrap_or_else(|| panic!("no {coordinate}''")).1
    }

    pub fn reaction(&self, name: &str) -> &Expr {
        &self.reactions.iter().find(|(c, _)| c == name).unwrap_or_else(|| panic!("no reaction {name}")).1
    }

    pub fn assert_equiv(&self, got: &Expr, want: &Expr, what: &str) {
        assert_equiv(got, want, &self.positive, what);
    }
}

/// `got` and `want` are the same expression: by the normal form (exact, but the derivation's
/// own machinery) and, independently of it, by their values at random points
/// ([`numeric_agreement`]), so that a normal-form bug that equates different expressions fails.
#[track_caller]
pub fn assert_equiv(got: &Expr, want: &Expr, positive: &Assumptions, what: &str) {
    assert!(got.equivalent(want, positive), "{what}: got {got}, want {want}");
    if let Err(e) = numeric_agreement(got, want, positive) {
        panic!("{what}: the normal form says got {got} = want {want}, their values do not: {e}");
    }
}

/// Points at which [`numeric_agreement`] compared values, and points it skipped.
#[derive(Debug, PartialEq, Eq)]
pub struct Agreement {
    pub compared: usize,
    pub skipped: usize,
}

/// Points compared by [`numeric_agreement`] (when the expressions have symbols), out of at
/// most [`MAX_POINTS`] drawn.
pub const MIN_COMPARED: usize = 12;
pub const MAX_POINTS: usize = 64;

/// `a` and `b` evaluated in f64 (`Expr::eval_with_error`, which shares no code with the normal
/// form) at points drawn by a fixed-seed generator: each symbol in `[0.25, 2]`, with a random
/// sign unless `positive` declares it positive (away from 0, where the chapter's expressions have
/// their poles, and of the size of their parameters). A point where either side has no value (or
/// none f64 can bound: a divisor within its rounding error of zero) is skipped and counted; the
/// others must agree to their error bounds plus 1e-9 of the larger magnitude. Err on a
/// disagreement, or when fewer than [`MIN_COMPARED`] points could be compared.
pub fn numeric_agreement(a: &Expr, b: &Expr, positive: &Assumptions) -> Result<Agreement, String> {
    let mut symbols = a.symbols();
    symbols.extend(b.symbols());
    symbols.sort();
    symbols.dedup();
    // splitmix64: deterministic, and no dependency
    let mut state = 0x6f72_6163_6c65_7321_u64;
    let mut unit = move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    // without symbols one point is all there is
    let (wanted, draws) = if symbols.is_empty() { (1, 1) } else { (MIN_COMPARED, MAX_POINTS) };
    let mut n = Agreement { compared: 0, skipped: 0 };
    for _ in 0..draws {
        if n.compared == wanted {
            break;
        }
        let point: Vec<(Symbol, f64)> = symbols
            .iter()
            .map(|&s| {
                let magnitude = 0.25 + 1.75 * unit();
                let negative = !positive.is_positive(s) && unit() < 0.5;
                (s, if negative { -magnitude } else { magnitude })
            })
            .collect();
        let env = |s: Symbol| point.iter().find(|(x, _)| *x == s).map(|(_, v)| *v);
        let (Ok((va, ea)), Ok((vb, eb))) = (a.eval_with_error(&env), b.eval_with_error(&env)) else {
            n.skipped += 1;
            continue;
        };
        if (va - vb).abs() > 16.0 * (ea + eb) + 1e-9 * va.abs().max(vb.abs()) {
            return Err(format!("{a} = {va:e} (± {ea:e}) but {b} = {vb:e} (± {eb:e}) at {point:?}"));
        }
        n.compared += 1;
    }
    if n.compared < wanted {
        return Err(format!(
            "only {} of {} points compared (both sides defined), {wanted} needed",
            n.compared,
            n.compared + n.skipped
        ));
    }
    Ok(n)
}

/// Derive an example through the command line (JSON) and read the result back. The
/// parameters are positive, as the model declares them, except those declared otherwise.
pub fn derive(name: &str, positive: &[&str]) -> Derived {
    let (code, out, err) = motus(&["derive", &example(name), "--format", "json"]);
    assert_eq!((code, err.as_str()), (0, ""), "{name}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let list = |key: &str, a: &str, b: &str| -> Vec<(String, Expr)> {
        v[key]
            .as_array()
            .expect("array")
            .iter()
            .map(|e| (e[a].as_str().unwrap().to_owned(), p(e[b].as_str().unwrap())))
            .collect()
    };
    Derived {
        positive: Assumptions::positive(positive.iter().map(|s| Symbol::new(s))),
        equations: list("equations", "coordinate", "rhs"),
        reactions: list("reactions", "name", "expr"),
    }
}

/// The text output of an example, which must succeed.
pub fn text(name: &str, extra: &[&str]) -> String {
    let path = example(name);
    let mut args = vec!["derive", path.as_str()];
    args.extend(extra);
    let (code, out, err) = motus(&args);
    assert_eq!((code, err.as_str()), (0, ""), "{name}");
    out
}

/// Whether `stderr` is exactly `simulate`'s note that the stop condition `condition` ended the
/// run (the rule of docs/model-format.md "Why a run stopped"); the time there, if so.
pub fn stop_note(stderr: &str, condition: &str) -> Option<f64> {
    let rest = stderr.strip_prefix("note: stopped at t = ")?;
    let (t, rest) = rest.split_once(": ")?;
    (rest == format!("\"{condition}\" became true\n")).then_some(())?;
    t.parse().ok()
}
