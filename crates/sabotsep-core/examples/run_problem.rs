//! Run a problem JSON file and print the petal's history (a development aid).

fn main() {
    let path = std::env::args()
        .nth(1)
        .expect("usage: run_problem PROBLEM.json");
    let text = std::fs::read_to_string(&path).expect("readable file");
    let out = sabotsep_core::sim::simulate_json(&text).unwrap_or_else(|e| panic!("{e}"));
    let tr = &out.trajectory;
    let col = |n: &str| tr.column(n).expect("column");
    let (t, r, dr, a, m) = (
        col("t_s"),
        col("r_m"),
        col("dr_m"),
        col("alpha_deg"),
        col("switch_margin_N"),
    );
    for i in (0..t.len())
        .filter(|&i| tr.body_of(i) == "petal1")
        .step_by(10)
    {
        println!(
            "t={:.5} x={:.3} r={:.5} dr={:.5} alpha={:.3} {} margin={:.2}",
            t[i],
            t[i] * 2599.97,
            r[i],
            dr[i],
            a[i],
            tr.regime[i],
            m[i]
        );
    }
    println!("events: {:?}", tr.events);
    println!(
        "steps {} rejected {} fevals {}",
        tr.n_steps, tr.n_rejected, tr.n_fevals
    );
    println!("error: {:?}", out.error);
}
