//! The fatigue section's table, figures and report paragraphs.

use std::fmt::Write as _;

use envsim_road::IsoClass;

use super::Error;
use super::engine::MODELS;
use super::fatigue::{FIGURE_SPEED, Fatigue, FatigueRun, N_REF, SLOPES, SPEEDS, spread};
use super::table::{Cell, Table, format_sig};
use crate::plots::chart::{DEC_COLOR, RWF_COLOR, SCP_COLOR};

/// The runs of one class at one speed, by model.
fn runs_of<'a>(f: &'a Fatigue, class: IsoClass, speed: f64, model: &str) -> Vec<&'a FatigueRun> {
    f.runs
        .iter()
        .filter(|r| r.class == class && r.speed == speed && r.model == model)
        .collect()
}

/// Per-seed ratios of `model`'s damage to DEC's (slope index `j`).
fn ratios(f: &Fatigue, class: IsoClass, speed: f64, model: &str, j: usize) -> Vec<f64> {
    let dec = runs_of(f, class, speed, "dec");
    runs_of(f, class, speed, model)
        .iter()
        .zip(&dec)
        .map(|(a, d)| a.damage[j] / d.damage[j])
        .collect()
}

fn classes(f: &Fatigue) -> Vec<IsoClass> {
    f.seeds.iter().map(|(c, _)| *c).collect()
}

/// `fatigue.csv`: class, speed, model, slope, the damage and DEL (median and
/// 5–95 % over the seeds), the damage ratio to DEC (the same), valid runs.
pub fn table(f: &Fatigue) -> Table {
    let mut t = Table::new(
        "fatigue",
        &[
            "class",
            "speed_m_s",
            "model",
            "k",
            "damage_median",
            "damage_p05",
            "damage_p95",
            "del_median_n",
            "del_p05_n",
            "del_p95_n",
            "ratio_to_dec_median",
            "ratio_to_dec_p05",
            "ratio_to_dec_p95",
            "valid_runs",
            "runs",
        ],
    );
    for class in classes(f) {
        for &speed in &SPEEDS {
            for model in MODELS {
                let rs = runs_of(f, class, speed, model);
                for (j, &k) in SLOPES.iter().enumerate() {
                    let d = spread(&rs.iter().map(|r| r.damage[j]).collect::<Vec<_>>());
                    let l = spread(&rs.iter().map(|r| r.del[j]).collect::<Vec<_>>());
                    let q = spread(&ratios(f, class, speed, model, j));
                    t.push(vec![
                        class.to_string().into(),
                        speed.into(),
                        model.into(),
                        k.into(),
                        d.0.into(),
                        d.1.into(),
                        d.2.into(),
                        l.0.into(),
                        l.1.into(),
                        l.2.into(),
                        q.0.into(),
                        q.1.into(),
                        q.2.into(),
                        Cell::Int(rs.iter().filter(|r| r.valid).count() as u64),
                        Cell::Int(rs.len() as u64),
                    ]);
                }
            }
        }
    }
    t
}

/// One load-spectrum figure per class: the three envelopes, first seed, at
/// [`FIGURE_SPEED`].
pub fn figures(f: &Fatigue) -> Result<Vec<(String, String)>, Error> {
    let mut out = Vec::new();
    for class in classes(f) {
        let colors = [SCP_COLOR, RWF_COLOR, DEC_COLOR];
        let curves: Vec<_> = MODELS
            .iter()
            .zip(colors)
            .filter_map(|(m, c)| {
                runs_of(f, class, FIGURE_SPEED, m)
                    .first()
                    .and_then(|r| r.spectrum.clone())
                    .map(|s| (m.to_uppercase(), c, s))
            })
            .collect();
        let what = format!("f_axle [N], ISO {class}, {FIGURE_SPEED} m/s");
        let svg = crate::plots::spectrum_figure(&curves, &what).map_err(Error::from)?;
        out.push((
            format!("fatigue_spectrum_{}", class.to_string().to_lowercase()),
            svg,
        ));
    }
    Ok(out)
}

fn interval(q: (f64, f64, f64)) -> String {
    format!(
        "{} [{}–{}]",
        format_sig(q.0, 3),
        format_sig(q.1, 3),
        format_sig(q.2, 3)
    )
}

/// The report's fatigue section.
pub fn markdown(f: &Fatigue) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "\n## Fatigue of the axle force\n");
    let _ = writeln!(
        md,
        "The question the seed paper's forces are for: what does the envelope do to the \
         fatigue damage of the axle? For every ISO road, {} each \
         ({} m analysed per run, seeds listed below), at {} m/s, the \
         axle force `f_axle` of each envelope is rainflow counted (four-point, residue as half \
         cycles) and its Palmgren–Miner damage summed on an elementary S–N curve of slope \
         k = 5 (welded steel) and k = 8 (forged parts): `D ∝ Σ n S_aᵏ`, so the ratio between \
         envelopes does not depend on the curve's knee. DEL: the range of `f_axle` that does \
         the same damage in {} cycles. Each cell: the median over the realisations and, in \
         brackets, the 5–95 % interval of the per-realisation ratio to DEC (the same road \
         under both envelopes). A difference **exceeds the spread** when that interval does \
         not contain 1.",
        crate::study::table::counted(f.realisations, "road realisation"),
        format_sig(f.length, 3),
        SPEEDS.map(|s| format_sig(s, 3)).join(", "),
        format_sig(N_REF, 3)
    );
    for (j, &k) in SLOPES.iter().enumerate() {
        let _ = writeln!(
            md,
            "\n| k = {k} | speed, m/s | SCP/DEC damage | RWF/DEC damage | DEL SCP / RWF / DEC, N | beyond the spread | valid runs |\n|---|---|---|---|---|---|---|"
        );
        for class in classes(f) {
            for &speed in &SPEEDS {
                let scp = spread(&ratios(f, class, speed, "scp", j));
                let rwf = spread(&ratios(f, class, speed, "rwf", j));
                let del: Vec<String> = MODELS
                    .iter()
                    .map(|m| {
                        let v: Vec<f64> = runs_of(f, class, speed, m)
                            .iter()
                            .map(|r| r.del[j])
                            .collect();
                        format_sig(spread(&v).0, 3)
                    })
                    .collect();
                let beyond: Vec<&str> = [("SCP", scp), ("RWF", rwf)]
                    .iter()
                    .filter(|(_, q)| q.1 > 1.0 || q.2 < 1.0)
                    .map(|(n, _)| *n)
                    .collect();
                let all: Vec<&FatigueRun> = f
                    .runs
                    .iter()
                    .filter(|r| r.class == class && r.speed == speed)
                    .collect();
                let valid = all.iter().filter(|r| r.valid).count();
                let _ = writeln!(
                    md,
                    "| ISO {class} | {} | {} | {} | {} | {} | {valid} of {}{} |",
                    format_sig(speed, 3),
                    interval(scp),
                    interval(rwf),
                    del.join(" / "),
                    if beyond.is_empty() {
                        "none".to_string()
                    } else {
                        beyond.join(", ")
                    },
                    all.len(),
                    if valid < all.len() {
                        " (outside the model's validity)"
                    } else {
                        ""
                    }
                );
            }
        }
    }
    let _ = writeln!(md, "\nSeeds of the realisations:");
    for (c, s) in &f.seeds {
        let _ = writeln!(
            md,
            "ISO {c}: {}.",
            s.iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let _ = writeln!(
        md,
        "\nValidity: a run is within the model's range when the tyre deflection stays below \
         the rim and the tyre is in the air at most 5 % of the time (the criteria of the \
         speed sweep); a row with invalid runs states a difference the model cannot vouch \
         for. The load spectra (cycles of at least each range, log axis) of the first \
         realisation at {} m/s:\n",
        format_sig(FIGURE_SPEED, 3)
    );
    for c in classes(f) {
        let name = c.to_string().to_lowercase();
        let _ = writeln!(
            md,
            "![load spectra of f_axle, ISO {c}](figures/fatigue_spectrum_{name}.svg)"
        );
    }
    md
}
