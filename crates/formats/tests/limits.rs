//! Issue 25's file-reader reproducers: no unbounded read (`/dev/zero` as
//! every kind of file, a CRG whose `$ROAD_CRG_FILE` names it, a data part
//! longer than its header implies on a stream), no non-finite value from a
//! CRG header or cell, no float32 overflow written, file text echoed
//! through the one quote rule.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use envsim_formats::crg::{CrgGrid, Encoding, read_crg, write_crg};
use envsim_formats::{Error, read_rdf, read_tir};

fn dir() -> PathBuf {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("envsim-formats-limits");
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir().join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// Runs `f` and checks it took well under the time a read to the end of
/// memory would (seconds), not as a timing assertion on the result.
fn quick<T>(f: impl FnOnce() -> T) -> T {
    let t = Instant::now();
    let r = f();
    assert!(
        t.elapsed() < Duration::from_secs(30),
        "took {:?}",
        t.elapsed()
    );
    r
}

#[test]
fn dev_zero_is_refused_at_its_first_byte_as_every_kind() {
    let z = std::path::Path::new("/dev/zero");
    for e in [
        quick(|| read_tir(z).unwrap_err()),
        quick(|| read_rdf(z).unwrap_err()),
        quick(|| read_crg(z).unwrap_err()),
    ] {
        assert!(matches!(e, Error::NotText { offset: 0, .. }), "{e}");
        assert_eq!(e.to_string(), "/dev/zero: byte 0 is NUL: not a text file");
    }
}

#[test]
fn a_crg_naming_dev_zero_as_its_data_file_is_refused() {
    let p = write("ref.crg", b"$ROAD_CRG_FILE\n/dev/zero\n$\n");
    assert!(std::fs::metadata(&p).unwrap().len() < 100);
    let e = quick(|| read_crg(&p).unwrap_err());
    assert!(matches!(e, Error::NotText { .. }), "{e}");
}

#[test]
fn a_file_larger_than_its_limit_is_refused_before_it_is_read() {
    // A sparse file: 17 MiB by its size, nothing on disk to read.
    let p = dir().join("big.tir");
    let f = std::fs::File::create(&p).unwrap();
    f.set_len(envsim_formats::limits::MAX_TIR_BYTES + 1)
        .unwrap();
    let e = quick(|| read_tir(&p).unwrap_err());
    assert!(
        matches!(e, Error::TooLarge { size: Some(n), .. } if n == envsim_formats::limits::MAX_TIR_BYTES + 1),
        "{e}"
    );
    assert!(
        e.to_string()
            .contains("a .tir file larger than 16777216 bytes (16777217 bytes)"),
        "{e}"
    );
}

fn grid_crg(enc: Encoding) -> Vec<u8> {
    let z: Vec<f64> = (0..12).map(|i| i as f64 * 1e-3).collect();
    let g = CrgGrid::new(0.0, 0.1, vec![-0.5, 0.0, 0.5], z).unwrap();
    let p = dir().join(format!("g-{}.crg", enc.name()));
    write_crg(&p, &g, enc).unwrap();
    std::fs::read(&p).unwrap()
}

#[test]
fn a_crg_data_part_on_a_stream_is_read_no_further_than_its_header_implies() {
    let fifo = dir().join("stream.crg");
    let _ = std::fs::remove_file(&fifo);
    let ok = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(ok.success());
    let bytes = grid_crg(Encoding::KRBI);
    let writer = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            use std::io::Write;
            let mut f = std::fs::OpenOptions::new().write(true).open(&fifo).unwrap();
            let mut sent = 0usize;
            // The file, then 64 MiB more: the reader must stop long before.
            let _ = f.write_all(&bytes).map(|_| sent += bytes.len());
            let junk = vec![0x41u8; 1 << 16];
            for _ in 0..1024 {
                match f.write_all(&junk) {
                    Ok(()) => sent += junk.len(),
                    Err(_) => break,
                }
            }
            sent
        })
    };
    let e = quick(|| read_crg(&fifo).unwrap_err());
    assert!(matches!(e, Error::DataTooLong { expected: 80, .. }), "{e}");
    let sent = writer.join().unwrap();
    assert!(sent < 8 << 20, "the writer could send {sent} bytes");
    let _ = std::fs::remove_file(&fifo);
}

#[test]
fn a_regular_crg_longer_than_its_header_is_refused_with_both_sizes() {
    let mut b = grid_crg(Encoding::KRBI);
    b.extend_from_slice(&[0u8; 80]);
    let e = read_crg(write("long.crg", &b)).unwrap_err();
    assert!(
        matches!(
            e,
            Error::DataSize {
                expected: 80,
                actual: 160,
                ..
            }
        ),
        "{e}"
    );
}

/// A text CRG (LDFI) with `key = value` lines replaced.
fn ldfi_with(replace: &[(&str, &str)]) -> Vec<u8> {
    let mut s = String::from_utf8(grid_crg(Encoding::LDFI)).unwrap();
    for (a, b) in replace {
        assert!(s.contains(a), "{a} not in\n{s}");
        s = s.replacen(a, b, 1);
    }
    s.into_bytes()
}

#[test]
fn every_derived_value_of_a_crg_header_is_finite() {
    // LONG_SECTION_V_INCREMENT = 1e308: v overflows to inf.
    let s = String::from_utf8(ldfi_with(&[])).unwrap();
    let inc = s
        .lines()
        .find(|l| l.starts_with("LONG_SECTION_V_INCREMENT"))
        .unwrap();
    let left = s
        .lines()
        .find(|l| l.starts_with("LONG_SECTION_V_LEFT"))
        .unwrap();
    let b = ldfi_with(&[(inc, "LONG_SECTION_V_INCREMENT = 1e308"), (left, "")]);
    let e = read_crg(write("inc.crg", &b)).unwrap_err();
    assert!(matches!(e, Error::NotFinite { .. }), "{e}");
    assert!(
        e.to_string().contains("v of the left-most long section"),
        "{e}"
    );
    // u overflowing at the end of the line.
    let start = s
        .lines()
        .find(|l| l.starts_with("REFERENCE_LINE_INCREMENT"))
        .unwrap();
    let uinc = s
        .lines()
        .find(|l| l.starts_with("U:reference line u"))
        .unwrap();
    let end = s
        .lines()
        .find(|l| l.starts_with("REFERENCE_LINE_END_U"))
        .unwrap();
    let b = ldfi_with(&[
        (start, "REFERENCE_LINE_INCREMENT = 1e308"),
        (uinc, "U:reference line u,m,0,1e308"),
        (end, ""),
    ]);
    let e = read_crg(write("uinc.crg", &b)).unwrap_err();
    assert!(matches!(e, Error::NotFinite { .. }), "{e}");
}

#[test]
fn infinite_cells_are_refused_in_binary_and_text() {
    // Text: a field "inf" (and one that overflows: 1e999).
    for cell in ["inf", "-1e999"] {
        let s = String::from_utf8(ldfi_with(&[])).unwrap();
        let data = s.rfind("$$$$").unwrap();
        let nl = data + s[data..].find('\n').unwrap() + 1;
        let mut t = s[..nl].to_string();
        let first = &s[nl..nl + 20];
        t.push_str(&format!("{cell:>20}"));
        t.push_str(&s[nl + first.len()..]);
        let e = read_crg(write("inf.crg", t.as_bytes())).unwrap_err();
        assert!(matches!(e, Error::NotFinite { .. }), "{cell}: {e}");
        assert!(
            e.to_string()
                .contains("cross section 0 (u = 0.0), long section 0"),
            "{e}"
        );
    }
    // Binary: an f32 +inf cell.
    let mut b = grid_crg(Encoding::KRBI);
    let at = b.len() - 80 + 4 * 4; // row 1, long section 1 (the data part is 80 bytes)
    b[at..at + 4].copy_from_slice(&f32::INFINITY.to_be_bytes());
    let e = read_crg(write("infb.crg", &b)).unwrap_err();
    assert!(
        e.to_string()
            .contains("cross section 1 (u = 0.1), long section 1 (v = 0.0) is inf"),
        "{e}"
    );
}

#[test]
fn float32_overflow_is_refused_not_written_as_inf() {
    let g = CrgGrid::new(0.0, 0.1, vec![0.0, 1.0, 2.0], vec![1e300; 9]).unwrap();
    for enc in Encoding::ALL {
        let p = dir().join(format!("o-{}.crg", enc.name()));
        let r = write_crg(&p, &g, enc);
        if enc.double {
            r.unwrap();
            let road = read_crg(&p).unwrap();
            assert_eq!(road.eval(0.1, 1.0).unwrap(), 1e300);
        } else {
            let e = r.unwrap_err().to_string();
            assert!(
                e.contains("1e300 at index 0 overflows float32"),
                "{}: {e}",
                enc.name()
            );
        }
    }
}

#[test]
fn file_text_in_errors_is_escaped_and_short() {
    // A raw ESC in a key name, a 2 MB line.
    let e = read_tir(write("e.tir", b"[MDI_HEADER]\nFOO = 1\n\x1b[31mRED = 2\n"))
        .unwrap_err()
        .to_string();
    assert!(!e.contains('\x1b'), "{e:?}");
    assert!(e.contains(r"'\u{1b}[31mRED' is not a key name"), "{e}");
    let long = format!("[VERTICAL\n{}\n", "x".repeat(2_000_000));
    let e = read_tir(write(
        "l.tir",
        format!("[A]\nB = 1\n{}", &long[1..]).as_bytes(),
    ))
    .unwrap()
    .number("VERTICAL", "FNOMIN")
    .unwrap_err()
    .to_string();
    assert!(e.len() < 200, "{} bytes", e.len());
    let big = format!("[SEC]\n{} = 1\n", "K".repeat(2_000_000));
    let e = read_tir(write("k.tir", big.as_bytes()))
        .unwrap_err()
        .to_string();
    assert!(e.len() < 200 && e.contains("(2000000 characters)"), "{e}");
    let e = read_crg(write(
        "c.crg",
        b"$KD_DEFINITION\n#:\x1bKRBI\nD:long section 1,m\n$$$$\n",
    ))
    .unwrap_err()
    .to_string();
    assert!(!e.contains('\x1b') && e.contains(r"'\u{1b}KRBI'"), "{e}");
}

/// A KDBI/KRBI file of `grid_crg`'s shape whose cell `k` (row-major) is
/// replaced by `value`, the header's `[REFERENCE_LINE]` lifted by `start_z`.
fn patched(enc: Encoding, cells: &[(usize, f64)], start_z: Option<f64>) -> Vec<u8> {
    let b = grid_crg(enc);
    let w: usize = if enc.double { 8 } else { 4 };
    let data = b.len() - (12 * w).div_ceil(80) * 80;
    let mut b = b;
    for &(k, v) in cells {
        let at = data + k * w;
        if enc.double {
            b[at..at + 8].copy_from_slice(&v.to_be_bytes());
        } else {
            b[at..at + 4].copy_from_slice(&(v as f32).to_be_bytes());
        }
    }
    let Some(z) = start_z else { return b };
    let (head, tail) = b.split_at(data);
    let head = String::from_utf8(head.to_vec()).unwrap();
    let key = "$ROAD_CRG\n";
    assert!(head.contains(key), "{head}");
    let mut out = head
        .replacen(key, &format!("{key}REFERENCE_LINE_START_Z = {z:?}\n"), 1)
        .into_bytes();
    out.extend_from_slice(tail);
    out
}

#[test]
fn an_infinite_cell_behind_a_nan_and_an_overflowing_elevation_are_found() {
    for enc in [Encoding::KRBI, Encoding::parse("KDBI").unwrap()] {
        // Row 1 (cells 3..6): a NaN first, then -inf: the row is filled
        // and its ±inf is still the one named.
        let b = patched(enc, &[(3, f64::NAN), (5, f64::NEG_INFINITY)], None);
        let e = read_crg(write("nan-inf.crg", &b)).unwrap_err().to_string();
        assert!(
            e.contains("cross section 1 (u = 0.1), long section 2 (v = 0.5) is -inf"),
            "{}: {e}",
            enc.name()
        );
        // A NaN row alone is filled, not refused.
        let b = patched(enc, &[(3, f64::NAN), (4, f64::NAN)], None);
        let r = read_crg(write("nan.crg", &b)).unwrap();
        let z5 = if enc.double { 5e-3 } else { 5e-3f32 as f64 };
        assert_eq!(&r.filled().unwrap()[3..6], &[z5; 3][..]);
    }
    // |z| + |reference z| overflows: named with the exact sum; a large
    // reference z over small cells is accepted (f64 and f32 data).
    let kdbi = Encoding::parse("KDBI").unwrap();
    let b = patched(kdbi, &[(7, -1.5e308)], Some(1e308));
    let e = read_crg(write("top.crg", &b)).unwrap_err();
    assert!(matches!(e, Error::NotFinite { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("the largest elevation |z| + |reference z| + |banking·v|"),
        "{e}"
    );
    for enc in [Encoding::KRBI, kdbi] {
        let b = patched(enc, &[(3, f64::NAN)], Some(1.7e308));
        let r = read_crg(write("lifted.crg", &b)).unwrap();
        assert_eq!(r.nu(), 4, "{}", enc.name());
    }
}
