//! The flags of a road input against the input they come with, and the
//! exit code of a spacing the command line set (one rule each, in
//! `crates/cli/src/args/grid.rs`), for every command that reads a road
//! profile; and `info`'s listing of numbers and text.

mod common;

use common::{fails, ok, run, stderr, tmp};

fn data(name: &str) -> String {
    format!("{}/../../examples/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The commands reading a road profile, with what else each needs.
fn commands() -> Vec<(&'static str, Vec<&'static str>)> {
    vec![
        ("filter", vec![]),
        ("simulate", vec!["--speed", "10"]),
        ("iri", vec![]),
        ("classify", vec![]),
    ]
}

#[test]
fn a_flag_the_input_has_no_use_for_is_refused_naming_it() {
    let csv = data("road.csv");
    let crg = data("belgian_block.crg");
    let rdf = data("road.rdf");
    // (input, flag, value): each once silently ignored.
    let cases: Vec<(&str, &str, Option<&str>)> = vec![
        (&csv, "--v", Some("0.5")),
        (&crg, "--x-col", Some("q")),
        (&crg, "--z-col", Some("q")),
        (&crg, "--dx", Some("0.02")),
        (&crg, "--delimiter", Some(";")),
        (&crg, "--flexible", None),
        (&rdf, "--x-col", Some("q")),
        (&rdf, "--z-col", Some("q")),
        (&rdf, "--delimiter", Some(";")),
        (&rdf, "--flexible", None),
    ];
    for (cmd, extra) in commands() {
        for (input, flag, value) in &cases {
            let mut args = vec![cmd, *input];
            args.extend(&extra);
            args.push(flag);
            args.extend(value);
            let o = run(&args, None);
            let err = stderr(&o);
            assert_eq!(o.status.code(), Some(2), "envsim {}: {err}", args.join(" "));
            assert!(err.contains(flag), "envsim {}: {err}", args.join(" "));
        }
    }
}

#[test]
fn dx_is_the_sampling_step_of_an_rdf_road() {
    let rdf = data("road.rdf");
    // Honoured, not dropped: filter's rows follow the step (20 m every
    // 0.25 m, the road's own, or every 0.05 m).
    let rows = |dx: Option<&str>| {
        let mut a = vec!["filter", &rdf];
        if let Some(d) = dx {
            a.extend(["--dx", d]);
        }
        ok(&a, None).lines().count() - 1
    };
    assert_eq!((rows(None), rows(Some("0.05"))), (81, 401));
}

#[test]
fn a_spacing_the_command_line_set_and_a_library_refuses_is_usage() {
    let heights = "0\n0\n0\n".repeat(10);
    for (args, flag) in [
        (vec!["iri", "-", "--dx", "1e-30"], "--dx"),
        (vec!["iri", "-", "--dx", "0.5"], "--dx"),
        (vec!["iri", "-", "--dx", "1e-308"], "--dx"),
    ] {
        fails(&args, Some(heights.as_bytes()), 2, flag);
    }
    let road = data("road.csv");
    for (cmd, extra) in commands() {
        let mut args = vec![cmd, road.as_str(), "--resample", "1e-12"];
        args.extend(&extra);
        if cmd == "classify" {
            // (its own resampling guard refuses 1e-12 from one gap first)
            continue;
        }
        fails(&args, None, 2, "--resample");
    }
    fails(
        &["classify", &road, "--x-scale", "1e-308"],
        None,
        2,
        "--x-scale",
    );
    // The same spacing read from a file is the data's: exit 1.
    let fine = tmp("fine.csv", "x,z\n0,0\n1e-12,0\n2e-12,0\n");
    fails(&["iri", fine.to_str().unwrap()], None, 1, "too small");
}

#[test]
fn info_prints_numbers_short_and_text_through_the_quote_rule() {
    let tir = std::fs::read_to_string(data("tno_205_60r15.tir")).unwrap();
    let tir: String = tir
        .lines()
        .map(|l| {
            if l.starts_with("FNOMIN") {
                "FNOMIN = 1e308".to_string()
            } else if l.starts_with("PROPERTY_FILE_FORMAT") {
                format!("PROPERTY_FILE_FORMAT = '{}'", "\u{7}X".repeat(700))
            } else {
                l.to_string()
            }
        })
        .map(|l| l + "\n")
        .collect();
    let p = tmp("big.tir", &tir);
    let text = ok(&["info", p.to_str().unwrap()], None);
    assert!(text.contains("FNOMIN: 1e308"), "{text}");
    assert!(!text.contains("00000000000"), "{text}");
    assert!(!text.contains('\u{7}'), "a raw control character");
    assert!(text.lines().all(|l| l.len() < 1200), "a line too long");
}
