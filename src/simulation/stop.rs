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

/// Every watched value of a run at `(t, y)`, into `out`: the conditions' `value`s (and, in a
/// switched run, the switches' arguments after them).
pub(crate) type ConditionValues = Arc<dyn Fn(f64, &[f64], &mut [f64]) + Send + Sync>;

/// One event of a run over its shared values: the event's name, direction, whether it ends
/// the run; event `i` watches output `i` of the values.
pub(crate) struct Watched {
    pub(crate) name: String,
    pub(crate) direction: Direction,
    pub(crate) terminal: bool,
}

/// The stop conditions, then the recorded ones (`records`), as watched values: `value < 0`
/// becomes true falling through zero.
pub(crate) fn watched(stops: &[StopCondition], records: &[StopCondition]) -> Vec<Watched> {
    let terminal = stops.iter().map(|_| true).chain(records.iter().map(|_| false));
    stops
        .iter()
        .chain(records)
        .zip(terminal)
        .map(|(c, terminal)| {
            let direction = match (c.below, inclusive(c)) {
                (true, false) => Direction::Falling,
                (true, true) => Direction::FallingToZero,
                (false, false) => Direction::Rising,
                (false, true) => Direction::RisingToZero,
            };
            Watched { name: c.text.clone(), direction, terminal }
        })
        .collect()
}

/// The stop conditions, then the recorded ones (`records`), as the solver's events (the
/// recorded ones [`Event::recorded`]: they do not stop the run). `values(t, y, out)` computes
/// every condition's `value` at once (one tape, in this order), so event `i` is stop condition
/// `i`, and event `stops.len() + j` recorded condition `j`.
pub(crate) fn events(
    stops: &[StopCondition],
    records: &[StopCondition],
    values: ConditionValues,
) -> Vec<Event> {
    shared_events(watched(stops, records), values)
}

/// How many points' values [`shared_events`] keeps: motus-ode looks at every event at the
/// same 8 points of a step (7 from the dense output and the step's end), event after event.
const SHARED_POINTS: usize = 16;

/// The values at the last [`SHARED_POINTS`] points `(t, y)` looked at, newest last.
#[derive(Default)]
struct SharedPoints {
    points: Vec<(f64, Vec<f64>, Vec<f64>)>,
    next: usize,
}

/// `watched` as the solver's events, all reading one evaluation of `values` per point: the
/// solver asks each event at the same points of a step in turn, and each asking the whole
/// tape would evaluate it once per event (n events, n evaluations of every watched value).
/// The first event to ask at a point evaluates every value there; the others read them.
pub(crate) fn shared_events(watched: Vec<Watched>, values: ConditionValues) -> Vec<Event> {
    let n = watched.len();
    let shared = Arc::new(std::sync::Mutex::new(SharedPoints::default()));
    watched
        .into_iter()
        .enumerate()
        .map(|(i, w)| {
            let (values, shared) = (values.clone(), shared.clone());
            let g = move |t: f64, y: &[f64]| {
                // (a poisoned lock only means another event's evaluation panicked)
                let mut shared = shared.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
                let same = |(tp, yp, _): &&(f64, Vec<f64>, Vec<f64>)| {
                    tp.to_bits() == t.to_bits() && yp.iter().zip(y).all(|(a, b)| a.to_bits() == b.to_bits())
                };
                if let Some((_, _, out)) = shared.points.iter().find(same) {
                    return out[i];
                }
                // the oldest point's buffers reused once there are enough (no allocation then)
                if shared.points.len() < SHARED_POINTS {
                    shared.points.push((t, y.to_vec(), vec![0.0; n]));
                    shared.next = shared.points.len() % SHARED_POINTS;
                    let (_, _, out) = shared.points.last_mut().expect("just pushed");
                    values(t, y, out);
                    return out[i];
                }
                let k = shared.next;
                shared.next = (k + 1) % SHARED_POINTS;
                let (tp, yp, out) = &mut shared.points[k];
                *tp = t;
                yp.clear();
                yp.extend_from_slice(y);
                values(t, y, out);
                out[i]
            };
            if w.terminal {
                Event::new(w.name, w.direction, g)
            } else {
                Event::recorded(w.name, w.direction, g)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use motus_ode::{FnSystem, Options, solve};
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// `y > threshold` as a stop condition (its value is not read: the events read `values`).
    fn above(threshold: f64) -> StopCondition {
        StopCondition {
            text: format!("y > {threshold}"),
            value: Expr::rational(0, 1),
            below: false,
            span: Span::new(0, 0),
        }
    }

    /// `y' = cos(t)` from 0 to 3 watched by `y > threshold` for each threshold (stop
    /// conditions): the solution's stop, its accepted steps, and how many times the values
    /// of all the conditions were computed.
    fn watch(thresholds: &[f64]) -> (Option<motus_ode::StopInfo>, usize, usize) {
        let evaluations = Arc::new(AtomicUsize::new(0));
        let counted = evaluations.clone();
        let thresholds_owned = thresholds.to_vec();
        let values: ConditionValues = Arc::new(move |_t: f64, y: &[f64], out: &mut [f64]| {
            counted.fetch_add(1, Ordering::Relaxed);
            for (o, h) in out.iter_mut().zip(&thresholds_owned) {
                *o = y[0] - h;
            }
        });
        let stops: Vec<StopCondition> = thresholds.iter().map(|&h| above(h)).collect();
        let events = events(&stops, &[], values);
        let system = FnSystem::new(1, |t: f64, _y: &[f64], dy: &mut [f64]| dy[0] = t.cos());
        let options = Options { rtol: 1e-10, atol: 1e-12, ..Options::new(0.0, 3.0) };
        let solution = solve(&system, &[0.0], &options, &events).unwrap();
        (solution.stop, solution.stats.accepted, evaluations.load(Ordering::Relaxed))
    }

    /// n conditions cost one evaluation of the condition values per point the solver looks at,
    /// as one condition does: at `t0`, then at the 8 points of each accepted step.
    #[test]
    fn every_event_of_a_run_reads_one_evaluation_per_point() {
        // y = sin(t) <= 1: none of these becomes true
        let (stop_one, accepted_one, one) = watch(&[2.0]);
        let (stop_six, accepted_six, six) = watch(&[2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
        assert!(stop_one.is_none() && stop_six.is_none());
        assert_eq!(accepted_one, accepted_six);
        assert_eq!(one, 1 + 8 * accepted_one, "one condition");
        assert_eq!(six, one, "six conditions: {six} evaluations, one condition: {one}");
    }

    /// Each event reads its own value from the shared evaluation: the stop is the condition that
    /// becomes true first (`sin(t) > 1/2` at `t = pi/6`), whatever its place among the others.
    #[test]
    fn each_event_reads_its_own_value() {
        for place in 0..4 {
            let mut thresholds = vec![2.0, 3.0, 0.9];
            thresholds.insert(place, 0.5);
            let (stop, _, _) = watch(&thresholds);
            let stop = stop.expect("sin(t) passes 1/2");
            assert_eq!(stop.event, place);
            assert!((stop.t - std::f64::consts::FRAC_PI_6).abs() < 1e-9, "at {}", stop.t);
        }
    }
}
