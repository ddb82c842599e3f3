//! A native host loop through the FMU's C functions (`fmi2SetReal`,
//! `fmi2DoStep`, `fmi2GetReal` per communication step, as a multibody
//! tool calls them): the time per 1 ms step of the vertical ring (RK4 and
//! the implicit rule) and of the in-plane ring (at a constant speed, and
//! with the speed changing every step: a new RK4 stability limit each
//! step), and the real-time factor of a 10 s run on the Belgian block
//! (`.crg`, the long section at v = 0).
//!
//! ```text
//! cargo bench -p envsim-fmu --bench host
//! ```

// A host of the C API calls the `fmi2*` functions with raw pointers, as a
// multibody tool does: that needs `unsafe` (each block says why it is sound).
#![allow(unsafe_code)]

use std::ffi::{CString, c_void};
use std::time::Instant;

use envsim_fmu::ffi::*;
use envsim_fmu::vars::{guid, index};

const OK: i32 = 0;

fn data(name: &str) -> String {
    format!("{}/../../examples/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The ring and integrator of an instance.
#[derive(Clone, Copy)]
struct Setup {
    in_plane: bool,
    implicit: bool,
}

const VERTICAL: Setup = Setup {
    in_plane: false,
    implicit: false,
};

/// An initialised instance on `road` with the wheel centre at `x0`, speed
/// `vx`; its `z_static` and `omega_free`.
fn instance(road: &str, x0: f64, vx: f64, setup: Setup) -> (*mut c_void, f64, f64) {
    let name = CString::new("bench").unwrap();
    let id = CString::new(guid()).unwrap();
    let res = CString::new("file:///nonexistent").unwrap();
    // SAFETY: valid strings; no callbacks (null) is allowed by this FMU.
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            1,
            id.as_ptr(),
            res.as_ptr(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert!(!c.is_null());
    let road = CString::new(road).unwrap();
    let vr_road = [index("road") as u32];
    let vr_in = [index("x") as u32, index("vx") as u32];
    let vr_ip = [index("in_plane") as u32];
    let vr_int = [index("integrator") as u32];
    let integrator = CString::new(if setup.implicit { "implicit" } else { "rk4" }).unwrap();
    let mut z0 = [0.0, 0.0];
    // SAFETY: c is live; the arrays hold one/two elements as passed.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(
            fmi2SetString(c, vr_road.as_ptr(), 1, [road.as_ptr()].as_ptr()),
            OK
        );
        assert_eq!(
            fmi2SetString(c, vr_int.as_ptr(), 1, [integrator.as_ptr()].as_ptr()),
            OK
        );
        let on = [i32::from(setup.in_plane)];
        assert_eq!(fmi2SetBoolean(c, vr_ip.as_ptr(), 1, on.as_ptr()), OK);
        assert_eq!(fmi2SetReal(c, vr_in.as_ptr(), 2, [x0, vx].as_ptr()), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        let vr = [index("z_static") as u32, index("omega_free") as u32];
        assert_eq!(fmi2GetReal(c, vr.as_ptr(), 2, z0.as_mut_ptr()), OK);
    }
    (c, z0[0], z0[1])
}

/// `steps` host steps of `h` from `x0` at `vx` (`vary`: 0.1 % slower
/// every other step), the rim at `omega`; returns seconds and the last fz.
#[allow(clippy::too_many_arguments)]
fn run(
    c: *mut c_void,
    z0: f64,
    omega: f64,
    x0: f64,
    vx: f64,
    h: f64,
    steps: usize,
    vary: bool,
) -> (f64, f64) {
    let vr_in = [
        index("x") as u32,
        index("vx") as u32,
        index("z") as u32,
        index("vz") as u32,
        index("omega") as u32,
    ];
    let vr_out = [index("fz") as u32];
    let mut fz = [0.0];
    let start = Instant::now();
    for i in 0..steps {
        let t = i as f64 * h;
        let v = if vary && i % 2 == 1 { 0.999 * vx } else { vx };
        let u = [x0 + vx * t, v, z0, 0.0, omega];
        // SAFETY: c is live; arrays of the lengths passed.
        unsafe {
            assert_eq!(fmi2SetReal(c, vr_in.as_ptr(), 5, u.as_ptr()), OK);
            assert_eq!(fmi2DoStep(c, t, h, 1), OK);
            assert_eq!(fmi2GetReal(c, vr_out.as_ptr(), 1, fz.as_mut_ptr()), OK);
        }
    }
    (start.elapsed().as_secs_f64(), fz[0])
}

/// Best time per step of 5 runs of 999 steps on road.csv at 20 m/s.
fn per_step(setup: Setup, vary: bool) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let (c, z0, omega) = instance(&data("road.csv"), 0.0, 20.0, setup);
        let (s, fz) = run(c, z0, omega, 0.0, 20.0, 1e-3, 999, vary);
        assert!(fz.is_finite());
        best = best.min(s / 999.0);
        // SAFETY: c is live and freed once.
        unsafe { fmi2FreeInstance(c) };
    }
    best
}

fn main() {
    let h = 1e-3;
    // road.csv: 20 m at 20 m/s, 1 ms steps (4 road samples per step).
    let rows = [
        ("vertical ring, rk4", VERTICAL, false),
        (
            "vertical ring, implicit",
            Setup {
                in_plane: false,
                implicit: true,
            },
            false,
        ),
        (
            "in-plane ring, rk4",
            Setup {
                in_plane: true,
                implicit: false,
            },
            false,
        ),
        (
            "in-plane ring, rk4, vx changing every step",
            Setup {
                in_plane: true,
                implicit: false,
            },
            true,
        ),
        (
            "in-plane ring, implicit",
            Setup {
                in_plane: true,
                implicit: true,
            },
            false,
        ),
    ];
    for (name, setup, vary) in rows {
        println!(
            "road.csv, V = 20 m/s, 1 ms communication steps, {name}: {:.3} us per step (best of 5 runs of 999 steps)",
            per_step(setup, vary) * 1e6
        );
    }

    // The Belgian block: 10 m (u = 730..740) at 1 m/s, 10 s of 1 ms steps.
    let (c, z0, _) = instance(&data("belgian_block.crg"), 730.0, 1.0, VERTICAL);
    let (s, fz) = run(c, z0, 0.0, 730.0, 1.0, h, 9999, false);
    assert!(fz.is_finite());
    println!(
        "belgian_block.crg, V = 1 m/s, 10 s in 1 ms steps: {:.4} s wall, {:.0}x faster than real time ({:.3} us per step)",
        s,
        10.0 / s,
        s / 9999.0 * 1e6
    );
    // SAFETY: c is live and freed once.
    unsafe { fmi2FreeInstance(c) };
}
