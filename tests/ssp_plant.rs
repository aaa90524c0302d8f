//! The drive package (out/VibrationTablePlant-drive.ssp) run by a small SSP master of our own,
//! with the binaries of the platform it runs on taken from the FMUs inside the package: on
//! Linux the linux64 ones, under Wine the win64 ones (issue 22, item 4). The master reads
//! SystemStructure.ssd (components, connections), applies the .ssv parameter sets, and couples
//! the three FMUs Jacobi-style at 1e-3 s for the package's 6 s; it writes the trajectory (every
//! 0.1 s) to the exchange folder as `<os>-ssp-drive.txt` and compares it bit for bit with the
//! peers' files named by `VIBTABLE_EXCHANGE_PEERS` (as `tests/exchange.rs` does). The package
//! exists only after build_fmu, so the test is ignored by a plain `cargo test`;
//! `scripts/cross_tests.sh` runs it on Linux, under Wine, and on Linux again with the peer.

mod common;

use common::importer::{Library, Slave};
use quick_xml::events::Event;
use quick_xml::Reader;
use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use vibtable::fmi2::types::Fmi2Status;

const STEP: f64 = 1e-3;

/// Attributes of an element by local name (namespace prefixes dropped).
fn attrs(e: &quick_xml::events::BytesStart) -> HashMap<String, String> {
    e.attributes()
        .filter_map(Result::ok)
        .map(|a| {
            let key = a.key.local_name().as_ref().to_string();
            // Raw values: the names, numbers and paths read here hold no entities.
            (key, a.value.to_string())
        })
        .collect()
}

/// Every element of `xml` as (local name, attributes, the local name of its parent).
fn elements(xml: &str) -> Vec<(String, HashMap<String, String>, String)> {
    let mut reader = Reader::from_str(xml);
    let (mut out, mut stack) = (vec![], vec![String::new()]);
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(e) => {
                let name = e.local_name().as_ref().to_string();
                out.push((name.clone(), attrs(&e), stack.last().unwrap().clone()));
                stack.push(name);
            }
            Event::Empty(e) => {
                let name = e.local_name().as_ref().to_string();
                out.push((name, attrs(&e), stack.last().unwrap().clone()));
            }
            Event::End(_) => {
                stack.pop();
            }
            Event::Eof => return out,
            _ => {}
        }
    }
}

fn entry(archive: &[u8], name: &str) -> Vec<u8> {
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(archive)).expect("a zip archive");
    let mut file = zip.by_name(name).unwrap_or_else(|_| panic!("{name} in the archive"));
    let mut bytes = vec![];
    file.read_to_end(&mut bytes).unwrap();
    bytes
}

/// FMI 2.0 platform folder and binary suffix of this process.
fn platform() -> (&'static str, &'static str) {
    if cfg!(windows) {
        ("win64", "dll")
    } else {
        ("linux64", "so")
    }
}

struct Fmu {
    lib: &'static Library,
    guid: String,
    /// name -> (value reference, type element)
    vars: HashMap<String, (u32, String)>,
}

/// The FMU at `resources/<file>` of the package: its description and its binary for this
/// platform, unpacked into `dir` and loaded.
fn load_fmu(package: &[u8], source: &str, dir: &Path) -> Fmu {
    let fmu = entry(package, source);
    let description = String::from_utf8(entry(&fmu, "modelDescription.xml")).unwrap();
    let (mut guid, mut id, mut vars, mut current) = (String::new(), String::new(), HashMap::new(), None);
    for (name, a, _) in elements(&description) {
        match name.as_str() {
            "fmiModelDescription" => guid = a["guid"].clone(),
            "CoSimulation" => id = a["modelIdentifier"].clone(),
            "ScalarVariable" => current = Some((a["name"].clone(), a["valueReference"].parse::<u32>().unwrap())),
            "Real" | "Boolean" | "Integer" => {
                if let Some((var, vr)) = current.take() {
                    vars.insert(var, (vr, name));
                }
            }
            _ => {}
        }
    }
    let (folder, suffix) = platform();
    let binary = dir.join(format!("{id}.{suffix}"));
    std::fs::write(&binary, entry(&fmu, &format!("binaries/{folder}/{id}.{suffix}"))).unwrap();
    let lib: &'static Library = Box::leak(Box::new(Library::load(&binary).expect("load the FMU's binary")));
    Fmu { lib, guid, vars }
}

fn os() -> &'static str {
    if cfg!(windows) {
        "windows"
    } else {
        "linux"
    }
}

fn exchange_dir() -> PathBuf {
    let dir = std::env::var_os("VIBTABLE_EXCHANGE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join(format!("vibtable-ssp-{}", std::process::id())));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
#[ignore = "needs out/VibrationTablePlant-drive.ssp from build_fmu: scripts/cross_tests.sh runs it"]
fn the_drive_package_runs_on_this_platforms_binaries_as_on_the_others() {
    let path = std::env::var_os("VIBTABLE_SSP")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("out").join("VibrationTablePlant-drive.ssp"));
    let package = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}; run build_fmu first", path.display()));
    let ssd = String::from_utf8(entry(&package, "SystemStructure.ssd")).unwrap();
    let scratch = exchange_dir().join(format!("{}-ssp-binaries", os()));
    std::fs::create_dir_all(&scratch).unwrap();

    // Components with their FMUs and parameter sets; connections.
    let (mut fmus, mut slaves, mut connections, mut component) = (HashMap::new(), HashMap::new(), vec![], None);
    let mut stop = 0.0;
    for (name, a, parent) in elements(&ssd) {
        match name.as_str() {
            "Component" => {
                let fmu = load_fmu(&package, &a["source"], &scratch);
                component = Some(a["name"].clone());
                fmus.insert(a["name"].clone(), fmu);
            }
            "ParameterBinding" if parent == "ParameterBindings" => {
                let inst = component.clone().expect("a binding inside a component");
                let values = String::from_utf8(entry(&package, &a["source"])).unwrap();
                let list: Vec<_> = elements(&values);
                let mut pending: Option<String> = None;
                for (n, v, _) in list {
                    match n.as_str() {
                        "Parameter" => pending = Some(v["name"].clone()),
                        "Real" | "Boolean" => {
                            let var = pending.take().unwrap();
                            slaves.entry(inst.clone()).or_insert_with(Vec::new).push((var, n, v["value"].clone()));
                        }
                        _ => {}
                    }
                }
            }
            "Connection" => connections.push((
                a["startElement"].clone(),
                a["startConnector"].clone(),
                a["endElement"].clone(),
                a["endConnector"].clone(),
            )),
            "DefaultExperiment" => stop = a["stopTime"].parse().unwrap(),
            _ => {}
        }
    }
    assert_eq!(fmus.len(), 3, "table, drive, converter");
    assert_eq!(stop, 6.0);

    let mut names: Vec<String> = fmus.keys().cloned().collect();
    names.sort();
    let instances: HashMap<String, Slave> = names
        .iter()
        .map(|n| {
            let f = &fmus[n];
            let s = Slave::instantiate(f.lib, n, &f.guid, false).expect("instantiate");
            for (var, ty, value) in slaves.get(n).map(Vec::as_slice).unwrap_or(&[]) {
                let vr = f.vars[var].0;
                let status = match ty.as_str() {
                    "Real" => s.set_real(&[vr], &[value.parse().unwrap()]),
                    _ => s.set_boolean(&[vr], &[value == "true"]),
                };
                assert_eq!(status, Fmi2Status::Ok, "{n}.{var}: {}", s.last_message());
            }
            assert_eq!(s.setup_experiment(None, 0.0, Some(stop)), Fmi2Status::Ok);
            assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
            assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok, "{n}: {}", s.last_message());
            (n.clone(), s)
        })
        .collect();
    let get = |inst: &str, var: &str| -> f64 {
        let mut v = [0.0];
        assert_eq!(instances[inst].get_real(&[fmus[inst].vars[var].0], &mut v), Fmi2Status::Ok);
        v[0]
    };
    let record = [("table", "phi2_dot"), ("table", "y1"), ("converter", "omega0"), ("drive", "M")];
    let n = (stop / STEP).round() as usize;
    let mut trajectory = vec![];
    for k in 0..=n {
        // Jacobi: every input from the outputs at the same communication point.
        let values: Vec<f64> = connections.iter().map(|(a, out, _, _)| get(a, out)).collect();
        for ((_, _, b, inp), value) in connections.iter().zip(values) {
            let status = instances[b.as_str()].set_real(&[fmus[b.as_str()].vars[inp].0], &[value]);
            assert_eq!(status, Fmi2Status::Ok, "{b}.{inp}");
        }
        if k % 100 == 0 {
            trajectory.extend(record.iter().map(|(i, v)| get(i, v)));
        }
        if k < n {
            for name in &names {
                let s = &instances[name];
                assert_eq!(s.do_step(k as f64 * STEP, STEP), Fmi2Status::Ok, "{name}: {}", s.last_message());
            }
        }
    }
    // The scenario: 290 rad/s before the load at 4 s and again at the end.
    let speed_at = |t: f64| trajectory[(t / 0.1).round() as usize * record.len()];
    assert!((speed_at(3.9) - 290.0).abs() < 1.0 && (speed_at(6.0) - 290.0).abs() < 1.0, "{}", speed_at(3.9));

    let dir = exchange_dir();
    let text: String = trajectory.iter().map(|v| format!("{v:.16e}\n")).collect();
    std::fs::write(dir.join(format!("{}-ssp-drive.txt", os())), text).unwrap();
    let peers = std::env::var("VIBTABLE_EXCHANGE_PEERS").unwrap_or_default();
    for peer in peers.split(',').filter(|p| !p.is_empty()) {
        let file = dir.join(format!("{peer}-ssp-drive.txt"));
        let theirs: Vec<f64> = std::fs::read_to_string(&file)
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()))
            .lines()
            .map(|l| l.parse().unwrap())
            .collect();
        assert_eq!(theirs.len(), trajectory.len());
        for (i, (a, b)) in trajectory.iter().zip(&theirs).enumerate() {
            assert_eq!(a.to_bits(), b.to_bits(), "sample {i}: {a:.16e} on {}, {b:.16e} on {peer}", os());
        }
        println!("{peer}'s run of the drive package: the same {} values bit for bit", theirs.len());
    }
}
