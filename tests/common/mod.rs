//! Helpers shared by the command-line tests.

// each test crate uses its own subset
#![allow(dead_code)]

pub mod solver_counts;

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
        assert!(got.equivalent(want, &self.positive), "{what}: got {got}, want {want}");
    }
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
