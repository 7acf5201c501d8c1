//! `motus codegen --lang c --header FILE.h`: the declarations of the generated C, for the
//! callers' own files. The header holds the model's comment lines (state, parameter and
//! reaction layout, the parameters' values), an include guard named after the file, the
//! layout's sizes (`PREFIX_N_STATES`, `PREFIX_N_PARAMETERS`, `PREFIX_N_REACTIONS`), each
//! function's cache length (`PREFIX_RHS_CACHE_LEN`, the same definition as the source's, which
//! C allows twice) and a prototype of every function the source defines with external linkage.

use super::{Generated, Target};
use motus_expr::print::escape::{code_comment, visible};
use std::path::Path;

/// The name the source includes: the header's file name, which must be a plain `NAME.h` (it
/// is written inside `#include "…"`, and names the include guard).
pub fn include_name(path: &Path) -> Result<String, String> {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let plain = name.ends_with(".h")
        && name.len() > 2
        && name.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    if plain {
        Ok(name.to_owned())
    } else {
        Err(format!(
            "error: --header {}: not a plain C header name\n  hint: a file name of ASCII letters, digits, `_`, `-` and `.` ending in `.h` (e.g. --header foucault.h)\n",
            visible(&path.display().to_string())
        ))
    }
}

/// The include guard of `name`: `MOTUS_` and its upper-case letters and digits, `_` for the
/// rest (`foucault-rhs.h` → `MOTUS_FOUCAULT_RHS_H`).
fn guard(name: &str) -> String {
    let body: String =
        name.chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_uppercase() } else { '_' }).collect();
    format!("MOTUS_{body}")
}

/// The header's text for the source `g`, named `name`.
pub fn header(g: &Generated, target: &Target, name: &str) -> String {
    let guard = guard(name);
    let upper = |base: &str| target.name(base).to_ascii_uppercase();
    let mut s = String::new();
    for line in &g.about {
        s.push_str(&format!("/* {} */\n", code_comment(line)));
    }
    s.push_str(&format!(
        "/* The declarations of the C source that includes this header. Every array is of doubles:\n   \
         y (the state, {n} values, in the order above), p (the parameters, {np} values, in the order\n   \
         above), out / dy (written by the function), cache (written by NAME_prelude(p, cache) once per\n   \
         parameter values, read by NAME_cached, which gives NAME's results bit for bit). */\n",
        n = size(g, "N_STATES"),
        np = size(g, "N_PARAMETERS"),
    ));
    s.push_str(&format!("#ifndef {guard}\n#define {guard}\n\n"));
    for (what, value) in &g.sizes {
        s.push_str(&format!("#define {} {value}\n", upper(what)));
    }
    for t in &g.tapes {
        let f = &t.name;
        s.push_str(&format!(
            "\n#define {}_CACHE_LEN {}\nvoid {f}(double t, const double *y, const double *p, double *out);\n\
             void {f}_prelude(const double *p, double *cache);\n\
             void {f}_cached(double t, const double *y, const double *p, const double *cache, double *out);\n",
            f.to_ascii_uppercase(),
            t.cache_len
        ));
    }
    for p in &g.prototypes {
        s.push_str(&format!("\n{p};\n"));
    }
    s.push_str(&format!("\n#endif /* {guard} */\n"));
    s
}

fn size(g: &Generated, what: &str) -> usize {
    g.sizes.iter().find(|(w, _)| *w == what).map(|(_, v)| *v).unwrap_or(0)
}
