//! `envsim weight` runs the library's block kernel on blocks of rows: the
//! output is the per-sample weighting bit for bit (every value, and so every
//! byte, as the per-row path printed it), whatever the block boundaries and
//! wherever a bad row stops it; the memory stays that of a block.

mod common;

use common::{parse, spawn, tmp};
use envsim::comfort::{Filter, Weighting};

const FS: f64 = 500.0;

/// `n` rows of a signal at [`FS`], as values and as `t,a` CSV.
fn signal(n: usize) -> (Vec<f64>, String) {
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / FS;
            0.8 * (2.0 * std::f64::consts::PI * 4.7 * t).sin()
                + 0.3 * (2.0 * std::f64::consts::PI * 31.0 * t).cos()
                + ((i * 7919 % 1013) as f64 / 1013.0 - 0.5)
        })
        .collect();
    let mut csv = String::from("t,a\n");
    for (i, v) in x.iter().enumerate() {
        csv.push_str(&format!("{:?},{v:?}\n", i as f64 / FS));
    }
    (x, csv)
}

/// The per-sample oracle: `Filter::step` row by row from rest.
fn stepped(x: &[f64], w: Weighting) -> Vec<f64> {
    let mut f = Filter::new(w, FS).unwrap();
    x.iter().map(|&v| f.step(v)).collect()
}

/// `envsim weight - --column a --fs 500 --weighting <w>`: the weighting
/// of a signal on standard input.
fn from_stdin(w: &str) -> [&str; 8] {
    [
        "weight",
        "-",
        "--column",
        "a",
        "--fs",
        "500",
        "--weighting",
        w,
    ]
}

/// Bit patterns, for exact comparisons that show the first difference.
fn bits(v: impl IntoIterator<Item = f64>) -> Vec<u64> {
    v.into_iter().map(f64::to_bits).collect()
}

/// The `(t, a_w)` rows of `weight`'s output, checked against the oracle: the
/// header, `t = i / fs` and every weighted value bit for bit.
fn check_rows(stdout: &[u8], want: &[f64]) {
    let (head, rows) = parse(stdout);
    assert_eq!(head, ["t", "a_w"]);
    assert_eq!(rows.len(), want.len());
    let t = bits(rows.iter().map(|r| r[0]));
    assert_eq!(t, bits((0..want.len()).map(|i| i as f64 / FS)));
    assert_eq!(bits(rows.iter().map(|r| r[1])), bits(want.iter().copied()));
}

#[test]
fn blocks_give_the_per_sample_signal_bit_for_bit() {
    // Lengths around the CLI's 4096-row block and the pipeline's 8 sections
    // (2 rows at least: the time column gives fs).
    for n in [2, 7, 8, 9, 4095, 4096, 4097, 3 * 4096 + 5] {
        let (x, csv) = signal(n);
        for w in [Weighting::Wk, Weighting::Wd, Weighting::Wb] {
            let want = stepped(&x, w);
            let name = w.name().to_ascii_lowercase();
            // From a file with the time column giving fs, and from stdin with --fs.
            let path = tmp("sig.csv", &csv);
            let p = path.to_str().unwrap();
            let (a, _) = spawn(&["weight", p, "--column", "a", "--weighting", &name], None);
            assert!(a.status.success(), "{}", common::stderr(&a));
            check_rows(&a.stdout, &want);
            let (b, _) = spawn(&from_stdin(&name), Some(csv.as_bytes()));
            assert!(b.status.success(), "{}", common::stderr(&b));
            assert_eq!(a.stdout, b.stdout, "{w} n = {n}: file and stdin");
        }
    }
}

#[test]
fn a_bad_row_stops_the_output_after_the_rows_before_it() {
    // A NaN (refused by the reader) at, inside and at the end of the second
    // block: every row before it is written (as the per-row path wrote
    // them), none after, exit 1 naming the line.
    let (x, csv) = signal(9000);
    let want = stepped(&x, Weighting::Wk);
    for bad in [4096, 5000, 8999] {
        let mut lines: Vec<String> = csv.lines().map(str::to_string).collect();
        lines[bad + 1] = format!("{:?},nan", bad as f64 / FS);
        let text = lines.join("\n") + "\n";
        let (out, _) = spawn(&from_stdin("wk"), Some(text.as_bytes()));
        assert_eq!(out.status.code(), Some(1), "{}", common::stderr(&out));
        let err = common::stderr(&out);
        let says = format!("<stdin>:{}: a is not finite (NaN)", bad + 2);
        assert!(err.contains(&says), "{err}");
        check_rows(&out.stdout, &want[..bad]);
    }
    // A value the weighting overflows on: the rows before the one that
    // overflows, then exit 1 naming that row.
    let mut big = x[..5000].to_vec();
    big[4500] = f64::MAX;
    big[4501] = -f64::MAX;
    let want = stepped(&big, Weighting::Wk);
    let first = want.iter().position(|v| !v.is_finite()).unwrap();
    let mut text = String::from("a\n");
    big.iter().for_each(|v| text.push_str(&format!("{v:?}\n")));
    let (out, _) = spawn(&from_stdin("wk"), Some(text.as_bytes()));
    assert_eq!(out.status.code(), Some(1), "{}", common::stderr(&out));
    let err = common::stderr(&out);
    assert!(err.contains(&format!("row {}", first + 1)), "{err}");
    check_rows(&out.stdout, &want[..first]);
}

/// The peak resident memory (kB) of `weight` once it has written `blocks`
/// full blocks read from a standard input that stays open (it then waits for
/// more input, alive, so its `/proc` status can be read).
fn peak_after(blocks: usize) -> u64 {
    use std::io::{BufRead, BufReader, Write};
    let rows = blocks * 4096;
    let mut child = common::piped(&from_stdin("wk"));
    let mut stdin = child.stdin.take().unwrap();
    let feeder = std::thread::spawn(move || {
        let mut text = String::from("a\n");
        (0..rows).for_each(|i| text.push_str(&format!("{:?}\n", (i as f64 * 0.01).sin())));
        stdin.write_all(text.as_bytes()).unwrap();
        stdin // kept open until the memory is read
    });
    let mut out = BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    for _ in 0..=rows {
        line.clear();
        assert!(out.read_line(&mut line).unwrap() > 0, "output ended early");
    }
    let status = std::fs::read_to_string(format!("/proc/{}/status", child.id())).unwrap();
    let kb = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap();
    drop(feeder.join().unwrap());
    assert!(child.wait().unwrap().success());
    kb
}

#[test]
fn the_memory_stays_that_of_a_block() {
    // Ten times the rows: the peak grows by far less than the 8 bytes per
    // row that keeping the signal would cost (here 4.7 MB).
    if !std::path::Path::new("/proc/self/status").exists() {
        return; // (no /proc: the peak cannot be read)
    }
    let (small, large) = (peak_after(16), peak_after(160));
    eprintln!("peak {small} kB after 16 blocks, {large} kB after 160");
    assert!(
        large.saturating_sub(small) < 1500,
        "peak {small} kB after 16 blocks, {large} kB after 160"
    );
}
