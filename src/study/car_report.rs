//! The car section's tables (`car.csv`, `car_findings.csv`), figures and
//! report paragraphs.

use std::fmt::Write as _;

use super::Error;
use super::belgian::color;
use super::car::{
    CRG_MODELS, CarRoad, CarRun, CarStudy, Comparison, FZ, Metric, PRESET, SPEEDS, compare, mean_sd,
};
use super::engine::MODELS;
use super::fatigue::{N_REF, SLOPES};
use super::physics::{AVAILABLE_DEFLECTION, MAX_AIRBORNE};
use super::plot::{LinePlot, Series};
use super::table::{Cell, Table, format_sig};
use super::verdicts::{AGREEMENT, MIN_VALID, Verdict};

/// The section's roads, in table order.
fn roads(s: &CarStudy) -> Vec<CarRoad> {
    let mut r = vec![CarRoad::Belgian];
    r.extend(s.seeds.iter().map(|(c, _)| CarRoad::Iso(*c)));
    r
}

fn models(road: CarRoad) -> &'static [&'static str] {
    match road {
        CarRoad::Belgian => &CRG_MODELS,
        CarRoad::Iso(_) => &MODELS,
    }
}

/// The envelopes set against DEC on `road`.
fn against(road: CarRoad) -> Vec<&'static str> {
    models(road)
        .iter()
        .copied()
        .filter(|m| *m != "dec")
        .collect()
}

fn runs_of<'a>(s: &'a CarStudy, road: CarRoad, speed: f64, model: &str) -> Vec<&'a CarRun> {
    s.runs
        .iter()
        .filter(|r| r.road == road && r.speed == speed && r.model == model)
        .collect()
}

/// The per-run values of `car.csv`, by column stem.
fn values(r: &CarRun) -> Vec<f64> {
    let m = &r.metrics;
    let mut v: Vec<f64> = m.peak.to_vec();
    v.extend(m.rms_dyn);
    v.extend(m.damage);
    v.extend(m.del);
    v.push(m.a_w);
    v
}

fn stems() -> Vec<String> {
    let mut s: Vec<String> = FZ.iter().map(|f| format!("peak_{f}_n")).collect();
    s.extend(FZ.iter().map(|f| format!("rms_dyn_{f}_n")));
    s.extend(SLOPES.iter().map(|k| format!("damage_fl_k{k}")));
    s.extend(SLOPES.iter().map(|k| format!("del_fl_k{k}_n")));
    s.push("a_w_seat_m_s2".into());
    s
}

/// `car.csv` (per road, speed, model: the mean and sample standard
/// deviation over the valid realisations; `n/a` where there are too few),
/// `car_runs.csv` (every run, valid or not) and `car_findings.csv` (every
/// [`Comparison`]).
pub fn tables(s: &CarStudy) -> Vec<Table> {
    let stems = stems();
    let mut header: Vec<String> = ["road", "speed_m_s", "model", "runs", "valid_runs"]
        .map(String::from)
        .to_vec();
    for st in &stems {
        header.push(format!("{st}_mean"));
        header.push(format!("{st}_sd"));
    }
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut t = Table::new("car", &header);
    let num = |x: f64, ok: bool| if ok { Cell::Num(x) } else { Cell::from("n/a") };
    for road in roads(s) {
        for &speed in &SPEEDS {
            for &model in models(road) {
                let rs = runs_of(s, road, speed, model);
                let valid: Vec<Vec<f64>> = rs
                    .iter()
                    .filter(|r| r.metrics.valid())
                    .map(|r| values(r))
                    .collect();
                let mut row: Vec<Cell> = vec![
                    road.to_string().into(),
                    speed.into(),
                    model.into(),
                    Cell::Int(rs.len() as u64),
                    Cell::Int(valid.len() as u64),
                ];
                for j in 0..stems.len() {
                    let col: Vec<f64> = valid.iter().map(|v| v[j]).collect();
                    let (m, sd) = mean_sd(&col);
                    row.push(num(m, !col.is_empty()));
                    row.push(num(sd, col.len() > 1));
                }
                t.push(row);
            }
        }
    }
    let mut header: Vec<String> = ["road", "seed", "speed_m_s", "model"]
        .map(String::from)
        .to_vec();
    header.extend(stems.iter().cloned());
    header.extend(["max_deflection_m", "airborne_fraction", "valid"].map(String::from));
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut each = Table::new("car_runs", &header);
    for r in &s.runs {
        let mut row: Vec<Cell> = vec![
            r.road.to_string().into(),
            r.seed.map_or(Cell::from("measured"), Cell::Int),
            r.speed.into(),
            r.model.into(),
        ];
        row.extend(values(r).into_iter().map(Cell::Num));
        row.push(r.metrics.max_deflection.into());
        row.push(r.metrics.airborne.into());
        row.push(if r.metrics.valid() { "yes" } else { "no" }.into());
        each.push(row);
    }
    let mut f = Table::new(
        "car_findings",
        &[
            "road",
            "speed_m_s",
            "metric",
            "model",
            "realisations",
            "valid_realisations",
            "ratio_to_dec_mean",
            "ratio_to_dec_hw90",
            "dec_seed_cv",
            "margin_mean",
            "margin_hw90",
            "verdict",
        ],
    );
    for c in comparisons(s) {
        let ok = !c.ratios.is_empty();
        let more = c.ratios.len() > 1;
        f.push(vec![
            c.road.to_string().into(),
            c.speed.into(),
            c.metric.name().into(),
            c.model.into(),
            Cell::Int(c.n as u64),
            Cell::Int(c.ratios.len() as u64),
            num(c.ratio.0, ok),
            num(c.ratio.1, more),
            num(c.seed_cv, more),
            num(c.margin.0, ok),
            num(c.margin.1, more),
            word(c.verdict).into(),
        ]);
    }
    vec![t, each, f]
}

/// Every comparison: road, speed, metric, envelope.
pub fn comparisons(s: &CarStudy) -> Vec<Comparison> {
    let mut out = Vec::new();
    for road in roads(s) {
        for &speed in &SPEEDS {
            for metric in Metric::ALL {
                for m in against(road) {
                    out.push(compare(s, road, speed, metric, m));
                }
            }
        }
    }
    out
}

/// The verdict in the section's words.
pub fn word(v: Verdict) -> &'static str {
    match v {
        Verdict::Holds => "same",
        Verdict::Fails => "changes",
        Verdict::Unresolved => "not resolved",
        Verdict::NoVerdict => "no verdict",
    }
}

/// The figures: name, y label, log y, metric.
const FIGURES: [(&str, &str, bool, Metric); 2] = [
    ("car_seat_aw", "seat a_w [m/s²]", false, Metric::SeatAw),
    (
        "car_damage_fl",
        "FL knuckle damage, k = 5 (unit curve)",
        true,
        Metric::DamageK5,
    ),
];

/// One panel per road with a valid run: per envelope the mean of `metric`
/// over the valid realisations against speed.
fn panels(s: &CarStudy, what: &str, log: bool, metric: Metric) -> Vec<LinePlot> {
    let mut panels = Vec::new();
    for road in roads(s) {
        let mut p = LinePlot::new(
            &format!("{PRESET}, {road}: {}", metric.name()),
            "speed [m/s]",
            what,
        );
        p.y_log = log;
        for &model in models(road) {
            let points: Vec<(f64, f64)> = SPEEDS
                .iter()
                .filter_map(|&v| {
                    let xs: Vec<f64> = runs_of(s, road, v, model)
                        .iter()
                        .filter(|r| r.metrics.valid())
                        .map(|r| metric.of(&r.metrics))
                        .collect();
                    (!xs.is_empty()).then(|| (v, mean_sd(&xs).0))
                })
                .collect();
            if !points.is_empty() {
                p.series.push(Series {
                    name: model.to_uppercase(),
                    points,
                    color: color(model),
                    width: 2,
                    dashed: model == "dec3d",
                });
            }
        }
        if !p.series.is_empty() {
            panels.push(p);
        }
    }
    panels
}

/// `car_seat_aw` and `car_damage_fl` (where any run is valid).
pub fn figures(s: &CarStudy) -> Result<Vec<(String, String)>, Error> {
    let mut out = Vec::new();
    for (name, what, log, metric) in FIGURES {
        let p = panels(s, what, log, metric);
        if !p.is_empty() {
            let h = 300 * p.len() as u32;
            out.push((
                name.to_string(),
                crate::plots::chart::stack_svg(&p, 800, h)?,
            ));
        }
    }
    Ok(out)
}

fn cell(c: &Comparison) -> String {
    if c.ratios.is_empty() {
        return "no valid realisation".into();
    }
    if c.ratios.len() == 1 {
        return format_sig(c.ratio.0, 3);
    }
    format!(
        "{} ± {} ({})",
        format_sig(c.ratio.0, 3),
        format_sig(c.ratio.1, 2),
        word(c.verdict)
    )
}

/// The report section.
pub fn markdown(s: &CarStudy) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "\n## The car on the road\n");
    let _ = writeln!(
        md,
        "The `{PRESET}` preset with the default driver's seat (`envsim vehicle simulate --preset {PRESET} --seat`), \
         its four wheels each on the vertical rigid ring behind one envelope, on the measured Belgian block \
         (examples/data/belgian_block.crg, the wheel paths at ±T/2 of the centre line, {} m analysed after a 1 m \
         lead-in; `dec3d` across each tyre's width) and on ISO B and D two-track roads (`envsim road iso8608 \
         --tracks 2 --track-width` the car's front track, dx = {} m, {} m analysed after the lead-in, {} \
         per class, seeds below), at {} m/s. Per run: the peak and the r.m.s. of `fz − F_static` of \
         each wheel, the front-left knuckle damage from `fz_fl` (the fatigue section's counting, unit elementary \
         curve, k = {} and {}; DEL at {} cycles), the seat's Wk-weighted `a_w`. A run is **valid** when the \
         largest tyre deflection of the four wheels stays below {} m and no wheel is in the air more than \
         {:.0} % of the time (the speed sweep's criteria); tables and findings use valid runs only. Mean and \
         sample standard deviation (sd) over the valid realisations: `car.csv`. The Belgian block is one \
         realisation: its numbers have no spread, and no verdict.\n",
        format_sig(s.belgian_length, 3),
        format_sig(s.dx, 3),
        format_sig(s.iso_length, 3),
        crate::study::table::counted(s.realisations, "realisation"),
        SPEEDS.map(|v| format_sig(v, 3)).join(", "),
        SLOPES[0],
        SLOPES[1],
        format_sig(N_REF, 3),
        format_sig(AVAILABLE_DEFLECTION, 4),
        100.0 * MAX_AIRBORNE,
    );
    let _ = writeln!(
        md,
        "| road | speed, m/s | model | valid | peak fz_fl, N | rms dyn fz_fl, N | FL damage k=5 | DEL k=5, N | seat a_w, m/s² |\n|---|---|---|---|---|---|---|---|---|"
    );
    for road in roads(s) {
        for &speed in &SPEEDS {
            for &model in models(road) {
                let rs = runs_of(s, road, speed, model);
                let valid: Vec<&&CarRun> = rs.iter().filter(|r| r.metrics.valid()).collect();
                let stat = |f: &dyn Fn(&CarRun) -> f64| {
                    let v: Vec<f64> = valid.iter().map(|r| f(r)).collect();
                    match v.len() {
                        // One run outside the model: shown, marked, not used.
                        0 if rs.len() == 1 => format!("({})", format_sig(f(rs[0]), 3)),
                        0 => "n/a".to_string(),
                        1 => format_sig(v[0], 3),
                        _ => {
                            let (m, sd) = mean_sd(&v);
                            format!("{} ± {}", format_sig(m, 3), format_sig(sd, 2))
                        }
                    }
                };
                let _ = writeln!(
                    md,
                    "| {road} | {} | {} | {} of {} | {} | {} | {} | {} | {} |",
                    format_sig(speed, 3),
                    model.to_uppercase(),
                    valid.len(),
                    rs.len(),
                    stat(&|r| r.metrics.peak[0]),
                    stat(&|r| r.metrics.rms_dyn[0]),
                    stat(&|r| r.metrics.damage[0]),
                    stat(&|r| r.metrics.del[0]),
                    stat(&|r| r.metrics.a_w),
                );
            }
        }
    }
    let out: Vec<&CarRun> = s.runs.iter().filter(|r| !r.metrics.valid()).collect();
    if !out.is_empty() {
        let air: Vec<f64> = out.iter().map(|r| r.metrics.airborne).collect();
        let lo = air.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = air.iter().copied().fold(0.0, f64::max);
        let _ = writeln!(
            md,
            "\n{} of {} runs are outside the model (a wheel in the air {:.0}–{:.0} % of the time, or \
             deflected to the rim; every run in `car_runs.csv`); a value in brackets is such a run's, shown and \
             not used.",
            out.len(),
            s.runs.len(),
            100.0 * lo,
            100.0 * hi
        );
    }
    findings(s, &mut md);
    let _ = writeln!(md, "\nSeeds of the ISO realisations:");
    for (c, v) in &s.seeds {
        let list: Vec<String> = v.iter().map(|x| x.to_string()).collect();
        let _ = writeln!(md, "ISO {c}: {}.", list.join(", "));
    }
    for (name, what, log, metric) in FIGURES {
        if !panels(s, what, log, metric).is_empty() {
            let _ = writeln!(
                md,
                "\n![{} per envelope and speed, valid runs](figures/{name}.svg)",
                metric.name()
            );
        }
    }
    md
}

/// The finding: each envelope's ratio to DEC against the seed-to-seed spread.
fn findings(s: &CarStudy, md: &mut String) {
    let pct = format!("{:.0} %", 100.0 * AGREEMENT);
    let _ = writeln!(
        md,
        "\n**What changes between SCP, RWF and DEC.** Per realisation whose runs are all valid, the ratio \
         of an envelope's metric to DEC's on the same road; each cell the mean ratio ± the half-width of its \
         90 % interval over the realisations (Student's t), and in brackets the verdict of the study's rule \
         (src/study/verdicts.rs) on the margin `{pct} − |ratio − 1|`: **same** where the whole interval of \
         the mean margin is above 0 (within {pct} of DEC), **changes** where it is below (beyond {pct}), \
         **not resolved** where it contains 0, **no verdict** with fewer than {MIN_VALID} valid realisations. \
         The last column is the seed-to-seed spread of DEC's own metric (sd/mean over the same \
         realisations): the road-to-road variation the envelope's ratio is set against.\n"
    );
    let all = comparisons(s);
    let _ = writeln!(
        md,
        "| road | speed, m/s | metric | SCP/DEC | RWF/DEC | DEC seed sd/mean |\n|---|---|---|---|---|---|"
    );
    let mut none: Vec<String> = Vec::new();
    for c in all.iter().filter(|c| c.model == "scp") {
        let rwf = all.iter().find(|d| {
            d.model == "rwf" && d.road == c.road && d.speed == c.speed && d.metric == c.metric
        });
        if c.ratios.is_empty() && rwf.is_none_or(|d| d.ratios.is_empty()) {
            let at = format!("{} at {} m/s", c.road, format_sig(c.speed, 3));
            if !none.contains(&at) {
                none.push(at);
            }
            continue;
        }
        let cv = if c.ratios.len() > 1 {
            format!("{:.0} %", 100.0 * c.seed_cv)
        } else {
            "one realisation".into()
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {cv} |",
            c.road,
            format_sig(c.speed, 3),
            c.metric.name(),
            cell(c),
            rwf.map_or("n/a".into(), cell),
        );
    }
    let block: Vec<&Comparison> = all
        .iter()
        .filter(|c| c.road == CarRoad::Belgian && c.model == "dec3d" && !c.ratios.is_empty())
        .collect();
    if !block.is_empty() {
        let list: Vec<String> = block
            .iter()
            .map(|c| {
                format!(
                    "{} at {} m/s {}",
                    c.metric.name(),
                    format_sig(c.speed, 3),
                    format_sig(c.ratio.0, 3)
                )
            })
            .collect();
        let _ = writeln!(
            md,
            "\nOn the block, `dec3d` (DEC across the tyre's width) against DEC along the wheel path \
             (one realisation): {}.",
            list.join("; ")
        );
    }
    if !none.is_empty() {
        let _ = writeln!(
            md,
            "\nNo realisation with every run valid, so nothing stated: {}.",
            none.join("; ")
        );
    }
    let _ = writeln!(
        md,
        "\nIn short, on the ISO roads (valid realisations only):"
    );
    for metric in Metric::ALL {
        let mut parts = Vec::new();
        for v in [Verdict::Fails, Verdict::Holds, Verdict::Unresolved] {
            let mut at: Vec<String> = Vec::new();
            for c in all
                .iter()
                .filter(|c| c.metric == metric && c.road != CarRoad::Belgian && c.verdict == v)
            {
                let models: Vec<String> = all
                    .iter()
                    .filter(|d| {
                        d.metric == metric
                            && d.road == c.road
                            && d.speed == c.speed
                            && d.verdict == v
                    })
                    .map(|d| format!("{}/DEC", d.model.to_uppercase()))
                    .collect();
                let cell = format!(
                    "{} {} m/s ({})",
                    c.road,
                    format_sig(c.speed, 3),
                    models.join(", ")
                );
                if !at.contains(&cell) {
                    at.push(cell);
                }
            }
            if !at.is_empty() {
                parts.push(format!("**{}** on {}", word(v), at.join(", ")));
            }
        }
        if !parts.is_empty() {
            let _ = writeln!(md, "- {}: {}.", metric.name(), parts.join("; "));
        }
    }
}
