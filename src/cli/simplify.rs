//! `motus simplify "EXPR"… [--file FILE] [--latex] [--assume-positive a,b,…]`

use anyhow::Context;
use clap::Args;
use motus_expr::{Assumptions, Ast, AstKind, BinOp, Expr, Normalizer, ParseError, SourceLines, Span, Symbol};
use motus_simplify::{Config, simplify};
use std::io::Write;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct SimplifyArgs {
    /// Expressions to simplify, each printed simplified on one line.
    #[arg(value_name = "EXPR")]
    exprs: Vec<String>,
    /// Read expressions from a file, one a line (`#` starts a comment).
    #[arg(long, value_name = "FILE")]
    file: Option<PathBuf>,
    /// Print LaTeX instead of the text syntax.
    #[arg(long)]
    latex: bool,
    /// Symbols known to be positive (physical parameters), comma separated.
    #[arg(long, value_name = "a,b,…", value_delimiter = ',')]
    assume_positive: Vec<String>,
    /// With --file, echo each input before its result (`input  =>  result`).
    #[arg(long)]
    echo: bool,
}

/// One expression to simplify and where it came from, for diagnostics.
struct Input<'a> {
    origin: &'a str,
    source: &'a str,
    offset: usize,
    text: &'a str,
}

pub fn run(args: &SimplifyArgs, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<u8> {
    let mut assumptions = Assumptions::real();
    for name in &args.assume_positive {
        let name = name.trim();
        if name.is_empty() {
            continue;
        }
        if !is_identifier(name) {
            writeln!(err, "error: `{name}` in --assume-positive is not a symbol name")?;
            writeln!(err, "  = hint: give names such as `m,g,l`")?;
            return Ok(1);
        }
        assumptions.assume_positive(Symbol::new(name));
    }
    let config = Config { assumptions, ..Config::default() };

    let file_text = match &args.file {
        Some(path) => {
            Some(std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?)
        }
        None => None,
    };
    let file_name = args.file.as_ref().map(|p| p.display().to_string()).unwrap_or_default();
    let mut inputs = Vec::new();
    for e in &args.exprs {
        // `run` protects expressions such as `-x` from being read as flags with a space
        let e = e.strip_prefix(' ').unwrap_or(e);
        inputs.push(Input { origin: "<argument>", source: e, offset: 0, text: e });
    }
    if let Some(text) = &file_text {
        let mut offset = 0;
        for line in text.split_inclusive('\n') {
            let content = line.split('#').next().unwrap_or("");
            if !content.trim().is_empty() {
                inputs.push(Input { origin: &file_name, source: text, offset, text: content });
            }
            offset += line.len();
        }
    }
    if inputs.is_empty() {
        writeln!(err, "error: nothing to simplify")?;
        writeln!(err, "  = hint: give an expression, e.g. motus simplify \"sin(x)^2 + cos(x)^2\"")?;
        return Ok(2);
    }

    // the file's lines indexed once: each diagnostic renders in the time of its own lines
    let file_lines = file_text.as_deref().map(SourceLines::new);
    let mut failed = false;
    for input in &inputs {
        // a division by an identically zero expression is refused, not folded (`0/0` is not 0)
        let parsed = motus_expr::parse_ast(input.text)
            .and_then(|ast| {
                motus_expr::check_divisors(&ast, &config.assumptions).map_err(|e| vec![e]).map(|()| ast)
            })
            .map(|ast| {
                let e = ast.to_expr();
                (ast, e)
            });
        match parsed {
            Ok((ast, expr)) => {
                let simplified = simplify(&expr, &config);
                // undefined is an error, never a result (`acos(1)/acos(1)` is not 1, nor
                // `1/(sqrt(x^2) - x)` with x positive `0^(-1)`): the simplifier returns the
                // undefined value for an undefined input or normal form
                if simplified.contains_undefined() {
                    failed = true;
                    report_undefined(
                        err,
                        input,
                        &ast,
                        &config.assumptions,
                        !args.assume_positive.is_empty(),
                    )?;
                    continue;
                }
                let shown = render(&simplified, args.latex);
                if args.echo {
                    writeln!(out, "{}  =>  {shown}", input.text.trim())?;
                } else {
                    writeln!(out, "{shown}")?;
                }
            }
            Err(errors) => {
                failed = true;
                for e in errors {
                    let shifted = ParseError {
                        span: Span { start: e.span.start + input.offset, end: e.span.end + input.offset },
                        ..e
                    };
                    let report = match (&file_lines, &file_text) {
                        (Some(lines), Some(text)) if std::ptr::eq(input.source, text.as_str()) => {
                            shifted.report_in(input.origin, lines)
                        }
                        _ => shifted.report(input.origin, input.source),
                    };
                    write!(err, "{report}")?;
                }
            }
        }
    }
    Ok(u8::from(failed))
}

/// Inputs longer than this are reported undefined as a whole: finding the innermost
/// undefined part normalises each part on the way down (quadratic in the depth).
const MAX_LOCATED_INPUT: usize = 4096;

/// The diagnostic of an input without a value: the innermost part that is undefined (under the
/// assumptions), its place, and a hint.
fn report_undefined(
    err: &mut dyn Write,
    input: &Input,
    ast: &Ast,
    assumptions: &Assumptions,
    assumed: bool,
) -> anyhow::Result<()> {
    let mut normalizer = Normalizer::new(assumptions);
    let mut culprit = ast;
    if input.text.len() <= MAX_LOCATED_INPUT {
        while let Some(c) = culprit.children().find(|c| normalizer.is_undefined(&c.to_expr())) {
            culprit = c;
        }
    }
    let part = &input.text[culprit.span.start..culprit.span.end];
    let whole = input.text.trim();
    let start = input.offset + culprit.span.start;
    let line = input.source[..start].matches('\n').count() + 1;
    let column = start - input.source[..start].rfind('\n').map_or(0, |i| i + 1) + 1;
    writeln!(err, "error: `{whole}` is undefined")?;
    writeln!(err, "  --> {}:{line}:{column}", input.origin)?;
    let under = if assumed { " under the --assume-positive assumptions" } else { "" };
    // the divisor that is 0: the last one of a product, or the base of a power
    let divisor = match &culprit.kind {
        AstKind::Product(factors) => factors
            .iter()
            .rev()
            .find(|f| f.op == BinOp::Div && normalizer.is_zero(&f.ast.to_expr()))
            .map(|f| &f.ast),
        AstKind::Pow(b, _) => Some(&**b),
        _ => None,
    };
    match divisor {
        Some(b) if normalizer.is_zero(&b.to_expr()) => {
            let b = &input.text[b.span.start..b.span.end];
            writeln!(err, "  = `{part}` divides by `{b}`, which is 0{under}")?;
        }
        _ => writeln!(err, "  = `{part}` has no value{under}")?,
    }
    writeln!(
        err,
        "  = hint: a division by zero, or a function outside its domain (`log(0)`, `acos(2)`, \
         `tan(pi/2)`), has no value; motus reports it instead of folding it to a number"
    )?;
    Ok(())
}

fn render(e: &Expr, latex: bool) -> String {
    if latex { motus_expr::to_latex(e) } else { e.to_string() }
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}
