//! The first-order system of a derivation: `y = [q1, q1', q2, q2', …]`, `dy = [q1', q1'', …]`.

use std::cell::RefCell;
use std::sync::Arc;

use motus_expr::{Expr, Symbol};
use motus_mechanics::EquationsOfMotion;

use crate::CompileError;
use crate::interp::{Compiled, Frame};
use crate::lower::{TapeBuilder, Value};
use crate::tape::{Inputs, Tape};

/// The equations of motion as a first-order system over `(t, y, p)`, compiled.
///
/// The state is ordered per free coordinate, `[q1, q1', q2, q2', …]`; its derivative is
/// `[q1', q1'', q2', q2'', …]`, with each `q''` the right-hand side of its equation. The
/// reactions and any extra scalar outputs (stop conditions, energies) are compiled in the same
/// graph: they may name `q''` (which stands for its equation's value) and reactions by name,
/// and they share every common subexpression with the right-hand side.
///
/// There are four tapes, cut from that one graph: the right-hand side alone (the hot path of
/// a solver), the reactions alone, the extras alone, and all of them at once
/// ([`FirstOrderSystem::eval_all`], at output points). Each has its own slot buffer, with the
/// prelude's values for the current parameter values (computed again by
/// [`FirstOrderSystem::set_parameter`]), so the system is `Send` but not `Sync` (see
/// [`Compiled`]).
#[derive(Clone, Debug)]
pub struct FirstOrderSystem {
    coordinates: Vec<Symbol>,
    parameters: Vec<Symbol>,
    values: Vec<f64>,
    reactions: Vec<Symbol>,
    extras: Vec<String>,
    /// Shared with the closures of [`FirstOrderSystem::rhs_fn`].
    rhs: Arc<Tape>,
    reaction_tape: Tape,
    extra_tape: Tape,
    all: Tape,
    frames: [RefCell<Frame>; 4],
    /// Held switches ([`FirstOrderSystem::from_equations_held`]): each site's text, and the
    /// tape of their arguments; the modes are the last parameters.
    switches: Vec<String>,
    switch_tape: Option<Arc<Tape>>,
}

impl FirstOrderSystem {
    /// The system of `eom` over `time` and `parameters` (symbols with their values, in the
    /// order of `p`, as in `motus_model::Model::parameters`); reactions included.
    pub fn from_equations(
        eom: &EquationsOfMotion,
        time: Symbol,
        parameters: &[(Symbol, f64)],
    ) -> Result<FirstOrderSystem, CompileError> {
        FirstOrderSystem::from_equations_with(eom, time, parameters, &[])
    }

    /// [`FirstOrderSystem::from_equations`] with extra named scalar outputs over the same
    /// inputs (`("stop", y)` for a stop condition `y < 0`, `("N", N)` for a reaction).
    pub fn from_equations_with(
        eom: &EquationsOfMotion,
        time: Symbol,
        parameters: &[(Symbol, f64)],
        extras: &[(String, Expr)],
    ) -> Result<FirstOrderSystem, CompileError> {
        FirstOrderSystem::build(eom, time, parameters, extras, false)
    }

    /// [`FirstOrderSystem::from_equations_with`] with the switching functions held
    /// ([`TapeBuilder::hold_switches`]): every tape reads each site's branch from a mode,
    /// the last [`FirstOrderSystem::switch_count`] parameters (set by
    /// [`FirstOrderSystem::set_modes`], `1` to start with), and
    /// [`FirstOrderSystem::switch_arguments`] computes the arguments to watch.
    pub fn from_equations_held(
        eom: &EquationsOfMotion,
        time: Symbol,
        parameters: &[(Symbol, f64)],
        extras: &[(String, Expr)],
    ) -> Result<FirstOrderSystem, CompileError> {
        FirstOrderSystem::build(eom, time, parameters, extras, true)
    }

    fn build(
        eom: &EquationsOfMotion,
        time: Symbol,
        parameters: &[(Symbol, f64)],
        extras: &[(String, Expr)],
        held: bool,
    ) -> Result<FirstOrderSystem, CompileError> {
        let coordinates = eom.free_coordinates.clone();
        let states: Vec<Symbol> = coordinates.iter().flat_map(|q| [*q, q.derivative()]).collect();
        let symbols: Vec<Symbol> = parameters.iter().map(|(s, _)| *s).collect();
        let mut b = TapeBuilder::new(Inputs::new(time, states.clone(), symbols.clone()))?;
        if held {
            b.hold_switches();
        }
        let mut dy = Vec::with_capacity(states.len());
        for q in &coordinates {
            let eq =
                eom.equations.iter().find(|e| e.coordinate == *q).ok_or(CompileError::MissingEquation(*q))?;
            let acceleration = q.derivative().derivative();
            let v = b.expr(&eq.rhs, &format!("the equation of {acceleration}"))?;
            let rate = b.symbol(q.derivative()).expect("a state");
            dy.extend([rate, v]);
            b.bind(acceleration, v)?;
        }
        let mut reactions = Vec::with_capacity(eom.reactions.len());
        for r in &eom.reactions {
            let v = b.expr(&r.expr, &format!("the reaction {}", r.name))?;
            b.bind(r.name, v)?;
            reactions.push(v);
        }
        // the conditions see the switches free (TapeBuilder::lowering_free)
        let extra_values = b.lowering_free(|b| {
            extras.iter().map(|(name, e)| b.expr(e, &format!("`{name}`"))).collect::<Result<Vec<Value>, _>>()
        })?;
        let all: Vec<Value> = dy.iter().chain(&reactions).chain(&extra_values).copied().collect();
        let switches = b.switches().to_vec();
        let arguments: Vec<Value> = switches.iter().map(|s| s.argument).collect();
        let switch_tape = if held { Some(Arc::new(b.tape(&arguments)?)) } else { None };
        // the modes are parameters after the model's (1 until set)
        let symbols: Vec<Symbol> = b.inputs().parameters.clone();
        let mut values: Vec<f64> = parameters.iter().map(|(_, v)| *v).collect();
        values.resize(symbols.len(), 1.0);
        let (rhs, reaction_tape, extra_tape, all) =
            (Arc::new(b.tape(&dy)?), b.tape(&reactions)?, b.tape(&extra_values)?, b.tape(&all)?);
        let frames = [&rhs, &reaction_tape, &extra_tape, &all].map(|t| RefCell::new(Frame::new(t, &values)));
        Ok(FirstOrderSystem {
            coordinates,
            parameters: symbols,
            values,
            reactions: eom.reactions.iter().map(|r| r.name).collect(),
            extras: extras.iter().map(|(n, _)| n.clone()).collect(),
            rhs,
            reaction_tape,
            extra_tape,
            all,
            frames,
            switches: switches.into_iter().map(|s| s.text).collect(),
            switch_tape,
        })
    }

    /// Number of held switching sites (0 unless built by
    /// [`FirstOrderSystem::from_equations_held`]).
    pub fn switch_count(&self) -> usize {
        self.switches.len()
    }

    /// Each held site as written (`step(d - x)`), in the order of the modes.
    pub fn switch_texts(&self) -> &[String] {
        &self.switches
    }

    /// The current modes (the last [`FirstOrderSystem::switch_count`] parameter values).
    pub fn modes(&self) -> &[f64] {
        &self.values[self.values.len() - self.switches.len()..]
    }

    /// Set every held site's mode (`1` or `-1`: the side of its argument's sign the branch is
    /// held on); every tape's prelude runs again.
    ///
    /// # Panics
    /// If `modes` has not [`FirstOrderSystem::switch_count`] elements.
    pub fn set_modes(&mut self, modes: &[f64]) {
        assert_eq!(modes.len(), self.switches.len(), "one mode per switching site");
        let first = self.values.len() - modes.len();
        self.values[first..].copy_from_slice(modes);
        let tapes = [&*self.rhs, &self.reaction_tape, &self.extra_tape, &self.all];
        for (f, t) in self.frames.iter_mut().zip(tapes) {
            f.get_mut().set_parameters(t, &self.values);
        }
    }

    /// The held sites' arguments, a function of `(t, y)` and the parameters (the modes
    /// included: an argument may contain another switch); `None` unless held.
    pub fn switch_tape(&self) -> Option<&Arc<Tape>> {
        self.switch_tape.as_ref()
    }

    /// The held sites' arguments at `(t, y)` with the current modes.
    ///
    /// # Panics
    /// If the system is not held, or a slice has the wrong length.
    pub fn switch_arguments(&self, t: f64, y: &[f64], out: &mut [f64]) {
        self.switch_tape.as_ref().expect("a held system").eval(t, y, &self.values, out);
    }

    /// The free coordinates, in order.
    pub fn coordinates(&self) -> &[Symbol] {
        &self.coordinates
    }

    /// The state's symbols: `[q1, q1', q2, q2', …]`.
    pub fn states(&self) -> &[Symbol] {
        &self.rhs.inputs.states
    }

    /// The state's names: `["theta", "theta'", …]`.
    pub fn state_names(&self) -> Vec<String> {
        self.states().iter().map(Symbol::to_string).collect()
    }

    /// Number of states (twice the number of free coordinates).
    pub fn dimension(&self) -> usize {
        self.states().len()
    }

    /// The reactions' symbols, in the order of [`FirstOrderSystem::reactions`]' output.
    pub fn reaction_symbols(&self) -> &[Symbol] {
        &self.reactions
    }

    /// The reactions' names.
    pub fn reaction_names(&self) -> Vec<String> {
        self.reactions.iter().map(Symbol::to_string).collect()
    }

    /// The extra outputs' names.
    pub fn extra_names(&self) -> &[String] {
        &self.extras
    }

    /// The parameters' symbols, in the order of `p`.
    pub fn parameters(&self) -> &[Symbol] {
        &self.parameters
    }

    /// The parameters' current values.
    pub fn parameter_values(&self) -> &[f64] {
        &self.values
    }

    /// Change one parameter's value; an error if `s` is not a parameter.
    pub fn set_parameter(&mut self, s: Symbol, value: f64) -> Result<(), CompileError> {
        let i = self.parameters.iter().position(|p| *p == s).ok_or(CompileError::NotAParameter(s))?;
        self.values[i] = value;
        let tapes = [&*self.rhs, &self.reaction_tape, &self.extra_tape, &self.all];
        for (f, t) in self.frames.iter_mut().zip(tapes) {
            f.get_mut().set_parameters(t, &self.values);
        }
        Ok(())
    }

    /// The right-hand side's tape: outputs `dy`.
    pub fn tape(&self) -> &Tape {
        &self.rhs
    }

    /// The reactions' tape.
    pub fn reaction_tape(&self) -> &Tape {
        &self.reaction_tape
    }

    /// The extras' tape.
    pub fn extra_tape(&self) -> &Tape {
        &self.extra_tape
    }

    /// One tape of everything: `dy`, then the reactions, then the extras.
    pub fn full_tape(&self) -> &Tape {
        &self.all
    }

    /// `dy = f(t, y)`.
    ///
    /// # Panics
    /// If `y` or `dy` has not [`FirstOrderSystem::dimension`] elements.
    pub fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let rhs = &*self.rhs;
        self.run(0, rhs, t, y, dy);
    }

    /// The reactions at `(t, y)`.
    ///
    /// # Panics
    /// If `y` or `out` has the wrong length.
    pub fn reactions(&self, t: f64, y: &[f64], out: &mut [f64]) {
        self.run(1, &self.reaction_tape, t, y, out);
    }

    /// The extra outputs at `(t, y)`.
    ///
    /// # Panics
    /// If `y` or `out` has the wrong length.
    pub fn extras(&self, t: f64, y: &[f64], out: &mut [f64]) {
        self.run(2, &self.extra_tape, t, y, out);
    }

    /// `dy`, the reactions and the extras in one pass.
    ///
    /// # Panics
    /// If a slice has the wrong length.
    pub fn eval_all(&self, t: f64, y: &[f64], dy: &mut [f64], reactions: &mut [f64], extras: &mut [f64]) {
        let (n, r) = (dy.len(), reactions.len());
        let mut out = vec![0.0; n + r + extras.len()];
        self.run(3, &self.all, t, y, &mut out);
        dy.copy_from_slice(&out[..n]);
        reactions.copy_from_slice(&out[n..n + r]);
        extras.copy_from_slice(&out[n + r..]);
    }

    fn run(&self, k: usize, tape: &Tape, t: f64, y: &[f64], out: &mut [f64]) {
        match self.frames[k].try_borrow_mut() {
            Ok(mut f) => f.call(tape, t, y, out),
            Err(_) => tape.eval(t, y, &self.values, out),
        }
    }

    /// The right-hand side as an interpreted closure with the current parameter values: it
    /// shares the system's tape and starts from a copy of its slot buffer (two allocations,
    /// no prelude to run).
    pub fn rhs_fn(&self) -> Compiled {
        let frame = match self.frames[0].try_borrow() {
            Ok(f) => f.clone(),
            Err(_) => Frame::new(&self.rhs, &self.values),
        };
        Compiled::from_parts(self.rhs.clone(), self.values.clone(), frame)
    }

    /// The right-hand side as native code with the current parameter values.
    #[cfg(feature = "jit")]
    pub fn jit_rhs(&self) -> Result<crate::JitCompiled, CompileError> {
        crate::JitTape::compile(&self.rhs)?.bind(&self.values)
    }
}
