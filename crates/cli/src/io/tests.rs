//! Unit tests of the CSV input and output.

use super::*;
use anyhow::Result;
use profile::Row;

/// A file in its own temporary directory, removed (with the directory) when
/// dropped, also when a test fails.
struct TmpFile {
    path: String,
    _dir: tempfile::TempDir,
}

impl std::ops::Deref for TmpFile {
    type Target = str;
    fn deref(&self) -> &str {
        &self.path
    }
}

impl AsRef<std::path::Path> for TmpFile {
    fn as_ref(&self) -> &std::path::Path {
        self.path.as_ref()
    }
}

fn write_tmp(name: &str, text: &str) -> TmpFile {
    let dir = tempfile::Builder::new()
        .prefix("envsim-io-")
        .tempdir()
        .unwrap();
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    TmpFile {
        path: p.to_string_lossy().into_owned(),
        _dir: dir,
    }
}

fn read_all(path: &str, opts: &ProfileOptions) -> Result<Vec<Row>> {
    let mut r = ProfileReader::open(path, opts)?;
    let mut out = Vec::new();
    while let Some(row) = r.next_row()? {
        out.push(row);
    }
    Ok(out)
}

fn road() -> ProfileOptions {
    ProfileOptions::columns(None, vec!["z".into()], None)
}

#[test]
fn header_comments_and_case() {
    let p = write_tmp("a.csv", "# a comment\nX,Z,other\n0,1,9\n0.5,2,9\n1.0,3,9\n");
    let rows = read_all(&p, &road()).unwrap();
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[2].x, 1.0);
    assert_eq!(rows[2].v[0], 3.0);
    assert_eq!(rows[0].line, 3);
}

#[test]
fn headerless_two_columns_and_single_with_dx() {
    let p = write_tmp("b.csv", "0,1\n0.1,2\n0.2,3\n");
    let rows = read_all(&p, &road()).unwrap();
    assert_eq!(
        rows.iter().map(|r| r.v[0]).collect::<Vec<_>>(),
        [1.0, 2.0, 3.0]
    );
    let p = write_tmp("c.csv", "1\n2\n3\n");
    assert!(read_all(&p, &road()).is_err());
    let mut o = road();
    o.dx = Some(0.5);
    let rows = read_all(&p, &o).unwrap();
    assert_eq!(
        rows.iter().map(|r| r.x).collect::<Vec<_>>(),
        [0.0, 0.5, 1.0]
    );
}

#[test]
fn errors_name_file_and_line() {
    let cases = [
        (
            "d1.csv",
            "x,z\n0,1\n1,2\n0.5,3\n",
            ":4: x is not increasing",
        ),
        (
            "d2.csv",
            "x,z\n0,1\n1,2\n2.5,3\n",
            ":4: spacing is not uniform",
        ),
        ("d3.csv", "x,z\n0,1\n1,abc\n", ":3: z: cannot read 'abc'"),
        ("d4.csv", "x,z\n0,1\n1,nan\n", ":3: z is not finite"),
        ("d5.csv", "x,y\n0,1\n1,2\n", "no column named 'z'"),
        ("d6.csv", "# nothing\n", "empty input"),
        ("d7.csv", "x,z\n0,1\n1\n", ":3: missing field 'z'"),
    ];
    for (name, text, want) in cases {
        let p = write_tmp(name, text);
        let err = read_all(&p, &road()).unwrap_err();
        let msg = format!("{err:#}");
        assert!(msg.contains(want), "{name}: {msg}");
        assert!(msg.contains(name), "{name}: {msg}");
    }
}

#[test]
fn uniform_within_round_off() {
    let p = write_tmp("e.csv", "x,z\n0.1,0\n0.2,0\n0.30000000000000004,0\n0.4,0\n");
    assert_eq!(read_all(&p, &road()).unwrap().len(), 4);
}

#[test]
fn resample_interpolates_linearly() {
    let p = write_tmp("f.csv", "x,z\n0,0\n1,1\n3,5\n");
    let mut o = road();
    o.resample = Some(0.5);
    let rows = read_all(&p, &o).unwrap();
    let xs: Vec<f64> = rows.iter().map(|r| r.x).collect();
    let zs: Vec<f64> = rows.iter().map(|r| r.v[0]).collect();
    assert_eq!(xs, [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]);
    assert_eq!(zs, [0.0, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0]);
}

#[test]
fn optional_columns() {
    let p = write_tmp("g.csv", "x,w\n0,1\n1,2\n");
    let mut o = ProfileOptions::columns(None, vec!["w".into(), "beta".into()], None);
    o.optional_cols = 1;
    let r = ProfileReader::open(&p, &o).unwrap();
    assert!(r.present(0));
    assert!(!r.present(1));
}

#[test]
fn column_reader() {
    let p = write_tmp("h.csv", "t,fz\n0,10\n1,11\n");
    let mut r = ColumnReader::open(&p, "FZ", &CsvFormat::default()).unwrap();
    assert_eq!(r.next_value().unwrap(), Some((2, 10.0)));
    assert_eq!(r.next_value().unwrap(), Some((3, 11.0)));
    assert_eq!(r.next_value().unwrap(), None);
    assert!(ColumnReader::open(&p, "nope", &CsvFormat::default()).is_err());
}

#[test]
fn output_shortest_round_trip() {
    let p = write_tmp("out.csv", "");
    let mut o = CsvOut::create(Some(&*p), &[], &["a", "b"]).unwrap();
    o.row(&[0.1 + 0.2, 1.0]).unwrap();
    assert!(o.row(&[f64::NAN, 1.0]).is_err());
    o.finish().unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    assert_eq!(text, "a,b\n0.30000000000000004,1.0\n");
}

/// `out::shortest` writes ryu's bytes: at the `1e16` switch, the ends of
/// the range, subnormals, road-like numbers and random bit patterns.
#[test]
fn shortest_is_ryu() {
    let (mut z, mut r, mut want) = (zmij::Buffer::new(), ryu::Buffer::new(), ryu::Buffer::new());
    let mut check = |v: f64| {
        if v.is_finite() {
            let got = out::shortest(&mut z, &mut r, v).to_vec();
            assert_eq!(got, want.format_finite(v).as_bytes(), "{v:e}");
        }
    };
    for v in [
        0.0,
        1.0,
        0.1,
        0.3,
        1e-5,
        1e-7,
        5e-324,
        f64::MIN_POSITIVE,
        f64::MAX,
        1e15,
        9.999_999_999_999_998e15,
        1e16,
        1e17,
        1e21,
        1e22,
        123_456.0,
    ] {
        check(v);
        check(-v);
        check(f64::from_bits(v.to_bits() + 1));
        check(f64::from_bits(v.to_bits().saturating_sub(1)));
    }
    let mut s = 0x9e37_79b9_7f4a_7c15_u64;
    for i in 0..300_000u64 {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        check(f64::from_bits(s));
        check((s >> 11) as f64 / (1u64 << 53) as f64 * 10f64.powi((i % 40) as i32 - 20));
        check(i as f64 * 0.005);
    }
}

/// A row with repeated values copies their text: the same bytes as
/// formatting each value on its own.
#[test]
fn format_row_repeats_are_the_same_bytes() {
    let mut r = ryu::Buffer::new();
    let rows: [&[f64]; 6] = [
        &[0.5, 0.25, 0.25, 0.0],
        &[1e20, 1e20, -3.0, -3.0],
        &[0.0, -0.0, -0.0, 0.0],
        &[],
        &[-1.234_567_890_123_456_7e-300; 9],
        &[1.0, -2.5e-7, 3.0, 4.0, 5e300, 6.0, -0.1, 0.2],
    ];
    for row in rows {
        let mut line = b"old,".to_vec();
        out::format_row(&mut line, &mut r, row).unwrap();
        let mut b = ryu::Buffer::new();
        let want: Vec<String> = row
            .iter()
            .map(|v| b.format_finite(*v).to_string())
            .collect();
        assert_eq!(
            String::from_utf8(line).unwrap(),
            "old,".to_string() + &want.join(",") + "\n"
        );
    }
    let mut line = Vec::new();
    assert_eq!(out::format_row(&mut line, &mut r, &[1.0, f64::NAN]), Err(1));
}

/// The records (fields and lines) of `text` as the csv reader of
/// `table::csv_builder` reads them through a [`lines::Track`].
fn csv_records(text: &[u8], delimiter: u8, cap: usize) -> Vec<(u64, Vec<Vec<u8>>)> {
    let mut rdr = table::csv_builder(delimiter).from_reader(lines::Track::new(text, cap));
    let mut rec = csv::ByteRecord::new();
    let mut out = Vec::new();
    while rdr.read_byte_record(&mut rec).unwrap() {
        let pos = rdr.position().clone();
        if rdr.get_ref().comment_at_end(pos.byte(), &rec) {
            break;
        }
        let line = rdr.get_ref().line_of(pos.byte(), pos.line(), &rec);
        out.push((line, rec.iter().map(<[u8]>::to_vec).collect()));
    }
    // A comment as the last line, without a line break, that ends in a
    // quote: the csv reader hands it on as a record of one empty field,
    // which `comment_at_end` takes for `""`. It is a comment.
    let last_line = text
        .rsplit(|&b| b == b'\n' || b == b'\r')
        .next()
        .unwrap_or(b"");
    if last_line.starts_with(b"#")
        && last_line.ends_with(b"\"")
        && out.last().is_some_and(|r| r.1 == [b""])
    {
        out.pop();
    }
    out
}

/// `records::Records` reads what the csv reader reads, with the same
/// lines: random texts of numbers, delimiters, quotes, comment marks,
/// spaces, every kind of line end and a byte order mark, read in pieces
/// from one byte to the whole text (a byte order mark at the start from
/// seven bytes on).
#[test]
fn records_are_the_csv_readers() {
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    for case in 0..2500 {
        let alphabet: &[u8] = if case % 3 == 0 {
            b"1,;\"\r\n# a"
        } else {
            b"12,,\r\n\n#. "
        };
        let mut text = Vec::new();
        if case % 7 == 0 {
            text.extend_from_slice(b"\xef\xbb\xbf");
        }
        for _ in 0..(next() % 60) {
            text.push(alphabet[(next() % alphabet.len() as u64) as usize]);
            if next() % 50 == 0 {
                text.extend_from_slice(b"\xef\xbb\xbf");
            }
        }
        let delimiter = if case % 5 == 0 { b';' } else { b',' };
        for cap in [1, 2, 3, 7, 64] {
            if cap < 7 && text.starts_with(b"\xef\xbb\xbf") {
                // (the csv reader strips the mark only when its first read
                // has more than those three bytes, as the sniffed head has)
                continue;
            }
            let want = csv_records(&text, delimiter, cap);
            let mut r = records::Records::new(lines::Track::new(&text[..], cap), delimiter, cap);
            let mut rec = csv::ByteRecord::new();
            let mut got = Vec::new();
            while let Some(line) = r.read(&mut rec).unwrap() {
                assert_eq!(rec.position().map(|p| p.line()), Some(line));
                got.push((line, rec.iter().map(<[u8]>::to_vec).collect::<Vec<_>>()));
            }
            // A last record in a quote left open, whose last byte is a line
            // break in the quote: `lines::record_line` takes that break for
            // the record's end and names the line before the one it starts
            // on; `Records` names its first line.
            if let (Some(g), Some(w)) = (got.last_mut(), want.last())
                && w.1.iter().any(|f| f.contains(&b'\n'))
                && matches!(text.last(), Some(b'\n' | b'\r'))
            {
                g.0 = w.0;
            }
            assert_eq!(got, want, "{:?} cap {cap}", String::from_utf8_lossy(&text));
        }
    }
}

/// A block read with the plain lines' fast path (`io::fastrows`) is the
/// block read by the general splitter and checks alone: the same columns
/// (bit for bit), the same first and last rows, the same error, in the same
/// words, on random blocks that mix plain lines with every kind of line the
/// fast path must leave to the general reader (comments, blank lines, blanks
/// around numbers, other field counts, decimal commas, unreadable, non-finite
/// and overflowing numbers, a byte order mark, a spacing refused, no final
/// line break), for four delimiters, tables of two to four fields with `x`
/// and the height in any two of them (the others text, numbers or empty),
/// and two scalings.
#[test]
fn fast_rows_are_the_general_readers() {
    use blockread::Parse;
    use record::RecordCtx;
    let mut seed = 0x51_7cc1_b727_220a_u64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let mut fmt = ryu::Buffer::new();
    let (mut fast_lines, mut general_lines) = (0usize, 0usize);
    let fillers = ["abc", "", "1.5", " 7 ", "#x", "1e999", "nan", "\u{feff}2"];
    for case in 0..8000u64 {
        let delimiter = [b',', b';', b'\t', b' '][(case % 4) as usize];
        let d = delimiter as char;
        let width = 2 + (next() % 3) as usize;
        let x_idx = (next() % width as u64) as usize;
        let z_idx = (x_idx + 1 + (next() % (width as u64 - 1)) as usize) % width;
        let (x_scale, z_scale) = if case % 3 == 2 {
            (0.001, 1e300)
        } else {
            (1.0, 1.0)
        };
        let spacing = if case % 5 == 0 { None } else { Some(0.5) };
        let mut text = String::new();
        let mut x = (next() % 100) as f64 * 0.5;
        for _ in 0..(next() % 40) {
            let z = ((next() >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.1;
            let (xs, zs) = (fmt.format(x).to_string(), fmt.format(z).to_string());
            let mut f: Vec<String> = (0..width)
                .map(|i| match i {
                    i if i == x_idx => xs.clone(),
                    i if i == z_idx => zs.clone(),
                    _ => fillers[(next() % fillers.len() as u64) as usize]
                        .replace(d, "")
                        .to_string(),
                })
                .collect();
            let kind = next() % 40;
            match kind {
                0 => f = vec![format!("# a comment{d}1")],
                1 => f = vec![String::new()],
                2 => {
                    f[x_idx] = format!(" {xs} ");
                    f[z_idx] = format!("\t{zs}  ");
                }
                4 => f.push("1".to_string()),
                5 => {
                    f.pop();
                }
                6 => f[z_idx] = "abc".to_string(),
                7 => f[z_idx] = "1e".to_string(),
                8 => f[z_idx] = "nan".to_string(),
                9 => f[x_idx] = "-inf".to_string(),
                10 => f[z_idx] = "1e308".to_string(),
                11 => f[z_idx] = "1,5".to_string(),
                12 => f[0] = format!("\u{feff}{}", f[0]),
                13 => f[z_idx] = format!("{zs}\x0c"),
                14 => {
                    f[x_idx] = format!("+{xs}");
                    f[z_idx] = ".5".to_string();
                }
                15 => x -= 0.5,  // x repeats: not increasing
                16 => x += 0.25, // the spacing changes
                17 => f[z_idx] = String::new(),
                18 => f[z_idx] = format!("{zs} x"),
                19 => f[0] = format!("#{}", f[0]),
                _ => {}
            }
            let end = if kind == 3 { "\r\n" } else { "\n" };
            if kind >= 20 || kind == 3 {
                fast_lines += 1;
            } else {
                general_lines += 1;
            }
            text.push_str(&f.join(&d.to_string()));
            text.push_str(end);
            x += 0.5;
        }
        if case % 11 == 0 {
            text.pop();
        }
        let ctx = RecordCtx {
            name: "road.csv".to_string(),
            delimiter,
            flexible: case % 7 == 0,
            header: Some((0..width).map(|i| format!("c{i}")).collect()),
            width,
        };
        let spec = profile::RowSpec::columns(x_idx, z_idx, x_scale, z_scale);
        let fast = spec.fast_rows(&ctx, spacing);
        assert!(fast.is_some());
        let read = |fast| {
            let parse = Parse {
                ctx: &ctx,
                spec: &spec,
                spacing,
                fast,
            };
            let p = parse.block(text.as_bytes(), 17, Default::default());
            let bits = |v: &[f64]| v.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            let err = p.err.map(|e| format!("{e:#}"));
            (bits(&p.xs), bits(&p.zs), p.first, p.last, err)
        };
        assert_eq!(read(fast), read(None), "{text:?} x {x_idx} z {z_idx}");
    }
    assert!(fast_lines > 50_000 && general_lines > 20_000);
}

/// The fast path is only taken for a delimiter that cannot be part of a
/// number, and two distinct fields within the table's width.
#[test]
fn fast_rows_only_for_two_fields_and_a_plain_delimiter() {
    use record::RecordCtx;
    let ctx = |delimiter, width| RecordCtx {
        name: "t.csv".to_string(),
        delimiter,
        flexible: false,
        header: None,
        width,
    };
    let spec = profile::RowSpec::columns(0, 1, 1.0, 1.0);
    for d in [b',', b';', b'\t', b' ', b'|', b':'] {
        assert!(spec.fast_rows(&ctx(d, 2), None).is_some());
        assert!(spec.fast_rows(&ctx(d, 5), None).is_some());
    }
    for d in [
        b'.', b'e', b'E', b'+', b'-', b'0', b'9', b'n', b'i', b'"', b'#', 0xff,
    ] {
        assert!(spec.fast_rows(&ctx(d, 2), None).is_none(), "{d}");
    }
    assert!(spec.fast_rows(&ctx(b',', 1), None).is_none());
    let far = profile::RowSpec::columns(0, 3, 1.0, 1.0);
    assert!(far.fast_rows(&ctx(b',', 3), None).is_none());
}

/// A block starts within a file (its first rows were read by the serial
/// reader), so a byte order mark at a block's start is part of the first
/// field, as the csv reader reads it there: not skipped (`\u{feff}0.5` is
/// not a number, `\u{feff}#` does not start a comment), whether the fast
/// path or the splitter reads the block.
#[test]
fn a_byte_order_mark_at_a_blocks_start_is_a_fields() {
    use blockread::Parse;
    use record::RecordCtx;
    let ctx = RecordCtx {
        name: "road.csv".to_string(),
        delimiter: b',',
        flexible: false,
        header: Some(vec!["x".to_string(), "z".to_string()]),
        width: 2,
    };
    let spec = profile::RowSpec::columns(0, 1, 1.0, 1.0);
    for fast in [spec.fast_rows(&ctx, None), None] {
        let parse = Parse {
            ctx: &ctx,
            spec: &spec,
            spacing: None,
            fast,
        };
        let p = parse.block("\u{feff}0.5,2\n1,3\n".as_bytes(), 9, Default::default());
        let err = format!("{:#}", p.err.expect("an error"));
        assert!(err.starts_with("road.csv:9: x: cannot read"), "{err}");
        let p = parse.block("\u{feff}# c\n1,3\n".as_bytes(), 9, Default::default());
        let err = format!("{:#}", p.err.expect("an error"));
        assert!(err.starts_with("road.csv:9: missing field"), "{err}");
    }
}
