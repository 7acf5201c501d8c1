//! Native code on the corner cases of a tape (feature `jit`; the random agreement with the
//! interpreter is in `random.rs`).
#![cfg(feature = "jit")]

use motus_compile::{CompileError, Inputs, Tape};
use motus_expr::{Symbol, parse};

fn tape(srcs: &[&str]) -> Tape {
    let s = Symbol::new;
    let inputs = Inputs::new(s("t"), vec![s("x"), Symbol::with_order("x", 1)], vec![s("g"), s("l")]);
    let exprs: Vec<_> = srcs.iter().map(|e| parse(e).expect("parses")).collect();
    Tape::compile(&exprs, &inputs).expect("compiles")
}

/// Interpreter, native code and bound native code at one point, for two parameter sets.
#[track_caller]
fn check(srcs: &[&str]) {
    let tape = tape(srcs);
    let jit = tape.jit().expect("native code");
    let mut bound = tape.jit().expect("native code").bind(&[9.81, 2.0]).expect("two parameters");
    for p in [[9.81, 2.0], [1.62, 0.5]] {
        bound.set_parameters(&p).unwrap();
        let n = tape.n_outputs();
        let (mut a, mut b, mut c) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        tape.eval(0.25, &[0.4, -1.3], &p, &mut a);
        jit.eval(0.25, &[0.4, -1.3], &p, &mut b);
        bound.call(0.25, &[0.4, -1.3], &mut c);
        assert_eq!(a, b, "{srcs:?}\n{tape}");
        assert_eq!(a, c, "{srcs:?}\n{tape}");
    }
}

#[test]
fn corner_cases() {
    check(&[]);
    check(&["x", "x'", "t", "g", "3", "pi"]);
    check(&["g/l", "sin(g)*l + 1"]);
    check(&["-g/l*sin(x)", "x' + g", "sign(x) + sign(-x) + sign(x - x) + abs(x')"]);
    check(&["x^100 + x^-70 + x^(2/3) + atan2(x, x') + (x')^(1/5) + (x')^(2/5) + x^x'"]);
}

#[test]
fn shapes_are_checked() {
    let jit = tape(&["x + g"]).jit().unwrap();
    assert_eq!(jit.shape(), (2, 2, 1));
    let mut out = [0.0];
    assert_eq!(
        jit.try_eval(0.0, &[1.0], &[1.0, 2.0], &mut out),
        Err(CompileError::Shape { what: "states", expected: 2, got: 1 })
    );
    assert_eq!(jit.try_eval(0.0, &[1.0, 0.0], &[2.0, 0.0], &mut out), Ok(()));
    assert_eq!(out, [3.0]);
    assert!(matches!(jit.bind(&[1.0]), Err(CompileError::Shape { what: "parameters", .. })));
}

#[test]
fn closures_are_send_and_sync() {
    fn assert_send_sync<T: Send + Sync>(_: &T) {}
    let f = tape(&["-g/l*sin(x)"]).jit().unwrap().bind(&[9.81, 2.0]).unwrap().into_fn();
    assert_send_sync(&f);
    let handle = std::thread::spawn(move || {
        let mut out = [0.0];
        f(0.0, &[0.5, 0.0], &mut out);
        out[0]
    });
    assert_eq!(handle.join().unwrap(), 0.5f64.sin() * -(9.81 / 2.0));
}
