//! The vehicle's RK4 driven by an analytic two-track road, for the numpy
//! oracle (`tests/python/test_vehicle_numpy.py`, `benches/vehicle_numpy.py`
//! writes the same road) and the benchmarks (`benches/vehicle_scipy.py`).
//!
//! ```text
//! vehicle_run run    PARAMS LAYOUT DT T_END SPEED AMP BUMP EVERY [rk4|implicit]  # CSV of the state, stdout
//! vehicle_run linear PARAMS LAYOUT                                 # M, C, K as CSV, stdout
//! vehicle_run time   PARAMS STEPS DT SPEED                         # seconds for STEPS RK4 steps: full car, the quarter car, the full car with the in-plane ring
//! vehicle_run damped PARAMS LAYOUT                                 # damped modes (and the undamped ones) as CSV
//! vehicle_run stream PARAMS KM DT SPEED                            # full car over KM km of road made on the fly
//! ```
//!
//! `PARAMS` is a preset name (`sedan`, `suv`) or a vehicle TOML file,
//! `LAYOUT` `full` or `half`. The road (the same formula as
//! `benches/vehicle_numpy.py::road`): on each track, for `x ≥ 0.5 m` after
//! a smooth onset, `AMP·(sin(2πx/1.3) + 0.6 sin(2πx/0.37 + φ))` (`φ` 0 left,
//! 1 right) plus, on the left track only, a cosine bump of height `BUMP`
//! 0.5 m long at `x = 3 m`; its slope `dw/dx` is the sample's `beta`. Front
//! wheels at `x = V t`, rear wheels the wheelbase behind (flat road before
//! `x = 0`). `run` prints every `EVERY`-th row: `t`, each active coordinate
//! (`q_<name>`) and velocity (`u_<name>`), then `fz_<corner>`.
//!
//! `stream` uses the same formula on the first 10 m and a stationary
//! pseudo-random road after (a sum of 64 sines, ISO 8608 class-B-like
//! amplitudes), so nothing but the state is kept: the memory is flat in
//! the road's length (`/usr/bin/time -v` reports the peak).
use std::f64::consts::PI;
use std::io::Write;
use std::time::Instant;

use envsim_ringmodel::{InPlaneParams, Model, RoadSample, SimOptions, Simulator, TyreParams};
use envsim_vehicle::{Layout, Vehicle, VehicleParams, VehicleSim};

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// The road height and slope at `x` on track `side` (0 left, 1 right).
fn road(x: f64, side: usize, amp: f64, bump: f64) -> (f64, f64) {
    let (x0, ramp) = (0.5, 1.0);
    if x <= x0 {
        return (0.0, 0.0);
    }
    let (e, de) = if x < x0 + ramp {
        let a = PI * (x - x0) / ramp;
        (0.5 * (1.0 - a.cos()), 0.5 * PI / ramp * a.sin())
    } else {
        (1.0, 0.0)
    };
    let phi = side as f64;
    let (k1, k2) = (2.0 * PI / 1.3, 2.0 * PI / 0.37);
    let s = (k1 * x).sin() + 0.6 * (k2 * x + phi).sin();
    let ds = k1 * (k1 * x).cos() + 0.6 * k2 * (k2 * x + phi).cos();
    let mut w = amp * e * s;
    let mut dw = amp * (de * s + e * ds);
    let (xb, lb) = (3.0, 0.5);
    if side == 0 && x > xb && x < xb + lb {
        let a = 2.0 * PI * (x - xb) / lb;
        w += 0.5 * bump * (1.0 - a.cos());
        dw += 0.5 * bump * 2.0 * PI / lb * a.sin();
    }
    (w, dw)
}

fn params(arg: &str) -> Res<VehicleParams> {
    if arg.ends_with(".toml") {
        Ok(VehicleParams::from_toml_str(&std::fs::read_to_string(
            arg,
        )?)?)
    } else {
        Ok(VehicleParams::preset(arg)?)
    }
}

/// The vehicle of arguments 2 (PARAMS) and 3 (LAYOUT).
fn car(a: &[String]) -> Res<Vehicle> {
    let p = params(a.get(2).ok_or("missing PARAMS")?)?;
    Ok(Vehicle::new(
        &p,
        layout(a.get(3).ok_or("missing LAYOUT")?)?,
    )?)
}

fn layout(arg: &str) -> Res<Layout> {
    match arg {
        "full" => Ok(Layout::Full),
        "half" => Ok(Layout::Half),
        _ => Err(format!("layout {arg:?}: full or half").into()),
    }
}

/// The samples under each corner at time `t` (front at `V t`, rear `L`
/// behind; the half car on the left track).
fn samples(car: &Vehicle, t: f64, v: f64, amp: f64, bump: f64, out: &mut [RoadSample; 4]) {
    let l = car.params().body.a + car.params().body.b;
    for (i, c) in car.corners().iter().enumerate() {
        let x = v * t - if c.axle == 0 { 0.0 } else { l };
        let side = usize::from(c.y < 0.0);
        let (w, beta) = road(x, side, amp, bump);
        out[i] = RoadSample { w, beta };
    }
}

fn arg<T: std::str::FromStr>(a: &[String], i: usize, what: &str) -> Res<T>
where
    T::Err: std::fmt::Display,
{
    let s = a.get(i).ok_or_else(|| format!("missing {what}"))?;
    s.parse::<T>()
        .map_err(|e| format!("{what} {s:?}: {e}").into())
}

fn run(a: &[String]) -> Res<()> {
    let car = car(a)?;
    let (dt, t_end, v) = (
        arg::<f64>(a, 4, "DT")?,
        arg::<f64>(a, 5, "T_END")?,
        arg::<f64>(a, 6, "SPEED")?,
    );
    let (amp, bump, every) = (
        arg::<f64>(a, 7, "AMP")?,
        arg::<f64>(a, 8, "BUMP")?,
        arg::<usize>(a, 9, "EVERY")?,
    );
    let dofs = car.active_dofs();
    let names: Vec<String> = dofs.iter().map(|&d| car.dof_name(d)).collect();
    let nc = car.corners().len();
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let mut head = vec!["t".to_string()];
    head.extend(names.iter().map(|n| format!("q_{n}")));
    head.extend(names.iter().map(|n| format!("u_{n}")));
    head.extend(car.corners().iter().map(|c| format!("fz_{}", c.name)));
    writeln!(out, "{}", head.join(","))?;
    let steps = (t_end / dt).round() as usize;
    let mut sim = match a.get(10).map(String::as_str) {
        None | Some("rk4") => VehicleSim::new(car, dt)?,
        Some("implicit") => VehicleSim::implicit(car, dt)?,
        Some(other) => return Err(format!("integrator {other:?}: rk4 or implicit").into()),
    };
    let mut s = [RoadSample::default(); 4];
    for k in 0..=steps {
        samples(sim.vehicle(), k as f64 * dt, v, amp, bump, &mut s);
        let row = sim.push(&s[..nc])?;
        if k % every == 0 {
            let st = sim.state();
            let mut line = format!("{:?}", row.t);
            for &d in &dofs {
                line += &format!(",{:?}", st.q[d]);
            }
            for &d in &dofs {
                line += &format!(",{:?}", st.u[d]);
            }
            for f in &row.fz[..nc] {
                line += &format!(",{f:?}");
            }
            writeln!(out, "{line}")?;
        }
    }
    Ok(())
}

fn linear(a: &[String]) -> Res<()> {
    let car = car(a)?;
    let (m, c, k) = car.linear_system();
    let names: Vec<String> = car.active_dofs().iter().map(|&d| car.dof_name(d)).collect();
    println!("matrix,row,{}", names.join(","));
    for (tag, mat) in [("M", &m), ("C", &c), ("K", &k)] {
        for r in 0..mat.nrows() {
            let vals: Vec<String> = (0..mat.ncols())
                .map(|j| format!("{:?}", mat[(r, j)]))
                .collect();
            println!("{tag},{},{}", names[r], vals.join(","));
        }
    }
    Ok(())
}

fn damped(a: &[String]) -> Res<()> {
    let car = car(a)?;
    let undamped = car.modes()?;
    println!(
        "label,freq_hz,damped_freq_hz,damping_ratio,re,im,undamped_label,undamped_freq_hz,modal_damping_ratio"
    );
    for (d, u) in car.damped_modes()?.iter().zip(&undamped) {
        println!(
            "{},{:?},{:?},{:?},{:?},{:?},{},{:?},{:?}",
            d.label,
            d.freq_hz,
            d.damped_freq_hz,
            d.damping_ratio,
            d.re,
            d.im,
            u.label,
            u.freq_hz,
            u.damping_ratio
        );
    }
    Ok(())
}

fn time(a: &[String]) -> Res<()> {
    let car = Vehicle::full(&params(a.get(2).ok_or("missing PARAMS")?)?)?;
    let (steps, dt, v) = (
        arg::<usize>(a, 3, "STEPS")?,
        arg::<f64>(a, 4, "DT")?,
        arg::<f64>(a, 5, "SPEED")?,
    );
    // the road first (not timed), then the steps
    let mut road = Vec::with_capacity(steps);
    let mut s = [RoadSample::default(); 4];
    for k in 0..steps {
        samples(&car, k as f64 * dt, v, 0.003, 0.02, &mut s);
        road.push(s);
    }
    let mut sim = VehicleSim::new(car, dt)?;
    let t0 = Instant::now();
    let mut acc = 0.0;
    for s in &road {
        acc += sim.push(s)?.fz[0];
    }
    let secs = t0.elapsed().as_secs_f64();
    println!(
        "steps={steps} seconds={secs:?} ns_per_step={:?} checksum={acc:?}",
        secs / steps as f64 * 1e9
    );
    // the quarter car of envsim-ringmodel on the front-left samples, side by side
    let quarter = Model::new(&TyreParams::quarter_car())?;
    let mut qs = Simulator::new(quarter, &SimOptions::new(v * dt, v))?;
    let t0 = Instant::now();
    let mut acc = 0.0;
    for s in &road {
        acc += qs.push(s[0])?.fz;
    }
    let qsecs = t0.elapsed().as_secs_f64();
    println!(
        "quarter_car seconds={qsecs:?} ns_per_step={:?} checksum={acc:?} full/quarter={:?}",
        qsecs / steps as f64 * 1e9,
        secs / qsecs
    );
    // the same car with the in-plane ring on every wheel, side by side
    let ring = Vehicle::full(&params(a.get(2).ok_or("missing PARAMS")?)?)?
        .with_in_plane(&InPlaneParams::tno_205_60_r15(), v)?;
    let mut rs = VehicleSim::new(ring, dt)?;
    let t0 = Instant::now();
    let mut acc = 0.0;
    for s in &road {
        acc += rs.push(s)?.fx[0];
    }
    let rsecs = t0.elapsed().as_secs_f64();
    println!(
        "in_plane seconds={rsecs:?} ns_per_step={:?} checksum={acc:?} in_plane/vertical={:?}",
        rsecs / steps as f64 * 1e9,
        rsecs / secs
    );
    Ok(())
}

/// A stationary random-looking road: 64 sines, wavelengths 0.3–60 m,
/// amplitudes of a PSD falling as `n⁻²` (ISO 8608's slope), fixed phases.
struct Sines {
    k: [f64; 64],
    amp: [f64; 64],
    phase: [[f64; 64]; 2],
}

impl Sines {
    fn new() -> Self {
        let mut s = Sines {
            k: [0.0; 64],
            amp: [0.0; 64],
            phase: [[0.0; 64]; 2],
        };
        let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (n_lo, n_hi) = (1.0f64 / 60.0, 1.0 / 0.3);
        for i in 0..64 {
            let n = n_lo * (n_hi / n_lo).powf(i as f64 / 63.0);
            let dn = n * (n_hi / n_lo).ln() / 63.0;
            // class B: Gd(n0) = 4e-6 m³ at n0 = 0.1 cycles/m, slope −2
            let gd = 4e-6 * (n / 0.1).powi(-2);
            s.k[i] = 2.0 * PI * n;
            s.amp[i] = (2.0 * gd * dn).sqrt();
            s.phase[0][i] = 2.0 * PI * rnd();
            s.phase[1][i] = 2.0 * PI * rnd();
        }
        s
    }

    fn at(&self, x: f64, side: usize) -> (f64, f64) {
        let (mut w, mut dw) = (0.0, 0.0);
        for i in 0..64 {
            let a = self.k[i] * x + self.phase[side][i];
            w += self.amp[i] * a.sin();
            dw += self.amp[i] * self.k[i] * a.cos();
        }
        (w, dw)
    }
}

fn stream(a: &[String]) -> Res<()> {
    let car = Vehicle::full(&params(a.get(2).ok_or("missing PARAMS")?)?)?;
    let (km, dt, v) = (
        arg::<f64>(a, 3, "KM")?,
        arg::<f64>(a, 4, "DT")?,
        arg::<f64>(a, 5, "SPEED")?,
    );
    let l = car.params().body.a + car.params().body.b;
    let axles: Vec<(usize, usize)> = car
        .corners()
        .iter()
        .map(|c| (c.axle, usize::from(c.y < 0.0)))
        .collect();
    let sines = Sines::new();
    let mut sim = VehicleSim::new(car, dt)?;
    let steps = (km * 1000.0 / (v * dt)).round() as u64;
    let (mut peak, mut sum2) = ([0.0f64; 4], 0.0);
    let mut s = [RoadSample::default(); 4];
    let t0 = Instant::now();
    for k in 0..steps {
        let t = k as f64 * dt;
        for (i, &(axle, side)) in axles.iter().enumerate() {
            let x = v * t - if axle == 0 { 0.0 } else { l };
            let (w, beta) = if x < 10.0 {
                road(x, side, 0.003, 0.0)
            } else {
                let (w, dw) = sines.at(x, side);
                // fade the random road in over 10..20 m
                let e = ((x - 10.0) / 10.0).min(1.0);
                (e * w, e * dw)
            };
            s[i] = RoadSample { w, beta };
        }
        let row = sim.push(&s)?;
        for (p, f) in peak.iter_mut().zip(row.fz) {
            *p = p.max(f);
        }
        sum2 += row.a_body * row.a_body;
    }
    println!(
        "km={km} steps={steps} seconds={:?} peak_fz={peak:?} rms_a_body={:?}",
        t0.elapsed().as_secs_f64(),
        (sum2 / steps as f64).sqrt()
    );
    Ok(())
}

fn main() -> Res<()> {
    let a: Vec<String> = std::env::args().collect();
    match a.get(1).map(String::as_str) {
        Some("run") => run(&a),
        Some("linear") => linear(&a),
        Some("time") => time(&a),
        Some("damped") => damped(&a),
        Some("stream") => stream(&a),
        _ => Err("usage: vehicle_run run|linear|time|stream ... (see the file's header)".into()),
    }
}
