//! The right-hand side of a mass-matrix system `M(q, t) q'' = f(q, q', t)`: one tape computes
//! `M` (row-major) and `f` together (sharing their subexpressions), then an LU factorisation
//! with partial pivoting solves for `q''` in buffers allocated once, at construction.
//!
//! The state is `y = [q1, q1', q2, q2', …]` and `dy = [q1', q1'', …]`, as in
//! [`crate::FirstOrderSystem`]. The tape runs in the interpreter or as native code (feature
//! `jit`); the solve is the same Rust code for both, so they agree to the tape's bits.

use std::cell::{Cell, RefCell};

use motus_expr::{Expr, Symbol};
use motus_mechanics::{MassMatrixForm, Reaction};

use crate::CompileError;
use crate::interp::Frame;
use crate::lower::{TapeBuilder, Value};
use crate::tape::{Inputs, Tape};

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

/// A pivot at most this times the largest entry of `M` counts as zero: `M` is then singular
/// to the precision of its own entries (a few ulps per elimination step of a small matrix).
const SINGULAR_RELATIVE: f64 = 1e-13;

/// The dense `n × n` solve of `M x = f` in place: `m` (row-major) becomes its LU factors,
/// `f` becomes `x`. No allocation; `perm` is scratch of length `n`.
pub fn lu_solve_in_place(
    n: usize,
    m: &mut [f64],
    f: &mut [f64],
    perm: &mut [usize],
    t: f64,
) -> Result<(), SingularMassMatrix> {
    // the same code with `n` a constant up to 16 links: the loop bounds known, the compiler
    // unrolls the short rows and drops their bounds checks (at n = 8 the loop overhead was most
    // of the solve); the same operations in the same order, so the same bits
    macro_rules! fixed {
        ($($k:literal)*) => {
            match n {
                $($k => lu_solve_sized::<$k>(m, f, perm, t),)*
                _ => lu_solve_any(n, m, f, perm, t),
            }
        };
    }
    fixed!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16)
}

fn lu_solve_sized<const N: usize>(
    m: &mut [f64],
    f: &mut [f64],
    perm: &mut [usize],
    t: f64,
) -> Result<(), SingularMassMatrix> {
    lu_solve_any(N, m, f, perm, t)
}

#[inline(always)]
fn lu_solve_any(
    n: usize,
    m: &mut [f64],
    f: &mut [f64],
    perm: &mut [usize],
    t: f64,
) -> Result<(), SingularMassMatrix> {
    debug_assert!(m.len() == n * n && f.len() == n && perm.len() == n);
    let (m, f, perm) = (&mut m[..n * n], &mut f[..n], &mut perm[..n]);
    // the largest |entry| in four running maxima, which vectorise: `max` is exact, associative
    // and commutative (a NaN entry is passed over in any order), so this is the one-pass fold's
    // value
    let mut maxima = [0.0f64; 4];
    let quads = m.chunks_exact(4);
    let rest = quads.remainder();
    for quad in quads {
        for (acc, x) in maxima.iter_mut().zip(quad) {
            *acc = acc.max(x.abs());
        }
    }
    let scale =
        rest.iter().fold(maxima[0].max(maxima[1]).max(maxima[2].max(maxima[3])), |a, x| a.max(x.abs()));
    for (i, p) in perm.iter_mut().enumerate() {
        *p = i;
    }
    for k in 0..n {
        let mut p = k;
        let mut best = m[k * n + k].abs();
        for i in k + 1..n {
            let v = m[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        // (a NaN entry is no pivot either: `best <= ...` is false for NaN, so it is tested apart)
        if best <= SINGULAR_RELATIVE * scale || best.is_nan() || !scale.is_finite() {
            return Err(SingularMassMatrix { t, column: k, pivot: best, scale });
        }
        if p != k {
            for j in 0..n {
                m.swap(k * n + j, p * n + j);
            }
            f.swap(k, p);
            perm.swap(k, p);
        }
        if k + 1 == n {
            break; // no row below the last pivot
        }
        // rows by slices, not indices: no bounds check in the inner loop, which the compiler
        // then vectorises (the same operations on each entry, in the same order)
        let (top, below) = m.split_at_mut((k + 1) * n);
        let pivot_row = &top[k * n..];
        let pivot = pivot_row[k];
        let (f_top, f_below) = f.split_at_mut(k + 1);
        let fk = f_top[k];
        for (row, fi) in below.chunks_exact_mut(n).zip(f_below.iter_mut()) {
            let r = row[k] / pivot;
            row[k] = r;
            for (a, b) in row[k + 1..].iter_mut().zip(&pivot_row[k + 1..]) {
                *a -= r * b;
            }
            *fi -= r * fk;
        }
    }
    for k in (0..n).rev() {
        let row = &m[k * n..(k + 1) * n];
        let mut s = f[k];
        for (a, x) in row[k + 1..].iter().zip(&f[k + 1..]) {
            s -= a * x;
        }
        f[k] = s / row[k];
    }
    Ok(())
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
        let (m, f) = outputs.split_at_mut(n * n);
        lu_solve_in_place(n, m, f, perm, t)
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
