//! motus-simplify: from an expression to the most readable equivalent one.
//!
//! Two stages, each doing what it is good at:
//!
//! 1. the **normal form** of `motus-expr` does the algebra: expansion, collection over exact
//!    rationals, common denominators, trigonometric and root reduction. It is exact, canonical
//!    for polynomial and trigonometric-polynomial expressions, and fast;
//! 2. the **e-graph** ([`egraph`]) chooses the presentation: factoring and grouping
//!    (`a*(b + c)`), identities that shorten (`sin(2*x)`, `tan(x)`), bounded by iteration and
//!    node limits only;
//! 3. the **presentation stage** ([`present`], on by default): a few identities on whole sums
//!    and products (`1 - sin(u)^2 = cos(u)^2`, `a^2 + 2*a*b + b^2 = (a + b)^2`, a constant
//!    distributed or collected), in an e-graph of their own, run on the best form of the
//!    stages before; cheap enough for every derivation (which skips stage 2).
//!
//! The result is the cheapest by [`cost`] of the input, its normal form, its factored form and
//! the e-graph's choice from the normal form (ties going to the later stage, then to the
//! shorter text, so the choice is deterministic; with [`Config::ties_to_fewer_operations`],
//! to fewer printed operations first), then presented; simplification never makes an
//! expression costlier.
//!
//! An undefined input or normal form ([`motus_expr::Kind::Undefined`]: `0/0`, `log(0)`, a
//! division by something zero under the assumptions) simplifies to the undefined value, never
//! to a number; callers that take expressions from users report it.
//!
//! A choice to know: `(1/r)*d/dt(r^2*theta')` is presented expanded, `r*theta'' + 2*r'*theta'`
//! — the normal form cancels the `1/r`, and the expanded sum is both shorter and the form the
//! equations of motion are read in (one term per acceleration contribution).

pub mod egraph;
pub mod factor;

pub use egraph::{
    EgraphConfig, EgraphOutcome, PRESENTATION_MAX_INPUT_COST, StopReason, cost, egraph_simplify,
    readability_key,
};

use motus_expr::{Assumptions, Expr, Normalizer};

/// Options of a simplification.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Config {
    /// What is known about the symbols (real by default; physical parameters positive when
    /// the caller says so).
    pub assumptions: Assumptions,
    /// E-graph rounds at most.
    pub iter_limit: usize,
    /// E-graph nodes at most.
    pub node_limit: usize,
    /// Run the presentation stage ([`present`]) on the chosen form.
    pub presentation: bool,
    /// Between forms of equal [`cost`], take the one that prints fewer operations
    /// ([`readability_key`]). `derive` sets it: an equation's common parameter factor is
    /// collected, `g*(sin(theta) - nu*cos(theta)*sign(x')) - a_T` ((6.8b)). Off by default:
    /// the calculator keeps a kinematic component one term per contribution,
    /// `r'' - r*theta'^2 - r*phi'^2*sin(theta)^2` ((6.5)), which the cost rates equal to
    /// `r'' - r*(theta'^2 + phi'^2*sin(theta)^2)`.
    pub ties_to_fewer_operations: bool,
}

impl Default for Config {
    fn default() -> Config {
        let e = EgraphConfig::default();
        Config {
            assumptions: Assumptions::real(),
            iter_limit: e.iter_limit,
            node_limit: e.node_limit,
            presentation: true,
            ties_to_fewer_operations: false,
        }
    }
}

impl Config {
    /// The default limits with the given assumptions.
    pub fn with_assumptions(assumptions: Assumptions) -> Config {
        Config { assumptions, ..Config::default() }
    }

    fn egraph(&self) -> EgraphConfig {
        EgraphConfig {
            iter_limit: self.iter_limit,
            node_limit: self.node_limit,
            assumptions: self.assumptions.clone(),
            ties_to_fewer_operations: self.ties_to_fewer_operations,
        }
    }
}

/// Which stage produced the result.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Chosen {
    Input,
    NormalForm,
    /// The normal form with common factors taken out ([`factor::factor`]).
    Factored,
    Egraph,
    /// The presentation stage's form of the best of the others ([`present`]).
    Presentation,
}

/// A simplification with its stages, for `--trace` and for tests.
#[derive(Clone, Debug)]
pub struct Simplification {
    /// The result.
    pub expr: Expr,
    /// The canonical normal form.
    pub normal: Expr,
    /// The e-graph run on the normal form.
    pub egraph: EgraphOutcome,
    /// Where the result came from.
    pub chosen: Chosen,
}

/// The presentation stage alone on `e` (an expression already simplified, such as a
/// derivation's written form): the cheapest form its identities reach, `e` itself unless one
/// is strictly cheaper. Nothing when `cfg.presentation` is off.
pub fn present(e: &Expr, cfg: &Config) -> Expr {
    if !cfg.presentation {
        return e.clone();
    }
    egraph::present(e, &egraph::presentation_config(&cfg.egraph())).expr
}

/// Simplify `e` (see the crate documentation).
pub fn simplify(e: &Expr, cfg: &Config) -> Expr {
    simplify_traced(e, cfg).expr
}

/// Simplify `e`, keeping the intermediate stages.
pub fn simplify_traced(e: &Expr, cfg: &Config) -> Simplification {
    let normal = Normalizer::new(&cfg.assumptions).normal_expr(e);
    simplify_from_normal(e, normal, cfg)
}

/// [`simplify`] with the caller's normaliser (whose assumptions must be `cfg`'s): its memo
/// answers for a normal form it computed itself (a derivation's pieces, each normalised just
/// before), where a fresh normaliser would compute it again. The memo is only a cache: the
/// same result as [`simplify`].
pub fn simplify_with(nz: &mut Normalizer<'_>, e: &Expr, cfg: &Config) -> Expr {
    debug_assert!(*nz.assumptions() == cfg.assumptions, "the normaliser assumes what cfg does");
    let normal = nz.normal_expr(e);
    simplify_from_normal(e, normal, cfg).expr
}

/// Simplify several expressions with one normalizer, sharing the work on common parts.
pub fn simplify_all(exprs: &[Expr], cfg: &Config) -> Vec<Expr> {
    let mut normalizer = Normalizer::new(&cfg.assumptions);
    exprs
        .iter()
        .map(|e| {
            let normal = normalizer.normal_expr(e);
            simplify_from_normal(e, normal, cfg).expr
        })
        .collect()
}

/// Above this cost the e-graph is not run: one round of rules on a large sum can add far more
/// than the node limit before egg checks it (egg checks between rounds), and a large normal
/// form is read for its terms, not its factoring.
pub const EGRAPH_MAX_INPUT_COST: usize = 400;

thread_local! {
    static SIMPLIFICATIONS: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// Simplifications ([`simplify`], [`simplify_traced`], [`simplify_all`]'s entries) run on this
/// thread so far: a count of the simplifier's work that does not depend on the machine, for
/// tests that a derivation simplifies each value once (motus-mechanics' mass-matrix form).
pub fn simplifications() -> u64 {
    SIMPLIFICATIONS.with(std::cell::Cell::get)
}

fn simplify_from_normal(e: &Expr, normal: Expr, cfg: &Config) -> Simplification {
    SIMPLIFICATIONS.with(|n| n.set(n.get() + 1));
    // an undefined input or normal form is the result, whatever is cheaper: undefined stays
    // undefined (`0/0` is not 1, `1/(sqrt(x^2) - x)` for positive x is not `0^(-1)`)
    if e.contains_undefined() || normal.contains_undefined() {
        let undefined = Expr::undefined();
        let c = cost(&undefined);
        let egraph = EgraphOutcome {
            expr: undefined.clone(),
            stop: StopReason::Other,
            iterations: 0,
            nodes: 0,
            cost_before: c,
            cost_after: c,
        };
        return Simplification {
            expr: undefined.clone(),
            normal: undefined,
            egraph,
            chosen: Chosen::NormalForm,
        };
    }
    let (input_cost, normal_cost) = (cost(e), cost(&normal));
    // common factors taken out directly (what the e-graph spends most of its rounds on), a
    // candidate of its own. Not for a normal form far longer than the input (a power of a sum
    // with a root, expanded and rationalised: `1/(y + z + sqrt(pi))^(75/8)` has one of 3 MB):
    // no grouping of its terms makes it shorter than the input, and factoring its large
    // coefficients took 20 s. (Derive passes the normal form itself as input: never skipped.)
    let factored = if normal_cost > EGRAPH_MAX_INPUT_COST && normal_cost > 8 * input_cost {
        normal.clone()
    } else {
        factor::factor_assuming(&normal, &cfg.assumptions)
    };
    // the e-graph starts from the normal form (from the factored form it explores more: the
    // spherical projections took 2-3x longer)
    let start = &normal;
    let egraph = if normal_cost <= EGRAPH_MAX_INPUT_COST && cfg.iter_limit > 0 {
        egraph_simplify(start, &cfg.egraph())
    } else {
        let c = normal_cost;
        EgraphOutcome {
            expr: start.clone(),
            stop: StopReason::Other,
            iterations: 0,
            nodes: 0,
            cost_before: c,
            cost_after: c,
        }
    };
    // ties go to fewer printed operations (when configured), then to the later stage (`x^2` over `x*x`), then to
    // the shorter text (printed only
    // for such a tie: printing every candidate is a quarter of a large derivation)
    let ops = |x: &Expr| if cfg.ties_to_fewer_operations { x.operation_count() } else { 0 };
    let mut best = (Chosen::Input, e.clone(), (input_cost, ops(e), 3u8));
    for (chosen, candidate, k) in [
        (Chosen::NormalForm, &normal, (normal_cost, ops(&normal), 2)),
        (Chosen::Factored, &factored, (cost(&factored), ops(&factored), 1)),
        (Chosen::Egraph, &egraph.expr, (cost(&egraph.expr), ops(&egraph.expr), 0)),
    ] {
        // (a candidate is defined where the input is; one that folded to undefined is a bug
        // of its stage, never chosen)
        if candidate.contains_undefined() {
            continue;
        }
        let better = match k.cmp(&best.2) {
            std::cmp::Ordering::Less => true,
            std::cmp::Ordering::Equal => candidate.to_string() < best.1.to_string(),
            std::cmp::Ordering::Greater => false,
        };
        if better {
            best = (chosen, candidate.clone(), k);
        }
    }
    if cfg.presentation {
        // from the best form and, with the general e-graph on (not in `derive`, where time
        // counts), the normal form too: its sums are whole where the factoring split them
        // (`4*x*y*(x*y + 3*z) + 9*z^2` hides the square the normal form shows)
        let others: &[&Expr] = if cfg.iter_limit > 0 { &[&normal] } else { &[] };
        let presented = egraph::present_forms(&best.1, others, &egraph::presentation_config(&cfg.egraph()));
        if presented.expr != best.1 {
            return Simplification { expr: presented.expr, normal, egraph, chosen: Chosen::Presentation };
        }
    }
    Simplification { expr: best.1, normal, egraph, chosen: best.0 }
}
