//! Recursive descent over the tokens, one function per binding strength:
//!
//! ```text
//! sum     = product (("+" | "-") product)*      -- one n-ary node per chain
//! product = unary (("*" | "/") unary)*          -- one n-ary node per chain
//! unary   = ("-" | "+") unary | power
//! power   = atom ("^" unary)?          -- right-associative; the exponent may be negated
//! atom    = number | name | "pi" | name "(" [sum ("," sum)*] ")" | "(" sum ")"
//!         | "if" "(" condition "," sum "," sum ")"
//! condition   = conjunction ("or" conjunction)*      -- left-associative
//! conjunction = comparison ("and" comparison)*       -- left-associative
//! comparison  = sum ("<" | "<=" | ">" | ">=") sum | "(" condition ")"
//! ```
//!
//! A comparison anywhere else (`step(x < 1)`, `x < 1` alone) is an error spanning it.
//!
//! Every error is recorded and parsing goes on from a sensible point, so that independent
//! mistakes are all reported; what the parser builds after an error is a placeholder that is
//! never handed out.

use num_rational::BigRational;
use num_traits::Zero;

use super::lexer::{Tok, Token, quote};
use super::{Ast, AstKind, BinOp, Callee, Operand, ParseError, ParseErrorKind, Span};
use crate::{Func, Symbol};

/// Deepest nesting of parentheses, signs, powers and calls.
pub const MAX_DEPTH: usize = 256;
/// The condition a comparison token builds, and whether its sides swap (`a > b` is `b < a`).
fn comparison_op(tok: &Tok) -> Option<(Func, bool)> {
    Some(match tok {
        Tok::Less => (Func::Less, false),
        Tok::LessEq => (Func::LessEq, false),
        Tok::Greater => (Func::Less, true),
        Tok::GreaterEq => (Func::LessEq, true),
        _ => return None,
    })
}

/// After this many errors the parser stops: the rest would be noise.
pub(crate) const MAX_ERRORS: usize = 16;

pub(crate) struct Parser<'s> {
    src: &'s str,
    toks: Vec<Token>,
    pos: usize,
    pub errors: Vec<ParseError>,
    depth: usize,
    /// Parentheses (of groups and calls) open at the current position.
    open: usize,
    /// Set by a too-deep nesting or too many errors: unwind without reporting anything more.
    fatal: bool,
}

/// An operand as parsed: the node, and the source it covers including any parentheses and
/// unary `+` around it (the node's own span leaves those out).
struct Parsed {
    ast: Ast,
    outer: Span,
}

impl Parsed {
    fn plain(ast: Ast) -> Parsed {
        let outer = ast.span;
        Parsed { ast, outer }
    }
}

fn placeholder(at: usize) -> Parsed {
    Parsed::plain(Ast { kind: AstKind::Num(BigRational::zero()), span: Span::new(at, at) })
}

impl<'s> Parser<'s> {
    pub(crate) fn new(src: &'s str, toks: Vec<Token>, errors: Vec<ParseError>) -> Parser<'s> {
        let fatal = errors.len() >= MAX_ERRORS;
        Parser { src, toks, pos: 0, errors, depth: 0, open: 0, fatal }
    }

    /// The whole input: an expression and nothing after it.
    pub(crate) fn parse_all(&mut self) -> Ast {
        let parsed = self.sum();
        self.end_of_input();
        parsed.ast
    }

    /// The whole input as a condition (what `if` takes first) and nothing after it.
    pub(crate) fn parse_condition_all(&mut self) -> Ast {
        let parsed = self.condition();
        self.end_of_input();
        parsed.ast
    }

    /// Whatever is left after a complete expression or condition, reported once.
    fn end_of_input(&mut self) {
        if !self.fatal && self.peek().tok != Tok::Eof {
            // Whatever is left cannot continue the expression (operators and stray `)` are
            // taken care of inside `sum`): report it once, as a whole.
            let first = self.peek().clone();
            let last_end = self.toks[self.toks.len().saturating_sub(2)].span.end;
            let found = self.describe(&first);
            self.error(ParseErrorKind::TrailingInput { found }, Span::new(first.span.start, last_end));
        }
    }

    // ----- tokens ------------------------------------------------------------------------

    fn peek(&self) -> &Token {
        &self.toks[self.pos]
    }

    fn bump(&mut self) -> Token {
        let t = self.toks[self.pos].clone();
        if t.tok != Tok::Eof {
            self.pos += 1;
        }
        t
    }

    fn error(&mut self, kind: ParseErrorKind, span: Span) {
        if self.fatal {
            return;
        }
        self.errors.push(ParseError { kind, span });
        if self.errors.len() >= MAX_ERRORS {
            self.fatal = true;
        }
    }

    /// How a token is named in a message: ``number `9.81` ``, ``name `y` ``, `` `)` ``,
    /// `end of input`.
    fn describe(&self, t: &Token) -> String {
        let text = quote(&self.src[t.span.start..t.span.end]);
        match t.tok {
            Tok::Eof => "end of input".to_owned(),
            Tok::Num(_) => format!("number `{text}`"),
            Tok::Ident { .. } => format!("name `{text}`"),
            _ => format!("`{text}`"),
        }
    }

    fn starts_operand(&self) -> bool {
        matches!(
            self.peek().tok,
            Tok::Num(_) | Tok::Ident { .. } | Tok::LParen | Tok::Minus | Tok::Plus | Tok::BadAtom | Tok::Bad
        )
    }

    /// Skip to just after the `)` that closes the group the parser is in; false if the input
    /// ends first.
    fn skip_past_close(&mut self) -> Option<Span> {
        let mut nested = 0usize;
        loop {
            let t = self.bump();
            match t.tok {
                Tok::LParen => nested += 1,
                Tok::RParen if nested == 0 => return Some(t.span),
                Tok::RParen => nested -= 1,
                Tok::Eof => return None,
                _ => {}
            }
        }
    }

    // ----- grammar -----------------------------------------------------------------------

    fn sum(&mut self) -> Parsed {
        let lhs = self.binary(1);
        if self.fatal || comparison_op(&self.peek().tok).is_none() {
            return lhs;
        }
        // a comparison where a value is due: reported as a whole, read on after it
        let op = self.bump();
        let rhs = self.binary(1);
        let op = self.src[op.span.start..op.span.end].to_owned();
        self.error(ParseErrorKind::ComparisonOutsideIf { op }, Span::new(lhs.outer.start, rhs.outer.end));
        lhs
    }

    /// The condition of `if`: comparisons joined by `and` and `or`.
    fn condition(&mut self) -> Parsed {
        self.logical(Func::Or)
    }

    /// A left-associative chain of `or` (of `and` chains) or of `and` (of comparisons). Each
    /// link is one level of nesting (counted against [`MAX_DEPTH`]): the chain is a tree.
    fn logical(&mut self, join: Func) -> Parsed {
        let operand = |p: &mut Self| if join == Func::Or { p.logical(Func::And) } else { p.comparison() };
        let mut left = operand(self);
        let depth_before = self.depth;
        while !self.fatal && self.at_word(join.name()) {
            if self.depth >= MAX_DEPTH {
                let span = self.peek().span;
                self.error(ParseErrorKind::TooDeep { limit: MAX_DEPTH }, span);
                self.fatal = true;
                break;
            }
            self.depth += 1;
            self.bump();
            let right = operand(self);
            let span = Span::new(left.outer.start, right.outer.end);
            let kind = AstKind::Call { func: Callee::Func(join), args: vec![left.ast, right.ast] };
            left = Parsed::plain(Ast { kind, span });
        }
        self.depth = depth_before;
        left
    }

    /// Whether the next token is the bare name `word` (`and`, `or`).
    fn at_word(&self, word: &str) -> bool {
        let t = self.peek();
        matches!(t.tok, Tok::Ident { primes: 0, .. }) && &self.src[t.span.start..t.span.end] == word
    }

    /// `a < b` (and `<=`, `>`, `>=`; `a > b` is read as `b < a`), or a condition in
    /// parentheses.
    fn comparison(&mut self) -> Parsed {
        if self.peek().tok == Tok::LParen && self.group_is_condition() {
            let open = self.bump();
            self.open += 1;
            self.depth += 1;
            let inner = self.condition();
            self.depth -= 1;
            let end = match self.peek().tok {
                _ if self.fatal => inner.outer.end,
                Tok::RParen => self.bump().span.end,
                _ => {
                    let next = self.peek().clone();
                    let found = self.describe(&next);
                    let expected = "`and`, `or` or `)`".to_owned();
                    self.error(ParseErrorKind::UnexpectedToken { expected, found }, next.span);
                    self.skip_past_close().map_or(inner.outer.end, |s| s.end)
                }
            };
            self.open -= 1;
            return Parsed { ast: inner.ast, outer: Span::new(open.span.start, end) };
        }
        let lhs = self.binary(1);
        if self.fatal {
            return lhs;
        }
        let Some((func, swap)) = comparison_op(&self.peek().tok) else {
            let next = self.peek().clone();
            let found = self.describe(&next);
            let expected = "a comparison (`<`, `<=`, `>`, `>=`) in the condition of `if`".to_owned();
            self.error(ParseErrorKind::UnexpectedToken { expected, found }, next.span);
            return lhs;
        };
        self.bump();
        let rhs = self.binary(1);
        if !self.fatal && comparison_op(&self.peek().tok).is_some() {
            let next = self.peek().clone();
            let found = self.describe(&next);
            let expected = "`and` or `or` between comparisons (`a < b and b < c`)".to_owned();
            self.error(ParseErrorKind::UnexpectedToken { expected, found }, next.span);
        }
        let span = Span::new(lhs.outer.start, rhs.outer.end);
        let args = if swap { vec![rhs.ast, lhs.ast] } else { vec![lhs.ast, rhs.ast] };
        Parsed::plain(Ast { kind: AstKind::Call { func: Callee::Func(func), args }, span })
    }

    /// Whether the group opening at the current `(` holds a condition: a comparison, `and` or
    /// `or` directly inside it (not inside a nested group or call).
    fn group_is_condition(&self) -> bool {
        let mut nested = 0usize;
        for t in &self.toks[self.innermost_wrapper()..] {
            match t.tok {
                Tok::LParen => nested += 1,
                Tok::RParen if nested <= 1 => return false,
                Tok::RParen => nested -= 1,
                Tok::Comma if nested <= 1 => return false,
                Tok::Eof => return false,
                Tok::Less | Tok::LessEq | Tok::Greater | Tok::GreaterEq if nested == 1 => return true,
                Tok::Ident { primes: 0, .. } if nested == 1 => {
                    let word = &self.src[t.span.start..t.span.end];
                    if word == "and" || word == "or" {
                        return true;
                    }
                }
                _ => {}
            }
        }
        false
    }

    /// The position of the innermost of the groups that wrap only one another from the
    /// current `(` on: the `(` of `(x < 1)` in `((x < 1))`, so that the group is a condition
    /// when what they wrap is. (One pass: the closes of the leading run of `(`.)
    fn innermost_wrapper(&self) -> usize {
        let start = self.pos;
        let run = self.toks[start..].iter().take_while(|t| t.tok == Tok::LParen).count();
        // closes[j]: where the `(` at start + j closes
        let mut closes = vec![usize::MAX; run];
        let mut depth = 0usize;
        for (i, t) in self.toks.iter().enumerate().skip(start) {
            match t.tok {
                Tok::LParen => depth += 1,
                Tok::RParen if depth > 0 => {
                    depth -= 1;
                    // the first close back to this depth is the leading `(`'s own: a later
                    // group at the same depth (`sqrt(x)` in `((x + 1)/2 < x and x < sqrt(x))`)
                    // is another pair
                    if depth < run && closes[depth] == usize::MAX {
                        closes[depth] = i;
                    }
                    if depth == 0 {
                        break;
                    }
                }
                Tok::Eof => break,
                _ => {}
            }
        }
        let mut inner = 0;
        while inner + 1 < run && closes[inner + 1] != usize::MAX && closes[inner + 1] + 1 == closes[inner] {
            inner += 1;
        }
        start + inner
    }

    /// Left-associative operators of binding strength `min` or more (1: `+ -`, 2: `* /`),
    /// gathered into one n-ary node per chain: `a - b + c` is one [`AstKind::Sum`], so the
    /// tree is only as deep as the nesting of parentheses, signs, powers and calls (which
    /// [`MAX_DEPTH`] bounds), however long the chain.
    fn binary(&mut self, min: u8) -> Parsed {
        let operand = |p: &mut Self| if min >= 2 { p.unary() } else { p.binary(min + 1) };
        let first_op = if min == 1 { BinOp::Add } else { BinOp::Mul };
        let first = operand(self);
        let mut chain = vec![(first_op, first)];
        loop {
            if self.fatal {
                break;
            }
            let t = self.peek().clone();
            let (op, prec) = match t.tok {
                Tok::Plus => (BinOp::Add, 1),
                Tok::Minus => (BinOp::Sub, 1),
                Tok::Star => (BinOp::Mul, 2),
                Tok::Slash => (BinOp::Div, 2),
                Tok::RParen if self.open == 0 => {
                    self.error(ParseErrorKind::UnmatchedCloseParen, t.span);
                    self.bump();
                    continue;
                }
                // An unexpected character between two operands (`x $ y`) was reported by the
                // lexer; read on as if it were an operator.
                Tok::Bad if min == 2 => {
                    self.bump();
                    if !self.starts_operand() {
                        continue;
                    }
                    (BinOp::Mul, 2)
                }
                _ => break,
            };
            if prec != min {
                break;
            }
            if t.tok != Tok::Bad {
                self.bump();
            }
            let rhs = operand(self);
            chain.push((op, rhs));
        }
        if chain.len() == 1 {
            return chain.pop().expect("one operand").1;
        }
        let start = chain[0].1.outer.start;
        let end = chain[chain.len() - 1].1.outer.end;
        let operands: Vec<Operand> = chain
            .into_iter()
            .map(|(op, p)| Operand { op, upto: Span::new(start, p.outer.end), ast: p.ast })
            .collect();
        let kind = if min == 1 { AstKind::Sum(operands) } else { AstKind::Product(operands) };
        Parsed::plain(Ast { kind, span: Span::new(start, end) })
    }

    fn unary(&mut self) -> Parsed {
        if self.fatal {
            return placeholder(self.peek().span.start);
        }
        if self.depth >= MAX_DEPTH {
            let span = self.peek().span;
            self.error(ParseErrorKind::TooDeep { limit: MAX_DEPTH }, span);
            self.fatal = true;
            return placeholder(span.start);
        }
        self.depth += 1;
        let parsed = self.unary_inner();
        self.depth -= 1;
        parsed
    }

    fn unary_inner(&mut self) -> Parsed {
        // Step over what cannot start an operand, reporting it (unless the lexer did).
        loop {
            if self.fatal {
                return placeholder(self.peek().span.start);
            }
            let t = self.peek().clone();
            match t.tok {
                Tok::Bad => {}
                Tok::Star | Tok::StarStar | Tok::Slash | Tok::Caret => {
                    let found = self.describe(&t);
                    let expected = "an expression".to_owned();
                    self.error(ParseErrorKind::UnexpectedToken { expected, found }, t.span);
                }
                Tok::RParen if self.open == 0 => {
                    self.error(ParseErrorKind::UnmatchedCloseParen, t.span);
                }
                _ => break,
            }
            self.bump();
            if !self.starts_operand() {
                return placeholder(t.span.end);
            }
        }
        let t = self.peek().clone();
        match t.tok {
            Tok::Minus => {
                self.bump();
                let operand = self.unary();
                let span = Span::new(t.span.start, operand.outer.end);
                Parsed::plain(Ast { kind: AstKind::Neg(Box::new(operand.ast)), span })
            }
            Tok::Plus => {
                self.bump();
                let operand = self.unary();
                Parsed { ast: operand.ast, outer: Span::new(t.span.start, operand.outer.end) }
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Parsed {
        let base = self.atom();
        match self.peek().tok {
            Tok::Caret => {}
            Tok::StarStar => {
                let t = self.peek().clone();
                let found = self.describe(&t);
                let expected = "an operator".to_owned();
                self.error(ParseErrorKind::UnexpectedToken { expected, found }, t.span);
            }
            _ => return base,
        }
        self.bump();
        let exponent = self.unary();
        let span = Span::new(base.outer.start, exponent.outer.end);
        Parsed::plain(Ast { kind: AstKind::Pow(Box::new(base.ast), Box::new(exponent.ast)), span })
    }

    fn atom(&mut self) -> Parsed {
        let t = self.peek().clone();
        match &t.tok {
            Tok::Num(value) => {
                self.bump();
                Parsed::plain(Ast { kind: AstKind::Num(value.clone()), span: t.span })
            }
            Tok::BadAtom => {
                self.bump();
                placeholder(t.span.start)
            }
            Tok::Ident { name_end, primes } => {
                self.bump();
                let name = &self.src[t.span.start..*name_end];
                if self.peek().tok == Tok::LParen {
                    return self.call(&t);
                }
                if *primes == 0 && (name == "sqrt" || Func::from_name(name).is_some()) {
                    let next = self.peek().clone();
                    let expected = format!("`(` after the function name `{name}`");
                    let found = self.describe(&next);
                    self.error(ParseErrorKind::UnexpectedToken { expected, found }, next.span);
                    // Read `sin x` as `sin(x)` would be, so that the `x` is not reported too.
                    if self.starts_operand() {
                        self.unary();
                    }
                    return placeholder(t.span.start);
                }
                let kind = if name == "pi" && *primes == 0 {
                    AstKind::Pi
                } else {
                    AstKind::Sym(Symbol::with_order(name, *primes))
                };
                Parsed::plain(Ast { kind, span: t.span })
            }
            Tok::LParen => {
                self.bump();
                self.open += 1;
                let inner = self.sum();
                let end = match self.peek().tok {
                    _ if self.fatal => inner.outer.end,
                    Tok::RParen => self.bump().span.end,
                    Tok::Eof => {
                        self.error(ParseErrorKind::UnclosedParen, t.span);
                        inner.outer.end
                    }
                    _ => {
                        let next = self.peek().clone();
                        let found = self.describe(&next);
                        let expected = "an operator or `)`".to_owned();
                        self.error(ParseErrorKind::UnexpectedToken { expected, found }, next.span);
                        self.skip_past_close().map_or(inner.outer.end, |s| s.end)
                    }
                };
                self.open -= 1;
                Parsed { ast: inner.ast, outer: Span::new(t.span.start, end) }
            }
            _ => {
                // `)`, `,` or the end, where an operand was due.
                let found = self.describe(&t);
                let expected = "an expression".to_owned();
                self.error(ParseErrorKind::UnexpectedToken { expected, found }, t.span);
                placeholder(t.span.start)
            }
        }
    }

    /// `name(args…)`, the name already consumed.
    fn call(&mut self, name_tok: &Token) -> Parsed {
        let open_paren = self.bump();
        self.open += 1;
        let mut args = Vec::new();
        let mut end;
        // Whether the argument list was malformed (and reported): then its length means nothing.
        let mut malformed = false;
        let name = &self.src[name_tok.span.start..name_tok.span.end];
        let condition_first = name == "if";
        if self.peek().tok == Tok::RParen {
            end = self.bump().span.end;
        } else {
            loop {
                let arg = if condition_first && args.is_empty() { self.condition() } else { self.sum() };
                end = arg.outer.end;
                args.push(arg.ast);
                if self.fatal {
                    break;
                }
                let next = self.peek().clone();
                match next.tok {
                    Tok::Comma => {
                        self.bump();
                    }
                    Tok::RParen => {
                        end = self.bump().span.end;
                        break;
                    }
                    Tok::Eof => {
                        self.error(ParseErrorKind::UnclosedParen, open_paren.span);
                        break;
                    }
                    _ => {
                        let found = self.describe(&next);
                        let expected = "`,` or `)`".to_owned();
                        self.error(ParseErrorKind::UnexpectedToken { expected, found }, next.span);
                        malformed = true;
                        if let Some(s) = self.skip_past_close() {
                            end = s.end;
                        }
                        break;
                    }
                }
            }
        }
        self.open -= 1;
        let span = Span::new(name_tok.span.start, end);
        let callee = match name {
            "sqrt" => Some(Callee::Sqrt),
            _ => Func::from_name(name).map(Callee::Func),
        };
        let Some(func) = callee else {
            let name = quote(name);
            self.error(ParseErrorKind::UnknownFunction { name }, name_tok.span);
            return placeholder(span.start);
        };
        if malformed {
            return placeholder(span.start);
        }
        if args.len() != func.arity() {
            let kind = ParseErrorKind::WrongArity {
                func: func.name().to_owned(),
                expected: func.arity(),
                found: args.len(),
            };
            self.error(kind, span);
            return placeholder(span.start);
        }
        Parsed::plain(Ast { kind: AstKind::Call { func, args }, span })
    }
}
