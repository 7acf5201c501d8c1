//! Interned symbols. A symbol is a name together with a time-derivative order, so that a
//! coordinate `x` and its rates `x'`, `x''` are first-class atoms of an expression.

use std::collections::HashMap;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::sync::{Mutex, OnceLock};

struct SymbolData {
    name: &'static str,
    order: u8,
    id: u32,
    /// The first eight bytes of the name, big-endian, zero-padded: comparing these orders
    /// most pairs of names as comparing the names does, without reading the strings.
    prefix: u64,
}

fn name_prefix(name: &str) -> u64 {
    let mut bytes = [0u8; 8];
    let n = name.len().min(8);
    bytes[..n].copy_from_slice(&name.as_bytes()[..n]);
    u64::from_be_bytes(bytes)
}

/// An interned symbol: `Copy`, compared by identity, ordered by `(name, order)` so that every
/// order that output depends on is independent of the order in which symbols were created.
#[derive(Clone, Copy)]
pub struct Symbol(&'static SymbolData);

/// The symbols by name and order, and each name once (leaked once, shared by its orders).
#[derive(Default)]
struct Table {
    symbols: HashMap<(&'static str, u8), &'static SymbolData>,
    names: std::collections::HashSet<&'static str>,
}

fn table() -> &'static Mutex<Table> {
    static TABLE: OnceLock<Mutex<Table>> = OnceLock::new();
    TABLE.get_or_init(|| Mutex::new(Table::default()))
}

impl Symbol {
    /// The symbol `name` (derivative order 0).
    pub fn new(name: &str) -> Symbol {
        Symbol::with_order(name, 0)
    }

    /// The `order`-th time derivative of the symbol `name`: `with_order("x", 2)` is `x''`.
    pub fn with_order(name: &str, order: u8) -> Symbol {
        let mut table = table().lock().unwrap_or_else(|e| e.into_inner());
        if let Some(&data) = table.symbols.get(&(name, order)) {
            return Symbol(data);
        }
        // Symbols live for the whole process: a model has tens of them, and leaking keeps
        // `Symbol` a plain reference that needs no lock to read.
        // (a lookup: a scan of the table made N new names cost N^2)
        let name: &'static str = match table.names.get(name) {
            Some(n) => n,
            None => {
                let leaked: &'static str = Box::leak(name.to_owned().into_boxed_str());
                table.names.insert(leaked);
                leaked
            }
        };
        let id = u32::try_from(table.symbols.len()).expect("fewer than 2^32 symbols");
        let prefix = name_prefix(name);
        let data: &'static SymbolData = Box::leak(Box::new(SymbolData { name, order, id, prefix }));
        table.symbols.insert((name, order), data);
        Symbol(data)
    }

    /// The name without primes.
    pub fn name(self) -> &'static str {
        self.0.name
    }

    /// How many times the base symbol is differentiated in time.
    pub fn order(self) -> u8 {
        self.0.order
    }

    /// The undifferentiated symbol: `base(x'') = x`.
    pub fn base(self) -> Symbol {
        if self.0.order == 0 { self } else { Symbol::with_order(self.0.name, 0) }
    }

    /// The time derivative of this symbol taken as a coordinate: `x' -> x''`.
    pub fn derivative(self) -> Symbol {
        Symbol::with_order(self.0.name, self.0.order.saturating_add(1))
    }

    /// A process-unique number, for hashing. Not an order: never sort by it.
    pub fn id(self) -> u32 {
        self.0.id
    }
}

impl PartialEq for Symbol {
    fn eq(&self, other: &Symbol) -> bool {
        std::ptr::eq(self.0, other.0)
    }
}
impl Eq for Symbol {}

impl Hash for Symbol {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.0.id.hash(state);
    }
}

impl Ord for Symbol {
    fn cmp(&self, other: &Symbol) -> std::cmp::Ordering {
        if self == other {
            return std::cmp::Ordering::Equal;
        }
        // different prefixes order the names as the bytes do (a shorter name's zero padding
        // is below any byte but zero, and a zero byte pads equal); equal names share their str
        match self.0.prefix.cmp(&other.0.prefix) {
            std::cmp::Ordering::Equal if std::ptr::eq(self.0.name, other.0.name) => {
                self.0.order.cmp(&other.0.order)
            }
            std::cmp::Ordering::Equal => (self.0.name, self.0.order).cmp(&(other.0.name, other.0.order)),
            o => o,
        }
    }
}
impl PartialOrd for Symbol {
    fn partial_cmp(&self, other: &Symbol) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl fmt::Display for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.0.name)?;
        for _ in 0..self.0.order {
            f.write_str("'")?;
        }
        Ok(())
    }
}

impl fmt::Debug for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interning_is_identity() {
        assert_eq!(Symbol::new("phi"), Symbol::new("phi"));
        assert_ne!(Symbol::new("phi"), Symbol::with_order("phi", 1));
        assert_eq!(Symbol::new("phi").derivative().derivative().to_string(), "phi''");
        assert_eq!(Symbol::with_order("phi", 2).base(), Symbol::new("phi"));
    }

    #[test]
    fn order_is_by_name_then_derivative() {
        let mut v = [Symbol::new("z"), Symbol::with_order("a", 2), Symbol::new("a")];
        v.sort();
        let names: Vec<String> = v.iter().map(|s| s.to_string()).collect();
        assert_eq!(names, ["a", "a''", "z"]);
    }

    #[test]
    fn order_is_the_order_of_the_names() {
        let names =
            ["", "a", "a\0", "a\0b", "ab", "abcdefgh", "abcdefghi", "abcdefgi", "b", "x1", "x10", "x2", "é"];
        for a in names {
            for b in names {
                for (oa, ob) in [(0, 0), (0, 1), (2, 1)] {
                    let (sa, sb) = (Symbol::with_order(a, oa), Symbol::with_order(b, ob));
                    assert_eq!(sa.cmp(&sb), (a, oa).cmp(&(b, ob)), "{a:?}/{oa} against {b:?}/{ob}");
                }
            }
        }
    }
}
