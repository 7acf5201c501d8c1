//! Native code for a tape, by Cranelift (feature `jit`).
//!
//! The tape becomes two functions of the platform's C calling convention, in one module:
//! `prelude(p: *const f64, cache: *mut f64)`, the values of the parameters only, into a cache,
//! and `body(t: f64, y: *const f64, p, cache: *const f64, out: *mut f64)`, the rest.
//! [`JitCompiled`] runs the prelude when its parameters are set, [`JitTape::eval`] at every
//! call. (A third function for the whole tape, as there was, compiled every instruction a
//! second time for a call path no solve takes.)
//!
//! Each is one basic block that computes every instruction in SSA form, in the tape's order
//! (the slots' reuse is just renaming here; no Cranelift mid-end, which reordered it), loading
//! an input at each use and, in the body, each non-zero constant from the cache after the
//! prelude's values (the prelude materialises its own), and stores its results.
//! Arithmetic, `sqrt`,
//! `abs`, negation and `sign` are instructions; every other function calls an `extern "C"`
//! helper of this crate that applies [`Op::apply`], the interpreter's own definition, so
//! native code and interpreter agree bit for bit (Cranelift never reassociates or contracts
//! floating-point arithmetic); `sin` and `cos` call glibc's own, the functions `Op::apply`
//! calls, where that is the C library. The slices' lengths are checked before every call.
//!
//! A `sin` and a `cos` of one value are one call of `sin_cos`, which the Rust compiler makes
//! one `sincos` where the platform has one, as in the interpreter: one call where there were
//! two (the spherical pendulum's and Foucault's angles); with glibc, of its `sincos` directly.

use std::collections::{HashMap, HashSet};
use std::sync::Mutex;

use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::{
    AbiParam, FuncRef, InstBuilder, MemFlagsData, Signature, StackSlotData, StackSlotKind, UserFuncName,
    types,
};
use cranelift_codegen::settings::{self, Configurable};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{FuncId, Linkage, Module, default_libcall_names};

use crate::CompileError;
use crate::tape::{Instr, Op, Tape};

type PreludeEntry = unsafe extern "C" fn(*const f64, *mut f64);
type BodyEntry = unsafe extern "C" fn(f64, *const f64, *const f64, *const f64, *mut f64);

/// A tape compiled to native code. The code lives as long as the value.
pub struct JitTape {
    prelude: PreludeEntry,
    body: BodyEntry,
    /// Number of values the prelude computes.
    n_prelude: usize,
    /// The non-zero constants of the body, after the prelude's values in the cache.
    body_constants: Vec<f64>,
    n_states: usize,
    n_params: usize,
    n_outputs: usize,
    /// Number of calls of [`sin_cos`] in the prelude and the body.
    n_sin_cos: usize,
    /// The machine code's size in bytes: the prelude's and the body's.
    code_bytes: (usize, usize),
    /// Owns the code's memory, freed on drop; never used otherwise (the `Mutex` only makes the
    /// `Send` module `Sync`, it is never locked).
    module: Mutex<Option<JITModule>>,
}

impl std::fmt::Debug for JitTape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("JitTape")
            .field("n_states", &self.n_states)
            .field("n_params", &self.n_params)
            .field("n_outputs", &self.n_outputs)
            .finish_non_exhaustive()
    }
}

impl Drop for JitTape {
    fn drop(&mut self) {
        let module = match self.module.get_mut() {
            Ok(m) => m.take(),
            Err(poisoned) => poisoned.into_inner().take(),
        };
        if let Some(module) = module {
            // SAFETY: the only pointers into the module's memory are the entries, which die with
            // `self`; no call can be running, as calls borrow `self`.
            unsafe { module.free_memory() };
        }
    }
}

fn jit_error(stage: &'static str) -> impl Fn(String) -> CompileError {
    move |message| CompileError::Jit { stage, message }
}

/// The helper function of an operation that has no instruction: its symbol and address.
fn helper(op: Op) -> Option<(&'static str, *const u8)> {
    macro_rules! unary {
        ($name:literal, $op:expr) => {{
            extern "C" fn f(x: f64) -> f64 {
                $op.apply(x, 0.0)
            }
            Some(($name, f as *const u8))
        }};
    }
    macro_rules! binary {
        ($name:literal, $op:expr) => {{
            extern "C" fn f(x: f64, y: f64) -> f64 {
                $op.apply(x, y)
            }
            Some(($name, f as *const u8))
        }};
    }
    match op {
        Op::Add | Op::Sub | Op::Mul | Op::Div | Op::Neg | Op::Sqrt | Op::Abs | Op::Sign => None,
        Op::Powi(_) => {
            extern "C" fn f(x: f64, n: i32) -> f64 {
                Op::Powi(n).apply(x, 0.0)
            }
            Some(("motus_powi", f as *const u8))
        }
        Op::Powf => binary!("motus_powf", Op::Powf),
        Op::Atan2 => binary!("motus_atan2", Op::Atan2),
        Op::PowOdd => binary!("motus_pow_odd", Op::PowOdd),
        Op::PowEven => binary!("motus_pow_even", Op::PowEven),
        Op::Cbrt => unary!("motus_cbrt", Op::Cbrt),
        #[cfg(all(target_os = "linux", target_env = "gnu"))]
        Op::Sin => Some(("sin", sin as *const u8)),
        #[cfg(all(target_os = "linux", target_env = "gnu"))]
        Op::Cos => Some(("cos", cos as *const u8)),
        #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
        Op::Sin => unary!("motus_sin", Op::Sin),
        #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
        Op::Cos => unary!("motus_cos", Op::Cos),
        Op::Tan => unary!("motus_tan", Op::Tan),
        Op::Asin => unary!("motus_asin", Op::Asin),
        Op::Acos => unary!("motus_acos", Op::Acos),
        Op::Atan => unary!("motus_atan", Op::Atan),
        Op::Sinh => unary!("motus_sinh", Op::Sinh),
        Op::Cosh => unary!("motus_cosh", Op::Cosh),
        Op::Tanh => unary!("motus_tanh", Op::Tanh),
        Op::Exp => unary!("motus_exp", Op::Exp),
        Op::Ln => unary!("motus_ln", Op::Ln),
        Op::Step => unary!("motus_step", Op::Step),
        Op::Min => binary!("motus_min", Op::Min),
        Op::Max => binary!("motus_max", Op::Max),
        Op::Less => binary!("motus_less", Op::Less),
        Op::LessEq => binary!("motus_less_eq", Op::LessEq),
        Op::Pick => binary!("motus_pick", Op::Pick),
        Op::PickElse => binary!("motus_pick_else", Op::PickElse),
        Op::NanIfAbove => binary!("motus_nan_if_above", Op::NanIfAbove),
        Op::NanIfBelow => binary!("motus_nan_if_below", Op::NanIfBelow),
    }
}

/// The symbol of `sin_cos` (or of glibc's `sincos`).
const SIN_COS: &str = "motus_sin_cos";

// glibc's `sincos`, `sin` and `cos`: the functions `f64::sin` and `f64::cos` call, and the one
// the compiler makes of [`sin_cos`]'s two calls, so the same bits called from native code
// directly, without a helper's frame and jump in between (issue 16 item 2: the examples' closures
// call them directly too)
#[cfg(all(target_os = "linux", target_env = "gnu"))]
unsafe extern "C" {
    fn sincos(x: f64, sin: *mut f64, cos: *mut f64);
    fn sin(x: f64) -> f64;
    fn cos(x: f64) -> f64;
}

/// Whether [`SIN_COS`] is glibc's `sincos` (the addresses of the `sin` and of the `cos` as two
/// arguments) or `sin_cos` (one address, of both).
const SIN_COS_IS_LIBM: bool = cfg!(all(target_os = "linux", target_env = "gnu"));

/// The address of the function [`SIN_COS`] names.
fn sin_cos_entry() -> *const u8 {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        sincos as *const u8
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        sin_cos as *const u8
    }
}

/// `sin(x)` into `out[0]` and `cos(x)` into `out[1]` by [`Op::apply`], side by side, so that
/// the compiler makes them one `sincos` call where the platform has one; glibc's gives the
/// bits of its `sin` and `cos` (the interpreter's test `sin_cos_pairs_are_bit_identical`, and
/// tests/jit_sin_cos.rs against the plain run of the tape). Where that is glibc's, native code
/// calls `sincos` itself.
#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
extern "C" fn sin_cos(x: f64, out: *mut f64) {
    let (sin, cos) = (Op::Sin.apply(x, 0.0), Op::Cos.apply(x, 0.0));
    // SAFETY: the native code passes the address of a stack slot of two `f64`
    unsafe {
        out.write(sin);
        out.add(1).write(cos);
    }
}

/// The operands of a block that it takes both the `sin` and the `cos` of, each as a value:
/// its slot and the number of writes to that slot before it (the slots are reused).
fn sin_cos_operands(instrs: &[Instr]) -> HashSet<(u32, u32)> {
    let mut writes: HashMap<u32, u32> = HashMap::new();
    let (mut sin, mut cos) = (HashSet::new(), HashSet::new());
    for i in instrs {
        let value = (i.a, writes.get(&i.a).copied().unwrap_or(0));
        match i.op {
            Op::Sin => sin.insert(value),
            Op::Cos => cos.insert(value),
            _ => false,
        };
        *writes.entry(i.dst).or_default() += 1;
    }
    sin.intersection(&cos).copied().collect()
}

/// Which function of a tape to define.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Part {
    /// `(p, cache)`: the prelude, its values stored in `cache`.
    Prelude,
    /// `(t, y, p, cache, out)`: the body, the prelude's values loaded from `cache`.
    Body,
}

/// A function defined: its id, its number of [`sin_cos`] calls, the constants it loads from
/// the cache (after the prelude's values) and its size in bytes.
struct Defined {
    id: FuncId,
    sin_cos: usize,
    constants: Vec<f64>,
    bytes: usize,
}

/// Define one function of `tape` in `module`.
fn define(module: &mut JITModule, name: &str, tape: &Tape, part: Part) -> Result<Defined, CompileError> {
    let ptr = module.target_config().pointer_type();
    let mut sig = module.make_signature();
    let params: &[_] = match part {
        Part::Prelude => &[ptr, ptr],
        Part::Body => &[types::F64, ptr, ptr, ptr, ptr],
    };
    sig.params.extend(params.iter().map(|t| AbiParam::new(*t)));
    let id = module
        .declare_function(name, Linkage::Export, &sig)
        .map_err(|e| jit_error("declare")(e.to_string()))?;
    let mut ctx = module.make_context();
    ctx.func.signature = sig;
    ctx.func.name = UserFuncName::user(0, id.as_u32());
    let mut fctx = FunctionBuilderContext::new();
    let mut bcx = FunctionBuilder::new(&mut ctx.func, &mut fctx);
    let block = bcx.create_block();
    bcx.append_block_params_for_function_params(block);
    bcx.switch_to_block(block);
    bcx.seal_block(block);
    let args = bcx.block_params(block).to_vec();
    let (t, y, p, cache, out) = match part {
        Part::Prelude => (None, None, args[0], Some(args[1]), None),
        Part::Body => (Some(args[0]), Some(args[1]), args[2], Some(args[3]), Some(args[4])),
    };
    let flags = MemFlagsData::trusted();
    let mut values: Vec<Option<cranelift_codegen::ir::Value>> = vec![None; tape.slot_count()];
    values[0] = t;
    // in the body, the prelude's values come from the cache
    let cached: HashMap<u32, usize> = match part {
        Part::Body => tape.prelude.iter().enumerate().map(|(k, i)| (i.dst, k)).collect(),
        _ => HashMap::new(),
    };
    // the body's non-zero constants: each a load from the cache (folded into the operation
    // that uses it), where an `f64const` is two instructions and 15 bytes of code (`movabs`,
    // `movq`) at every use: the 16-link pendulum's body did not fit the instruction cache
    let mut constants: Vec<f64> = Vec::new();
    let mut constant_index: HashMap<u32, usize> = HashMap::new();
    // the body's negations: `xorpd` with the sign bit loaded from the cache (its first
    // constant), where `fneg` materialises the mask at each (three instructions, 19 bytes)
    let sign_mask = (part == Part::Body && tape.instrs.iter().any(|i| i.op == Op::Neg)).then(|| {
        constants.push(-0.0);
        offset(tape.prelude.len())
    });
    let mut get = |bcx: &mut FunctionBuilder<'_>, values: &mut [Option<_>], slot: u32| {
        let s = slot as usize;
        if let Some(v) = values[s] {
            return v;
        }
        if let Some(c) = tape.const_slot(slot) {
            if let (Part::Body, Some(cache), false) = (part, cache, c.to_bits() == 0) {
                let k = *constant_index.entry(slot).or_insert_with(|| {
                    constants.push(c);
                    constants.len() - 1
                });
                return bcx.ins().load(types::F64, flags, cache, offset(tape.prelude.len() + k));
            }
            // zero (`xorpd`), and the prelude's constants (run once per parameter values)
            return bcx.ins().f64const(c);
        }
        // An input (a state, a parameter, a cached prelude value) is loaded again at every
        // use, not kept: kept across a helper call (which clobbers every float register) or a
        // long stretch of arithmetic, it is spilled to the stack and reloaded, a store more
        // than a load from where it lives.
        if let (Some(k), Some(cache)) = (cached.get(&slot), cache) {
            bcx.ins().load(types::F64, flags, cache, offset(*k))
        } else if let (true, Some(y)) = (s <= tape.n_states(), y) {
            bcx.ins().load(types::F64, flags, y, offset(s - 1))
        } else {
            bcx.ins().load(types::F64, flags, p, offset(s - 1 - tape.n_states()))
        }
    };
    let instrs: Vec<_> = match part {
        Part::Prelude => tape.prelude.clone(),
        Part::Body => tape.instrs.clone(),
    };
    let mut helpers: HashMap<&'static str, FuncRef> = HashMap::new();
    // a sin and a cos of one value: one call, its two results kept for the other
    let paired = sin_cos_operands(&instrs);
    let mut writes: HashMap<u32, u32> = HashMap::new();
    let mut sin_cos_of = HashMap::new();
    let mut sin_cos_slot = None;
    for i in &instrs {
        let a = get(&mut bcx, &mut values, i.a);
        let b = if i.op.arity() == 2 { get(&mut bcx, &mut values, i.b) } else { a };
        let operand = (i.a, writes.get(&i.a).copied().unwrap_or(0));
        *writes.entry(i.dst).or_default() += 1;
        let v = match i.op {
            Op::Sin | Op::Cos if paired.contains(&operand) => {
                let (sin, cos) = match sin_cos_of.get(&operand) {
                    Some(pair) => *pair,
                    None => {
                        let fref = match helpers.get(SIN_COS) {
                            Some(f) => *f,
                            None => {
                                let mut s = Signature::new(module.isa().default_call_conv());
                                s.params.extend([AbiParam::new(types::F64), AbiParam::new(ptr)]);
                                if SIN_COS_IS_LIBM {
                                    s.params.push(AbiParam::new(ptr));
                                }
                                let fid = module
                                    .declare_function(SIN_COS, Linkage::Import, &s)
                                    .map_err(|e| jit_error("declare")(e.to_string()))?;
                                let f = module.declare_func_in_func(fid, bcx.func);
                                helpers.insert(SIN_COS, f);
                                f
                            }
                        };
                        let slot = *sin_cos_slot.get_or_insert_with(|| {
                            // two f64, aligned to 8 bytes (2^3)
                            bcx.create_sized_stack_slot(StackSlotData::new(
                                StackSlotKind::ExplicitSlot,
                                16,
                                3,
                            ))
                        });
                        let address = bcx.ins().stack_addr(ptr, slot, 0);
                        if SIN_COS_IS_LIBM {
                            let cos_address = bcx.ins().stack_addr(ptr, slot, 8);
                            bcx.ins().call(fref, &[a, address, cos_address]);
                        } else {
                            bcx.ins().call(fref, &[a, address]);
                        }
                        let pair = (
                            bcx.ins().load(types::F64, flags, address, 0),
                            bcx.ins().load(types::F64, flags, address, 8),
                        );
                        sin_cos_of.insert(operand, pair);
                        pair
                    }
                };
                if i.op == Op::Sin { sin } else { cos }
            }
            Op::Add => bcx.ins().fadd(a, b),
            Op::Sub => bcx.ins().fsub(a, b),
            Op::Mul => bcx.ins().fmul(a, b),
            Op::Div => bcx.ins().fdiv(a, b),
            Op::Neg => match (sign_mask, cache) {
                (Some(at), Some(cache)) => {
                    let mask = bcx.ins().load(types::F64, flags, cache, at);
                    bcx.ins().bxor(a, mask)
                }
                _ => bcx.ins().fneg(a),
            },
            Op::Sqrt => bcx.ins().sqrt(a),
            Op::Abs => bcx.ins().fabs(a),
            Op::Sign => {
                let (one, minus, zero) =
                    (bcx.ins().f64const(1.0), bcx.ins().f64const(-1.0), bcx.ins().f64const(0.0));
                let gt = bcx.ins().fcmp(FloatCC::GreaterThan, a, zero);
                let lt = bcx.ins().fcmp(FloatCC::LessThan, a, zero);
                let r = bcx.ins().select(lt, minus, zero);
                bcx.ins().select(gt, one, r)
            }
            op => {
                let Some((name, _)) = helper(op) else {
                    return Err(jit_error("lower")(format!("no helper for {}", op.name())));
                };
                let fref = match helpers.get(name) {
                    Some(f) => *f,
                    None => {
                        let mut s = Signature::new(module.isa().default_call_conv());
                        s.params.push(AbiParam::new(types::F64));
                        match op {
                            Op::Powi(_) => s.params.push(AbiParam::new(types::I32)),
                            op if op.arity() == 2 => s.params.push(AbiParam::new(types::F64)),
                            _ => {}
                        }
                        s.returns.push(AbiParam::new(types::F64));
                        let fid = module
                            .declare_function(name, Linkage::Import, &s)
                            .map_err(|e| jit_error("declare")(e.to_string()))?;
                        let f = module.declare_func_in_func(fid, bcx.func);
                        helpers.insert(name, f);
                        f
                    }
                };
                let args = match op {
                    Op::Powi(n) => vec![a, bcx.ins().iconst(types::I32, i64::from(n))],
                    op if op.arity() == 2 => vec![a, b],
                    _ => vec![a],
                };
                let call = bcx.ins().call(fref, &args);
                bcx.inst_results(call)[0]
            }
        };
        values[i.dst as usize] = Some(v);
    }
    match (part, out, cache) {
        (Part::Prelude, _, Some(cache)) => {
            for (k, i) in tape.prelude.iter().enumerate() {
                let v = get(&mut bcx, &mut values, i.dst);
                bcx.ins().store(flags, v, cache, offset(k));
            }
        }
        (_, Some(out), _) => {
            for (k, slot) in tape.outputs.iter().enumerate() {
                let v = get(&mut bcx, &mut values, *slot);
                bcx.ins().store(flags, v, out, offset(k));
            }
        }
        _ => {}
    }
    bcx.ins().return_(&[]);
    bcx.finalize(module.target_config());
    module.define_function(id, &mut ctx).map_err(|e| jit_error("compile")(format!("{e:?}")))?;
    let bytes = ctx.compiled_code().map_or(0, |c| c.code_info().total_size as usize);
    module.clear_context(&mut ctx);
    Ok(Defined { id, sin_cos: sin_cos_of.len(), constants, bytes })
}

impl JitTape {
    /// Compile `tape` to native code for this machine: its prelude and its body.
    pub fn compile(tape: &Tape) -> Result<JitTape, CompileError> {
        let mut flags = settings::builder();
        let set = |flags: &mut settings::Builder, k: &str, v: &str| {
            flags.set(k, v).map_err(|e| CompileError::Jit { stage: "settings", message: e.to_string() })
        };
        // No mid-end: the tape is already optimised (CSE, hoisting, constants), and the mid-end's
        // scheduling moved each pure operation to its first use, keeping hundreds of values
        // live across the helper calls (the 16-link pendulum's body: a 13 KB frame of spills,
        // 4 KB without; the 96-state chain: 187 stack accesses, 78 without). The tape's order
        // is the order of evaluation; the register allocator runs either way.
        set(&mut flags, "opt_level", "none")?;
        set(&mut flags, "is_pic", "false")?;
        set(&mut flags, "use_colocated_libcalls", "false")?;
        let isa = cranelift_native::builder()
            .map_err(|e| jit_error("host")(e.to_string()))?
            .finish(settings::Flags::new(flags))
            .map_err(|e| jit_error("host")(e.to_string()))?;
        let mut builder = JITBuilder::with_isa(isa, default_libcall_names());
        for i in tape.all_instructions() {
            if let Some((name, address)) = helper(i.op) {
                builder.symbol(name, address);
            }
        }
        builder.symbol(SIN_COS, sin_cos_entry());
        let mut module = JITModule::new(builder);
        let prelude = define(&mut module, "motus_prelude", tape, Part::Prelude)?;
        let body = define(&mut module, "motus_body", tape, Part::Body)?;
        module.finalize_definitions().map_err(|e| jit_error("link")(e.to_string()))?;
        // SAFETY: each address is a function just defined with the matching signature in the
        // platform's default (C) calling convention.
        let (prelude_entry, body_entry) = unsafe {
            (
                std::mem::transmute::<*const u8, PreludeEntry>(module.get_finalized_function(prelude.id)),
                std::mem::transmute::<*const u8, BodyEntry>(module.get_finalized_function(body.id)),
            )
        };
        Ok(JitTape {
            prelude: prelude_entry,
            body: body_entry,
            n_prelude: tape.prelude.len(),
            body_constants: body.constants,
            code_bytes: (prelude.bytes, body.bytes),
            n_states: tape.n_states(),
            n_params: tape.n_parameters(),
            n_outputs: tape.n_outputs(),
            n_sin_cos: prelude.sin_cos + body.sin_cos,
            module: Mutex::new(Some(module)),
        })
    }

    /// Number of calls of the helper that computes a `sin` and a `cos` of one value together,
    /// in the prelude and the body (each stands for two of the tape's instructions).
    pub fn sin_cos_calls(&self) -> usize {
        self.n_sin_cos
    }

    /// The size in bytes of the machine code of the prelude and of the body.
    pub fn code_bytes(&self) -> (usize, usize) {
        self.code_bytes
    }

    /// The body's machine code, for inspection (a disassembler's input).
    pub fn body_code(&self) -> &[u8] {
        // SAFETY: the body's `code_bytes.1` bytes of code live in the module's memory, which is
        // freed only when `self` is dropped, and are never written after finalisation
        unsafe { std::slice::from_raw_parts(self.body as *const u8, self.code_bytes.1) }
    }

    /// The cache's length: the prelude's values, then the body's constants.
    fn cache_len(&self) -> usize {
        self.n_prelude + self.body_constants.len()
    }

    /// A cache for the parameters `p`: the prelude run on them, the body's constants after.
    ///
    /// # Safety
    /// `p` has `n_params` values and `cache` [`JitTape::cache_len`].
    unsafe fn fill_cache(&self, p: &[f64], cache: &mut [f64]) {
        debug_assert!(p.len() == self.n_params && cache.len() == self.cache_len());
        cache[self.n_prelude..].copy_from_slice(&self.body_constants);
        // SAFETY: the prelude reads `p[..n_params]` and writes `cache[..n_prelude]`.
        unsafe { (self.prelude)(p.as_ptr(), cache.as_mut_ptr()) };
    }

    /// Number of states, parameters and outputs.
    pub fn shape(&self) -> (usize, usize, usize) {
        (self.n_states, self.n_params, self.n_outputs)
    }

    /// Evaluate as [`Tape::eval`] does, in native code.
    ///
    /// # Panics
    /// If `y`, `p` or `out` has not the tape's length ([`JitTape::try_eval`] returns an error
    /// instead).
    #[inline]
    pub fn eval(&self, t: f64, y: &[f64], p: &[f64], out: &mut [f64]) {
        if let Err(e) = self.try_eval(t, y, p, out) {
            panic!("native tape called with the wrong shape: {e}");
        }
    }

    /// [`JitTape::eval`], with an error instead of a panic on slices of the wrong length.
    #[inline]
    pub fn try_eval(&self, t: f64, y: &[f64], p: &[f64], out: &mut [f64]) -> Result<(), CompileError> {
        let check = |what, expected, got| {
            if expected == got { Ok(()) } else { Err(CompileError::Shape { what, expected, got }) }
        };
        check("states", self.n_states, y.len())?;
        check("parameters", self.n_params, p.len())?;
        check("outputs", self.n_outputs, out.len())?;
        // the cache on the stack for a short one (no allocation per call)
        let mut small = [0.0; 32];
        let mut large = Vec::new();
        let cache: &mut [f64] = if self.cache_len() <= small.len() {
            &mut small[..self.cache_len()]
        } else {
            large.resize(self.cache_len(), 0.0);
            &mut large
        };
        // SAFETY: `p` and the cache have the lengths `fill_cache` needs; the body reads
        // `y[..n_states]`, `p`, the cache and writes `out[..n_outputs]`, whose lengths were
        // just checked; neither touches other memory.
        unsafe {
            self.fill_cache(p, cache);
            (self.body)(t, y.as_ptr(), p.as_ptr(), cache.as_ptr(), out.as_mut_ptr());
        }
        Ok(())
    }

    /// The native code with the parameters `p` captured. An error if `p` has the wrong length.
    pub fn bind(self, p: &[f64]) -> Result<JitCompiled, CompileError> {
        if p.len() != self.n_params {
            return Err(CompileError::Shape { what: "parameters", expected: self.n_params, got: p.len() });
        }
        let mut cache = vec![0.0; self.cache_len()];
        // SAFETY: `p` has `n_params` values (checked above) and the cache `cache_len`.
        unsafe { self.fill_cache(p, &mut cache) };
        Ok(JitCompiled { jit: self, params: p.to_vec(), cache })
    }
}

fn offset(index: usize) -> i32 {
    // slot counts are u32 and tapes are far smaller than 2^28 inputs
    i32::try_from(index * 8).unwrap_or(i32::MAX)
}

/// Native code with its parameters and the prelude's values for them: `Send + Sync`, no
/// scratch at all.
#[derive(Debug)]
pub struct JitCompiled {
    jit: JitTape,
    params: Vec<f64>,
    cache: Vec<f64>,
}

impl JitCompiled {
    /// `out = outputs(t, y)` with the bound parameters.
    ///
    /// # Panics
    /// If `y` or `out` has not the tape's length.
    #[inline]
    pub fn call(&self, t: f64, y: &[f64], out: &mut [f64]) {
        let j = &self.jit;
        if y.len() != j.n_states || out.len() != j.n_outputs {
            panic!(
                "native tape called with the wrong shape: expected {} states and {} outputs, got {} and {}",
                j.n_states,
                j.n_outputs,
                y.len(),
                out.len()
            );
        }
        // SAFETY: the body reads `y[..n_states]`, `params[..n_params]`, `cache[..cache_len]`
        // and writes `out[..n_outputs]`; the lengths are checked above and at `bind`.
        unsafe { (j.body)(t, y.as_ptr(), self.params.as_ptr(), self.cache.as_ptr(), out.as_mut_ptr()) };
    }

    /// The bound parameter values.
    pub fn parameters(&self) -> &[f64] {
        &self.params
    }

    /// Change the bound parameter values. An error if the length is wrong.
    pub fn set_parameters(&mut self, p: &[f64]) -> Result<(), CompileError> {
        if p.len() != self.params.len() {
            return Err(CompileError::Shape {
                what: "parameters",
                expected: self.params.len(),
                got: p.len(),
            });
        }
        self.params.copy_from_slice(p);
        // SAFETY: as in `JitTape::bind`.
        unsafe { self.jit.fill_cache(&self.params, &mut self.cache) };
        Ok(())
    }

    /// As a closure of the shape the ODE layer takes.
    pub fn into_fn(self) -> impl Fn(f64, &[f64], &mut [f64]) + Send + Sync {
        move |t, y, out| self.call(t, y, out)
    }
}

impl Tape {
    /// This tape as native code ([`JitTape::compile`]).
    pub fn jit(&self) -> Result<JitTape, CompileError> {
        JitTape::compile(self)
    }
}
