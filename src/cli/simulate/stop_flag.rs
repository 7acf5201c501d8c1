//! `--stop-when CONDITION`: a stop condition from the command line, read as `[simulate]
//! stop_when` reads one (one comparison `<`, `<=`, `>`, `>=` between expressions of `t`, the
//! parameters, the free coordinates and their rates, and the reactions), the diagnostics naming
//! the flag instead of a place in the file.

use anyhow::bail;
use motus_expr::{Span, Symbol, check_divisors, parse_ast};
use motus_model::{Model, StopCondition};

/// The names a stop condition may use in `model`.
fn allowed(model: &Model) -> Vec<Symbol> {
    let mut names: Vec<Symbol> = model.parameters.iter().map(|(p, _)| *p).collect();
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

/// `text` read as a stop condition of `model`.
pub(crate) fn stop_condition(model: &Model, text: &str) -> anyhow::Result<StopCondition> {
    let text = text.trim();
    let mut places: Vec<usize> =
        ["<=", ">=", "<", ">"].iter().flat_map(|op| text.match_indices(op).map(|(i, _)| i)).collect();
    places.sort_unstable();
    places.dedup();
    let [place] = places[..] else {
        let why = if places.is_empty() {
            "no comparison: write it as `lhs < rhs` or `lhs > rhs`"
        } else {
            "more than one comparison"
        };
        bail!("--stop-when \"{text}\": {why}, e.g. --stop-when \"y < 0\"");
    };
    let op_len = if text[place..].starts_with("<=") || text[place..].starts_with(">=") { 2 } else { 1 };
    let names = allowed(model);
    let side = |piece: &str| -> anyhow::Result<motus_expr::Expr> {
        let ast = parse_ast(piece).map_err(|errors| {
            let messages: Vec<String> = errors.iter().map(|e| e.message()).collect();
            anyhow::anyhow!("--stop-when \"{text}\": `{}`: {}", piece.trim(), messages.join("; "))
        })?;
        check_divisors(&ast, &model.problem.assumptions)
            .map_err(|e| anyhow::anyhow!("--stop-when \"{text}\": {}", e.message()))?;
        for (s, _) in ast.symbols_with_spans() {
            if !names.contains(&s) {
                let written: Vec<String> = names.iter().map(Symbol::to_string).collect();
                let hint = match motus_expr::suggest::nearest(&s.to_string(), written) {
                    Some(near) => format!("did you mean `{near}`?"),
                    None => "a stop condition may use `t`, the parameters, the free coordinates and their rates (`y'`), and the reactions".into(),
                };
                bail!("--stop-when \"{text}\": `{s}` is not a name of this model; {hint}");
            }
        }
        Ok(ast.to_expr())
    };
    let lhs = side(&text[..place])?;
    let rhs = side(&text[place + op_len..])?;
    Ok(StopCondition {
        text: text.to_owned(),
        value: lhs - rhs,
        below: text[place..].starts_with('<'),
        // not in the file: the flag's diagnostics do not point into it
        span: Span::new(0, 0),
    })
}
