//! Stop conditions given to a run (`Settings::stop_when`, `--stop-when CONDITION`) and
//! recorded ones (`Settings::record_when`, `--record-when CONDITION`), read as
//! `[simulate] stop_when` reads one (comparisons `<`, `<=`, `>`, `>=` joined by `and`/`or`, between expressions of
//! `t`, the parameters, the free coordinates and their rates, and the reactions), the
//! diagnostics naming the setting or the flag instead of a place in the file; and each
//! condition as the solver's event.

use anyhow::bail;
use motus_expr::parse::{Ast, AstKind, Callee, ParseError};
use motus_expr::{Expr, Func, Span, Symbol, check_divisors, parse_ast};
use motus_model::{Model, StopCondition, condition_tree};
use motus_ode::{Direction, Event};
use std::sync::Arc;

/// The names a stop condition may use in `model`.
fn allowed(model: &Model) -> Vec<Symbol> {
    let mut names: Vec<Symbol> = model.parameters.iter().map(|p| p.symbol).collect();
    names.extend(model.unknowns.iter().map(|(u, _)| *u));
    for p in &model.problem.particles {
        for q in p.placement.free_coordinates() {
            names.push(q);
            names.push(q.derivative());
        }
    }
    names.push(model.problem.time);
    names
}

/// What a condition given to a run is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Purpose {
    /// It ends the run (`stop_when`).
    Stop,
    /// Its crossings are recorded (`record_when`).
    Record,
}

/// `text` read as a stop condition of `model`; `flag`: given on the command line.
pub(crate) fn stop_condition(model: &Model, text: &str, flag: bool) -> anyhow::Result<StopCondition> {
    condition(model, text, Purpose::Stop, flag)
}

/// `text` read as a condition of `model` for `purpose`; `flag`: given on the command line.
pub(crate) fn condition(
    model: &Model,
    text: &str,
    purpose: Purpose,
    flag: bool,
) -> anyhow::Result<StopCondition> {
    let text = text.trim();
    let (name, example) = match (purpose, flag) {
        (Purpose::Stop, true) => ("--stop-when", "--stop-when \"y < 0\""),
        (Purpose::Stop, false) => ("stop_when", "\"y < 0\""),
        (Purpose::Record, true) => ("--record-when", "--record-when \"phi' < 0\""),
        (Purpose::Record, false) => ("record_when", "\"phi' < 0\""),
    };
    let located = |message: &str, at: Span| {
        let excerpt = text.get(at.start..at.end).filter(|e| !e.is_empty());
        match excerpt {
            Some(e) => anyhow::anyhow!("{name} \"{text}\": {message} (at `{e}`), e.g. {example}"),
            None => anyhow::anyhow!("{name} \"{text}\": {message}, e.g. {example}"),
        }
    };
    let condition = parse_condition(text).map_err(|e| match condition_tree(text) {
        // the structure's own message where it is wrong (`or` without a side, …): it names
        // the join; else the expression parser's
        Err(structure) => located(&structure.message, Span::new(structure.at.start, structure.at.end)),
        Ok(_) => located(&e.0, e.1),
    })?;
    check_divisors(&condition, &model.problem.assumptions).map_err(|e| located(&e.message(), e.span))?;
    let names = allowed(model);
    for (s, _) in condition.symbols_with_spans() {
        if !names.contains(&s) {
            let written: Vec<String> = names.iter().map(Symbol::to_string).collect();
            let hint = match motus_expr::suggest::nearest(&s.to_string(), written) {
                Some(near) => format!("did you mean `{near}`?"),
                None => "a condition may use `t`, the parameters, the free coordinates and their rates (`y'`), and the reactions".into(),
            };
            bail!("{name} \"{text}\": `{s}` is not a name of this model; {hint}");
        }
    }
    let (value, below) = match comparison(&condition) {
        // one comparison as written: `lhs - rhs`, below for `<`
        Some((lhs, rhs, written_below, _)) => (lhs.to_expr() - rhs.to_expr(), written_below),
        None => (value_below(&condition), true),
    };
    Ok(StopCondition {
        text: text.to_owned(),
        value,
        below,
        // not in the file: the flag's diagnostics do not point into it
        span: Span::new(0, 0),
    })
}

/// `text` read by the expression parser as a condition (`if`'s first argument: comparisons
/// joined by `and`/`or`, any expression on each side, `if(…)` and `step(…)` included); the
/// error's message and span are in `text` (an error past its end: a side is missing there).
fn parse_condition(text: &str) -> Result<Ast, (String, Span)> {
    const OPEN: &str = "if(";
    let wrapped = format!("{OPEN}{text}, 0, 0)");
    let back = |span: Span| {
        let start = span.start.saturating_sub(OPEN.len()).min(text.len());
        Span::new(start, span.end.saturating_sub(OPEN.len()).clamp(start, text.len()))
    };
    let ast = parse_ast(&wrapped).map_err(|errors| {
        let first: ParseError = errors.into_iter().next().expect("at least one error");
        if first.span.start >= OPEN.len() + text.len() {
            let end = Span::new(text.len(), text.len());
            return ("the condition ends where an expression is due".to_owned(), end);
        }
        (first.message(), back(first.span))
    })?;
    match &ast.kind {
        AstKind::Call { func: Callee::Func(Func::If), args } if args.len() == 3 => {
            let mut condition = args[0].clone();
            condition.for_each_node_mut(&mut |n| n.span = back(n.span));
            Ok(condition)
        }
        _ => unreachable!("`if(…, 0, 0)` parses to if"),
    }
}

/// A single comparison's sides `(lhs, rhs)` as written, whether it is `<`/`<=` as written,
/// and whether it includes equality; `None` for `and`/`or`. (`a > b` is parsed as
/// `Less(b, a)`: the order of the sides in the text tells which was written.)
fn comparison(c: &Ast) -> Option<(&Ast, &Ast, bool, bool)> {
    let AstKind::Call { func: Callee::Func(f @ (Func::Less | Func::LessEq)), args } = &c.kind else {
        return None;
    };
    let (small, large) = (&args[0], &args[1]);
    let written_below = small.span.start <= large.span.start;
    let (lhs, rhs) = if written_below { (small, large) } else { (large, small) };
    Some((lhs, rhs, written_below, *f == Func::LessEq))
}

/// The condition as one value negative exactly where it holds: `lhs < rhs` is `lhs - rhs`,
/// `lhs > rhs` is `rhs - lhs`, `a and b` is `max(g_a, g_b)`, `a or b` is `min(g_a, g_b)`
/// (written with `abs`, as the model reader writes them: continuous, so the change of sign
/// is an event, and the same expression for the same text).
fn value_below(c: &Ast) -> Expr {
    if let Some((lhs, rhs, written_below, _)) = comparison(c) {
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

/// Whether every comparison of a parsed condition includes equality.
fn all_inclusive(c: &Ast) -> bool {
    if let Some((_, _, _, inclusive)) = comparison(c) {
        return inclusive;
    }
    match &c.kind {
        AstKind::Call { args, .. } => args.iter().all(all_inclusive),
        _ => false,
    }
}

/// Whether a stop condition includes equality: every comparison is `<=` or `>=` (the text was
/// read as a condition, so it reads again).
fn inclusive(c: &StopCondition) -> bool {
    match parse_condition(&c.text) {
        Ok(parsed) => all_inclusive(&parsed),
        // a file's condition the model reader accepted and this parser does not
        Err(_) => condition_tree(&c.text).is_ok_and(|t| t.inclusive()),
    }
}

/// Every condition's `value` at `(t, y)`, into `out`.
pub(crate) type ConditionValues = Arc<dyn Fn(f64, &[f64], &mut [f64]) + Send + Sync>;

/// The stop conditions, then the recorded ones (`records`), as the solver's events (the
/// recorded ones [`Event::recorded`]: they do not stop the run): `value < 0` becomes true
/// falling through zero. `values(t, y, out)` computes every condition's `value` at once (one
/// tape, in this order), so event `i` is stop condition `i`, and event `stops.len() + j`
/// recorded condition `j`.
pub(crate) fn events(
    stops: &[StopCondition],
    records: &[StopCondition],
    values: ConditionValues,
) -> Vec<Event> {
    let n = stops.len() + records.len();
    stops
        .iter()
        .chain(records)
        .enumerate()
        .map(|(i, c)| {
            let values = values.clone();
            // Evaluated at 8 points of every step and in the root search: no allocation for
            // the usual handful of conditions.
            let g = move |t: f64, y: &[f64]| {
                let (mut small, mut large) = ([0.0; 8], Vec::new());
                let out = if n <= small.len() {
                    &mut small[..n]
                } else {
                    large.resize(n, 0.0);
                    &mut large[..]
                };
                values(t, y, out);
                out[i]
            };
            let direction = match (c.below, inclusive(c)) {
                (true, false) => Direction::Falling,
                (true, true) => Direction::FallingToZero,
                (false, false) => Direction::Rising,
                (false, true) => Direction::RisingToZero,
            };
            if i < stops.len() {
                Event::new(c.text.clone(), direction, g)
            } else {
                Event::recorded(c.text.clone(), direction, g)
            }
        })
        .collect()
}
