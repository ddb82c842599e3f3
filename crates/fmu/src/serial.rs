//! The byte layout of a serialised FMU state (`fmi2SerializeFMUstate`):
//! versioned, tied to the variable table, checksummed, so that a buffer of
//! another FMU, another version, a truncated or a garbled one is refused
//! with an error naming what is wrong (never a panic, never a state read
//! from garbage).
//!
//! Layout (little endian): `b"envsimFS"`, the layout version (u32), the
//! GUID ([`crate::vars::guid`], u32 length + UTF-8), the body length (u32),
//! the body, the CRC-32 ([`crate::pack::crc32`]) of everything before it
//! (u32). Body: phase (u8), time (f64), outputs-stale flag (u8), the
//! number of variables (u32) and each value (type tag u8: 0 real f64,
//! 1 integer i32, 2 Boolean u8, 3 string u32 length + UTF-8), the belt:
//! the numbers of chain masses and in-plane states (u32 each), the chain's
//! time, displacements, velocities (f64), contact (u8), the in-plane state
//! (f64), its speed, the road velocity and the reference road height (f64).

use envsim_ringmodel::{InPlaneState, MAX_MASSES, MAX_STATES, State};

use crate::Error;
use crate::instance::{Dynamic, Phase, Snapshot};
use crate::physics::Belt;
use crate::vars::{VARIABLES, Value};

const MAGIC: &[u8; 8] = b"envsimFS";
/// The layout version written (and the only one read).
pub const VERSION: u32 = 1;

fn bad(reason: impl Into<String>) -> Error {
    Error::SerializedState {
        reason: reason.into(),
    }
}

struct Writer(Vec<u8>);

impl Writer {
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn len(&mut self, n: usize) {
        self.u32(u32::try_from(n).expect("a state far below 4 GB"));
    }
    fn str(&mut self, s: &str) {
        self.len(s.len());
        self.0.extend_from_slice(s.as_bytes());
    }
}

struct Reader<'a> {
    data: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], Error> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.data.len());
        let Some(end) = end else {
            return Err(bad(format!(
                "{} bytes end inside {what} (at byte {})",
                self.data.len(),
                self.at
            )));
        };
        let s = &self.data[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u8(&mut self, what: &str) -> Result<u8, Error> {
        Ok(self.take(1, what)?[0])
    }
    fn u32(&mut self, what: &str) -> Result<u32, Error> {
        let b = self.take(4, what)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    fn f64(&mut self, what: &str) -> Result<f64, Error> {
        let mut a = [0u8; 8];
        a.copy_from_slice(self.take(8, what)?);
        Ok(f64::from_le_bytes(a))
    }
    fn str(&mut self, what: &str) -> Result<String, Error> {
        let n = self.u32(what)? as usize;
        String::from_utf8(self.take(n, what)?.to_vec())
            .map_err(|_| bad(format!("{what} is not UTF-8")))
    }
    fn count(&mut self, what: &str, expected: usize) -> Result<(), Error> {
        let n = self.u32(what)? as usize;
        if n != expected {
            return Err(bad(format!("{n} {what}, this FMU has {expected}")));
        }
        Ok(())
    }
}

fn phase_code(p: Phase) -> u8 {
    match p {
        Phase::Instantiated => 0,
        Phase::Initialization => 1,
        Phase::Stepping => 2,
        Phase::Terminated => 3,
    }
}

impl Snapshot {
    /// The serialised state (the layout of this module).
    pub fn to_bytes(&self) -> Vec<u8> {
        let d = &self.0;
        let mut body = Writer(Vec::new());
        body.u8(phase_code(d.phase));
        body.f64(d.time);
        body.u8(u8::from(d.dirty));
        body.len(d.values.len());
        for v in &d.values {
            match v {
                Value::Real(r) => {
                    body.u8(0);
                    body.f64(*r);
                }
                Value::Integer(i) => {
                    body.u8(1);
                    body.0.extend_from_slice(&i.to_le_bytes());
                }
                Value::Boolean(b) => {
                    body.u8(2);
                    body.u8(u8::from(*b));
                }
                Value::String(s) => {
                    body.u8(3);
                    body.str(s);
                }
            }
        }
        let b = &d.belt;
        body.len(MAX_MASSES);
        body.len(MAX_STATES);
        body.f64(b.state.t);
        for x in b.state.z.iter().chain(&b.state.v) {
            body.f64(*x);
        }
        body.u8(u8::from(b.state.contact));
        for x in b.ring.iter().chain([&b.speed, &b.wdot, &b.w_ref]) {
            body.f64(*x);
        }
        let mut out = Writer(Vec::with_capacity(body.0.len() + 64));
        out.0.extend_from_slice(MAGIC);
        out.u32(VERSION);
        out.str(&crate::vars::guid());
        out.len(body.0.len());
        out.0.extend_from_slice(&body.0);
        let crc = crate::pack::crc32(&out.0);
        out.u32(crc);
        out.0
    }

    /// Reads a serialised state; a buffer that is not one of this FMU's
    /// (magic, version, GUID), is short, long or garbled (the checksum, a
    /// value of the wrong type) is an error naming what is wrong.
    pub fn from_bytes(data: &[u8]) -> Result<Snapshot, Error> {
        if data.len() < MAGIC.len() || &data[..MAGIC.len()] != MAGIC {
            return Err(bad("not a state of this FMU (no envsimFS header)"));
        }
        let mut r = Reader {
            data,
            at: MAGIC.len(),
        };
        let version = r.u32("the version")?;
        if version != VERSION {
            return Err(bad(format!(
                "layout version {version}, this FMU reads {VERSION}"
            )));
        }
        let guid = r.str("the GUID")?;
        if guid != crate::vars::guid() {
            return Err(bad(format!("saved by another FMU (GUID {guid})")));
        }
        let n = r.u32("the body length")? as usize;
        let body_at = r.at;
        r.take(n, "the body")?;
        let end = r.at;
        let crc = r.u32("the checksum")?;
        if r.at != data.len() {
            return Err(bad(format!(
                "{} bytes after the state's {} bytes",
                data.len() - r.at,
                r.at
            )));
        }
        if crate::pack::crc32(&data[..end]) != crc {
            return Err(bad("the checksum does not match (a garbled buffer)"));
        }
        let mut r = Reader {
            data: &data[..end],
            at: body_at,
        };
        let phase = match r.u8("the phase")? {
            0 => Phase::Instantiated,
            1 => Phase::Initialization,
            2 => Phase::Stepping,
            3 => Phase::Terminated,
            p => return Err(bad(format!("phase code {p}"))),
        };
        let time = r.f64("the time")?;
        let dirty = r.u8("the flag")? != 0;
        r.count("variables", VARIABLES.len())?;
        let mut values = Vec::with_capacity(VARIABLES.len());
        for var in VARIABLES {
            let v = match r.u8(var.name)? {
                0 => Value::Real(r.f64(var.name)?),
                1 => {
                    let b = r.take(4, var.name)?;
                    Value::Integer(i32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                }
                2 => Value::Boolean(r.u8(var.name)? != 0),
                3 => Value::String(r.str(var.name)?),
                t => return Err(bad(format!("{}: type tag {t}", var.name))),
            };
            if v.kind() != var.kind {
                return Err(bad(format!("{} is not a {}", var.name, var.kind.name())));
            }
            values.push(v);
        }
        r.count("chain masses", MAX_MASSES)?;
        r.count("in-plane states", MAX_STATES)?;
        let mut state = State::rest();
        state.t = r.f64("the belt")?;
        for x in state.z.iter_mut().chain(state.v.iter_mut()) {
            *x = r.f64("the belt")?;
        }
        state.contact = r.u8("the belt")? != 0;
        let mut ring: InPlaneState = [0.0; MAX_STATES];
        for x in ring.iter_mut() {
            *x = r.f64("the in-plane state")?;
        }
        let (speed, wdot, w_ref) = (r.f64("the belt")?, r.f64("the belt")?, r.f64("the belt")?);
        if r.at != end {
            return Err(bad(format!("{} bytes left in the body", end - r.at)));
        }
        Ok(Snapshot(Dynamic {
            phase,
            values,
            time,
            belt: Belt {
                state,
                ring,
                speed,
                wdot,
                w_ref,
            },
            dirty,
        }))
    }
}
