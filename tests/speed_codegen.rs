//! `motus codegen` hoists the values of the parameters only (issue 16, item 2): besides
//! `rhs(t, y, p, dy)` it writes `rhs_prelude(p, cache)`, run once per parameter values, and
//! `rhs_cached(t, y, p, cache, dy)`, which computes no `sin`, `cos` or quotient of parameters
//! alone and gives `rhs`'s bits (compiled by `cc` and run side by side).

mod common;

use common::{example, motus};

/// The per-call function of `src` (from `void rhs_cached` to the next function).
fn cached_function<'s>(src: &'s str, name: &str) -> &'s str {
    let start = src.find(&format!("void {name}_cached(")).unwrap_or_else(|| panic!("no {name}_cached"));
    let rest = &src[start..];
    &rest[..rest.find("\n}\n").expect("the function ends") + 3]
}

#[test]
fn codegen_prelude_and_cached_functions_give_rhs_bits() {
    for name in ["foucault.toml", "spherical-pendulum.toml", "pendulum-cylindrical.toml"] {
        let (code, src, err) = motus(&["codegen", &example(name), "--lang", "c"]);
        assert_eq!((code, err.as_str()), (0, ""), "{name}");
        let cached = cached_function(&src, "rhs");
        // every parameter is loaded into a local `pN`; none is the whole argument of a function
        // or both sides of a quotient in the per-call code
        for f in ["sin", "cos", "sqrt"] {
            assert!(!cached.contains(&format!("{f}(p")), "{name}: {f} of a parameter per call\n{cached}");
        }
        let quotient = cached.lines().any(|l| {
            l.split(" = ")
                .nth(1)
                .and_then(|v| v.trim_end_matches(';').split_once(" / "))
                .is_some_and(|(a, b)| a.starts_with('p') && b.starts_with('p'))
        });
        assert!(!quotient, "{name}: a quotient of parameters per call\n{cached}");
        let prelude_len: usize = src
            .lines()
            .find_map(|l| l.strip_prefix("#define RHS_CACHE_LEN "))
            .expect("the cache length")
            .parse()
            .expect("a number");
        assert!(prelude_len >= 1, "{name}");
        let n: usize = src
            .lines()
            .find_map(|l| l.strip_prefix("// y = ["))
            .map(|l| l.trim_end_matches(']').split(", ").count())
            .expect("the state list");
        let params: Vec<&str> = src
            .lines()
            .find_map(|l| l.strip_prefix("// p = ["))
            .map(|l| l.trim_end_matches(']').split(", ").map(|a| a.split(" = ").nth(1).unwrap()).collect())
            .expect("the parameter list");
        let main = format!(
            "{src}\n#include <stdio.h>\n#include <stdlib.h>\nint main(int argc, char **argv) {{\n  \
             double y[{n}], p[] = {{{}}}, out[{n}], cache[RHS_CACHE_LEN];\n  (void)argc;\n  \
             for (int i = 0; i < {n}; i++) y[i] = strtod(argv[i + 1], 0);\n  rhs(0.7, y, p, out);\n  \
             for (int i = 0; i < {n}; i++) printf(\"%a \", out[i]);\n  rhs_prelude(p, cache);\n  \
             rhs_cached(0.7, y, p, cache, out);\n  for (int i = 0; i < {n}; i++) printf(\"%a \", out[i]);\n  \
             printf(\"\\n\");\n  return 0;\n}}\n",
            params.join(", ")
        );
        let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!(
            "speed-codegen-{}-{}",
            name.replace('.', "_"),
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("rhs.c"), main).unwrap();
        let status = std::process::Command::new("cc")
            .args(["-O2", "-Wall", "-Werror", "-o"])
            .arg(dir.join("rhs"))
            .arg(dir.join("rhs.c"))
            .arg("-lm")
            .status()
            .expect("cc runs (the test needs a C compiler)");
        assert!(status.success(), "{name}: the exported C compiles");
        for k in 0..3 {
            let y: Vec<String> = (0..n).map(|i| format!("{:?}", 0.3 + 0.17 * (i + k) as f64)).collect();
            let run = std::process::Command::new(dir.join("rhs")).args(&y).output().expect("runs");
            let text = String::from_utf8(run.stdout).unwrap();
            let values: Vec<&str> = text.split_whitespace().collect();
            assert_eq!(values.len(), 2 * n, "{name}: {text}");
            assert_eq!(values[..n], values[n..], "{name} at {y:?}: rhs against rhs_cached");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
