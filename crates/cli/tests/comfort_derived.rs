//! A comfort window refused because of the rate names the rate's flag: the
//! library's error stays in the chain, and the CLI's one rule
//! (`args::refused`) leads the message with the flag the value came from.

mod common;

#[test]
fn a_window_refused_for_the_rate_names_fs() {
    let mut csv = String::from("a\n");
    for i in 0..2000 {
        csv.push_str(&format!("{}\n", (i as f64 * 0.05).sin()));
    }
    let path = common::tmp("derived_fs.csv", &csv);
    let p = path.display().to_string();
    for fs in ["1e308", "1e-308"] {
        let arg = format!("--fs={fs}");
        common::fails(
            &["comfort", &p, "--column", "a", &arg],
            None,
            2,
            &format!("--fs {fs}"),
        );
    }
    // --tau itself, given: named as before.
    common::fails(
        &[
            "comfort", &p, "--column", "a", "--fs", "500", "--tau", "1e300",
        ],
        None,
        2,
        "--tau",
    );
}
