//! The right-hand side of a mass-matrix system `M(q, t) q'' = f(q, q', t)`: one tape computes
//! `M` (row-major) and `f` together (sharing their subexpressions), then a dense solve gives
//! `q''` in buffers allocated once, at construction.
//!
//! The solve (solve.rs): when `M` is symmetric (each entry `(i, j)` the same expression as
//! `(j, i)`, or the same normal form; so is every `M` of a kinetic energy, the n-link
//! pendulum's included), LDLᵀ without pivoting, the work of LU halved and no pivot search; at a
//! state where a pivot is not positive (`M` indefinite, singular or NaN there) the tape runs
//! again and LU with partial pivoting decides, so a singular `M` is the same
//! [`SingularMassMatrix`] as before. Any other `M`: LU. This is a decision about bits: LDLᵀ's
//! `q''` differs from LU's by rounding (both are backward stable; tests/mass_matrix_solve.rs
//! checks the residuals and the agreement); the interpreter and the native tape still share
//! the solve, so they agree bit for bit.
//!
//! The state is `y = [q1, q1', q2, q2', …]` and `dy = [q1', q1'', …]`, as in
//! [`crate::FirstOrderSystem`]. The tape runs in the interpreter or as native code (feature
//! `jit`).

use std::cell::{Cell, RefCell};

use motus_expr::{Expr, Symbol};
use motus_mechanics::{MassMatrixForm, Reaction};

use crate::CompileError;
use crate::interp::Frame;
use crate::lower::{TapeBuilder, Value};
use crate::tape::{Inputs, Tape};

mod solve;
mod symmetry;

pub use solve::{NotPositiveDefinite, ldlt_solve_in_place, lu_solve_in_place};

/// `M` has no usable pivot at a state: no unique `q''` there.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error(
    "the mass matrix is singular at t = {t} (column {column} of q'': pivot {pivot:e}, largest entry {scale:e})"
)]
pub struct SingularMassMatrix {
    pub t: f64,
    /// The column (acceleration, in coordinate order) without a pivot.
    pub column: usize,
    pub pivot: f64,
    /// The largest magnitude of an entry of `M` (the pivot is compared with it).
    pub scale: f64,
}

/// How the tape of `M` and `f` runs.
#[derive(Debug)]
enum Engine {
    Interpreted(RefCell<Frame>),
    #[cfg(feature = "jit")]
    Native(Box<crate::JitCompiled>),
}

/// The buffers of one call: the tape's outputs (`M` row-major, then `f`) and the pivots.
#[derive(Clone, Debug)]
struct Buffers {
    outputs: Vec<f64>,
    perm: Vec<usize>,
    /// `[y…, q''…]`: the inputs of the reactions' tape.
    extended: Vec<f64>,
}

/// A mass-matrix system compiled: `dy = [q1', q1'', …]` with `q''` solving `M q'' = f`.
///
/// [`MassMatrixSystem::try_rhs`] returns a [`SingularMassMatrix`] where `M` has no unique
/// solution; [`MassMatrixSystem::rhs`] (the shape an ODE solver takes) writes NaN there and
/// keeps the error for [`MassMatrixSystem::take_singular`]: never a silent NaN.
#[derive(Debug)]
pub struct MassMatrixSystem {
    coordinates: Vec<Symbol>,
    parameters: Vec<Symbol>,
    values: Vec<f64>,
    tape: Tape,
    engine: Engine,
    reaction_tape: Tape,
    reaction_frame: RefCell<Frame>,
    reactions: Vec<Symbol>,
    buffers: RefCell<Buffers>,
    singular: Cell<Option<SingularMassMatrix>>,
    /// `M` is symmetric: solved by LDLᵀ (LU where that finds a pivot that is not positive).
    symmetric: bool,
}

impl MassMatrixSystem {
    /// The system of a derived mass-matrix form, interpreted.
    pub fn from_form(
        form: &MassMatrixForm,
        time: Symbol,
        parameters: &[(Symbol, f64)],
    ) -> Result<MassMatrixSystem, CompileError> {
        MassMatrixSystem::new(
            &form.free_coordinates,
            &form.mass_matrix,
            &form.forcing,
            &form.reactions,
            time,
            parameters,
        )
    }

    /// The system of `M q'' = f` over the free coordinates `coordinates` (column `j` of `M`
    /// multiplies `coordinates[j]''`), with reactions that may name the `q''`, interpreted.
    pub fn new(
        coordinates: &[Symbol],
        mass_matrix: &[Vec<Expr>],
        forcing: &[Expr],
        reactions: &[Reaction],
        time: Symbol,
        parameters: &[(Symbol, f64)],
    ) -> Result<MassMatrixSystem, CompileError> {
        let n = coordinates.len();
        let shape = |what, got| CompileError::Shape { what, expected: n, got };
        if mass_matrix.len() != n {
            return Err(shape("rows of the mass matrix", mass_matrix.len()));
        }
        if let Some(row) = mass_matrix.iter().find(|r| r.len() != n) {
            return Err(shape("columns of the mass matrix", row.len()));
        }
        if forcing.len() != n {
            return Err(shape("entries of f", forcing.len()));
        }
        let states: Vec<Symbol> = coordinates.iter().flat_map(|q| [*q, q.derivative()]).collect();
        let symbols: Vec<Symbol> = parameters.iter().map(|(s, _)| *s).collect();
        let values: Vec<f64> = parameters.iter().map(|(_, v)| *v).collect();
        let mut b = TapeBuilder::new(Inputs::new(time, states.clone(), symbols.clone()))?;
        let mut outputs: Vec<Value> = Vec::with_capacity(n * n + n);
        for (i, row) in mass_matrix.iter().enumerate() {
            for (j, e) in row.iter().enumerate() {
                outputs.push(b.expr(e, &format!("M[{i}][{j}]"))?);
            }
        }
        for (i, e) in forcing.iter().enumerate() {
            outputs.push(b.expr(e, &format!("f[{i}]"))?);
        }
        let tape = b.tape(&outputs)?;
        // the reactions over [y…, q''…]: the accelerations are inputs there
        let accelerations: Vec<Symbol> = coordinates.iter().map(|q| q.derivative().derivative()).collect();
        let extended: Vec<Symbol> = states.iter().chain(&accelerations).copied().collect();
        let mut rb = TapeBuilder::new(Inputs::new(time, extended.clone(), symbols.clone()))?;
        let reaction_values = reactions
            .iter()
            .map(|r| rb.expr(&r.expr, &format!("the reaction {}", r.name)))
            .collect::<Result<Vec<Value>, _>>()?;
        let reaction_tape = rb.tape(&reaction_values)?;
        let engine = Engine::Interpreted(RefCell::new(Frame::new(&tape, &values)));
        let reaction_frame = RefCell::new(Frame::new(&reaction_tape, &values));
        Ok(MassMatrixSystem {
            coordinates: coordinates.to_vec(),
            parameters: symbols,
            values,
            tape,
            engine,
            reaction_tape,
            reaction_frame,
            reactions: reactions.iter().map(|r| r.name).collect(),
            buffers: RefCell::new(Buffers {
                outputs: vec![0.0; n * n + n],
                perm: vec![0; n],
                extended: vec![0.0; extended.len()],
            }),
            singular: Cell::new(None),
            symmetric: symmetry::is_symmetric(mass_matrix),
        })
    }

    /// The same system with `M` and `f` as native code (the solve stays in Rust).
    #[cfg(feature = "jit")]
    pub fn into_native(mut self) -> Result<MassMatrixSystem, CompileError> {
        let native = crate::JitTape::compile(&self.tape)?.bind(&self.values)?;
        self.engine = Engine::Native(Box::new(native));
        Ok(self)
    }

    /// New parameter values `p` (in the order of [`MassMatrixSystem::parameters`]) for the
    /// next calls: the tapes (and the native code) are kept, their preludes run again.
    pub fn set_parameters(&mut self, p: &[f64]) -> Result<(), CompileError> {
        if p.len() != self.values.len() {
            return Err(CompileError::Shape {
                what: "parameters",
                expected: self.values.len(),
                got: p.len(),
            });
        }
        self.values.copy_from_slice(p);
        match &mut self.engine {
            Engine::Interpreted(frame) => frame.get_mut().set_parameters(&self.tape, p),
            #[cfg(feature = "jit")]
            Engine::Native(native) => native.set_parameters(p)?,
        }
        self.reaction_frame.get_mut().set_parameters(&self.reaction_tape, p);
        Ok(())
    }

    /// Whether `M` is symmetric (then solved by LDLᵀ, with LU at states where it is not
    /// positive definite).
    pub fn is_symmetric(&self) -> bool {
        self.symmetric
    }

    /// Whether `M` and `f` run as native code.
    pub fn is_native(&self) -> bool {
        !matches!(self.engine, Engine::Interpreted(_))
    }

    /// The free coordinates, in order.
    pub fn coordinates(&self) -> &[Symbol] {
        &self.coordinates
    }

    /// Number of states (twice the number of free coordinates).
    pub fn dimension(&self) -> usize {
        2 * self.coordinates.len()
    }

    /// The parameters' symbols, in the order of `p`.
    pub fn parameters(&self) -> &[Symbol] {
        &self.parameters
    }

    /// The reactions' names, in the order of [`MassMatrixSystem::reactions`]' output.
    pub fn reaction_symbols(&self) -> &[Symbol] {
        &self.reactions
    }

    /// The tape of `M` (row-major) and `f`.
    pub fn tape(&self) -> &Tape {
        &self.tape
    }

    /// The reactions' tape, over `t`, `[y…, q''…]` and `p`.
    pub fn reaction_tape(&self) -> &Tape {
        &self.reaction_tape
    }

    /// `M` (row-major, `n*n`) and `f` (`n`) at `(t, y)`, into `out`.
    ///
    /// # Panics
    /// If `y` or `out` has the wrong length.
    pub fn mass_matrix_and_forcing(&self, t: f64, y: &[f64], out: &mut [f64]) {
        match &self.engine {
            Engine::Interpreted(frame) => match frame.try_borrow_mut() {
                Ok(mut f) => f.call(&self.tape, t, y, out),
                Err(_) => self.tape.eval(t, y, &self.values, out),
            },
            #[cfg(feature = "jit")]
            Engine::Native(native) => native.call(t, y, out),
        }
    }

    /// `q''` at `(t, y)`, into the last `n` entries of `bufs.outputs`.
    fn accelerations_into(&self, t: f64, y: &[f64], bufs: &mut Buffers) -> Result<(), SingularMassMatrix> {
        let n = self.coordinates.len();
        let Buffers { outputs, perm, .. } = bufs;
        self.mass_matrix_and_forcing(t, y, outputs);
        solve_mass_matrix(self.symmetric, n, outputs, perm, t, |o| self.mass_matrix_and_forcing(t, y, o))
    }

    /// `dy = [q1', q1'', …]` at `(t, y)`, or why `M` has no unique solution there.
    ///
    /// # Panics
    /// If `y` or `dy` has not [`MassMatrixSystem::dimension`] elements.
    pub fn try_rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SingularMassMatrix> {
        let n = self.coordinates.len();
        assert!(
            y.len() == 2 * n && dy.len() == 2 * n,
            "expected {} states, got {} and {}",
            2 * n,
            y.len(),
            dy.len()
        );
        // (the system is not `Sync`, and nothing it calls calls it again: one borrow at a time)
        let mut bufs = self.buffers.borrow_mut();
        self.accelerations_into(t, y, &mut bufs)?;
        let f = &bufs.outputs[n * n..];
        for i in 0..n {
            dy[2 * i] = y[2 * i + 1];
            dy[2 * i + 1] = f[i];
        }
        Ok(())
    }

    /// [`MassMatrixSystem::try_rhs`] in the shape of an ODE right-hand side: where `M` is
    /// singular, `dy` is NaN (so a solver stops) and the error is kept for
    /// [`MassMatrixSystem::take_singular`].
    pub fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        if let Err(e) = self.try_rhs(t, y, dy) {
            dy.fill(f64::NAN);
            self.singular.set(Some(e));
        }
    }

    /// The last singular `M` met by [`MassMatrixSystem::rhs`] (cleared).
    pub fn take_singular(&self) -> Option<SingularMassMatrix> {
        self.singular.take()
    }

    /// The reactions at `(t, y)`, with `q''` from the solve.
    ///
    /// # Panics
    /// If `y` or `out` has the wrong length.
    pub fn reactions(&self, t: f64, y: &[f64], out: &mut [f64]) -> Result<(), SingularMassMatrix> {
        let n = self.coordinates.len();
        let mut bufs = self.buffers.borrow_mut();
        self.accelerations_into(t, y, &mut bufs)?;
        let Buffers { outputs, extended, .. } = &mut *bufs;
        extended[..2 * n].copy_from_slice(y);
        extended[2 * n..].copy_from_slice(&outputs[n * n..]);
        match self.reaction_frame.try_borrow_mut() {
            Ok(mut f) => f.call(&self.reaction_tape, t, extended, out),
            Err(_) => self.reaction_tape.eval(t, extended, &self.values, out),
        }
        Ok(())
    }
}

/// `M q'' = f` solved in place as a [`MassMatrixSystem`] solves it: `m_f` holds `M` (row-major)
/// then `f`, and its last `n` entries become `q''`. A `symmetric` `M` by LDLᵀ; where LDLᵀ
/// meets a pivot that is not positive, `refill` writes `M` and `f` again (LDLᵀ spent them) and
/// LU with partial pivoting decides, as it does for any other `M`. `perm` is LU's scratch.
/// Whoever needs a system's `q''` bits (its stop conditions) solves with this.
pub fn solve_mass_matrix(
    symmetric: bool,
    n: usize,
    m_f: &mut [f64],
    perm: &mut [usize],
    t: f64,
    refill: impl FnOnce(&mut [f64]),
) -> Result<(), SingularMassMatrix> {
    if symmetric {
        let (m, f) = m_f.split_at_mut(n * n);
        if ldlt_solve_in_place(n, m, f).is_ok() {
            return Ok(());
        }
        refill(m_f);
    }
    let (m, f) = m_f.split_at_mut(n * n);
    lu_solve_in_place(n, m, f, perm, t)
}
