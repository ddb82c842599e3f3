//! `StudyConfig::realisations` (`envsim study --realisations N`) sets the
//! road realisations of the comfort, fatigue and car sections too, not only
//! of the main sections: with 2, each runs 2 roads per class and its report
//! says 2.

use std::collections::BTreeSet;

use envsim_road::IsoClass;

use super::StudyConfig;
use crate::study::{car, car_report, comfort, fatigue, fatigue_report};

/// A short study of one class with 2 roads per class.
fn two_roads_of(class: IsoClass) -> StudyConfig {
    let cfg = StudyConfig {
        classes: vec![class],
        length: 25.0,
        lead_in: 5.0,
        stretch_start: 10.0,
        realisations: 2,
        ..StudyConfig::reduced()
    };
    cfg.validate().unwrap();
    cfg
}

/// The distinct seeds of `runs` (`seed` of each), which must be one run
/// per seed, model and speed (3 models, `speeds` speeds) of 2 seeds.
fn seeds_of<R>(runs: &[R], seed: impl Fn(&R) -> u64, speeds: usize) -> BTreeSet<u64> {
    assert_eq!(runs.len(), 2 * 3 * speeds);
    runs.iter().map(seed).collect()
}

/// Asserts that the report `md` says `text`.
fn says(md: &str, text: &str) {
    assert!(md.contains(text), "{text:?} not in:\n{md}");
}

#[test]
fn the_comfort_fatigue_and_car_sections_run_the_configured_realisations() {
    // (the comfort and the car sections' ISO roads are B and D among the
    // study's classes)
    let (b, d) = (two_roads_of(IsoClass::B), two_roads_of(IsoClass::D));
    let rc = comfort::compute(&b, b.vehicle.static_load()).unwrap();
    let f = fatigue::compute(&d, d.vehicle.static_load()).unwrap();
    let s = car::compute(&b).unwrap();
    // the runs: 2 roads per class
    let seeds = seeds_of(&rc.runs, |r| r.seed, comfort::SPEEDS.len());
    assert_eq!(seeds, BTreeSet::from([1, 2]));
    let indices = seeds_of(&f.runs, |r| r.seed_index, fatigue::SPEEDS.len());
    assert_eq!(indices, BTreeSet::from([0, 1]));
    let iso: BTreeSet<u64> = s.runs.iter().filter_map(|r| r.seed).collect();
    assert_eq!(iso.len(), 2);
    assert_eq!(iso, s.seeds[0].1.iter().copied().collect());
    // the reports say 2
    let md = comfort::markdown(&rc);
    says(&md, ", 2 road seeds per class.");
    let rows: Vec<&str> = md.lines().filter(|l| l.starts_with("| B |")).collect();
    assert_eq!(rows.len(), 3 * comfort::SPEEDS.len(), "{md}");
    for row in rows {
        // the valid runs out of the 2 seeds
        assert!(row.split(" | ").nth(3).unwrap().ends_with("/2"), "{row}");
    }
    let fatigue_md = fatigue_report::markdown(&f);
    says(&fatigue_md, "For every ISO road, 2 road realisations each");
    let car_md = car_report::markdown(&s);
    says(&car_md, " 2 realisations per class, seeds below");
    // and list their class's 2 seeds
    for (md, seeds) in [(&fatigue_md, &f.seeds), (&car_md, &s.seeds)] {
        assert_eq!(seeds.len(), 1);
        let (class, v) = &seeds[0];
        assert_eq!(v.len(), 2);
        says(md, &format!("ISO {class}: {}, {}.", v[0], v[1]));
    }
}
