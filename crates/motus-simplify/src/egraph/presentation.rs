//! The presentation stage: a few targeted identities on the factored form, in an e-graph, and
//! the cheapest combination of their results by [`cost`](super::cost).
//!
//! The general rule table ([`super::rules`]) works on binary sums and needs commutativity and
//! associativity to bring `1` next to `-sin(u)^2` in a sum of five terms; on an equation of
//! motion that is most of a derivation's time. The identities here look at a whole sum (or
//! product) at once, so they need no reordering:
//!
//! - `presentation_rules::sum_forms`: the cheaper side of `1 - sin(u)^2 = cos(u)^2`,
//!   `1 - cos(u)^2 = sin(u)^2`, `cosh(u)^2 - 1 = sinh(u)^2`, `1 + sinh(u)^2 = cosh(u)^2`, with
//!   any common factor (`omega^2*r - omega^2*r*sin(alpha)^2`); `a^2 + 2*a*b + b^2 = (a + b)^2`
//!   among any terms of a sum; the common factor of the terms collected (`2*a + 2*b =
//!   2*(a + b)`, `F0*k_s - F0*m*w^2 = F0*(k_s - m*w^2)`);
//! - `presentation_rules::product_forms`: a constant distributed over a sum factor
//!   (`(2*a - 4*g)/2 = a - 2*g`), a positive symbol's reciprocal taken into a fractional power
//!   of a sum (`(c^2 - v^2)^(3/2)/c^3 = (1 - v^2/c^2)^(3/2)` for `c > 0`).
//!
//! Each result is added to the e-graph and merged with the class of the subterm it rewrites,
//! so extraction combines the choices of every subterm. Every identity has the same domain on
//! both sides (the policy of [`super::rules`]). The run is bounded by rounds (a round rewrites
//! the subterms the previous round created) and by nodes, never by time: deterministic.

use std::collections::HashSet;

use egg::{EGraph, Extractor, Id};
use motus_expr::{Expr, Kind};
use num_traits::Signed;

use super::analysis::Facts;
use super::language::{self, Math};
use super::presentation_rules::{product_forms, sum_forms};
use super::{EgraphConfig, EgraphOutcome, StopReason, cost, readability_key};

/// Above this cost the presentation stage is not run: a long normal form is read for its
/// terms, and the rules' pairwise search of a sum's terms grows with their square.
pub const PRESENTATION_MAX_INPUT_COST: usize = 400;

/// The limits of the presentation stage: rounds and nodes (the nodes are few: each rule adds
/// one rewritten subterm per match, not every reordering of a sum).
pub fn presentation_config(cfg: &EgraphConfig) -> EgraphConfig {
    EgraphConfig { iter_limit: 3, node_limit: 4_000, ..cfg.clone() }
}

/// The cheapest form of `e` that the presentation identities reach within the limits of
/// `cfg`; `e` itself unless one is strictly cheaper.
pub fn present(e: &Expr, cfg: &EgraphConfig) -> EgraphOutcome {
    present_forms(e, &[], cfg)
}

/// [`present`] from `e` and other forms of it (its normal form, where a sum that the factored
/// form split is whole): all start in the root's class. Forms above
/// [`PRESENTATION_MAX_INPUT_COST`] are left out.
pub fn present_forms(e: &Expr, others: &[&Expr], cfg: &EgraphConfig) -> EgraphOutcome {
    let cost_before = cost(e);
    let unchanged = |stop, iterations, nodes| EgraphOutcome {
        expr: e.clone(),
        stop,
        iterations,
        nodes,
        cost_before,
        cost_after: cost_before,
    };
    if e.contains_undefined() || cost_before > PRESENTATION_MAX_INPUT_COST || cfg.iter_limit == 0 {
        return unchanged(StopReason::Other, 0, 0);
    }
    let mut seen = HashSet::new();
    let mut round = Vec::new();
    // sums under a root keep their terms: `sqrt((a + b)^2)` is `abs(a + b)`, which is the
    // normal form's to decide (its roots of perfect squares), not a presentation
    let mut root_bases = HashSet::new();
    push_subterms(e, &mut seen, &mut root_bases, &mut round);
    let others: Vec<&Expr> = others
        .iter()
        .copied()
        .filter(|o| !o.contains_undefined() && cost(o) <= PRESENTATION_MAX_INPUT_COST && *o != e)
        .collect();
    for other in &others {
        push_subterms(other, &mut seen, &mut root_bases, &mut round);
    }
    // built at the first rule that applies: most forms have none, and then cost no graph
    let mut graph: Option<(EGraph<Math, Facts>, Id)> = None;
    let mut iterations = 0;
    let mut stop = StopReason::Saturated;
    let mut changed = false;
    'rounds: while !round.is_empty() {
        if iterations == cfg.iter_limit {
            stop = StopReason::IterationLimit;
            break;
        }
        iterations += 1;
        let mut next = Vec::new();
        for term in std::mem::take(&mut round) {
            let forms = match term.kind() {
                Kind::Add(terms) => sum_forms(terms, !root_bases.contains(&term)),
                Kind::Mul(factors) => product_forms(factors, &cfg.assumptions),
                _ => Vec::new(),
            };
            if forms.iter().all(Expr::contains_undefined) {
                continue;
            }
            let (egraph, _) = graph.get_or_insert_with(|| {
                let mut egraph = EGraph::new(Facts::new(cfg.assumptions.clone()));
                let root = egraph.add_expr(&language::to_rec(e));
                for other in &others {
                    let id = egraph.add_expr(&language::to_rec(other));
                    egraph.union(root, id);
                }
                (egraph, root)
            });
            let class = egraph.add_expr(&language::to_rec(&term));
            for form in forms {
                if form.contains_undefined() {
                    continue;
                }
                let id = egraph.add_expr(&language::to_rec(&form));
                changed |= egraph.union(class, id);
                push_subterms(&form, &mut seen, &mut root_bases, &mut next);
                if egraph.total_size() > cfg.node_limit {
                    stop = StopReason::NodeLimit;
                    break 'rounds;
                }
            }
        }
        // (no rebuild between rounds: nothing searches the graph, and one at the end
        // restores its invariants for extraction)
        round = next;
    }
    let Some((mut egraph, root)) = graph else { return unchanged(stop, iterations, 0) };
    egraph.rebuild();
    let nodes = egraph.total_size();
    if !changed {
        return unchanged(stop, iterations, nodes);
    }
    let root: Id = egraph.find(root);
    let rank = |x: &Expr| if cfg.ties_to_fewer_operations { readability_key(x) } else { (cost(x), 0) };
    let extractor = Extractor::new(&egraph, super::cost::Readable { with_text: true });
    let (_, best) = extractor.find_best(root);
    match language::from_rec(&best) {
        Some(candidate)
            if !candidate.contains_undefined()
                && rank(&candidate) < rank(e)
                && opposite_powers(&candidate) <= opposite_powers(e) =>
        {
            let cost_after = cost(&candidate);
            EgraphOutcome { expr: candidate, stop, iterations, nodes, cost_before, cost_after }
        }
        _ => unchanged(stop, iterations, nodes),
    }
}

/// The products of `e` with a base both in the numerator and the denominator
/// (`Q*cos(u)^2/cos(u)`): a rule's result inside a quotient. They cannot be cancelled (the
/// quotient is undefined where `cos(u) = 0`), and read worse than the form they came from, so
/// a candidate with more of them than the input is not taken.
fn opposite_powers(e: &Expr) -> usize {
    let mut count = 0;
    e.visit(&mut |x| {
        let Kind::Mul(factors) = x.kind() else { return };
        let mut signs: Vec<(&Expr, bool)> = Vec::with_capacity(factors.len());
        for f in factors.iter() {
            let (base, negative) = match f.kind() {
                Kind::Pow(b, p) if p.as_num().is_some() => (b, p.as_num().is_some_and(|p| p.is_negative())),
                _ => (f, false),
            };
            signs.push((base, negative));
        }
        if signs.iter().any(|(b, n)| signs.iter().any(|(c, m)| n != m && b == c)) {
            count += 1;
        }
    });
    count
}

/// The sums and products of `e` not seen before, in pre-order (deterministic), and the bases
/// of its roots (powers with a fractional exponent).
fn push_subterms(e: &Expr, seen: &mut HashSet<Expr>, root_bases: &mut HashSet<Expr>, out: &mut Vec<Expr>) {
    e.visit(&mut |x| {
        if let Kind::Pow(b, p) = x.kind()
            && p.as_num().is_some_and(|p| !p.is_integer())
        {
            root_bases.insert(b.clone());
        }
        if matches!(x.kind(), Kind::Add(_) | Kind::Mul(_)) && seen.insert(x.clone()) {
            out.push(x.clone());
        }
    });
}
