//! The fatigue section on the study's two deterministic roads: the measured
//! Belgian block ([`super::belgian`]: the axle force `f_axle` of each
//! envelope) and the cleat test ([`super::cleat`]: the contact forces `fz`
//! and `fx` of the in-plane ring). The forces are those the two sections
//! already computed (nothing is run twice); they are counted as the ISO rows
//! are ([`super::fatigue`]: four-point, no gate, no classes, residue as half
//! cycles, the unit elementary S–N curves of slope [`SLOPES`]).
//!
//! Neither has a run-to-run spread: the Belgian block is one measured
//! realisation (one centre line of one road), the cleat is deterministic.

use std::fmt::Write as _;

use envsim_fatigue::{DelSum, Options, signal_damage};

use super::Error;
use super::belgian::{self, Belgian};
use super::cleat::Cleat;
use super::fatigue::{N_REF, SLOPES, unit_curves};
use super::physics::MAX_AIRBORNE;
use super::table::{Table, format_sig};

/// One force of one envelope on one road at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredRun {
    /// `belgian_block`, or `cleat_<h>x<l>mm`.
    pub road: String,
    /// Speed, m/s.
    pub speed: f64,
    /// The envelope (`dec3d`: DEC over the tyre's width, Belgian block only).
    pub model: &'static str,
    /// `f_axle` (Belgian block), `fz` or `fx` (cleat).
    pub signal: &'static str,
    /// Damage `Σ n S_aᵏ` on the unit curve, for each of [`SLOPES`].
    pub damage: [f64; 2],
    /// Damage-equivalent load (a range of the force, N) for `m = k` and [`N_REF`].
    pub del: [f64; 2],
    /// Fraction of the samples with the tyre in the air (`fz ≤ 0`).
    pub airborne: f64,
    /// Samples counted.
    pub samples: usize,
}

impl MeasuredRun {
    /// Whether the run is in the model's range by the study's rule on the
    /// time in the air ([`MAX_AIRBORNE`]); the deflection is not kept by the
    /// two sections, so only that half of the rule is applied.
    pub fn valid(&self) -> bool {
        self.airborne <= MAX_AIRBORNE
    }
}

/// The damage and DEL of `x` for each of [`SLOPES`].
fn count(x: &[f64]) -> Result<([f64; 2], [f64; 2]), Error> {
    let curves = unit_curves();
    let opts = Options::default();
    let (mut damage, mut del) = ([0.0; 2], [0.0; 2]);
    for (j, &k) in SLOPES.iter().enumerate() {
        let s = signal_damage(x, &opts, Some(&curves[j]), Some(DelSum::new(k, N_REF)?))?;
        damage[j] = s.damage;
        del[j] = s.del.unwrap_or(0.0);
    }
    Ok((damage, del))
}

/// The name of a cleat road.
fn cleat_name(height: f64, length: f64) -> String {
    format!("cleat_{:.0}x{:.0}mm", 1e3 * height, 1e3 * length)
}

/// Counts the Belgian block's and the cleats' forces.
pub fn compute(b: &Belgian, c: &Cleat) -> Result<Vec<MeasuredRun>, Error> {
    let mut out = Vec::new();
    for r in &b.runs {
        let (damage, del) = count(&r.f_axle)?;
        out.push(MeasuredRun {
            road: "belgian_block".into(),
            speed: r.speed,
            model: r.model,
            signal: "f_axle",
            damage,
            del,
            airborne: r.metrics.liftoff_fraction,
            samples: r.f_axle.len(),
        });
    }
    for r in &c.runs {
        let airborne = r.fz.iter().filter(|&&f| f <= 0.0).count() as f64 / r.fz.len().max(1) as f64;
        for (signal, x) in [("fz", &r.fz), ("fx", &r.fx)] {
            let (damage, del) = count(x)?;
            out.push(MeasuredRun {
                road: cleat_name(r.height, r.length),
                speed: r.speed,
                model: r.model,
                signal,
                damage,
                del,
                airborne,
                samples: x.len(),
            });
        }
    }
    Ok(out)
}

/// The same road, speed and force under DEC (centre line).
fn dec_of<'a>(runs: &'a [MeasuredRun], r: &MeasuredRun) -> Option<&'a MeasuredRun> {
    runs.iter().find(|d| {
        d.road == r.road && d.speed == r.speed && d.signal == r.signal && d.model == "dec"
    })
}

/// `fatigue_measured.csv`: road, speed, model, force, slope, damage, DEL,
/// the damage ratio to DEC, the time in the air, validity.
pub fn table(runs: &[MeasuredRun]) -> Table {
    let mut t = Table::new(
        "fatigue_measured",
        &[
            "road",
            "speed_m_s",
            "model",
            "signal",
            "k",
            "damage",
            "del_n",
            "ratio_to_dec",
            "airborne_fraction",
            "valid",
            "samples",
        ],
    );
    for r in runs {
        let dec = dec_of(runs, r);
        for (j, &k) in SLOPES.iter().enumerate() {
            t.push(vec![
                r.road.as_str().into(),
                r.speed.into(),
                r.model.into(),
                r.signal.into(),
                k.into(),
                r.damage[j].into(),
                r.del[j].into(),
                dec.map_or(f64::NAN, |d| r.damage[j] / d.damage[j]).into(),
                r.airborne.into(),
                if r.valid() { "yes" } else { "no" }.into(),
                super::table::Cell::Int(r.samples as u64),
            ]);
        }
    }
    t
}

/// The ratio of `model`'s damage to DEC's on the same road, speed and force.
fn ratio(runs: &[MeasuredRun], road: &str, speed: f64, signal: &str, model: &str, j: usize) -> f64 {
    let find = |m: &str| {
        runs.iter()
            .find(|r| r.road == road && r.speed == speed && r.signal == signal && r.model == m)
    };
    match (find(model), find("dec")) {
        (Some(a), Some(d)) => a.damage[j] / d.damage[j],
        _ => f64::NAN,
    }
}

/// The report's paragraphs on the Belgian block and the cleats, inside the
/// fatigue section.
pub fn markdown(runs: &[MeasuredRun]) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "\n### The Belgian block and the cleats\n\n\
         `fatigue_measured.csv`: the same counting and curves on the study's two deterministic roads, \
         from the forces their own sections computed. The Belgian block: `f_axle` of SCP, RWF and DEC on \
         the centre line and of DEC over the width (dec3d), after the first {} m. It is **one \
         realisation** (one measured road, one line across it), so there is no spread to set a \
         difference against: a ratio here is one draw. The cleats: `fz` and `fx` of the in-plane ring \
         over the whole run; the cleat test is **deterministic** (one road, no seed), so its ratios are \
         exact for this tyre and road but say nothing about a population of obstacles. Each cell: the \
         damage ratio to DEC (the same road, speed and force) and the DEL, N.\n",
        format_sig(belgian::LEAD_IN, 3)
    );
    let mut roads: Vec<(&str, f64, &str)> = Vec::new();
    for r in runs {
        if !roads.contains(&(r.road.as_str(), r.speed, r.signal)) {
            roads.push((r.road.as_str(), r.speed, r.signal));
        }
    }
    let _ = writeln!(
        md,
        "| road | speed, m/s | force | k | SCP/DEC | RWF/DEC | dec3d/DEC | DEL SCP / RWF / DEC, N | in the air | valid |\n|---|---|---|---|---|---|---|---|---|---|"
    );
    for &(road, speed, signal) in &roads {
        let these: Vec<&MeasuredRun> = runs
            .iter()
            .filter(|r| r.road == road && r.speed == speed && r.signal == signal)
            .collect();
        let air_max = these.iter().fold(0.0f64, |m, r| m.max(r.airborne));
        let valid = these.iter().filter(|r| r.valid()).count();
        for (j, &k) in SLOPES.iter().enumerate() {
            let q = |m: &str| {
                let v = ratio(runs, road, speed, signal, m, j);
                if v.is_nan() {
                    "–".to_string()
                } else {
                    format_sig(v, 3)
                }
            };
            let del: Vec<String> = ["scp", "rwf", "dec"]
                .iter()
                .map(|m| {
                    these
                        .iter()
                        .find(|r| r.model == *m)
                        .map_or("–".into(), |r| format_sig(r.del[j], 3))
                })
                .collect();
            let _ = writeln!(
                md,
                "| {road} | {} | {signal} | {k} | {} | {} | {} | {} | up to {:.0} % | {valid} of {} |",
                format_sig(speed, 3),
                q("scp"),
                q("rwf"),
                q("dec3d"),
                del.join(" / "),
                100.0 * air_max,
                these.len()
            );
        }
    }
    let _ = writeln!(md, "\n{}", findings(runs, &roads));
    md
}

/// The smallest and largest finite value of `v`.
fn span(v: &[f64]) -> (f64, f64) {
    v.iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        })
}

/// `a–b` of a span, three significant digits.
fn show(s: (f64, f64)) -> String {
    format!("{}–{}", format_sig(s.0, 3), format_sig(s.1, 3))
}

/// What the envelope does to the damage on these roads, read off the runs.
fn findings(runs: &[MeasuredRun], roads: &[(&str, f64, &str)]) -> String {
    let ratios = |cleat: bool, model: &str, j: usize| -> Vec<f64> {
        roads
            .iter()
            .filter(|(r, _, _)| (*r != "belgian_block") == cleat)
            .map(|&(road, speed, signal)| ratio(runs, road, speed, signal, model, j))
            .collect()
    };
    let both = |cleat: bool, model: &str| -> Vec<f64> {
        (0..SLOPES.len())
            .flat_map(|j| ratios(cleat, model, j))
            .collect()
    };
    // rows (cleat, model, road/speed/force) where k = 8 moves the ratio further from 1 than k = 5
    let (mut steeper, mut pairs) = (0, 0);
    for m in ["scp", "rwf"] {
        for (a, b) in ratios(true, m, 0).iter().zip(ratios(true, m, 1)) {
            if a.is_finite() && b.is_finite() {
                pairs += 1;
                steeper += usize::from(b.ln().abs() > a.ln().abs());
            }
        }
    }
    let mut s = String::new();
    let _ = write!(
        s,
        "What the envelope does to the damage there. On the cleats (deterministic; both cleats, both \
         speeds, `fz` and `fx`, k = 5 and 8) RWF/DEC spans {} and SCP/DEC {}; the ratio is further from 1 \
         at k = 8 than at k = 5 in {steeper} of {pairs} rows (the steeper curve weights the largest cycles, \
         the hits at the cleat's edges, which is where the envelopes differ). SCP's numbers rest on its \
         slope at the cleat's edges, the central difference of the raw road, which grows without bound \
         as the grid is refined (the cleat section; {} mm here): they are a property of the grid as much \
         as of the envelope. ",
        show(span(&both(true, "rwf"))),
        show(span(&both(true, "scp"))),
        format_sig(1e3 * super::cleat::DX, 3)
    );
    let belgian: Vec<&MeasuredRun> = runs.iter().filter(|r| r.road == "belgian_block").collect();
    let invalid = belgian.iter().filter(|r| !r.valid()).count();
    let d3 = both(false, "dec3d");
    let _ = write!(
        s,
        "On the Belgian block (one realisation) the damage ratios to centre-line DEC are SCP {}, RWF {}, \
         dec3d {} (DEC over the width below centre-line DEC in {} of {} rows); but {invalid} of its {} runs \
         have the tyre in the air more than {:.0} % of the time: by the study's validity rule they are \
         outside the model's range and their damage is that of lift-off and landing, so these ratios are \
         no verdict on the envelopes, and being one draw they carry no spread.",
        show(span(&both(false, "scp"))),
        show(span(&both(false, "rwf"))),
        show(span(&d3)),
        d3.iter().filter(|&&v| v < 1.0).count(),
        d3.iter().filter(|v| v.is_finite()).count(),
        belgian.len(),
        100.0 * MAX_AIRBORNE
    );
    s
}
