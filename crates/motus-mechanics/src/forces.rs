//! Force expressions: a parsed expression ([`Ast`]) evaluated to a vector, with vectors and
//! scalars told apart. Basis vectors (`i`, `j`, `k`, and the system's `e_r`, …), `pos`, `vel`
//! are vectors; `speed` and every other name are scalars; `dot`, `cross`, `norm`, `unit` have
//! their vector meaning. Mistakes are reported with the span of the offending part.

use motus_expr::{
    Assumptions, Ast, AstKind, BigRational, BinOp, Callee, Expr, Func, Normalizer, Span, Substitution, Symbol,
};

use crate::Vector;

/// Why a force expression has no vector value.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ForceErrorKind {
    #[error("`{name}` is not a basis vector of {system} coordinates")]
    BasisNotInSystem { name: String, system: &'static str },
    #[error("a force must be a vector, but this is a scalar")]
    NotAVector,
    #[error("`{op}` needs {expected}, but {found}")]
    Mismatch { op: String, expected: &'static str, found: &'static str },
    #[error("`{func}` takes {expected}")]
    WrongArgument { func: &'static str, expected: &'static str },
    #[error("a vector cannot be raised to a power or passed to `{0}`")]
    VectorInScalarPosition(String),
    /// A divisor (or the vector of `unit`, the base of a negative power, the argument of
    /// `log`) that is identically zero once the model's fixed coordinates and frame are in:
    /// `(r - l)/(r - l)` with `r` fixed to `l`, `unit(vel)` of a particle whose every
    /// coordinate is fixed. `what` is the part in its role (``division by `r - l` ``), `at`
    /// the values that make it 0 (`r = l`; empty when it is 0 whatever they are).
    #[error("undefined {}: {what}, which is 0 {}", where_(at), there(at))]
    Undefined { what: String, at: String },
}

fn where_(at: &str) -> String {
    if at.is_empty() { "in this model".into() } else { format!("where {at}") }
}

fn there(at: &str) -> &'static str {
    if at.is_empty() { "for every state" } else { "there" }
}

/// A force-expression error with the span of the part it is about.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{kind}")]
pub struct ForceError {
    pub kind: ForceErrorKind,
    pub span: Span,
}

impl ForceError {
    /// A hint for the user.
    pub fn hint(&self) -> Option<String> {
        match &self.kind {
            ForceErrorKind::BasisNotInSystem { .. } => {
                Some("write the force on the system's basis, or on i, j, k when the system has them".into())
            }
            ForceErrorKind::NotAVector => Some("multiply by a direction, e.g. `-m*g*k`".into()),
            ForceErrorKind::Mismatch { .. } => {
                Some("vectors add to vectors; scale a vector by a scalar".into())
            }
            ForceErrorKind::Undefined { .. } => Some(
                "with the fixed coordinates put in, this vanishes for every state, so the force is undefined: write it without this part, or free the coordinate (a direction `unit(v)` needs a nonzero `v`)".into(),
            ),
            _ => None,
        }
    }
}

/// A value of a force expression.
#[derive(Clone, Debug)]
pub enum Value {
    Scalar(Expr),
    Vector(Vector),
}

impl Value {
    fn kind(&self) -> &'static str {
        match self {
            Value::Scalar(_) => "a scalar",
            Value::Vector(_) => "a vector",
        }
    }
}

/// What names mean while a force is evaluated.
pub struct Context<'a> {
    /// The system's name, for messages.
    pub system: &'static str,
    /// Vector names and their values on the working basis (`i, j, k`, the system's basis,
    /// `pos`, `vel`, other particles' positions, …).
    pub vectors: &'a [(Symbol, Vector)],
    /// Names that are vectors in some system but not this one (`j` for curvature-only
    /// intrinsic coordinates, `e_theta` in cylindrical ones).
    pub foreign_vectors: &'a [Symbol],
    /// Scalar names with a value (`speed`).
    pub scalars: &'a [(Symbol, Expr)],
    /// The fixed coordinates and their rates, put in where they are named: every divisor is
    /// tested with them in (`r - l` with `r = l` is 0).
    pub fixed: &'a Substitution,
    /// What is known of the parameters' signs, for the zero tests.
    pub assumptions: &'a Assumptions,
}

/// Every basis-vector name of every system (for "not a basis vector of this system").
pub const ALL_BASIS_NAMES: [&str; 10] =
    ["i", "j", "k", "e_r", "e_phi", "e_z", "e_theta", "e_t", "e_n", "e_b"];

/// Whether `name` is a basis vector's: `e_r`, or another particle's, `e_r_B` (the vectors of a
/// [`Context`] are the basis vectors, `pos`, `vel`, `pos_B`, `vel_B` and `<basis>_B`: no other
/// name of them starts with a basis vector's name and `_`).
pub fn is_basis_name(name: &str) -> bool {
    ALL_BASIS_NAMES.iter().any(|b| {
        name.strip_prefix(b).is_some_and(|rest| rest.is_empty() || (rest.len() > 1 && rest.starts_with('_')))
    })
}

/// Evaluate a force expression to a vector.
pub fn force_vector(ast: &Ast, cx: &Context<'_>) -> Result<Vector, ForceError> {
    match eval(ast, cx)? {
        Value::Vector(v) => Ok(v),
        Value::Scalar(_) => Err(ForceError { kind: ForceErrorKind::NotAVector, span: ast.span }),
    }
}

/// Evaluate an expression that may be scalar or vector.
pub fn eval(ast: &Ast, cx: &Context<'_>) -> Result<Value, ForceError> {
    let mut ev = Evaluator { cx, normalizer: None };
    ev.eval(ast).map(|known| known.value)
}

/// A value with its norm when that is known exactly and cheaply: a basis vector's is 1, so is
/// `unit(v)`'s, so `unit(unit(v))` is `unit(v)` without a norm of a quotient of norms (whose
/// size grew eightfold per level of nesting).
struct Known {
    value: Value,
    norm: Option<Expr>,
}

impl Known {
    fn scalar(e: Expr) -> Known {
        Known { value: Value::Scalar(e), norm: None }
    }

    fn vector(v: Vector) -> Known {
        Known { value: Value::Vector(v), norm: None }
    }
}

struct Evaluator<'c, 'a> {
    cx: &'c Context<'a>,
    /// For the zero tests under the assumptions, made when first needed.
    normalizer: Option<Normalizer<'a>>,
}

impl<'a> Evaluator<'_, 'a> {
    fn vanishes(&mut self, e: &Expr) -> bool {
        motus_expr::vanishes(e, self.cx.assumptions, &mut self.normalizer)
    }

    /// The error for `part`, which is 0 where it must not be (`what`: ``division by `r - l` ``),
    /// naming the fixed values it names and the vectors it names that are zero (`vel = 0`).
    fn undefined(&mut self, part: &Ast, what: String) -> ForceError {
        let mut at = self.cx.fixed.describe(part);
        let mut named: Vec<Symbol> = Vec::new();
        for (s, _) in part.symbols_with_spans() {
            if named.contains(&s) {
                continue;
            }
            named.push(s);
            let Some((_, v)) = self.cx.vectors.iter().find(|(n, _)| *n == s) else { continue };
            if v.0.iter().all(|c| self.vanishes(c)) {
                let sep = if at.is_empty() { "" } else { ", " };
                at = format!("{at}{sep}{s} = 0");
            }
        }
        ForceError { kind: ForceErrorKind::Undefined { what, at }, span: part.span }
    }

    fn eval(&mut self, ast: &Ast) -> Result<Known, ForceError> {
        let cx = self.cx;
        let err = |kind, span| Err(ForceError { kind, span });
        Ok(match &ast.kind {
            AstKind::Num(_) | AstKind::Pi => Known::scalar(ast.to_expr()),
            AstKind::Sym(s) => {
                if let Some((_, v)) = cx.vectors.iter().find(|(n, _)| n == s) {
                    // the basis vectors are unit vectors
                    let norm = is_basis_name(s.name()).then(Expr::one);
                    Known { value: Value::Vector(v.clone()), norm }
                } else if let Some((_, e)) = cx.scalars.iter().find(|(n, _)| n == s) {
                    Known::scalar(e.clone())
                } else if let Some(e) = cx.fixed.get(*s) {
                    Known::scalar(e.clone())
                } else if cx.foreign_vectors.contains(s) {
                    return err(
                        ForceErrorKind::BasisNotInSystem { name: s.to_string(), system: cx.system },
                        ast.span,
                    );
                } else {
                    Known::scalar(Expr::sym(*s))
                }
            }
            AstKind::Neg(a) => {
                let known = self.eval(a)?;
                let value = match known.value {
                    Value::Scalar(e) => Value::Scalar(-e),
                    Value::Vector(v) => Value::Vector(v.neg()),
                };
                Known { value, norm: known.norm }
            }
            AstKind::Sum(terms) => {
                // every term's parts gathered, then one sum per component: adding the terms
                // one by one would copy the sum so far at each (quadratic in the length)
                let mut scalars: Vec<Expr> = Vec::new();
                let mut vectors: [Vec<Expr>; 3] = Default::default();
                let mut first: Option<&'static str> = None;
                for t in terms {
                    let v = self.eval(&t.ast)?.value;
                    let kind = v.kind();
                    if *first.get_or_insert(kind) != kind {
                        let found = if kind == "a vector" {
                            "a scalar and a vector"
                        } else {
                            "a vector and a scalar"
                        };
                        return err(
                            ForceErrorKind::Mismatch {
                                op: t.op.symbol().into(),
                                expected: "two scalars or two vectors",
                                found,
                            },
                            t.upto,
                        );
                    }
                    let negate = t.op == BinOp::Sub;
                    match v {
                        Value::Scalar(e) => scalars.push(if negate { -e } else { e }),
                        Value::Vector(v) => {
                            let v = if negate { v.neg() } else { v };
                            for (parts, c) in vectors.iter_mut().zip(v.0) {
                                parts.push(c);
                            }
                        }
                    }
                }
                if first == Some("a vector") {
                    let [x, y, z] = vectors.map(Expr::add);
                    Known::vector(Vector::new(x, y, z))
                } else {
                    Known::scalar(Expr::add(scalars))
                }
            }
            AstKind::Product(factors) => {
                let mut scalars: Vec<Expr> = Vec::new();
                let mut vector: Option<Known> = None;
                for f in factors {
                    let known = self.eval(&f.ast)?;
                    match (f.op, known.value) {
                        (BinOp::Div, Value::Scalar(y)) => {
                            if self.vanishes(&y) {
                                let what = format!("division by `{}`", f.ast.to_expr());
                                return Err(self.undefined(&f.ast, what));
                            }
                            scalars.push(Expr::powi(y, -1));
                        }
                        (BinOp::Div, Value::Vector(_)) => {
                            let found =
                                if vector.is_some() { "two vectors" } else { "a scalar and a vector" };
                            return err(
                                ForceErrorKind::Mismatch {
                                    op: "/".into(),
                                    expected: "a scalar divisor",
                                    found,
                                },
                                f.upto,
                            );
                        }
                        (_, Value::Scalar(x)) => scalars.push(x),
                        (_, Value::Vector(v)) => {
                            if vector.is_some() {
                                return err(
                                    ForceErrorKind::Mismatch {
                                        op: "*".into(),
                                        expected: "a scalar on one side (use `dot` or `cross` for two vectors)",
                                        found: "two vectors",
                                    },
                                    f.upto,
                                );
                            }
                            vector = Some(Known { value: Value::Vector(v), norm: known.norm });
                        }
                    }
                }
                let scale = Expr::mul(scalars);
                match vector {
                    None => Known::scalar(scale),
                    Some(Known { value: Value::Vector(v), norm }) => {
                        let norm = norm.map(|n| Expr::call1(Func::Abs, scale.clone()) * n);
                        Known { value: Value::Vector(v.scale(&scale)), norm }
                    }
                    Some(_) => unreachable!("a vector factor"),
                }
            }
            AstKind::Pow(a, b) => {
                let (x, y) = (self.eval(a)?.value, self.eval(b)?.value);
                match (x, y) {
                    (Value::Scalar(x), Value::Scalar(y)) => {
                        if y.as_num().is_some_and(|n| n < &BigRational::from_integer(0.into()))
                            && self.vanishes(&x)
                        {
                            let what = format!("division by `{}`", a.to_expr());
                            return Err(self.undefined(a, what));
                        }
                        Known::scalar(Expr::pow(x, y))
                    }
                    _ => return err(ForceErrorKind::VectorInScalarPosition("^".into()), ast.span),
                }
            }
            AstKind::Call { func, args } => {
                let mut vals = Vec::with_capacity(args.len());
                for a in args {
                    vals.push(self.eval(a)?);
                }
                let vector_arg = |i: usize, name: &'static str| match &vals[i].value {
                    Value::Vector(v) => Ok(v.clone()),
                    Value::Scalar(_) => Err(ForceError {
                        kind: ForceErrorKind::WrongArgument { func: name, expected: "vectors" },
                        span: args[i].span,
                    }),
                };
                match func {
                    Callee::Func(Func::Dot) => {
                        Known::scalar(vector_arg(0, "dot")?.dot(&vector_arg(1, "dot")?))
                    }
                    Callee::Func(Func::Cross) => {
                        Known::vector(vector_arg(0, "cross")?.cross(&vector_arg(1, "cross")?))
                    }
                    Callee::Func(Func::Norm) => {
                        let v = vector_arg(0, "norm")?;
                        Known::scalar(vals[0].norm.clone().unwrap_or_else(|| v.norm()))
                    }
                    Callee::Func(Func::Unit) => {
                        let v = vector_arg(0, "unit")?;
                        let unit = match vals[0].norm.take() {
                            // a unit vector is its own direction (and is nonzero)
                            Some(n) if n.is_one() => v,
                            known => {
                                // the zero vector has no direction: each component 0
                                if v.0.iter().all(|c| self.vanishes(c)) {
                                    let what = format!("`unit` of `{}`", args[0].to_expr());
                                    return Err(self.undefined(&args[0], what));
                                }
                                let norm = known.unwrap_or_else(|| v.norm());
                                v.scale(&Expr::powi(norm, -1))
                            }
                        };
                        Known { value: Value::Vector(unit), norm: Some(Expr::one()) }
                    }
                    _ => {
                        let mut scalars = Vec::with_capacity(vals.len());
                        for (v, a) in vals.into_iter().zip(args) {
                            match v.value {
                                Value::Scalar(e) => scalars.push(e),
                                Value::Vector(_) => {
                                    return err(
                                        ForceErrorKind::VectorInScalarPosition(func.name().into()),
                                        a.span,
                                    );
                                }
                            }
                        }
                        if *func == Callee::Func(Func::Log) && self.vanishes(&scalars[0]) {
                            let what = format!("`log` of `{}`", args[0].to_expr());
                            return Err(self.undefined(&args[0], what));
                        }
                        Known::scalar(match func {
                            Callee::Sqrt => Expr::sqrt(scalars.pop().expect("one argument")),
                            Callee::Func(f) => Expr::call(*f, scalars),
                        })
                    }
                }
            }
        })
    }
}
