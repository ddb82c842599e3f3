//! Every TOML parameter file is read through one bound
//! (`envsim_ringmodel::read_parameter_file`, 1 MiB): the vehicle's
//! `--params` too, so `/dev/zero` is refused at once instead of being read
//! until memory runs out.

mod common;

use std::time::{Duration, Instant};

#[test]
fn a_vehicle_parameter_file_is_read_no_further_than_its_limit() {
    let road = common::data("road.csv");
    for args in [
        vec!["vehicle", "modes", "--params", "/dev/zero"],
        vec![
            "vehicle",
            "simulate",
            &road,
            "--params",
            "/dev/zero",
            "--speed",
            "20",
        ],
    ] {
        let t = Instant::now();
        common::fails(&args, None, 1, "larger than 1048576 bytes");
        assert!(
            t.elapsed() < Duration::from_secs(60),
            "{args:?}: {:?}",
            t.elapsed()
        );
    }
}
