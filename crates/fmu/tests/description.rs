//! `modelDescription.xml` lists exactly the variable table, with the
//! attributes FMI 2.0 asks for, and the archive holds what an importer reads.

use envsim_fmu::vars::{Causality, Kind, Start, VARIABLES, Value, guid, model_description};

/// The value of attribute `name` in the element text `el`.
fn attr<'a>(el: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let at = el.find(&key)? + key.len();
    Some(&el[at..at + el[at..].find('"')?])
}

#[test]
fn the_description_lists_exactly_the_table() {
    let xml = model_description(&[]).unwrap();
    let vars: Vec<&str> = xml.split("<ScalarVariable").skip(1).collect();
    assert_eq!(vars.len(), VARIABLES.len());
    for (i, (el, var)) in vars.iter().zip(VARIABLES).enumerate() {
        assert_eq!(attr(el, "name"), Some(var.name));
        assert_eq!(attr(el, "valueReference"), Some(i.to_string().as_str()));
        assert_eq!(attr(el, "causality"), Some(var.causality.name()));
        let body = &el[el.find('>').unwrap() + 1..];
        assert!(
            body.trim_start()
                .starts_with(&format!("<{}", var.kind.name())),
            "{el}"
        );
        assert_eq!(attr(body, "unit"), var.unit, "{}", var.name);
        match var.start {
            Start::Computed => assert_eq!(attr(body, "start"), None),
            Start::Real(r) => assert_eq!(attr(body, "start"), Some(format!("{r:?}").as_str())),
            Start::Boolean(b) => assert_eq!(attr(body, "start"), Some(b.to_string().as_str())),
            Start::String(s) => assert_eq!(attr(body, "start"), Some(s)),
        }
    }
    // every unit used is defined
    for u in VARIABLES.iter().filter_map(|v| v.unit) {
        assert!(xml.contains(&format!("<Unit name=\"{u}\">")), "{u}");
    }
    // outputs (1-based) in ModelStructure
    let outputs: Vec<usize> = VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    let section = &xml[xml.find("<Outputs>").unwrap()..xml.find("</Outputs>").unwrap()];
    let listed: Vec<usize> = section
        .split("index=\"")
        .skip(1)
        .map(|s| s[..s.find('"').unwrap()].parse().unwrap())
        .collect();
    assert_eq!(listed, outputs);
    assert_eq!(attr(&xml, "guid"), Some(guid().as_str()));
    assert!(xml.contains("modelIdentifier=\"envsim_fmu\""));
}

#[test]
fn the_spec_names_are_in_the_table() {
    let names: Vec<&str> = VARIABLES.iter().map(|v| v.name).collect();
    for n in [
        "road",
        "v_lateral",
        "model",
        "tyre",
        "integrator",
        "in_plane",
        "x",
        "vx",
        "z",
        "vz",
        "omega",
        "fz",
        "fx",
        "my",
        "w",
        "beta",
        "deflection",
        "contact",
    ] {
        assert!(names.contains(&n), "{n}");
    }
    let contact = VARIABLES.iter().find(|v| v.name == "contact").unwrap();
    assert_eq!(contact.kind, Kind::Integer);
}

#[test]
fn start_values_are_set_and_escaped_and_checked() {
    let xml = model_description(&[
        ("road", Value::String("a&b<\"c\".csv".into())),
        ("v_lateral", Value::Real(0.5)),
    ])
    .unwrap();
    assert!(xml.contains("start=\"a&amp;b&lt;&quot;c&quot;.csv\""));
    assert!(xml.contains("start=\"0.5\""));
    assert!(model_description(&[("v_lateral", Value::Real(f64::NAN))]).is_err());
    assert!(model_description(&[("v_lateral", Value::String("x".into()))]).is_err());
    assert!(model_description(&[("x", Value::Real(1.0))]).is_err());
}

#[test]
fn the_packed_start_values_round_trip_and_an_instance_starts_from_them() {
    use envsim_fmu::vars::{STARTS_FILE, index, parse_starts, starts_file};
    let starts = [
        ("road", Value::String("a\\b\nc=d.csv".into())),
        ("v_lateral", Value::Real(-0.25)),
        ("in_plane", Value::Boolean(true)),
    ];
    let text = starts_file(&starts).unwrap();
    let back = parse_starts(&text).unwrap();
    let want: Vec<(usize, Value)> = starts.iter().map(|(n, v)| (index(n), v.clone())).collect();
    assert_eq!(back, want);
    assert!(parse_starts("fz=1").is_err());
    assert!(parse_starts("v_lateral=abc").is_err());
    let dir = std::env::temp_dir().join(format!("fmu-starts-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(STARTS_FILE), &text).unwrap();
    let mut f = envsim_fmu::Instance::open(Some(dir.clone())).unwrap();
    let vr = index("v_lateral") as u32;
    assert_eq!(f.get(vr, Kind::Real).unwrap(), &Value::Real(-0.25));
    f.set(vr, Value::Real(1.0)).unwrap();
    f.reset();
    assert_eq!(f.get(vr, Kind::Real).unwrap(), &Value::Real(-0.25));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_docs_table_is_the_variable_table() {
    let page =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/fmu.md")).unwrap();
    let table = envsim_fmu::vars::markdown_table();
    assert!(
        page.contains(&table),
        "docs/fmu.md's Interface table is not envsim_fmu::vars::markdown_table(); paste:\n{table}"
    );
}
