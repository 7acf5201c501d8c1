//! The equations an analysis works on, and the context shared by its parts: the normalizer,
//! the simplifier's configuration, and the parameter values for numeric decisions.

use std::collections::{BTreeMap, HashMap};

use motus_expr::{Assumptions, BigRational, Expr, Kind, NormalForm, Normalizer, Symbol};
use motus_mechanics::{EquationsOfMotion, MassMatrixForm};
use motus_simplify::{Config, simplify};

use crate::AnalysisError;

/// Second-order equations of motion `q_i'' = f_i(q, q', t)` with what the analysis needs to
/// know about their symbols.
#[derive(Clone, Debug)]
pub struct System {
    /// The time symbol (`t`).
    pub time: Symbol,
    /// The free coordinates `q_i`, in the order of the equations.
    pub coordinates: Vec<Symbol>,
    /// `f_i`: each `q_i''` as an expression of `t`, the parameters, `q` and `q'`; in the
    /// mass-matrix form (`mass_matrix` given) the right sides of `M q'' = f` instead.
    pub rhs: Vec<Expr>,
    /// `M(q, t)` of `M q'' = f` when the equations are in the mass-matrix form (the explicit
    /// solve of a coupled chain is too long to analyse): then `f(q, 0) = 0` at an equilibrium
    /// where `M` is regular, and the linearisation there is `M(q_E)^-1` times `f`'s.
    pub mass_matrix: Option<Vec<Vec<Expr>>>,
    /// Parameter values, for the decisions that need numbers (a sign no assumption proves, a
    /// root no formula gives). May be empty: then such decisions are left open.
    pub parameters: Vec<(Symbol, f64)>,
    /// What is known of the symbols (physical parameters positive).
    pub assumptions: Assumptions,
    /// Initial values of coordinates (`q`) and rates (`q'`), possibly symbolic; a coordinate or
    /// rate not listed starts at zero, as in the simulator.
    pub initial: Vec<(Symbol, Expr)>,
}

impl System {
    /// The system of hand-built or derived equations, with the given context.
    pub fn from_equations(
        eom: &EquationsOfMotion,
        time: Symbol,
        parameters: Vec<(Symbol, f64)>,
        assumptions: Assumptions,
        initial: Vec<(Symbol, Expr)>,
    ) -> Result<System, AnalysisError> {
        let mut coordinates = Vec::new();
        let mut rhs = Vec::new();
        for q in &eom.free_coordinates {
            let eq = eom
                .equations
                .iter()
                .find(|e| e.coordinate == *q)
                .ok_or(AnalysisError::MissingEquation(*q))?;
            coordinates.push(*q);
            rhs.push(eq.rhs.clone());
        }
        let system = System { time, coordinates, rhs, mass_matrix: None, parameters, assumptions, initial };
        system.check_initial()?;
        Ok(system)
    }

    /// The system of equations in the mass-matrix form `M(q, t) q'' = f(q, q', t)`, with the
    /// given context.
    pub fn from_mass_matrix(
        form: &MassMatrixForm,
        time: Symbol,
        parameters: Vec<(Symbol, f64)>,
        assumptions: Assumptions,
        initial: Vec<(Symbol, Expr)>,
    ) -> Result<System, AnalysisError> {
        let system = System {
            time,
            coordinates: form.free_coordinates.clone(),
            rhs: form.forcing.clone(),
            mass_matrix: Some(form.mass_matrix.clone()),
            parameters,
            assumptions,
            initial,
        };
        system.check_initial()?;
        Ok(system)
    }

    fn check_initial(&self) -> Result<(), AnalysisError> {
        for (s, _) in &self.initial {
            if s.order() > 1 || !self.coordinates.contains(&s.base()) {
                return Err(AnalysisError::InitialNotCoordinate(*s));
            }
        }
        Ok(())
    }

    /// Whether `s` is a coordinate, a rate of one, or the time.
    pub fn is_state_or_time(&self, s: Symbol) -> bool {
        s == self.time || self.coordinates.contains(&s.base())
    }

    /// The system with parameters replaced by expressions (`--set`): in the equations and the
    /// initial values.
    pub fn with_substitutions(&self, set: &[(Symbol, Expr)]) -> Result<System, AnalysisError> {
        let mut out = self.clone();
        for (s, by) in set {
            if self.is_state_or_time(*s) {
                return Err(AnalysisError::SetNotParameter(*s));
            }
            out.rhs = out.rhs.iter().map(|e| e.subs(*s, by)).collect();
            if let Some(m) = &mut out.mass_matrix {
                *m = m.iter().map(|row| row.iter().map(|e| e.subs(*s, by)).collect()).collect();
            }
            out.initial = out.initial.iter().map(|(q, e)| (*q, e.subs(*s, by))).collect();
        }
        Ok(out)
    }

    /// The initial value of `s` (a coordinate or a rate): as given, or zero.
    pub fn initial_value(&self, s: Symbol) -> Expr {
        self.initial.iter().find(|(q, _)| *q == s).map(|(_, e)| e.clone()).unwrap_or_else(Expr::zero)
    }
}

/// An `f64` as the exact decimal it prints as (`9.81` is `981/100`).
pub fn number(v: f64) -> Expr {
    if v.is_finite() {
        let text = format!("{v}");
        if let Ok(e) = motus_expr::parse(&text)
            && e.as_num().is_some()
        {
            return e;
        }
        if let Some(r) = BigRational::from_float(v) {
            return Expr::num(r);
        }
    }
    Expr::zero()
}

/// What the parts of an analysis share.
pub(crate) struct Ctx<'a> {
    pub sys: &'a System,
    pub norm: Normalizer<'a>,
    pub config: Config,
    pub values: BTreeMap<Symbol, f64>,
    /// [`Ctx::simplify`]'s answers by normal form: the e-graph is the analysis's cost (a
    /// double pendulum's roots and conditions simplify the same discriminants at each
    /// equilibrium, an n-link's stiffness entries recur across its 2^n equilibria), and its
    /// answer depends on the normal form and the fixed configuration only.
    simplified: HashMap<Expr, Expr>,
}

impl<'a> Ctx<'a> {
    pub fn new(sys: &'a System) -> Ctx<'a> {
        Ctx {
            sys,
            norm: Normalizer::new(&sys.assumptions),
            config: Config::with_assumptions(sys.assumptions.clone()),
            values: sys.parameters.iter().copied().collect(),
            simplified: HashMap::new(),
        }
    }

    pub fn nf(&mut self, e: &Expr) -> NormalForm {
        self.norm.normalize(e)
    }

    pub fn normal(&mut self, e: &Expr) -> Expr {
        self.norm.normal_expr(e)
    }

    pub fn is_zero(&mut self, e: &Expr) -> bool {
        self.norm.normalize(e).is_zero()
    }

    pub fn equivalent(&mut self, a: &Expr, b: &Expr) -> bool {
        self.norm.equivalent(a, b)
    }

    /// The most readable form (the simplifier), for output.
    pub fn simplify(&mut self, e: &Expr) -> Expr {
        let n = self.normal(e);
        if let Some(done) = self.simplified.get(&n) {
            return done.clone();
        }
        let done = simplify(&n, &self.config);
        self.simplified.insert(n, done.clone());
        done
    }

    /// The value at the parameter values, if every symbol has one.
    pub fn value(&self, e: &Expr) -> Option<f64> {
        e.eval(&|s| self.values.get(&s).copied()).ok()
    }

    /// The value with extra bindings (coordinates, time) on top of the parameters.
    pub fn value_with(&self, e: &Expr, extra: &BTreeMap<Symbol, f64>) -> Option<f64> {
        e.eval(&|s| extra.get(&s).or_else(|| self.values.get(&s)).copied()).ok()
    }

    /// Whether the expression depends on a coordinate, a rate or the time.
    pub fn depends_on_state(&self, e: &Expr) -> bool {
        e.any_symbol(&|s| self.sys.is_state_or_time(s))
    }
}

/// Whether an expression contains a root (a power with a fractional exponent).
pub(crate) fn has_root(e: &Expr) -> bool {
    let mut found = false;
    e.visit(&mut |x| {
        if let Kind::Pow(_, p) = x.kind()
            && p.as_num().is_some_and(|n| !n.is_integer())
        {
            found = true;
        }
    });
    found
}
