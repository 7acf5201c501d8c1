use motus_expr::{Assumptions, Symbol, parse};
use motus_simplify::egraph::{EgraphConfig, egraph_simplify};
fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (pos, exprs): (Vec<&String>, Vec<&String>) = args.iter().partition(|a| a.starts_with('+'));
    let cfg = EgraphConfig {
        assumptions: Assumptions::positive(pos.iter().map(|p| Symbol::new(&p[1..]))),
        ..EgraphConfig::default()
    };
    for s in exprs {
        let e = parse(s).unwrap();
        let t = std::time::Instant::now();
        let o = egraph_simplify(&e, &cfg);
        println!("{e}  ->  {}   [{:?} it={} nodes={} cost {}->{} {:.1?}]", o.expr, o.stop, o.iterations, o.nodes, o.cost_before, o.cost_after, t.elapsed());
    }
}
