//! motus-compile: right-hand sides as fast code. Expressions over a time, a state vector and
//! parameters become a flat instruction [`Tape`], which runs in an interpreter, as native code
//! (feature `jit`, by Cranelift), or as exported Rust or C source.
//!
//! ```text
//! Expr… ─TapeBuilder─▶ value graph ─tape(outputs)─▶ Tape ─eval──────▶ f64s   (interpreter)
//!        (CSE, folding)             (DCE, slots)        ├─JitTape───▶ native fn (feature jit)
//!                                                       └─to_rust/to_c▶ source
//! ```
//!
//! # Design
//!
//! - **Value graph.** [`TapeBuilder`] lowers expressions by value numbering: each `Expr` node
//!   is lowered once (memo on the hash-consed node), and every operation is hash-consed on
//!   `(op, operands)` (commutative operands ordered), so `sin(x)^2 + sin(x)` has one `sin`.
//!   Exact constants and `pi` become `f64` constants; an operation on constants is folded on
//!   the spot with the same `f64` function that runs later ([`Op::apply`]), so folding never
//!   changes a result. Only exact identities are applied (`x*1`, `x*(-1) = -x`,
//!   `a + (-b) = a - b`, `-(-x)`): the tape computes what the expression says, in its order.
//! - **Lowering.** Sums fold left in the expression's order, subtracting negative terms;
//!   products are quotients (one division instead of a reciprocal and a product). Factors and
//!   terms that depend on parameters only are grouped and computed apart (`g*sin(x)/l` is
//!   `sin(x) * (g/l)`); that reassociation moves results by an ulp or so, within the error
//!   bound of the expression's own evaluation, which the property tests check. Integer powers up to 64 are square-and-multiply chains (the scheme of
//!   `f64::powi`), negative ones a reciprocal; `x^(p/2)` uses `sqrt`, `x^(1/3)` and `x^(2/3)`
//!   `cbrt`, other odd roots are real for negative bases as `motus_expr`'s `eval` defines
//!   them. Vector functions are an error, and so is a symbol that is no input, named with the
//!   output it occurs in and the nearest input.
//! - **Tapes.** [`TapeBuilder::tape`] cuts a tape for any list of outputs: dead code is
//!   dropped; the instructions that depend on parameters only form a *prelude*, run when the
//!   parameters change (`sin(lambda)`, `g/l`), the others the body, run on every call; slots
//!   are `[t, y…, p…, constants…, prelude…, temporaries…]`, and a temporary's slot is reused
//!   after its last use (a LIFO free list, so the scratch stays small and hot). Everything is
//!   built in creation order: the same input gives the same tape.
//! - **Interpreter.** A tape carries its code for the interpreter, built with it: one typed
//!   instruction per tape instruction, whose operand is read from an *accumulator* (a register
//!   of the loop) when it is the previous instruction's result, so that chains of operations
//!   do not go through memory; a binary operation and the next one on its result fused into
//!   one instruction (one dispatch for two); a `sin` and a `cos` of one value computed
//!   together (one `sincos` call, whose bits are those of `sin` and `cos`). [`Tape::eval`] runs it in one
//!   loop, a `match` per instruction, over a slot buffer whose length is a power of two, so
//!   that masked indices need no bounds check (all slots are checked once, when the code is
//!   built). The [`Scratch`] buffer holds the constants and the prelude's values between calls
//!   (the prelude runs again when `p` differs bit for bit from the last call's); [`Compiled`]
//!   (from [`Tape::bind`]) and [`FirstOrderSystem`] own buffers with the prelude's values for
//!   their parameters, computed when the parameters are set, so a call copies `t` and `y` in,
//!   runs the body and copies the outputs out, with one flag check (a `RefCell`) and the
//!   slices' lengths as the only checks: `Fn(f64, &[f64], &mut [f64])` with no allocation
//!   and no atomic; [`Tape::eval`] itself uses a thread-local scratch.
//! - **Native code** (feature `jit`). `JitTape` compiles the tape with Cranelift to
//!   `extern "C" fn(t, *const y, *const p, *mut out)` (and the prelude and body apart):
//!   arithmetic, `sqrt`, `abs` and `sign` inline, the other functions as calls of helpers that
//!   apply [`Op::apply`], so the JIT and the interpreter agree bit for bit. `JitCompiled`
//!   (from `JitTape::bind`) runs the prelude once per parameter values into a cache it owns;
//!   it is `Send + Sync` and needs no scratch.
//! - **First-order systems.** [`FirstOrderSystem`] turns `EquationsOfMotion` into
//!   `y = [q1, q1', q2, q2', …]`, `dy = [q1', q1'', …]`, with the reactions and extra scalar
//!   outputs (stop conditions) compiled in the same graph, where `q''` and reaction names
//!   stand for their computed values.
//! - **Mass-matrix systems.** [`MassMatrixSystem`] compiles `M(q, t) q'' = f(q, q', t)`: one
//!   tape (interpreted, or native with `into_native`) fills `M` and `f`, then a dense solve
//!   gives `q''` in buffers allocated at construction: LDLᵀ ([`ldlt_solve_in_place`]) for a
//!   symmetric `M`, LU with partial pivoting ([`lu_solve_in_place`]) for any other and where
//!   LDLᵀ meets a pivot that is not positive; a singular `M` is a [`SingularMassMatrix`] error.
//! - **Source export.** [`Tape::to_rust`], [`Tape::to_c`]: one `let` / `const double` per
//!   instruction, the same operations in the same order; [`Tape::to_rust_with_prelude`] and
//!   [`Tape::to_c_with_prelude`] also write the prelude and the body as two functions, so
//!   that the parameters' values are computed once per parameter set (`motus codegen`).
//! - **Reference tapes.** [`TapeBuilder::unoptimised`] shares and hoists nothing, with the
//!   same operations otherwise: the tests check that sharing and hoisting change no bit
//!   (against [`TapeBuilder::without_angle_differences`]: the one rewrite that changes bits,
//!   `sin`/`cos` of differences of angles from the angles', is checked within its bound).

mod error;
mod export;
mod interp;
mod lower;
mod mass_matrix;
mod system;
mod tape;

#[cfg(feature = "jit")]
mod jit;

pub use error::CompileError;
pub use interp::{Compiled, Scratch};
pub use lower::{Switch, TapeBuilder, Value};
pub use mass_matrix::{
    MassMatrixSystem, NotPositiveDefinite, SingularMassMatrix, ldlt_solve_in_place, lu_solve_in_place,
    solve_mass_matrix,
};
pub use system::FirstOrderSystem;
pub use tape::{Inputs, Instr, Op, Tape};

#[cfg(feature = "jit")]
pub use jit::{JitCompiled, JitTape};
