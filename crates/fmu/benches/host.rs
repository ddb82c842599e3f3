//! A native host loop through the FMU's C functions (`fmi2SetReal`,
//! `fmi2DoStep`, `fmi2GetReal` per communication step, as a multibody
//! tool calls them): the time per 1 ms step, and the real-time factor of a
//! 10 s run on the Belgian block (`.crg`, the long section at v = 0).
//!
//! ```text
//! cargo bench -p envsim-fmu --bench host
//! ```

use std::ffi::{CString, c_void};
use std::time::Instant;

use envsim_fmu::ffi::*;
use envsim_fmu::vars::{guid, index};

const OK: i32 = 0;

fn data(name: &str) -> String {
    format!("{}/../../examples/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// An initialised instance on `road` with the wheel centre at `x0`, speed `vx`.
fn instance(road: &str, x0: f64, vx: f64) -> (*mut c_void, f64) {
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
    let mut z0 = [0.0];
    // SAFETY: c is live; the arrays hold one/two elements as passed.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(
            fmi2SetString(c, vr_road.as_ptr(), 1, [road.as_ptr()].as_ptr()),
            OK
        );
        assert_eq!(fmi2SetReal(c, vr_in.as_ptr(), 2, [x0, vx].as_ptr()), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        let vr = [index("z_static") as u32];
        assert_eq!(fmi2GetReal(c, vr.as_ptr(), 1, z0.as_mut_ptr()), OK);
    }
    (c, z0[0])
}

/// `steps` host steps of `h` from `x0` at `vx`; returns seconds and the last fz.
fn run(c: *mut c_void, z0: f64, x0: f64, vx: f64, h: f64, steps: usize) -> (f64, f64) {
    let vr_in = [
        index("x") as u32,
        index("vx") as u32,
        index("z") as u32,
        index("vz") as u32,
    ];
    let vr_out = [index("fz") as u32];
    let mut fz = [0.0];
    let start = Instant::now();
    for i in 0..steps {
        let t = i as f64 * h;
        let u = [x0 + vx * t, vx, z0, 0.0];
        // SAFETY: c is live; arrays of the lengths passed.
        unsafe {
            assert_eq!(fmi2SetReal(c, vr_in.as_ptr(), 4, u.as_ptr()), OK);
            assert_eq!(fmi2DoStep(c, t, h, 1), OK);
            assert_eq!(fmi2GetReal(c, vr_out.as_ptr(), 1, fz.as_mut_ptr()), OK);
        }
    }
    (start.elapsed().as_secs_f64(), fz[0])
}

fn main() {
    let h = 1e-3;
    // road.csv: 20 m at 20 m/s, 1 ms steps (4 road samples per step).
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let (c, z0) = instance(&data("road.csv"), 0.0, 20.0);
        let (s, fz) = run(c, z0, 0.0, 20.0, h, 999);
        assert!(fz.is_finite());
        best = best.min(s / 999.0);
        // SAFETY: c is live and freed once.
        unsafe { fmi2FreeInstance(c) };
    }
    println!(
        "road.csv, V = 20 m/s, 1 ms communication steps: {:.3} us per step (best of 5 runs of 999 steps)",
        best * 1e6
    );

    // The Belgian block: 10 m (u = 730..740) at 1 m/s, 10 s of 1 ms steps.
    let (c, z0) = instance(&data("belgian_block.crg"), 730.0, 1.0);
    let (s, fz) = run(c, z0, 730.0, 1.0, h, 9999);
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
