//! The serialised FMU state: a round trip continues with the same bits in
//! the same and in a fresh instance; every truncation and every flipped
//! byte of the buffer is refused with an error, never read.

use envsim_fmu::vars::Value;
use envsim_fmu::{Instance, Snapshot};

mod common;
use common::{V, real, vr};

const H: f64 = 5e-4;

/// The instance at rest, the rim 1 % below its free-rolling spin.
fn initialised(in_plane: bool) -> Instance {
    common::rolling(
        &[
            ("in_plane", Value::Boolean(in_plane)),
            ("vx", Value::Real(V)),
        ],
        0.99,
    )
}

/// Steps `from..to` along the road with a bouncing wheel centre; the
/// outputs' bits.
fn run(f: &mut Instance, from: usize, to: usize) -> Vec<u64> {
    let mut bits = Vec::new();
    let z0 = real(f, "z_static");
    for k in from..to {
        let t = k as f64 * H;
        f.set(vr("x"), Value::Real(V * t)).unwrap();
        f.set(vr("z"), Value::Real(z0 + 0.002 * (40.0 * t).sin()))
            .unwrap();
        f.set(vr("vz"), Value::Real(0.08 * (40.0 * t).cos()))
            .unwrap();
        f.do_step(t, H).unwrap();
        for n in ["fz", "fx", "my", "deflection"] {
            bits.push(real(f, n).to_bits());
        }
    }
    bits
}

#[test]
fn a_serialised_state_continues_with_the_same_bits_here_and_in_a_fresh_instance() {
    for in_plane in [false, true] {
        let mut f = initialised(in_plane);
        run(&mut f, 0, 300);
        let bytes = f.save().to_bytes();
        let expected = run(&mut f, 300, 600);
        // the same instance, moved on, back to the read state
        let back = Snapshot::from_bytes(&bytes).unwrap();
        f.restore(&back).unwrap();
        assert_eq!(
            run(&mut f, 300, 600),
            expected,
            "in_plane {in_plane}: same instance"
        );
        // a fresh instance (parameters not set, not initialised)
        let mut g = Instance::new(None);
        g.restore(&back).unwrap();
        assert_eq!(
            run(&mut g, 300, 600),
            expected,
            "in_plane {in_plane}: fresh instance"
        );
        // the round trip is the identity on the bytes
        assert_eq!(back.to_bytes(), bytes);
    }
}

#[test]
fn a_short_garbled_or_foreign_buffer_is_refused() {
    let mut f = initialised(true);
    run(&mut f, 0, 10);
    let bytes = f.save().to_bytes();
    for n in 0..bytes.len() {
        let e = Snapshot::from_bytes(&bytes[..n]).unwrap_err().to_string();
        assert!(e.starts_with("serialized FMU state: "), "{n}: {e}");
    }
    for i in 0..bytes.len() {
        let mut b = bytes.clone();
        b[i] ^= 0x10;
        let e = Snapshot::from_bytes(&b).unwrap_err().to_string();
        assert!(e.starts_with("serialized FMU state: "), "{i}: {e}");
    }
    let mut long = bytes.clone();
    long.push(0);
    assert!(Snapshot::from_bytes(&long).is_err());
    let e = Snapshot::from_bytes(b"not a state at all").unwrap_err();
    assert!(e.to_string().contains("envsimFS"), "{e}");
    // a state of other parameters into an initialised instance
    let mut g = initialised(false);
    let e = g
        .restore(&Snapshot::from_bytes(&bytes).unwrap())
        .unwrap_err();
    assert!(e.to_string().starts_with("in_plane: "), "{e}");
}
