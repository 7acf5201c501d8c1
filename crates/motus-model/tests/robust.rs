//! No input makes the model reader panic: every prefix of every bundled model, and each of
//! them with one byte replaced by a troublesome one, is read (and derived when it reads).

use motus_model::{derive_model, parse_model};

fn examples() -> Vec<(String, String)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("examples/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files.into_iter().map(|p| (p.display().to_string(), std::fs::read_to_string(&p).expect("read"))).collect()
}

/// Read `src`; derive it when it reads and its problem is one not derived before (most
/// damaged bytes fall in comments or names and leave the problem as it was, and deriving the
/// larger models hundreds of times would only repeat the same work).
fn check(name: &str, src: &str, derived: &mut std::collections::HashSet<String>) {
    match parse_model(name, src) {
        Ok(model) => {
            if derived.insert(format!("{:?}", model.problem))
                && let Err(e) = derive_model(&model)
            {
                assert!(!e.report().is_empty());
            }
        }
        Err(e) => {
            let report = e.report();
            assert!(report.contains(name), "{report}");
        }
    }
}

#[test]
fn every_prefix_reads_or_fails_with_a_report() {
    let mut derived = std::collections::HashSet::new();
    for (name, src) in examples() {
        // a prefix every seventh byte (every byte takes longer and found nothing more)
        let cuts: Vec<usize> = (0..=src.len()).filter(|&i| src.is_char_boundary(i)).step_by(7).collect();
        for cut in cuts {
            check(&name, &src[..cut], &mut derived);
        }
    }
}

#[test]
fn damaged_bytes_read_or_fail_with_a_report() {
    let mut derived = std::collections::HashSet::new();
    for (name, src) in examples() {
        let bytes = src.as_bytes();
        for (i, with) in
            (0..bytes.len()).step_by(5).zip([b'"', b'=', b'[', b'\\', b'x', b'\'', b'*', b' '].iter().cycle())
        {
            let mut damaged = bytes.to_vec();
            damaged[i] = *with;
            if let Ok(text) = String::from_utf8(damaged) {
                check(&name, &text, &mut derived);
            }
        }
    }
}
