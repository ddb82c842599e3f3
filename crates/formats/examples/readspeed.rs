//! Speed of the readers on the shipped samples, without Python:
//! `cargo run --release -p envsim-formats --example readspeed [REPEAT]`
//! (best of REPEAT, default 200): `read_crg` of the Belgian block,
//! `read_tir` of the TNO 205/60 R15 file, `read_rdf` of `road.rdf`
//! (`examples/data`), and `read_crg` of a synthetic grid ten times the
//! Belgian block's size (10 010 × 341 cells, binary single precision like
//! the block, and binary double), written to the system's temporary
//! directory first.
use std::hint::black_box;
use std::time::Instant;

fn best(repeat: usize, mut f: impl FnMut()) -> f64 {
    (0..repeat)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let repeat = std::env::args()
        .nth(1)
        .map_or(200, |a| a.parse::<usize>().unwrap());
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/data/");
    let crg = format!("{data}belgian_block.crg");
    let tir = format!("{data}tno_205_60r15.tir");
    let rdf = format!("{data}road.rdf");
    let t_crg = best(repeat, || {
        black_box(envsim_formats::crg::read_crg(&crg).unwrap());
    });
    let t_tir = best(repeat, || {
        black_box(envsim_formats::read_tir(&tir).unwrap());
    });
    let t_rdf = best(repeat, || {
        black_box(envsim_formats::read_rdf(&rdf).map(|r| r.road_type).ok());
    });
    let (nu, nv) = (10_010, 341);
    let v: Vec<f64> = (0..nv).map(|k| -1.7 + 0.01 * k as f64).collect();
    let z: Vec<f64> = (0..nu * nv)
        .map(|i| 0.01 * ((i % 977) as f64 * 0.013).sin() + if i % 31 == 0 { f64::NAN } else { 0.0 })
        .collect();
    let grid = envsim_formats::CrgGrid::new(0.0, 0.01, v, z).unwrap();
    let dir = std::env::temp_dir().join(format!("envsim-readspeed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut big = Vec::new();
    for (name, enc) in [
        ("KRBI", envsim_formats::Encoding::KRBI),
        ("KDBI", envsim_formats::Encoding::parse("KDBI").unwrap()),
    ] {
        let p = dir.join(format!("big-{name}.crg"));
        envsim_formats::write_crg(&p, &grid, enc).unwrap();
        let t = best(repeat.div_ceil(10), || {
            black_box(envsim_formats::crg::read_crg(&p).unwrap());
        });
        big.push(format!("read_crg 10x {name} {:.1} us", t * 1e6));
    }
    let _ = std::fs::remove_dir_all(&dir);
    println!(
        "read_crg {:.1} us  read_tir {:.1} us  read_rdf {:.1} us  {}",
        t_crg * 1e6,
        t_tir * 1e6,
        t_rdf * 1e6,
        big.join("  ")
    );
}
