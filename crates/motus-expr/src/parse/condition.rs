//! A condition on its own (a model's `stop_when`/`record_when`, `--stop-when`): the
//! language of `if`'s first argument — comparisons `< <= > >=` of two expressions, `and`
//! (binding tighter) and `or` of them, parentheses grouping — read by the one expression
//! parser, so a condition means the same wherever it is written. Also the condition as one
//! value whose sign says whether it holds, which is what an event of the solver watches.

use super::{Ast, AstKind, Callee, ParseError, ParseErrorKind, Span, lexer, parser};
use crate::{Expr, Func};

/// Parse `src` as a condition into an [`Ast`] of [`Func::Less`]/[`Func::LessEq`] comparisons
/// (`a > b` is `Less(b, a)`) joined by [`Func::And`]/[`Func::Or`], or every error found, each
/// with its span in `src`.
pub fn parse_condition(src: &str) -> Result<Ast, Vec<ParseError>> {
    let mut errors = Vec::new();
    let toks = lexer::lex(src, &mut errors);
    if errors.is_empty() && toks.len() == 1 {
        let kind = ParseErrorKind::UnexpectedToken {
            expected: "a condition, such as `y < 0`".to_owned(),
            found: "end of input".to_owned(),
        };
        return Err(vec![ParseError { kind, span: Span::new(0, src.len()) }]);
    }
    if errors.is_empty()
        && let Some(e) = structure_error(src, &toks)
    {
        return Err(vec![e]);
    }
    let mut parser = parser::Parser::new(src, toks, errors);
    let ast = parser.parse_condition_all();
    let mut errors = std::mem::take(&mut parser.errors);
    errors.sort_by_key(|e| e.span.start);
    // `x = 1`: the lexer's `=`, then the comparison missing where it is; one error says it
    let equals = |e: &ParseError| matches!(e.kind, ParseErrorKind::UnexpectedChar { ch: '=' });
    if errors.iter().any(equals) {
        errors.retain(|e| equals(e) || !is_missing_comparison(e));
    }
    let mut errors: Vec<ParseError> = errors.into_iter().map(in_condition).collect();
    if errors.is_empty() {
        Ok(ast)
    } else {
        errors.truncate(parser::MAX_ERRORS);
        Err(errors)
    }
}

/// A mistake of the condition's structure, at its token: an unmatched parenthesis, or an
/// `and`/`or` with nothing to join on one side (`y < 0 and`, `or y < 0`, `(and …`), which is
/// what the parser's "found end of input" would be about.
fn structure_error(src: &str, toks: &[lexer::Token]) -> Option<ParseError> {
    use lexer::Tok;
    let word = |t: &lexer::Token| {
        let w = &src[t.span.start..t.span.end];
        (matches!(t.tok, Tok::Ident { primes: 0, .. }) && (w == "and" || w == "or")).then_some(w)
    };
    // an unmatched parenthesis, at itself (the parser would find the end of input instead)
    let mut open = Vec::new();
    for t in toks {
        match t.tok {
            Tok::LParen => open.push(t.span),
            Tok::RParen if open.pop().is_none() => {
                return Some(ParseError { kind: ParseErrorKind::UnmatchedCloseParen, span: t.span });
            }
            _ => {}
        }
    }
    if let Some(&span) = open.first() {
        return Some(ParseError { kind: ParseErrorKind::UnclosedParen, span });
    }
    for (i, t) in toks.iter().enumerate() {
        let Some(w) = word(t) else { continue };
        let before = i.checked_sub(1).map(|j| &toks[j]);
        let after = &toks[i + 1];
        let no_left = before.is_none_or(|b| matches!(b.tok, Tok::LParen | Tok::Comma) || word(b).is_some());
        let no_right = matches!(after.tok, Tok::Eof | Tok::RParen | Tok::Comma) || word(after).is_some();
        if no_left || no_right {
            let side = if no_left { "before" } else { "after" };
            let kind = ParseErrorKind::UnexpectedToken {
                expected: format!("a comparison on each side of `{w}`"),
                found: format!("none {side} it"),
            };
            return Some(ParseError { kind, span: t.span });
        }
    }
    None
}

/// The error "a comparison is due here".
fn is_missing_comparison(e: &ParseError) -> bool {
    matches!(&e.kind, ParseErrorKind::UnexpectedToken { expected, .. } if expected.starts_with("a comparison"))
}

/// An error of the parser as it reads in a condition standing alone: not "in the condition of
/// `if`", and `=` is not an operator of conditions.
fn in_condition(mut e: ParseError) -> ParseError {
    match &mut e.kind {
        ParseErrorKind::UnexpectedToken { expected, .. } => {
            if let Some(plain) = expected.strip_suffix(" in the condition of `if`") {
                *expected = plain.to_owned();
            }
        }
        ParseErrorKind::UnexpectedChar { ch: '=' } => {
            e.kind = ParseErrorKind::UnexpectedToken {
                expected: "a comparison (`<`, `<=`, `>`, `>=`)".to_owned(),
                found: "`=`".to_owned(),
            };
        }
        _ => {}
    }
    e
}

/// The sides `(lhs, rhs)` of a single comparison as written, whether it is `<`/`<=` as
/// written, and whether it includes equality; `None` for `and`/`or`. (`a > b` is parsed as
/// `Less(b, a)`: the order of the sides in the text tells which was written.)
pub fn comparison_sides(c: &Ast) -> Option<(&Ast, &Ast, bool, bool)> {
    let AstKind::Call { func: Callee::Func(f @ (Func::Less | Func::LessEq)), args } = &c.kind else {
        return None;
    };
    let (small, large) = (&args[0], &args[1]);
    let written_below = small.span.start <= large.span.start;
    let (lhs, rhs) = if written_below { (small, large) } else { (large, small) };
    Some((lhs, rhs, written_below, *f == Func::LessEq))
}

/// A parsed condition as one value `value` and a side: it holds where `value < 0` (`below`)
/// or `value > 0`. A single comparison `lhs < rhs` is `lhs - rhs` below, `lhs > rhs` is
/// `lhs - rhs` above (the value as written); a compound one is below, `a and b` being
/// `max(g_a, g_b)` and `a or b` `min(g_a, g_b)` of its parts' values `g` (negative where each
/// holds), written with `abs`: continuous, so the change of sign is an event.
pub fn condition_value(c: &Ast) -> (Expr, bool) {
    match comparison_sides(c) {
        Some((lhs, rhs, written_below, _)) => (lhs.to_expr() - rhs.to_expr(), written_below),
        None => (value_below(c), true),
    }
}

/// The condition as one value negative exactly where it holds.
fn value_below(c: &Ast) -> Expr {
    if let Some((lhs, rhs, written_below, _)) = comparison_sides(c) {
        let d = lhs.to_expr() - rhs.to_expr();
        return if written_below { d } else { Expr::neg(d) };
    }
    match &c.kind {
        AstKind::Call { func: Callee::Func(join @ (Func::And | Func::Or)), args } => {
            let (a, b) = (value_below(&args[0]), value_below(&args[1]));
            // max(a, b) = (a + b + |a - b|)/2, min(a, b) = (a + b - |a - b|)/2
            let gap = Expr::call1(Func::Abs, a.clone() - b.clone());
            let gap = if *join == Func::And { gap } else { Expr::neg(gap) };
            Expr::mul(vec![Expr::rational(1, 2), Expr::add(vec![a, b, gap])])
        }
        _ => unreachable!("a parsed condition is comparisons joined by and/or"),
    }
}

/// Whether every comparison of a parsed condition includes equality (`<=`, `>=`).
pub fn condition_inclusive(c: &Ast) -> bool {
    if let Some((_, _, _, inclusive)) = comparison_sides(c) {
        return inclusive;
    }
    match &c.kind {
        AstKind::Call { func: Callee::Func(Func::And | Func::Or), args } => {
            args.iter().all(condition_inclusive)
        }
        _ => false,
    }
}
