//! `StudyConfig::realisations` (`envsim study --realisations N`) sets the
//! road realisations of the comfort, fatigue and car sections too, not only
//! of the main sections: with 2, each runs 2 roads per class and its report
//! says 2.

use std::collections::BTreeSet;

use envsim_road::IsoClass;

use super::StudyConfig;
use crate::study::{car, car_report, comfort, fatigue, fatigue_report};

/// A short study of one class with `realisations` roads per class.
fn config(class: IsoClass, realisations: usize) -> StudyConfig {
    let cfg = StudyConfig {
        classes: vec![class],
        length: 25.0,
        lead_in: 5.0,
        stretch_start: 10.0,
        realisations,
        ..StudyConfig::reduced()
    };
    cfg.validate().unwrap();
    cfg
}

#[test]
fn the_comfort_section_runs_the_configured_seeds() {
    let cfg = config(IsoClass::B, 2);
    let rc = comfort::compute(&cfg, cfg.vehicle.static_load()).unwrap();
    let seeds: BTreeSet<u64> = rc.runs.iter().map(|r| r.seed).collect();
    assert_eq!(seeds, BTreeSet::from([1, 2]));
    assert_eq!(rc.runs.len(), 2 * 3 * comfort::SPEEDS.len());
    let md = comfort::markdown(&rc);
    assert!(md.contains(", 2 road seeds per class."), "{md}");
    // the valid-run counts are out of the 2 seeds
    let rows: Vec<&str> = md.lines().filter(|l| l.starts_with("| B |")).collect();
    assert_eq!(rows.len(), 3 * comfort::SPEEDS.len(), "{md}");
    for row in rows {
        let valid = row.split(" | ").nth(3).unwrap();
        assert!(valid.ends_with("/2"), "{row}");
    }
}

#[test]
fn the_fatigue_section_runs_the_configured_realisations() {
    let cfg = config(IsoClass::D, 2);
    let f = fatigue::compute(&cfg, cfg.vehicle.static_load()).unwrap();
    let indices: BTreeSet<u64> = f.runs.iter().map(|r| r.seed_index).collect();
    assert_eq!(indices, BTreeSet::from([0, 1]));
    assert_eq!(f.runs.len(), 2 * 3 * fatigue::SPEEDS.len());
    assert_eq!(f.seeds.len(), 1);
    assert_eq!(f.seeds[0].1.len(), 2);
    let md = fatigue_report::markdown(&f);
    assert!(
        md.contains("For every ISO road, 2 road realisations each"),
        "{md}"
    );
    let listed = format!("ISO D: {}, {}.", f.seeds[0].1[0], f.seeds[0].1[1]);
    assert!(md.contains(&listed), "{md}");
}

#[test]
fn the_car_section_runs_the_configured_realisations() {
    let cfg = config(IsoClass::B, 2);
    let s = car::compute(&cfg).unwrap();
    assert_eq!(s.seeds.len(), 1);
    assert_eq!(s.seeds[0].1.len(), 2);
    let iso: BTreeSet<u64> = s.runs.iter().filter_map(|r| r.seed).collect();
    assert_eq!(iso, s.seeds[0].1.iter().copied().collect());
    let md = car_report::markdown(&s);
    assert!(
        md.contains(" 2 realisations per class, seeds below"),
        "{md}"
    );
    let listed = format!("ISO B: {}, {}.", s.seeds[0].1[0], s.seeds[0].1[1]);
    assert!(md.contains(&listed), "{md}");
}
