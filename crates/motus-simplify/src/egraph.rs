//! The e-graph simplifier: among the forms of an expression that a table of sound identities
//! reaches, pick the most readable one — `a*(b + c)` rather than `a*b + a*c`, `sin(2*x)`
//! rather than `2*sin(x)*cos(x)`, `p*sqrt(1 - zeta^2)` rather than `sqrt(p^2 - p^2*zeta^2)`.
//!
//! - `language`: the e-graph nodes and the conversions from and to [`Expr`].
//! - `analysis`: per-class facts (exact constant, sign, defined everywhere) for the guards.
//! - `rules`: the rewrite table.
//! - `cost`: the readability measure, [`cost`] on motus expressions.
//! - `presentation` and `presentation_rules`: the presentation stage ([`present`]), a few
//!   identities on whole sums and products, cheap enough for every derivation.
//!
//! The run is bounded by an iteration limit and a node limit only, never by wall-clock time,
//! so the result is the same on every machine. (egg's default 5 s time limit is replaced by
//! one hour, which no bounded run reaches.) egg checks the node limit after each rule's
//! matches are applied, so the final graph can exceed the limit by what one rule adds.

mod analysis;
mod cost;
mod language;
mod presentation;
mod presentation_rules;
mod rules;

pub use presentation::{PRESENTATION_MAX_INPUT_COST, present, present_forms, presentation_config};

use std::sync::OnceLock;
use std::time::Duration;

use egg::{BackoffScheduler, Extractor, Rewrite, Runner};
use motus_expr::{Assumptions, Expr};

use analysis::Facts;
use language::Math;

/// Limits and assumptions of one run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EgraphConfig {
    /// Rule-application rounds at most.
    pub iter_limit: usize,
    /// E-nodes at most (checked after each rule's matches are applied).
    pub node_limit: usize,
    /// What is known about the symbols; it licenses `sqrt(l^2) = l`, `l/l = 1`, …
    pub assumptions: Assumptions,
    /// The presentation stage takes a form that costs the same as its input but prints fewer
    /// operations ([`readability_key`]); see [`crate::Config::ties_to_fewer_operations`].
    pub ties_to_fewer_operations: bool,
}

impl Default for EgraphConfig {
    fn default() -> EgraphConfig {
        EgraphConfig {
            iter_limit: 12,
            node_limit: 20_000,
            assumptions: Assumptions::real(),
            ties_to_fewer_operations: false,
        }
    }
}

/// Why the run stopped. Every reason is a normal outcome: the result is the best form found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// No rule had anything new to add: every reachable form was considered.
    Saturated,
    /// `iter_limit` rounds were run.
    IterationLimit,
    /// The graph reached `node_limit` nodes.
    NodeLimit,
    /// Anything else egg reports (a time limit of an hour, which a bounded run never meets).
    Other,
}

/// The result of [`egraph_simplify`], with the statistics of the run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EgraphOutcome {
    /// The cheapest form found; the input itself unless a strictly cheaper form was found
    /// (an input that is already readable keeps its shape).
    pub expr: Expr,
    pub stop: StopReason,
    /// Rounds of rule application.
    pub iterations: usize,
    /// E-nodes when the run stopped, as egg's node limit counts them (its table of nodes,
    /// which only grows: this is the peak).
    pub nodes: usize,
    /// [`cost`] of the input.
    pub cost_before: usize,
    /// [`cost`] of `expr`; never more than `cost_before`.
    pub cost_after: usize,
}

/// The readability cost of an expression, the measure the e-graph minimises; for callers
/// choosing between equivalent forms. Roughly the count of numbers, operators, functions and
/// grouping parentheses of its printed text, each symbol counting twice: a subtraction or a
/// division counts as one operator, a leading minus sign as one more; `x^2` costs less than
/// `x*x`, `a*(b + c)` less than `a*b + a*c`, `-sin(x)` less than `sin(-x)`.
pub fn cost(e: &Expr) -> usize {
    cost::expr_cost(e).total
}

/// The ranking of equivalent forms where ties go to fewer printed operations: by [`cost`],
/// then by [`Expr::operation_count`] (`g*(a - b*c) - d` over `g*a - g*b*c - d`, which the
/// cost rates equal, the grouping's parentheses costing what the second `g` saves).
pub fn readability_key(e: &Expr) -> (usize, usize) {
    (cost(e), e.operation_count())
}

/// An expression with the e-graph's extraction order (`(cost, nodes, text)`, the order of
/// [`extraction_key`]), so that other stages break ties the same way. The cost and node count
/// are read off the expression ([`cost::expr_cost`]); the text only for a tie of both (the
/// factoring compares thousands of candidates, and building the e-graph term and its text for
/// each was a third of a double pendulum's derivation).
pub(crate) struct Ranked {
    pub(crate) expr: Expr,
    rank: (usize, usize),
    text: std::cell::OnceCell<String>,
}

impl Ranked {
    pub(crate) fn new(expr: Expr) -> Ranked {
        let c = cost::expr_cost(&expr);
        Ranked { expr, rank: (c.total, c.size), text: std::cell::OnceCell::new() }
    }

    fn text(&self) -> &str {
        self.text.get_or_init(|| extraction_text(&language::to_rec(&self.expr)))
    }

    /// Whether `self` comes strictly before `other` in the extraction order.
    pub(crate) fn before(&self, other: &Ranked) -> bool {
        match self.rank.cmp(&other.rank) {
            std::cmp::Ordering::Equal => self.text() < other.text(),
            o => o.is_lt(),
        }
    }
}

/// The order in which the e-graph's extraction ranks equivalent terms: `(cost, nodes, text)`.
#[cfg(test)]
pub(crate) fn extraction_key(e: &Expr) -> (usize, usize, String) {
    use egg::CostFunction;
    let rec = language::to_rec(e);
    let c = cost::Readable { with_text: false }.cost_rec(&rec);
    (c.total, c.size, extraction_text(&rec))
}

/// The text that [`cost::Readable`] builds node by node (`(op child …)`, leaves as printed),
/// written in one pass with an explicit stack: concatenating the children's texts at every node
/// of a sum of N terms (a chain of N binary sums) is quadratic in time and memory (1.4 GB for
/// 16,384 terms), and recursion over the chain would overflow the stack.
fn extraction_text(rec: &egg::RecExpr<Math>) -> String {
    use egg::{Id, Language};
    enum Step {
        Node(Id),
        Space,
        Close,
    }
    let nodes = rec.as_ref();
    let mut out = String::new();
    let Some(last) = nodes.len().checked_sub(1) else { return out };
    let mut stack = vec![Step::Node(Id::from(last))];
    while let Some(step) = stack.pop() {
        match step {
            Step::Space => out.push(' '),
            Step::Close => out.push(')'),
            Step::Node(id) => {
                let node = &nodes[usize::from(id)];
                if node.is_leaf() {
                    out.push_str(&node.to_string());
                } else {
                    out.push('(');
                    out.push_str(&node.to_string());
                    stack.push(Step::Close);
                    for &child in node.children().iter().rev() {
                        stack.push(Step::Node(child));
                        stack.push(Step::Space);
                    }
                }
            }
        }
    }
    out
}

fn rule_table() -> &'static [Rewrite<Math, Facts>] {
    static RULES: OnceLock<Vec<Rewrite<Math, Facts>>> = OnceLock::new();
    RULES.get_or_init(rules::rules)
}

/// Number of rewrite rules in the table.
pub fn rule_count() -> usize {
    rule_table().len()
}

/// Simplify `e` to the most readable equivalent form the rules reach within the limits.
///
/// Deterministic: the same input, configuration and rules give the same output (and the same
/// statistics) in every process and on every machine. egg is built with its `deterministic`
/// feature, so its tables iterate in insertion order whatever the hash values; the run has
/// no time limit in effect; extraction breaks ties by the term's text.
pub fn egraph_simplify(e: &Expr, cfg: &EgraphConfig) -> EgraphOutcome {
    let cost_before = cost(e);
    // undefined stays undefined: no rule may see it (`x - x = 0`, `0*x = 0`)
    if e.contains_undefined() {
        return EgraphOutcome {
            expr: e.clone(),
            stop: StopReason::Other,
            iterations: 0,
            nodes: 0,
            cost_before,
            cost_after: cost_before,
        };
    }
    let runner = Runner::<Math, Facts>::new(Facts::new(cfg.assumptions.clone()))
        .with_iter_limit(cfg.iter_limit)
        .with_node_limit(cfg.node_limit)
        .with_time_limit(Duration::from_secs(3600))
        .with_scheduler(BackoffScheduler::default())
        .with_expr(&language::to_rec(e))
        .run(rule_table());
    let stop = match runner.stop_reason {
        Some(egg::StopReason::Saturated) => StopReason::Saturated,
        Some(egg::StopReason::IterationLimit(_)) => StopReason::IterationLimit,
        Some(egg::StopReason::NodeLimit(_)) => StopReason::NodeLimit,
        _ => StopReason::Other,
    };
    let extractor = Extractor::new(&runner.egraph, cost::Readable { with_text: true });
    let (_, best) = extractor.find_best(runner.roots[0]);
    // `None`: the best term has no motus form with its domain (`0/y`, see `from_rec`); the
    // input stands
    let (expr, cost_after) = match language::from_rec(&best) {
        // (a term the constructors fold to undefined, `0^-1`, has no value: not a candidate)
        Some(candidate) if !candidate.contains_undefined() && cost(&candidate) < cost_before => {
            let c = cost(&candidate);
            (candidate, c)
        }
        _ => (e.clone(), cost_before),
    };
    EgraphOutcome {
        expr,
        stop,
        iterations: runner.iterations.len(),
        nodes: runner.egraph.total_size(),
        cost_before,
        cost_after,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use egg::CostFunction;

    /// The key computed in one pass is the one the extractor's cost builds node by node.
    #[test]
    fn extraction_key_is_the_extractors() {
        use proptest::strategy::{Strategy, ValueTree};
        let mut runner = proptest::test_runner::TestRunner::deterministic();
        let mut exprs: Vec<Expr> =
            ["x", "-x", "2*x*y - sin(z)/3", "sqrt(x + 1)^3 + atan2(y, x)", "-a*(b + c)^-2"]
                .iter()
                .map(|s| motus_expr::parse(s).expect("parses"))
                .collect();
        for _ in 0..200 {
            exprs.push(motus_expr::strategy::arb_expr().new_tree(&mut runner).expect("a tree").current());
        }
        for e in exprs {
            let node_by_node = cost::Readable { with_text: true }.cost_rec(&language::to_rec(&e)).owned_key();
            assert_eq!(extraction_key(&e), node_by_node, "{e}");
        }
    }

    /// [`Ranked::before`] is the order of [`extraction_key`], on pairs of random expressions
    /// and on pairs that tie on cost and size (an expression against its operands reordered).
    #[test]
    fn ranked_is_the_extraction_order() {
        use proptest::strategy::{Strategy, ValueTree};
        let mut runner = proptest::test_runner::TestRunner::deterministic();
        let mut exprs: Vec<Expr> = ["x + y", "y + x", "x*y", "a*b", "-x", "x - y", "y - x", "2*x", "x"]
            .iter()
            .map(|s| motus_expr::parse(s).expect("parses"))
            .collect();
        for _ in 0..100 {
            exprs.push(motus_expr::strategy::arb_expr().new_tree(&mut runner).expect("a tree").current());
        }
        let mut ties = 0;
        for a in &exprs {
            for b in &exprs {
                let (ka, kb) = (extraction_key(a), extraction_key(b));
                ties += usize::from(ka.0 == kb.0 && ka.1 == kb.1 && a != b);
                assert_eq!(
                    Ranked::new(a.clone()).before(&Ranked::new(b.clone())),
                    ka < kb,
                    "{a} against {b}"
                );
            }
        }
        assert!(ties > 0, "some pairs tie on cost and size");
    }

    /// [`cost`], computed on the expression, is the cost of the e-graph term `to_rec` builds,
    /// on random expressions and on the shapes whose cost depends on the order of a chain
    /// (unit, reciprocal and negative factors, grouped terms, shared subexpressions).
    #[test]
    fn cost_is_the_cost_of_the_egraph_term() {
        use proptest::strategy::{Strategy, ValueTree};
        let mut runner = proptest::test_runner::TestRunner::deterministic();
        let fixed = [
            "x",
            "-x",
            "1/x",
            "-1/(2*x)",
            "x/y/z",
            "-a*(b + c)^-2",
            "a*(b + c) + d*(e - f) - g",
            "-x - y - z",
            "(x + 1)^2*(x + 1)^3*sin(x + 1)",
            "sqrt(x)^2 + exp(x)^2 + 0*x + x^0",
            "atan2(-y, x) + max(x, -y)*min(1/2, x)",
            "2*x*y - sin(z)/3",
        ];
        let mut exprs: Vec<Expr> = fixed.iter().map(|s| motus_expr::parse(s).expect("parses")).collect();
        for _ in 0..500 {
            exprs.push(motus_expr::strategy::arb_expr().new_tree(&mut runner).expect("a tree").current());
        }
        for e in &exprs {
            let via_term = cost::Readable { with_text: false }.cost_rec(&language::to_rec(e));
            let direct = cost::expr_cost(e);
            assert_eq!((direct.total, direct.size), (via_term.total, via_term.size), "{e}");
        }
        assert_eq!(exprs.len(), fixed.len() + 500);
    }
}
