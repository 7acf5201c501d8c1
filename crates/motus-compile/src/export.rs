//! Source export: the tape as straight-line Rust or C, one variable per instruction, for
//! `motus codegen` and for users who want the right-hand side in their own build.
//!
//! The code computes exactly what the interpreter computes, in the same order: the same
//! operations on the same constants (written as the shortest literals that round-trip), so
//! its results differ from the interpreter's only where the target's math library does (and
//! `powi` above the inline powers, which C writes as `pow(x, n)`).
//!
//! [`Tape::to_rust_with_prelude`] and [`Tape::to_c_with_prelude`] add the same computation in
//! two parts: `NAME_prelude(p, cache)`, the tape's prelude (the values of the parameters only),
//! for the caller to run once per parameter values, and `NAME_cached(t, y, p, cache, out)`, the
//! rest, which reads them; no compiler can hoist those values out of a function called again and
//! again, and in a right-hand side they are often the costly part (`sin(lambda)`).
//!
//! Symbol names appear only in comments, escaped by [`code_comment`] (a `Symbol` can be made
//! from any string); everything else the code contains is generated here.

use std::fmt::Write;

use motus_expr::print::escape::code_comment;

use crate::CompileError;
use crate::tape::{InputSlot, Op, Tape};

#[derive(Clone, Copy, PartialEq, Eq)]
enum Lang {
    Rust,
    C,
}

/// Which function of a tape to write.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Part {
    /// `name(t, y, p, out)`: every instruction.
    Full,
    /// `name_prelude(p, cache)`: the instructions of the parameters only, into `cache`.
    Prelude,
    /// `name_cached(t, y, p, cache, out)`: the others, the prelude's values read from `cache`.
    Cached,
}

impl Tape {
    /// The tape as a Rust function
    /// `pub fn fn_name(t: f64, y: &[f64], p: &[f64], out: &mut [f64])`, which panics if a
    /// slice has not the tape's length. An error if `fn_name` is not an identifier.
    pub fn to_rust(&self, fn_name: &str) -> Result<String, CompileError> {
        self.export(fn_name, Lang::Rust, Part::Full)
    }

    /// The tape as a C function
    /// `void fn_name(double t, const double *y, const double *p, double *out)`, preceded by
    /// `#include <math.h>`. An error if `fn_name` is not an identifier.
    pub fn to_c(&self, fn_name: &str) -> Result<String, CompileError> {
        self.export(fn_name, Lang::C, Part::Full)
    }

    /// [`Tape::to_rust`]'s function, then the same computation in two parts, so that the values
    /// of the parameters only (`sin(lambda)`, `g/l`) are computed once per parameter values
    /// rather than at every call: `pub const FN_NAME_CACHE_LEN: usize`,
    /// `pub fn fn_name_prelude(p: &[f64], cache: &mut [f64])` and
    /// `pub fn fn_name_cached(t: f64, y: &[f64], p: &[f64], cache: &[f64], out: &mut [f64])`
    /// (the same `p` as the prelude's), whose outputs are `fn_name`'s bit for bit.
    pub fn to_rust_with_prelude(&self, fn_name: &str) -> Result<String, CompileError> {
        let mut src = self.export(fn_name, Lang::Rust, Part::Full)?;
        src.push_str(&format!(
            "\n/// Number of values of `{fn_name}_prelude`.\npub const {}_CACHE_LEN: usize = {};\n\n",
            fn_name.to_ascii_uppercase(),
            self.prelude.len()
        ));
        src.push_str(&self.export(fn_name, Lang::Rust, Part::Prelude)?);
        src.push('\n');
        src.push_str(&self.export(fn_name, Lang::Rust, Part::Cached)?);
        Ok(src)
    }

    /// [`Tape::to_c`]'s function, then the same computation in two parts, as
    /// [`Tape::to_rust_with_prelude`]: `#define FN_NAME_CACHE_LEN` (at least 1, so that an array
    /// of that length is valid C), `void fn_name_prelude(const double *p, double *cache)` and
    /// `void fn_name_cached(double t, const double *y, const double *p, const double *cache,
    /// double *out)`.
    pub fn to_c_with_prelude(&self, fn_name: &str) -> Result<String, CompileError> {
        let mut src = self.export(fn_name, Lang::C, Part::Full)?;
        src.push_str(&format!(
            "\n/* Number of values of {fn_name}_prelude (at least 1). */\n#define {}_CACHE_LEN {}\n\n",
            fn_name.to_ascii_uppercase(),
            self.prelude.len().max(1)
        ));
        src.push_str(&self.export(fn_name, Lang::C, Part::Prelude)?);
        src.push('\n');
        src.push_str(&self.export(fn_name, Lang::C, Part::Cached)?);
        Ok(src)
    }

    fn export(&self, fn_name: &str, lang: Lang, part: Part) -> Result<String, CompileError> {
        let identifier = fn_name.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && fn_name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !identifier {
            return Err(CompileError::InvalidName(fn_name.to_owned()));
        }
        let (ny, np, no, nc) = (self.n_states(), self.n_parameters(), self.n_outputs(), self.prelude.len());
        let list =
            |names: &[motus_expr::Symbol]| names.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ");
        let mut src = String::new();
        let about = code_comment(&format!(
            "Generated by motus from a tape of {} instructions: {no} outputs of t = {}, y = [{}], p = [{}].",
            self.prelude.len() + self.instrs.len(),
            self.inputs.time,
            list(&self.inputs.states),
            list(&self.inputs.parameters)
        ));
        let w = &mut src;
        match (lang, part) {
            (Lang::Rust, Part::Full) => {
                let _ = writeln!(w, "/// {about}");
                let _ = writeln!(w, "#[allow(clippy::all)]");
                let _ = writeln!(w, "pub fn {fn_name}(t: f64, y: &[f64], p: &[f64], out: &mut [f64]) {{");
                let _ = writeln!(
                    w,
                    "    assert!(y.len() == {ny} && p.len() == {np} && out.len() == {no}, \"{fn_name}: \
                     expected {ny} states, {np} parameters and {no} outputs\");"
                );
            }
            (Lang::Rust, Part::Prelude) => {
                let _ = writeln!(
                    w,
                    "/// The values of `{fn_name}` that depend on the parameters only, for \
                     `{fn_name}_cached`: once per parameter values."
                );
                let _ = writeln!(w, "#[allow(clippy::all)]");
                let _ = writeln!(w, "pub fn {fn_name}_prelude(p: &[f64], cache: &mut [f64]) {{");
                let _ = writeln!(
                    w,
                    "    assert!(p.len() == {np} && cache.len() == {nc}, \"{fn_name}_prelude: \
                     expected {np} parameters and {nc} cached values\");"
                );
            }
            (Lang::Rust, Part::Cached) => {
                let _ = writeln!(
                    w,
                    "/// `{fn_name}` with the values of `{fn_name}_prelude(p, cache)` (the same `p`), \
                     the same bits."
                );
                let _ = writeln!(w, "#[allow(clippy::all)]");
                let _ = writeln!(
                    w,
                    "pub fn {fn_name}_cached(t: f64, y: &[f64], p: &[f64], cache: &[f64], out: &mut [f64]) {{"
                );
                let _ = writeln!(
                    w,
                    "    assert!(y.len() == {ny} && p.len() == {np} && cache.len() == {nc} && out.len() == {no}, \
                     \"{fn_name}_cached: expected {ny} states, {np} parameters, {nc} cached values and {no} \
                     outputs\");"
                );
            }
            (Lang::C, Part::Full) => {
                let _ = writeln!(w, "#include <math.h>\n\n/* {about} */");
                let _ =
                    writeln!(w, "void {fn_name}(double t, const double *y, const double *p, double *out) {{");
            }
            (Lang::C, Part::Prelude) => {
                let _ = writeln!(
                    w,
                    "/* The values of {fn_name} that depend on the parameters only, for {fn_name}_cached: \
                     once per parameter values. */"
                );
                let _ = writeln!(w, "void {fn_name}_prelude(const double *p, double *cache) {{");
            }
            (Lang::C, Part::Cached) => {
                let _ = writeln!(
                    w,
                    "/* {fn_name} with the values of {fn_name}_prelude(p, cache) (the same p), the same bits. */"
                );
                let _ = writeln!(
                    w,
                    "void {fn_name}_cached(double t, const double *y, const double *p, const double *cache, \
                     double *out) {{"
                );
            }
        }
        // the prelude's values in the cached body: the slot of each, by its index in the cache
        let cached: std::collections::HashMap<u32, usize> = match part {
            Part::Cached => self.prelude.iter().enumerate().map(|(k, i)| (i.dst, k)).collect(),
            Part::Full | Part::Prelude => Default::default(),
        };
        // each slot's current name: inputs (and cached values) are loaded into locals where
        // first used
        let mut names: Vec<Option<String>> = vec![None; self.slot_count()];
        let mut used = [false; 4];
        let mut body = String::new();
        let mut operand = |slot: u32, names: &mut Vec<Option<String>>, body: &mut String| -> String {
            if let Some(n) = &names[slot as usize] {
                return n.clone();
            }
            if let Some(c) = self.const_slot(slot) {
                return literal(c, lang);
            }
            let (name, load, what) = match (self.input_slot(slot), cached.get(&slot)) {
                (Some(InputSlot::Time), _) => {
                    used[0] = true;
                    ("t".to_owned(), None, self.inputs.time.to_string())
                }
                (Some(InputSlot::State(i)), _) => {
                    used[1] = true;
                    (format!("y{i}"), Some(format!("y[{i}]")), self.inputs.states[i].to_string())
                }
                (Some(InputSlot::Parameter(i)), _) => {
                    used[2] = true;
                    (format!("p{i}"), Some(format!("p[{i}]")), self.inputs.parameters[i].to_string())
                }
                (None, Some(&k)) => {
                    used[3] = true;
                    (format!("v{k}"), Some(format!("cache[{k}]")), "parameters only".to_owned())
                }
                (None, None) => unreachable!("every temporary is written before it is read"),
            };
            if let Some(load) = load {
                let what = code_comment(&what);
                let _ = match lang {
                    Lang::Rust => writeln!(body, "    let {name} = {load}; // {what}"),
                    Lang::C => writeln!(body, "    const double {name} = {load}; /* {what} */"),
                };
            }
            names[slot as usize] = Some(name.clone());
            name
        };
        let (first, instrs): (usize, Vec<_>) = match part {
            Part::Full => (0, self.all_instructions().collect()),
            Part::Prelude => (0, self.prelude.iter().collect()),
            Part::Cached => (self.prelude.len(), self.instrs.iter().collect()),
        };
        for (k, i) in instrs.into_iter().enumerate() {
            let k = first + k;
            let a = operand(i.a, &mut names, &mut body);
            let b = if i.op.arity() == 2 { operand(i.b, &mut names, &mut body) } else { String::new() };
            let value = match lang {
                Lang::Rust => rust_op(i.op, &a, &b),
                Lang::C => c_op(i.op, &a, &b),
            };
            let name = format!("v{k}");
            let _ = match lang {
                Lang::Rust => writeln!(body, "    let {name} = {value};"),
                Lang::C => writeln!(body, "    const double {name} = {value};"),
            };
            if part == Part::Prelude {
                let _ = writeln!(body, "    cache[{k}] = {name};");
            }
            names[i.dst as usize] = Some(name);
        }
        if part != Part::Prelude {
            for (k, slot) in self.outputs.iter().enumerate() {
                let v = match self.const_slot(*slot) {
                    // a whole right-hand side needs no parentheses
                    Some(c) => literal(c, lang).trim_start_matches('(').trim_end_matches(')').to_owned(),
                    None => operand(*slot, &mut names, &mut body),
                };
                let _ = writeln!(body, "    out[{k}] = {v};");
            }
        }
        // silence unused parameters (Rust's asserts read every slice)
        let arguments: &[&str] = match part {
            Part::Full => &["t", "y", "p"],
            Part::Prelude => &["", "", "p", "cache"],
            Part::Cached => &["t", "y", "p", "cache"],
        };
        let unused: Vec<&str> =
            arguments.iter().zip(used).filter(|(n, u)| !n.is_empty() && !u).map(|(n, _)| *n).collect();
        match lang {
            Lang::Rust if part == Part::Prelude || used[0] => {}
            Lang::Rust => {
                let _ = writeln!(w, "    let _ = t;");
            }
            Lang::C => {
                for n in unused {
                    // the prelude writes its cache even when it reads nothing
                    if !(part == Part::Prelude && n == "cache" && nc > 0) {
                        let _ = writeln!(w, "    (void){n};");
                    }
                }
                // a tape of no outputs (a prescribed motion's right-hand side) writes no `out`
                if part != Part::Prelude && no == 0 {
                    let _ = writeln!(w, "    (void)out;");
                }
            }
        }
        src.push_str(&body);
        src.push_str("}\n");
        Ok(src)
    }
}

/// The shortest literal that reads back as `c`.
fn literal(c: f64, lang: Lang) -> String {
    match lang {
        Lang::Rust if c.is_nan() => "f64::NAN".to_owned(),
        Lang::Rust if c == f64::INFINITY => "f64::INFINITY".to_owned(),
        Lang::Rust if c == f64::NEG_INFINITY => "f64::NEG_INFINITY".to_owned(),
        Lang::C if c.is_nan() => "NAN".to_owned(),
        Lang::C if c == f64::INFINITY => "INFINITY".to_owned(),
        Lang::C if c == f64::NEG_INFINITY => "(-INFINITY)".to_owned(),
        // `{:?}` always has a `.` or an exponent: `2.0`, `1e20`, `-0.5`
        Lang::Rust if c.is_sign_negative() => format!("({c:?}_f64)"),
        Lang::Rust => format!("{c:?}_f64"),
        Lang::C if c.is_sign_negative() => format!("({c:?})"),
        Lang::C => format!("{c:?}"),
    }
}

fn rust_op(op: Op, a: &str, b: &str) -> String {
    let method = match op {
        Op::Add => return format!("{a} + {b}"),
        Op::Sub => return format!("{a} - {b}"),
        Op::Mul => return format!("{a} * {b}"),
        Op::Div => return format!("{a} / {b}"),
        Op::Neg => return format!("-{a}"),
        Op::Powf => return format!("{a}.powf({b})"),
        Op::Atan2 => return format!("{a}.atan2({b})"),
        Op::PowOdd => return format!("if {a} < 0.0 {{ -(-{a}).powf({b}) }} else {{ {a}.powf({b}) }}"),
        Op::PowEven => return format!("if {a} < 0.0 {{ (-{a}).powf({b}) }} else {{ {a}.powf({b}) }}"),
        Op::Sign => return format!("if {a} > 0.0 {{ 1.0_f64 }} else if {a} < 0.0 {{ -1.0 }} else {{ 0.0 }}"),
        Op::Powi(n) => return format!("{a}.powi({n})"),
        Op::Step => {
            return format!(
                "if {a} > 0.0 {{ 1.0_f64 }} else if {a} < 0.0 {{ 0.0 }} else if {a} == 0.0 {{ 0.5 }} else {{ f64::NAN }}"
            );
        }
        Op::Min => return format!("{a}.min({b})"),
        Op::Max => return format!("{a}.max({b})"),
        Op::Less => return format!("if {a} < {b} {{ 1.0_f64 }} else {{ 0.0 }}"),
        Op::LessEq => return format!("if {a} <= {b} {{ 1.0_f64 }} else {{ 0.0 }}"),
        Op::Pick => return format!("if {a} != 0.0 {{ {b} }} else {{ 0.0 }}"),
        Op::PickElse => return format!("if {a} != 0.0 {{ 0.0 }} else {{ {b} }}"),
        Op::NanIfAbove => return format!("if {a} > 0.0 {{ f64::NAN }} else {{ {b} }}"),
        Op::NanIfBelow => return format!("if {a} < 0.0 {{ f64::NAN }} else {{ {b} }}"),
        Op::Sqrt => "sqrt",
        Op::Cbrt => "cbrt",
        Op::Abs => "abs",
        Op::Sin => "sin",
        Op::Cos => "cos",
        Op::Tan => "tan",
        Op::Asin => "asin",
        Op::Acos => "acos",
        Op::Atan => "atan",
        Op::Sinh => "sinh",
        Op::Cosh => "cosh",
        Op::Tanh => "tanh",
        Op::Exp => "exp",
        Op::Ln => "ln",
    };
    format!("{a}.{method}()")
}

fn c_op(op: Op, a: &str, b: &str) -> String {
    let func = match op {
        Op::Add => return format!("{a} + {b}"),
        Op::Sub => return format!("{a} - {b}"),
        Op::Mul => return format!("{a} * {b}"),
        Op::Div => return format!("{a} / {b}"),
        Op::Neg => return format!("-{a}"),
        Op::Powf => return format!("pow({a}, {b})"),
        Op::Atan2 => return format!("atan2({a}, {b})"),
        Op::PowOdd => return format!("{a} < 0.0 ? -pow(-{a}, {b}) : pow({a}, {b})"),
        Op::PowEven => return format!("{a} < 0.0 ? pow(-{a}, {b}) : pow({a}, {b})"),
        Op::Sign => return format!("(double)(({a} > 0.0) - ({a} < 0.0))"),
        Op::Powi(n) => return format!("pow({a}, {n}.0)"),
        Op::Step => return format!("{a} > 0.0 ? 1.0 : {a} < 0.0 ? 0.0 : {a} == 0.0 ? 0.5 : NAN"),
        // (`fmin`/`fmax` skip a NaN operand, as `f64::min`/`max` do)
        Op::Min => return format!("fmin({a}, {b})"),
        Op::Max => return format!("fmax({a}, {b})"),
        Op::Less => return format!("{a} < {b} ? 1.0 : 0.0"),
        Op::LessEq => return format!("{a} <= {b} ? 1.0 : 0.0"),
        Op::Pick => return format!("{a} != 0.0 ? {b} : 0.0"),
        Op::PickElse => return format!("{a} != 0.0 ? 0.0 : {b}"),
        Op::NanIfAbove => return format!("{a} > 0.0 ? NAN : {b}"),
        Op::NanIfBelow => return format!("{a} < 0.0 ? NAN : {b}"),
        Op::Sqrt => "sqrt",
        Op::Cbrt => "cbrt",
        Op::Abs => "fabs",
        Op::Sin => "sin",
        Op::Cos => "cos",
        Op::Tan => "tan",
        Op::Asin => "asin",
        Op::Acos => "acos",
        Op::Atan => "atan",
        Op::Sinh => "sinh",
        Op::Cosh => "cosh",
        Op::Tanh => "tanh",
        Op::Exp => "exp",
        Op::Ln => "log",
    };
    format!("{func}({a})")
}
