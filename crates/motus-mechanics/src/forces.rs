//! Force expressions: a parsed expression ([`Ast`]) evaluated to a vector, with vectors and
//! scalars told apart. Basis vectors (`i`, `j`, `k`, and the system's `e_r`, …), `pos`, `vel`
//! are vectors; `speed` and every other name are scalars; `dot`, `cross`, `norm`, `unit` have
//! their vector meaning. Mistakes are reported with the span of the offending part.

use motus_expr::{Ast, AstKind, BigRational, BinOp, Callee, Expr, Func, Span, Symbol};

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
    /// A divisor (or the vector of `unit`, or the base of a negative power) that is
    /// identically zero once the model's fixed coordinates and frame are in: `unit(vel)` of a
    /// particle whose every coordinate is fixed.
    #[error("division by zero: `{what}` is identically 0 in this model")]
    DivisionByZero { what: String },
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
            ForceErrorKind::DivisionByZero { .. } => Some(
                "with the fixed coordinates put in, this vanishes for every state, so the force is undefined (a direction `unit(v)` needs a nonzero `v`)".into(),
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
}

/// Every basis-vector name of every system (for "not a basis vector of this system").
pub const ALL_BASIS_NAMES: [&str; 10] =
    ["i", "j", "k", "e_r", "e_phi", "e_z", "e_theta", "e_t", "e_n", "e_b"];

/// Evaluate a force expression to a vector.
pub fn force_vector(ast: &Ast, cx: &Context<'_>) -> Result<Vector, ForceError> {
    match eval(ast, cx)? {
        Value::Vector(v) => Ok(v),
        Value::Scalar(_) => Err(ForceError { kind: ForceErrorKind::NotAVector, span: ast.span }),
    }
}

/// Evaluate an expression that may be scalar or vector.
pub fn eval(ast: &Ast, cx: &Context<'_>) -> Result<Value, ForceError> {
    let err = |kind, span| Err(ForceError { kind, span });
    Ok(match &ast.kind {
        AstKind::Num(_) | AstKind::Pi => Value::Scalar(ast.to_expr()),
        AstKind::Sym(s) => {
            if let Some((_, v)) = cx.vectors.iter().find(|(n, _)| n == s) {
                Value::Vector(v.clone())
            } else if let Some((_, e)) = cx.scalars.iter().find(|(n, _)| n == s) {
                Value::Scalar(e.clone())
            } else if cx.foreign_vectors.contains(s) {
                return err(
                    ForceErrorKind::BasisNotInSystem { name: s.to_string(), system: cx.system },
                    ast.span,
                );
            } else {
                Value::Scalar(Expr::sym(*s))
            }
        }
        AstKind::Neg(a) => match eval(a, cx)? {
            Value::Scalar(e) => Value::Scalar(-e),
            Value::Vector(v) => Value::Vector(v.neg()),
        },
        AstKind::Binary(op, a, b) => {
            let (va, vb) = (eval(a, cx)?, eval(b, cx)?);
            let mismatch = |expected| {
                err(
                    ForceErrorKind::Mismatch { op: op.symbol().into(), expected, found: found(&va, &vb) },
                    ast.span,
                )
            };
            match (op, va.clone(), vb.clone()) {
                (BinOp::Add, Value::Scalar(x), Value::Scalar(y)) => Value::Scalar(x + y),
                (BinOp::Add, Value::Vector(x), Value::Vector(y)) => Value::Vector(x.add(&y)),
                (BinOp::Sub, Value::Scalar(x), Value::Scalar(y)) => Value::Scalar(x - y),
                (BinOp::Sub, Value::Vector(x), Value::Vector(y)) => Value::Vector(x.sub(&y)),
                (BinOp::Add | BinOp::Sub, _, _) => return mismatch("two scalars or two vectors"),
                (BinOp::Mul, Value::Scalar(x), Value::Scalar(y)) => Value::Scalar(x * y),
                (BinOp::Mul, Value::Scalar(x), Value::Vector(v))
                | (BinOp::Mul, Value::Vector(v), Value::Scalar(x)) => Value::Vector(v.scale(&x)),
                (BinOp::Mul, Value::Vector(_), Value::Vector(_)) => {
                    return mismatch("a scalar on one side (use `dot` or `cross` for two vectors)");
                }
                (BinOp::Div, _, Value::Scalar(y)) if y.is_identically_zero() => {
                    return err(ForceErrorKind::DivisionByZero { what: y.to_string() }, b.span);
                }
                (BinOp::Div, Value::Scalar(x), Value::Scalar(y)) => Value::Scalar(x / y),
                (BinOp::Div, Value::Vector(v), Value::Scalar(y)) => {
                    Value::Vector(v.scale(&Expr::powi(y, -1)))
                }
                (BinOp::Div, _, Value::Vector(_)) => return mismatch("a scalar divisor"),
                (BinOp::Pow, Value::Scalar(x), Value::Scalar(y))
                    if y.as_num().is_some_and(|n| n < &BigRational::from_integer(0.into()))
                        && x.is_identically_zero() =>
                {
                    return err(ForceErrorKind::DivisionByZero { what: x.to_string() }, a.span);
                }
                (BinOp::Pow, Value::Scalar(x), Value::Scalar(y)) => Value::Scalar(Expr::pow(x, y)),
                (BinOp::Pow, _, _) => {
                    return err(ForceErrorKind::VectorInScalarPosition("^".into()), ast.span);
                }
            }
        }
        AstKind::Call { func, args } => {
            let vals: Vec<Value> = args.iter().map(|a| eval(a, cx)).collect::<Result<_, _>>()?;
            let vector_arg = |i: usize, name: &'static str| match &vals[i] {
                Value::Vector(v) => Ok(v.clone()),
                Value::Scalar(_) => Err(ForceError {
                    kind: ForceErrorKind::WrongArgument { func: name, expected: "vectors" },
                    span: args[i].span,
                }),
            };
            match func {
                Callee::Func(Func::Dot) => Value::Scalar(vector_arg(0, "dot")?.dot(&vector_arg(1, "dot")?)),
                Callee::Func(Func::Cross) => {
                    Value::Vector(vector_arg(0, "cross")?.cross(&vector_arg(1, "cross")?))
                }
                Callee::Func(Func::Norm) => Value::Scalar(vector_arg(0, "norm")?.norm()),
                Callee::Func(Func::Unit) => {
                    let v = vector_arg(0, "unit")?;
                    let norm = v.norm();
                    if norm.is_identically_zero() {
                        let what = format!("norm({})", args[0].to_expr());
                        return err(ForceErrorKind::DivisionByZero { what }, args[0].span);
                    }
                    Value::Vector(v.scale(&Expr::powi(norm, -1)))
                }
                _ => {
                    let mut scalars = Vec::with_capacity(vals.len());
                    for (v, a) in vals.into_iter().zip(args) {
                        match v {
                            Value::Scalar(e) => scalars.push(e),
                            Value::Vector(_) => {
                                return err(
                                    ForceErrorKind::VectorInScalarPosition(func.name().into()),
                                    a.span,
                                );
                            }
                        }
                    }
                    Value::Scalar(match func {
                        Callee::Sqrt => Expr::sqrt(scalars.pop().expect("one argument")),
                        Callee::Func(f) => Expr::call(*f, scalars),
                    })
                }
            }
        }
    })
}

fn found(a: &Value, b: &Value) -> &'static str {
    match (a, b) {
        (Value::Scalar(_), Value::Vector(_)) => "a scalar and a vector",
        (Value::Vector(_), Value::Scalar(_)) => "a vector and a scalar",
        (Value::Vector(_), Value::Vector(_)) => "two vectors",
        _ => a.kind(),
    }
}
