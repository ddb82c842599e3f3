//! ISO F with the tyre of a `.tir` file and its bottoming: the vehicle is the
//! study's with the file's tyre, every run is the chain stepped directly on
//! the envelope's output, bottoming engages exactly past its onset and
//! lowers the deflection against the same file without it, the validity of
//! each run follows its definition, and the report judges every finding
//! over speed with these runs.

use std::path::PathBuf;
use std::sync::OnceLock;

use envsim::ringmodel::{
    BottomingForm, Integrator, RoadSample, SimOptions, Simulator, TyreParams, VerticalLaw,
};
use envsim::road::IsoClass;
use envsim::study::physics::{MAX_AIRBORNE, SWEEP_SPEEDS};
use envsim::study::tir_runs::{DEFAULT_TIR, TirRuns, with_tir_tyre};
use envsim::study::{StudyConfig, StudyResults, compute};

fn cfg() -> StudyConfig {
    StudyConfig {
        classes: vec![IsoClass::F],
        ..StudyConfig::reduced()
    }
}

fn results() -> &'static StudyResults {
    static R: OnceLock<StudyResults> = OnceLock::new();
    R.get_or_init(|| compute(&cfg(), &mut |_| {}).unwrap())
}

fn tir_runs(r: &StudyResults) -> &TirRuns {
    r.robustness
        .tir
        .as_ref()
        .expect("ISO F runs with the .tir tyre")
}

/// The bottoming file without its bottoming keys, in a private directory.
fn without_bottoming() -> PathBuf {
    let text = std::fs::read_to_string(DEFAULT_TIR).unwrap();
    let kept: String = text
        .lines()
        .filter(|l| !l.starts_with("BOTTOM_"))
        .map(|l| format!("{l}\n"))
        .collect();
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("envsim-study-tir-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("no_bottoming.tir");
    std::fs::write(&path, kept).unwrap();
    path
}

#[test]
fn the_vehicle_is_the_quarter_car_with_the_files_tyre() {
    let t = tir_runs(results());
    assert_eq!(t.file, "examples/data/tno_205_60r15_bottoming.tir");
    let mut want = TyreParams::quarter_car();
    want.vertical = Some(VerticalLaw {
        unloaded_radius: Some(0.3135),
        rim_radius: Some(0.1905),
        bottom_offst: 0.01,
        bottom_stiff: 2.0e6,
        longvl: 16.7,
        ..VerticalLaw::default()
    });
    want.name = t.vehicle.name.clone();
    assert_eq!(t.vehicle, want);
    assert_eq!(t.bottom_onset, Some(0.3135 - 0.1905 - 0.01));
    assert_eq!(t.available, 0.3135 - 0.1905);
    // the file without its bottoming keys maps to the quarter car as it is
    let tir = envsim::formats::read_tir(without_bottoming()).unwrap();
    let mut plain = with_tir_tyre(&TyreParams::quarter_car(), &tir).unwrap();
    assert!(plain.vertical.as_ref().is_none_or(|v| !v.bottoming()));
    plain.name = "quarter-car".into();
    plain.vertical = None;
    assert_eq!(plain, TyreParams::quarter_car());
}

#[test]
fn every_run_is_the_chain_stepped_on_the_envelope() {
    let r = results();
    let t = tir_runs(r);
    let road = &r.roads[0];
    let cfg = cfg();
    assert_eq!(t.rows.len(), SWEEP_SPEEDS.len() * 3);
    for row in &t.rows {
        let run = road.runs.iter().find(|m| m.model == row.model).unwrap();
        let opts = SimOptions::new(cfg.dx, row.speed).with_integrator(Integrator::Rk4);
        let mut sim =
            Simulator::new(envsim::ringmodel::Model::new(&t.vehicle).unwrap(), &opts).unwrap();
        let mut fz = Vec::new();
        // The samples in which the bottoming element adds force, by its
        // form's definition: mf62 makes the road force max(F_c, F_btm), so it
        // acts where F_btm is the road force; parallel wherever F_btm > 0.
        let form = t.vehicle.vertical.as_ref().unwrap().bottoming;
        let mut engaged = 0usize;
        let w0 = run.w[0];
        for (i, (&w, &beta)) in run.w.iter().zip(&run.beta).enumerate() {
            let out = sim.push(RoadSample { w, beta }).unwrap();
            fz.push(out.fz);
            let fb = sim.model().bottoming_force(&out.z, w - w0);
            let on = match form {
                BottomingForm::Parallel => fb > 0.0,
                _ => fb > 0.0 && (out.fz - fb).abs() <= 1e-9 * fb,
            };
            if on && i >= road.first {
                engaged += 1;
            }
        }
        let tail = &fz[road.first..];
        let max = tail.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let air = tail.iter().filter(|f| **f <= 0.0).count() as f64 / tail.len() as f64;
        assert_eq!(row.metrics.max, max, "{} {}", row.speed, row.model);
        assert_eq!(row.metrics.liftoff_fraction, air);
        // the definition of validity
        assert_eq!(
            row.valid,
            row.max_deflection < t.available && air <= MAX_AIRBORNE
        );
        // the bottomed fraction counts the samples in which the law acts,
        // which needs the deflection past the spring's onset
        assert_eq!(row.bottomed_fraction, engaged as f64 / tail.len() as f64);
        let onset = t.bottom_onset.unwrap();
        assert!(row.bottomed_fraction == 0.0 || row.max_deflection > onset);
    }
    // the rule is exercised: some run of the ISO F road bottoms
    assert!(t.rows.iter().any(|r| r.bottomed_fraction > 0.0));
}

#[test]
fn bottoming_lowers_the_deflection_where_it_engages() {
    let r = results();
    let on = tir_runs(r);
    let off_cfg = StudyConfig {
        tir: Some(without_bottoming()),
        ..cfg()
    };
    let off = envsim::study::tir_runs::compute(&off_cfg, &r.roads, r.static_load)
        .unwrap()
        .unwrap();
    assert_eq!(off.bottom_onset, None);
    assert!(off.rows.iter().all(|x| x.bottomed_fraction == 0.0));
    // the file's bottoming is MF 6.2's max(F_tyre, F_btm): it acts only
    // where the bottoming spring alone carries more than the tyre, from
    // about K ρ_btm / (K − Cz) on (0.126 m), not from the onset 0.113 m
    let onset = on.bottom_onset.unwrap();
    let acts_from = on.bottom_stiff * onset / (on.bottom_stiff - 209_651.5);
    let same = |x: f64, y: f64| (x - y).abs() <= 1e-9 * y.abs();
    let mut engaged = 0;
    for (a, b) in on.rows.iter().zip(&off.rows) {
        assert_eq!((a.speed, a.model), (b.speed, b.model));
        let untouched = same(a.metrics.max, b.metrics.max)
            && same(a.metrics.rms_dyn, b.metrics.rms_dyn)
            && same(a.max_deflection, b.max_deflection);
        if !untouched {
            engaged += 1;
            assert!(a.bottomed_fraction > 0.0, "{} {}", a.speed, a.model);
            assert!(
                a.max_deflection < b.max_deflection,
                "{} {}: {} vs {}",
                a.speed,
                a.model,
                a.max_deflection,
                b.max_deflection
            );
            assert!(a.metrics.max > b.metrics.max);
        } else {
            // the same run (to round-off: the linear spring and the law
            // with bottoming off are evaluated apart): never far enough
            // past the onset for the bottoming spring to carry more
            assert!(
                b.max_deflection < acts_from + 0.002,
                "{} {}: {} untouched",
                a.speed,
                a.model,
                b.max_deflection
            );
        }
    }
    assert!(engaged > 0, "bottoming never engaged on ISO F");
}

#[test]
fn the_report_judges_each_finding_over_speed_with_these_runs() {
    let r = results();
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("envsim-study-tir-out-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    envsim::study::write(r, &dir, &[]).unwrap();
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for n in 1..=6 {
        let head = format!("**Finding {n} over speed, realisations and validity.**");
        let at = md
            .find(&head)
            .unwrap_or_else(|| panic!("no paragraph for finding {n}"));
        let para = &md[at..];
        let end = para[head.len()..]
            .find("**")
            .map_or(para.len(), |e| e + head.len());
        let para = &para[..end];
        assert!(
            para.contains(
                "with the tyre of `examples/data/tno_205_60r15_bottoming.tir` (bottoming on): one realisation"
            ),
            "{para}"
        );
    }
    let csv = std::fs::read_to_string(dir.join("iso_f_tir.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + SWEEP_SPEEDS.len() * 3);
    let _ = std::fs::remove_dir_all(&dir);
}
