//! `sin(x - y)` and `cos(x - y)` of many pairs of angles from the `sin` and `cos` of each
//! angle (issue 13, issue 16 item 2): the n-link pendulum's mass matrix and forces take both
//! of `phi_j - phi_k` for every pair `j < k`, `n(n-1)/2` `sincos` calls, where the angle-
//! difference identities need the `n` of the single angles (gravity's `sin(phi_j)` on the
//! tape already).
//!
//! # Accuracy
//!
//! The rewrite changes bits; it bounds the *absolute* error. Let `u = 2^-53`. The platform's
//! `sin` and `cos` are within an ulp, so `sx, cx, sy, cy` (in `[-1, 1]`) are each within `u`
//! of `sin x, cos x, sin y, cos y`. In `sx*cy - cx*sy` the factors' errors add up to at most
//! `u (|cy| + |sx| + |sy| + |cx|) <= 2√2 u`, the two products round by at most
//! `u (|sx cy| + |cx sy|) <= u` (Cauchy–Schwarz: the sum is at most 1) and the subtraction by
//! `u`: within `(2√2 + 2) u < 5u` of the exact `sin(x - y)` for any finite `x`, `y` (the same
//! for `cos`). Today's `sin(x - y)` rounds `x - y` first, by up to `u |x - y|`, then calls:
//! within `u + u (|x| + |y|)` of it, the same order for angles of order 1, and worse for large
//! ones. What is lost is the *relative* accuracy of `sin(x - y)` for tiny differences (`x - y`
//! is exact for `x` near `y`): `sin(x - x)` is `+0` either way, but `cos(x - x)` is `1` within
//! `2u` instead of exactly 1. Hence only where `x` and `y` are inputs (no rounding before the
//! angles, no cancellation the identity could hide) and both terms enter sums of order-1
//! terms (the n-link's entries; tests/angle_differences.rs compares the two tapes).
//!
//! Non-finite values: a NaN or infinite `x` or `y` makes `sx`, … NaN, and the result NaN, as
//! today's `sin(NaN)`, `sin(±inf)`. Finite `x` and `y` whose difference overflows would give a
//! finite result where today's is `sin(±inf) = NaN`: the result is `(…) + (x - y)*0`, NaN
//! exactly where `x - y` is not finite, and adding `±0` changes no other value (`+0` stays
//! `+0`). So the result is NaN exactly where today's is, and never infinite.
//!
//! # When
//!
//! By counting calls on the tape, never more than today: a pair costs its live `sin`/`cos`
//! nodes (one `sincos` call in either engine when both are there), an angle the ones of its
//! `sin` and `cos` not yet live (gravity's `sin(phi_j)` is free). From all the angles of such
//! differences, the ones that save least are dropped one by one (each dropped angle's pairs keep
//! their calls), and the rest is rewritten only if it needs no more `sin`/`cos` nodes and no more
//! `sincos` arguments than today, and fewer of one of them.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use super::reciprocals::Graph;
use super::{Node, Value};
use crate::CompileError;
use crate::tape::Op;

/// The calls of a set of `sin`/`cos` nodes: the nodes (each a call of the plain tape) and
/// their distinct arguments (each one `sincos` call in the interpreter and in native code).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Calls {
    nodes: usize,
    arguments: usize,
}

impl Calls {
    fn weight(self) -> usize {
        self.nodes + self.arguments
    }

    fn add(self, other: Calls) -> Calls {
        Calls { nodes: self.nodes + other.nodes, arguments: self.arguments + other.arguments }
    }
}

/// An unordered pair of angles (input nodes), the lower value first.
type Pair = (Value, Value);

/// The difference `x - y` of two distinct inputs that `node` takes the `sin` or `cos` of, and
/// whether it is a `sin`.
fn trig_of_difference(nodes: &[Node], varying: &[bool], node: Node) -> Option<(bool, Value, Value, Value)> {
    let Node::Op(op @ (Op::Sin | Op::Cos), d, _) = node else { return None };
    let Node::Op(Op::Sub, x, y) = nodes[d.0 as usize] else { return None };
    let input = |v: Value| matches!(nodes[v.0 as usize], Node::Input(_));
    (x != y && input(x) && input(y) && varying[d.0 as usize]).then_some((op == Op::Sin, d, x, y))
}

/// The angles whose pairs are rewritten (empty: none), chosen as the module's doc says.
fn chosen_angles(pairs: &BTreeMap<Pair, Calls>, single: &HashMap<(bool, Value), bool>) -> BTreeSet<Value> {
    // the calls an angle adds: its `sin` and `cos` not live yet, and one argument if neither is
    let added = |a: Value| {
        let (sin, cos) = (single.get(&(true, a)) == Some(&true), single.get(&(false, a)) == Some(&true));
        Calls { nodes: usize::from(!sin) + usize::from(!cos), arguments: usize::from(!sin && !cos) }
    };
    let mut angles: BTreeSet<Value> = pairs.keys().flat_map(|&(x, y)| [x, y]).collect();
    loop {
        // the angle whose pairs among the chosen save least against its own calls
        let saving = |a: Value| {
            let kept: usize = pairs
                .iter()
                .filter(|((x, y), _)| (*x == a && angles.contains(y)) || (*y == a && angles.contains(x)))
                .map(|(_, c)| c.weight())
                .sum();
            kept as isize - added(a).weight() as isize
        };
        let Some((worst, s)) = angles.iter().map(|&a| (a, saving(a))).min_by_key(|&(a, s)| (s, a)) else {
            break;
        };
        if s > 0 {
            break;
        }
        angles.remove(&worst);
    }
    let before = pairs.values().fold(Calls::default(), |acc, c| acc.add(*c));
    let after = pairs
        .iter()
        .filter(|((x, y), _)| !(angles.contains(x) && angles.contains(y)))
        .map(|(_, c)| *c)
        .chain(angles.iter().map(|&a| added(a)))
        .fold(Calls::default(), |acc, c| acc.add(c));
    let fewer = after.nodes <= before.nodes && after.arguments <= before.arguments && after != before;
    if fewer { angles } else { BTreeSet::new() }
}

/// The node graph with `sin(x - y)` as `sin x cos y - cos x sin y + (x - y)*0` and `cos(x - y)`
/// as `cos x cos y + sin x sin y + (x - y)*0` for the inputs `x`, `y` of the chosen angles
/// (see the module's doc), or the graph unchanged. For a builder that shares: each new node is
/// made once.
pub(super) fn angle_differences(
    nodes: &[Node],
    varying: &[bool],
    outputs: &[Value],
) -> Result<Graph, CompileError> {
    let mut live = vec![false; nodes.len()];
    for o in outputs {
        live[o.0 as usize] = true;
    }
    for i in (0..nodes.len()).rev() {
        if let (true, Node::Op(_, a, b)) = (live[i], nodes[i]) {
            live[a.0 as usize] = true;
            live[b.0 as usize] = true;
        }
    }
    // the live sin/cos nodes of each pair and their arguments; the sin/cos of single inputs
    let mut pairs: BTreeMap<Pair, (usize, BTreeSet<Value>)> = BTreeMap::new();
    let mut single: HashMap<(bool, Value), bool> = HashMap::new();
    for (i, node) in nodes.iter().enumerate() {
        if let Some((_, d, x, y)) = trig_of_difference(nodes, varying, *node).filter(|_| live[i]) {
            let entry = pairs.entry((x.min(y), x.max(y))).or_default();
            entry.0 += 1;
            entry.1.insert(d);
        }
        if let Node::Op(op @ (Op::Sin | Op::Cos), a, _) = *node
            && matches!(nodes[a.0 as usize], Node::Input(_))
        {
            *single.entry((op == Op::Sin, a)).or_default() |= live[i];
        }
    }
    let pairs: BTreeMap<Pair, Calls> =
        pairs.into_iter().map(|(p, (n, args))| (p, Calls { nodes: n, arguments: args.len() })).collect();
    let angles = chosen_angles(&pairs, &single);
    if angles.is_empty() {
        return Ok((nodes.to_vec(), varying.to_vec(), outputs.to_vec()));
    }
    let mut rewrite = Rewrite {
        nodes: Vec::with_capacity(nodes.len() + 8 * angles.len() * angles.len()),
        varying: Vec::with_capacity(nodes.len() + 8 * angles.len() * angles.len()),
        made: HashMap::new(),
        zero: None,
    };
    let mut map: Vec<Value> = Vec::with_capacity(nodes.len());
    for (i, node) in nodes.iter().enumerate() {
        let chosen = |x: &Value, y: &Value| angles.contains(x) && angles.contains(y);
        let value = match trig_of_difference(nodes, varying, *node) {
            Some((sin, d, x, y)) if live[i] && chosen(&x, &y) => {
                let (x, y, d) = (map[x.0 as usize], map[y.0 as usize], map[d.0 as usize]);
                rewrite.difference(sin, x, y, d)?
            }
            // a chosen angle's sin and cos are made together, adjacent: one `sincos` call
            _ if matches!(*node, Node::Op(Op::Sin | Op::Cos, a, _) if angles.contains(&a)) => {
                let Node::Op(op, a, _) = *node else { unreachable!() };
                let (sin, cos) = rewrite.angle(map[a.0 as usize])?;
                if op == Op::Sin { sin } else { cos }
            }
            _ => {
                let node = match *node {
                    Node::Op(op, a, b) => Node::Op(op, map[a.0 as usize], map[b.0 as usize]),
                    other => other,
                };
                rewrite.made_or_push(node, varying[i])?
            }
        };
        map.push(value);
    }
    Ok((rewrite.nodes, rewrite.varying, outputs.iter().map(|o| map[o.0 as usize]).collect()))
}

/// The rewritten graph being built.
struct Rewrite {
    nodes: Vec<Node>,
    varying: Vec<bool>,
    /// The operations this pass made, by operation and operands (commutative ones sorted).
    made: HashMap<(Op, Value, Value), Value>,
    zero: Option<Value>,
}

impl Rewrite {
    fn push(&mut self, node: Node, varying: bool) -> Result<Value, CompileError> {
        let v = Value(u32::try_from(self.nodes.len()).map_err(|_| CompileError::TooLarge)?);
        self.nodes.push(node);
        self.varying.push(varying);
        Ok(v)
    }

    fn is_varying(&self, v: Value) -> bool {
        self.varying[v.0 as usize]
    }

    /// The node, or the equal operation this pass made already (an operation varies where an
    /// operand does, as the builder's own: `varying` is for inputs and constants).
    fn made_or_push(&mut self, node: Node, varying: bool) -> Result<Value, CompileError> {
        match node {
            Node::Op(op, a, b) => self.op(op, a, b),
            Node::Const(c) if c.to_bits() == 0 => self.zero(),
            other => self.push(other, varying),
        }
    }

    /// `op(a, b)`, made once.
    fn op(&mut self, op: Op, a: Value, b: Value) -> Result<Value, CompileError> {
        let (a, b) = if op.is_commutative() && b < a { (b, a) } else { (a, b) };
        if let Some(v) = self.made.get(&(op, a, b)) {
            return Ok(*v);
        }
        let varying = self.is_varying(a) || self.is_varying(b);
        let v = self.push(Node::Op(op, a, b), varying)?;
        self.made.insert((op, a, b), v);
        Ok(v)
    }

    /// The constant `+0`, made once.
    fn zero(&mut self) -> Result<Value, CompileError> {
        if let Some(z) = self.zero {
            return Ok(z);
        }
        let z = self.push(Node::Const(0.0), false)?;
        self.zero = Some(z);
        Ok(z)
    }

    /// `sin x` and `cos x`, made once.
    fn angle(&mut self, x: Value) -> Result<(Value, Value), CompileError> {
        Ok((self.op(Op::Sin, x, x)?, self.op(Op::Cos, x, x)?))
    }

    /// `sin(x - y)` (else `cos`) of the inputs `x`, `y` with `d = x - y`.
    fn difference(&mut self, sin: bool, x: Value, y: Value, d: Value) -> Result<Value, CompileError> {
        let ((sx, cx), (sy, cy)) = (self.angle(x)?, self.angle(y)?);
        let value = if sin {
            let (p, q) = (self.op(Op::Mul, sx, cy)?, self.op(Op::Mul, cx, sy)?);
            self.op(Op::Sub, p, q)?
        } else {
            let (p, q) = (self.op(Op::Mul, cx, cy)?, self.op(Op::Mul, sx, sy)?);
            self.op(Op::Add, p, q)?
        };
        let zero = self.zero()?;
        // NaN exactly where `x - y` is not finite (see the module's doc)
        let guard = self.op(Op::Mul, d, zero)?;
        self.op(Op::Add, value, guard)
    }
}

impl super::TapeBuilder {
    /// A builder as [`TapeBuilder::new`]'s without this pass: its tapes give the bits of
    /// [`TapeBuilder::unoptimised`]'s, the optimised tape the bit-identity tests compare (the
    /// rewrite changes bits within the bound of the module's doc).
    ///
    /// [`TapeBuilder::new`]: super::TapeBuilder::new
    /// [`TapeBuilder::unoptimised`]: super::TapeBuilder::unoptimised
    pub fn without_angle_differences(inputs: crate::Inputs) -> Result<super::TapeBuilder, CompileError> {
        let mut b = super::TapeBuilder::new(inputs)?;
        b.angle_differences = false;
        Ok(b)
    }
}
