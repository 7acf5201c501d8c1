//! Helpers shared by the command-line tests.

/// Run the command line in-process; returns (exit code, stdout, stderr).
pub fn motus(args: &[&str]) -> (u8, String, String) {
    let mut argv: Vec<std::ffi::OsString> = vec!["motus".into()];
    argv.extend(args.iter().map(Into::into));
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = motus::cli::run(argv, &mut out, &mut err);
    (code, String::from_utf8(out).expect("utf-8"), String::from_utf8(err).expect("utf-8"))
}

/// An example's path relative to the package root (the tests' working directory), so that
/// outputs do not depend on where the repository is.
#[allow(dead_code)] // each test crate uses its own subset
pub fn example(name: &str) -> String {
    format!("examples/{name}")
}
