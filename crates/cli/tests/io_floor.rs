//! The I/O floor (`examples/io_floor.rs`, compiled in here) does the CLI's
//! parsing and formatting work: its `x,z,w` columns are the bytes
//! `envsim filter --model scp` writes for the same input (SCP's `w` is `z`),
//! and its `beta` column is `0.0`; with `--zmij` its bytes are those of the
//! floor with `ryu`.

#[allow(dead_code)]
#[path = "../examples/io_floor.rs"]
mod io_floor;

mod common;

use common::{bin, succeeded, tmp};

/// The first three columns of CSV text, and the fourth.
fn columns(text: &[u8]) -> (Vec<u8>, Vec<Vec<u8>>) {
    let (mut xzw, mut beta) = (Vec::new(), Vec::new());
    for line in text.split(|&b| b == b'\n').filter(|l| !l.is_empty()) {
        let cut = line.iter().rposition(|&b| b == b',').expect("four columns");
        xzw.extend_from_slice(&line[..cut]);
        xzw.push(b'\n');
        beta.push(line[cut + 1..].to_vec());
    }
    (xzw, beta)
}

fn same_as_scp(path: &std::path::Path) {
    let path_s = path.to_str().unwrap();
    let mut floor = Vec::new();
    io_floor::run(path_s, &mut floor).unwrap();
    // The floor with `zmij` writes the bytes of the floor with `ryu`.
    let mut fast = Vec::new();
    io_floor::run_with(path_s, &mut fast, io_floor::Fmt::Zmij).unwrap();
    assert!(
        fast == floor,
        "the zmij floor's bytes differ from the ryu floor's"
    );
    for threads in ["1", "2"] {
        let out = bin()
            .args([
                "filter",
                path_s,
                "--model",
                "scp",
                "--threads",
                threads,
                "-q",
            ])
            .output()
            .unwrap();
        succeeded(&out);
        let (cli, _) = columns(&out.stdout);
        let (fl, beta) = columns(&floor);
        assert_eq!(cli.len(), fl.len());
        assert!(
            cli == fl,
            "x,z,w differ from the floor's ({threads} threads)"
        );
        assert!(
            beta[1..].iter().all(|b| b == b"0.0"),
            "the floor's beta is 0.0"
        );
        assert_eq!(beta[0], b"beta");
    }
}

#[test]
fn floor_writes_the_clis_x_z_w_bytes() {
    // An ISO road as the CLI writes it (17-digit heights), 20 001 rows.
    let road = tmp("iso.csv", "");
    let st = bin()
        .args([
            "road", "iso8608", "--class", "C", "--length", "100", "--dx", "0.005",
        ])
        .args(["--seed", "3", "-q", "-o", road.to_str().unwrap()])
        .status()
        .unwrap();
    assert!(st.success());
    same_as_scp(&road);
    // Short numbers, spaces around fields, comments and blank lines, CRLF,
    // large and tiny magnitudes (exponent forms).
    let mut text = String::from("# a road\nx , z\r\n");
    for i in 0..3000 {
        let z = match i % 5 {
            0 => format!("{}", (i as f64 * 0.37).sin() * 1e-3),
            1 => format!("  {:.6} ", (i as f64 * 0.1).cos()),
            2 => format!("{:e}", 1e-9 * i as f64),
            3 => format!("{}", 1e17 + i as f64 * 1e3),
            _ => "0".to_string(),
        };
        text.push_str(&format!("{}.5,{z}\n", i));
        if i % 700 == 0 {
            text.push_str("\n# note\r\n");
        }
    }
    same_as_scp(&tmp("mixed.csv", &text));
}

#[test]
fn floor_refuses_what_the_cli_refuses() {
    for (text, what) in [
        ("x,z\n0,1\n1,2\n1,3\n", "not increasing"),
        ("x,z\n0,1\n1,2\n3,3\n", "not uniform"),
        ("x,z\n0,1\n1,abc\n", "not a finite number"),
        ("x,z\n0,1\n1,inf\n", "not a finite number"),
        ("x,z\n0,1\n1\n", "found record with 1 fields"),
    ] {
        let p = tmp("bad.csv", text);
        let err = io_floor::run(p.to_str().unwrap(), Vec::new()).unwrap_err();
        assert!(err.contains(what), "{text:?}: {err}");
        let cli = bin()
            .args(["filter", p.to_str().unwrap(), "--model", "scp", "-q"])
            .output()
            .unwrap();
        assert_eq!(cli.status.code(), Some(1), "{text:?}");
    }
}
