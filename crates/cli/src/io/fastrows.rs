//! The plain lines of a block read without the record splitter: a line of
//! the table's field count whose `x` and height fields are numbers (`x,z\n`,
//! spaces or tabs around a number, `\r\n` or `\n` at its end; the other
//! fields skipped, as the general reader leaves them unread) is parsed
//! straight from the block's bytes with `fast_float2::parse_partial`; the
//! first line that is anything else (a comment, a blank line, another field
//! count, a quote, a number it cannot read, a non-finite value, a spacing the
//! checks refuse) ends this path, and the general reader
//! (`blockread::Parse::block`: the record splitter, the serial reader's
//! checks and messages) takes the block from that line on.
//!
//! What it accepts it reads as the general reader does: a field the general
//! reader trims to exactly the bytes `parse_partial` consumed, and
//! `fast_float2::parse` (what `table::parse_f64` calls) is `parse_partial`
//! that must consume the whole field; the scales and the checks are the same
//! operations in the same order. `io::tests::fast_rows_are_the_general_readers`
//! checks this on random texts (valid lines mixed with every kind of line it
//! must leave to the general reader).

/// How a block's plain lines are read: which of how many fields, scaled.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FastRows {
    /// Fields per line.
    pub width: usize,
    /// The field of `x`.
    pub x_idx: usize,
    /// The field of the height.
    pub z_idx: usize,
    /// `x` is multiplied by this (`--x-scale`).
    pub x_scale: f64,
    /// The height is multiplied by this (`--z-scale`).
    pub z_scale: f64,
    /// The field delimiter.
    pub delimiter: u8,
    /// The first spacing of the file (the one every row is checked against).
    pub spacing: Option<f64>,
}

/// What [`FastRows::lines`] read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Taken {
    /// Bytes of the block read (whole lines).
    pub bytes: usize,
    /// Lines read.
    pub lines: u64,
    /// The last row's `x` and `z` (`None`: no line read).
    pub last: Option<(f64, f64)>,
}

impl FastRows {
    /// The fast path for `x` in field `x_idx` and the height in field
    /// `z_idx` of `width`, and a delimiter that cannot be part of a number
    /// (`fast_float2` reads digits, `.`, `e`, signs, `inf`, `nan`); `None`
    /// for any other delimiter, a field out of the width or the same field
    /// twice.
    pub(crate) fn new(
        (width, x_idx, z_idx): (usize, usize, usize),
        x_scale: f64,
        z_scale: f64,
        delimiter: u8,
        spacing: Option<f64>,
    ) -> Option<FastRows> {
        let ok = !delimiter.is_ascii_alphanumeric()
            && !matches!(delimiter, b'.' | b'+' | b'-' | b'\n' | b'\r' | b'"' | b'#')
            && delimiter.is_ascii()
            && x_idx != z_idx
            && x_idx.max(z_idx) < width;
        ok.then_some(FastRows {
            width,
            x_idx,
            z_idx,
            x_scale,
            z_scale,
            delimiter,
            spacing,
        })
    }

    /// Skips the spaces and tabs at `at` (none when one of them is the
    /// delimiter: the general reader splits there).
    #[inline(always)]
    fn skip_blank(&self, b: &[u8], mut at: usize) -> usize {
        if self.delimiter != b' ' && self.delimiter != b'\t' {
            while at < b.len() && (b[at] == b' ' || b[at] == b'\t') {
                at += 1;
            }
        }
        at
    }

    /// A number at `at` (after blanks) and the position after it and the
    /// blanks that follow it.
    #[inline(always)]
    fn number(&self, b: &[u8], at: usize) -> Option<(f64, usize)> {
        let at = self.skip_blank(b, at);
        let (v, n) = fast_float2::parse_partial::<f64, _>(&b[at..]).ok()?;
        Some((v, self.skip_blank(b, at + n)))
    }

    /// One plain line at `at`: its `(x, z)` scaled and the start of the
    /// next line.
    #[inline(always)]
    fn line(&self, b: &[u8], mut at: usize) -> Option<(f64, f64, usize)> {
        // (a `#` first makes the line a comment, whatever its field is)
        if b.get(at) == Some(&b'#') {
            return None;
        }
        let (mut x, mut z) = (0.0, 0.0);
        for f in 0..self.width {
            if f == self.x_idx || f == self.z_idx {
                let (v, next) = self.number(b, at)?;
                if f == self.x_idx {
                    x = v;
                } else {
                    z = v;
                }
                at = next;
            } else {
                // A field not read: up to the next delimiter or line end.
                at += memchr::memchr2(self.delimiter, b'\n', &b[at..])?;
            }
            if f + 1 < self.width {
                if b.get(at) != Some(&self.delimiter) {
                    return None;
                }
                at += 1;
            }
        }
        if b.get(at) == Some(&b'\r') {
            at += 1;
        }
        if b.get(at) != Some(&b'\n') {
            return None;
        }
        let (x, z) = (x * self.x_scale, z * self.z_scale);
        (x.is_finite() && z.is_finite()).then_some((x, z, at + 1))
    }

    /// Reads the plain lines at the start of `bytes` (a block: whole lines
    /// ending in `\n`, lone `\r` already `\n`) into `xs` and `zs`, checking
    /// the spacing from `prev` (the row before; `None` for the block's first,
    /// which its caller checks) on; stops before the first line that is not
    /// plain or that a check refuses.
    pub(crate) fn lines(
        &self,
        bytes: &[u8],
        mut prev: Option<f64>,
        xs: &mut Vec<f64>,
        zs: &mut Vec<f64>,
    ) -> Taken {
        let (mut at, mut lines, mut last) = (0, 0, None);
        while at < bytes.len() {
            let Some((x, z, next)) = self.line(bytes, at) else {
                break;
            };
            if let Some(p) = prev {
                // `profile::check_spacing`'s tests, as it makes them.
                let d = x - p;
                if d <= 0.0 || !d.is_finite() {
                    break;
                }
                if let Some(dx) = self.spacing
                    && (d - dx).abs() > 1e-6 * dx
                {
                    break;
                }
            }
            xs.push(x);
            zs.push(z);
            prev = Some(x);
            last = Some((x, z));
            at = next;
            lines += 1;
        }
        Taken {
            bytes: at,
            lines,
            last,
        }
    }
}
