//! The packager: builds the FMU library, renders modelDescription.xml, writes the .fmu and runs
//! the main job (the paper's 2 s start-up through the packaged library's C API).
//!
//! `cargo run --release --bin build_fmu -- --help` lists the options.

// Host-side code (an importer and the main job on it): part of the packager, not of the
// shipped library, so that the library builds for every target.
#[path = "build_fmu/analysis.rs"]
mod analysis;
#[cfg(test)]
#[path = "build_fmu/analysis_tests.rs"]
mod analysis_tests;
#[path = "build_fmu/book.rs"]
mod book;
#[allow(dead_code)]
#[path = "build_fmu/description.rs"]
mod description;
#[path = "build_fmu/fmu_page.rs"]
mod fmu_page;
#[allow(dead_code)]
#[path = "build_fmu/importer.rs"]
mod importer;
#[path = "build_fmu/main_job.rs"]
mod main_job;
#[path = "build_fmu/platforms.rs"]
mod platforms;
#[path = "build_fmu/ssp.rs"]
mod ssp;

use analysis::Figures;
use description::Fmu;
use importer::Library;
use platforms::{CrossTools, Platform};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use vibtable::table::variables::{self, Causality, MODEL_IDENTIFIER};

/// The help text (`--help`).
const USAGE: &str = include_str!("build_fmu/pages/usage.txt");

/// The main job's communication step unless `--step` says otherwise.
const DEFAULT_STEP: f64 = 1e-4;

struct Options {
    out: PathBuf,
    skip_main_job: bool,
    step: f64,
    model_identifier: String,
    /// None: every platform whose toolchain is present.
    platforms: Option<Vec<Platform>>,
}

fn parse_args(root: &Path) -> Result<Options, String> {
    let mut opts = Options {
        out: PathBuf::new(),
        skip_main_job: false,
        step: DEFAULT_STEP,
        model_identifier: MODEL_IDENTIFIER.to_string(),
        platforms: None,
    };
    let mut out = None;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "-h" | "--help" => {
                print!("{USAGE}");
                std::process::exit(0);
            }
            "--out" => out = Some(PathBuf::from(args.next().ok_or("--out needs a path")?)),
            "--model-identifier" => {
                let id = args.next().ok_or("--model-identifier needs a name")?;
                let valid = id.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                    && id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
                if !valid {
                    return Err(format!("--model-identifier {id}: must be a C identifier ([A-Za-z_][A-Za-z0-9_]*)"));
                }
                opts.model_identifier = id;
            }
            "--skip-main-job" => opts.skip_main_job = true,
            "--platforms" => {
                let list = args
                    .next()
                    .ok_or("--platforms needs a list (all, or linux64,win64,darwin64,aarch64-linux,wasm32)")?;
                let mut chosen = vec![];
                for name in list.split(',').map(str::trim) {
                    if name == "all" {
                        chosen.extend(platforms::ALL);
                    } else {
                        chosen.push(Platform::parse(name).ok_or_else(|| {
                            format!("--platforms: unknown platform {name} (known: all, linux64, win64, darwin64, aarch64-linux, wasm32)")
                        })?);
                    }
                }
                opts.platforms = Some(platforms::ALL.into_iter().filter(|p| chosen.contains(p)).collect());
            }
            "--step" => {
                let v = args.next().ok_or("--step needs a value")?;
                opts.step = v.parse().map_err(|_| format!("--step {v}: not a number"))?;
                if !(opts.step > 0.0 && opts.step <= 0.1) {
                    return Err(format!("--step {v}: must be in (0, 0.1] s"));
                }
            }
            other => return Err(format!("unknown option {other}\n\n{USAGE}")),
        }
    }
    let archive = format!("{}.fmu", opts.model_identifier);
    opts.out = match out {
        None => root.join("out").join(archive),
        Some(path) => out_archive(path, &archive)?,
    };
    Ok(opts)
}

/// What `--out PATH` names: the .fmu file itself, or a directory (an existing one, or a path
/// ending in a separator) to write `archive` into.
fn out_archive(path: PathBuf, archive: &str) -> Result<PathBuf, String> {
    let text = path.to_string_lossy();
    if path.is_dir() || text.ends_with('/') || text.ends_with(std::path::MAIN_SEPARATOR) {
        return Ok(path.join(archive));
    }
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("fmu")) {
        return Ok(path);
    }
    Err(format!(
        "--out {text}: give the .fmu file to write (e.g. --out dist/{archive}) or an existing directory to write \
         {archive} into (the FMI 3.0 archive goes beside it)"
    ))
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target"))
}

/// Build the release cdylib; returns its path.
fn build_library(root: &Path) -> Result<PathBuf, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .args(["build", "--release", "--lib", "--manifest-path"])
        .arg(root.join("Cargo.toml"))
        .status()
        .map_err(|e| format!("running cargo: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build --release --lib failed ({status})"));
    }
    let lib = target_dir(root).join("release").join("libvibtable.so");
    if lib.exists() {
        Ok(lib)
    } else {
        Err(format!("{} was not produced", lib.display()))
    }
}

/// The platforms to package: those asked for (an error names any missing toolchain and the
/// command that installs it), or by default linux64 and every cross platform whose toolchain is
/// present (saying which are left out and why).
fn choose_platforms(tools: &CrossTools, asked: Option<&[Platform]>) -> Result<Vec<Platform>, String> {
    let (mut chosen, mut problems) = (vec![], vec![]);
    for &p in asked.unwrap_or(&platforms::ALL) {
        match tools.missing(p).join("; ") {
            missing if missing.is_empty() => chosen.push(p),
            missing if asked.is_some() => problems.push(format!("{} needs {missing}", p.name())),
            missing => println!(
                "leaving out {}: missing {missing} (install with `{}`, or ask for it with --platforms)",
                p.name(),
                platforms::SETUP
            ),
        }
    }
    if !problems.is_empty() {
        let problems = problems.join("\n  ");
        return Err(format!("missing cross toolchain:\n  {problems}\ninstall them with: {}", platforms::SETUP));
    }
    Ok(chosen)
}

/// generationDateAndTime (xs:dateTime in UTC, whole seconds): SOURCE_DATE_EPOCH if set
/// (reproducible builds), else now.
fn generation_time() -> String {
    let epoch = std::env::var("SOURCE_DATE_EPOCH").ok().and_then(|s| s.parse::<u64>().ok());
    let time =
        epoch.map_or_else(std::time::SystemTime::now, |s| std::time::UNIX_EPOCH + std::time::Duration::from_secs(s));
    humantime::format_rfc3339_seconds(time).to_string()
}

/// Reference result of the default experiment (0 to 2 s), every output at 1 ms, computed at
/// tolerance 1e-10 through the library's C API: (_ref.csv, _ref.opt).
fn reference_results(lib: &Library) -> Result<(String, String), String> {
    let names: Vec<&str> =
        variables::variables().iter().filter(|v| v.causality == Causality::Output).map(|v| v.name).collect();
    let rows = main_job::record(lib, 1e-3, 2.0, &names, &[("tolerance", 1e-10)], 0.0)?;
    let mut csv: String =
        std::iter::once("time").chain(names.iter().copied()).map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(",");
    csv.push('\n');
    for row in rows {
        csv += &row.iter().map(|v| format!("{v:.12e}")).collect::<Vec<_>>().join(",");
        csv.push('\n');
    }
    let opt = "StartTime,    0.0\nStopTime,     2.0\nStepSize,     0.001\nRelTol,       1e-10\n".to_string();
    Ok((csv, opt))
}

/// The README of the reference result (FMI-LS-REF) in the table's archives.
const REF_README: &str = include_str!("build_fmu/pages/ref_readme.md");

/// The layered standard's manifest of the reference result.
const MANIFEST: &str = include_str!("build_fmu/pages/fmi-ls-manifest.xml");

/// fmi-ls-wasm's manifest, for the FMI 3.0 archives that carry the component.
const WASM_MANIFEST: &str = include_str!("build_fmu/pages/fmi-ls-wasm-manifest.xml");

fn write_zip(out: &Path, entries: &[(String, &[u8])]) -> Result<(), String> {
    use zip::write::SimpleFileOptions;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    }
    let file = std::fs::File::create(out).map_err(|e| format!("creating {}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options).map_err(|e| format!("zip {name}: {e}"))?;
        zip.write_all(bytes).map_err(|e| format!("zip {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("finishing {}: {e}", out.display()))?;
    Ok(())
}

/// Unpack the FMU's binary to a scratch folder, so the main job runs what was packaged.
fn extract_binary(fmu: &Path, dir: &Path, id: &str) -> Result<PathBuf, String> {
    let file = std::fs::File::open(fmu).map_err(|e| format!("opening {}: {e}", fmu.display()))?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| format!("reading {}: {e}", fmu.display()))?;
    let name = format!("binaries/linux64/{id}.so");
    let mut entry = archive.by_name(&name).map_err(|e| format!("{name} in the FMU: {e}"))?;
    std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    let path = dir.join(format!("{id}.so"));
    let mut out = std::fs::File::create(&path).map_err(|e| e.to_string())?;
    std::io::copy(&mut entry, &mut out).map_err(|e| e.to_string())?;
    Ok(path)
}

fn run() -> Result<(), String> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let opts = parse_args(&root)?;
    let tools = CrossTools::find(&root);
    let chosen = choose_platforms(&tools, opts.platforms.as_deref())?;
    let library = build_library(&root)?;
    let id = opts.model_identifier.as_str();
    // The committed descriptions of every FMU, FMI 2.0 and FMI 3.0 from the same variable table.
    for fmu in Fmu::all() {
        for fmi3 in [false, true] {
            write_if_changed(&root.join(fmu.committed_path(fmi3)), &fmu.committed(fmi3))?;
        }
    }
    write_if_changed(&root.join(description::BOOK_VARIABLES_PATH), &description::book_variables_page())?;
    let generated_at = generation_time();
    let cross: Vec<Platform> = chosen.iter().copied().filter(|&p| p != Platform::Linux64).collect();
    let mut built = platforms::build_cross(&tools, &root, &target_dir(&root), &cross, id)?;
    if chosen.contains(&Platform::Linux64) {
        let fmi3 = vec![(Platform::Linux64.fmi3_folders()[0].1, library.clone())];
        built.insert(0, platforms::Built { platform: Platform::Linux64, fmi2: Some(library.clone()), fmi3 });
    }
    let read = |path: &Path| std::fs::read(path).map_err(|e| format!("reading {}: {e}", path.display()));
    // One shared library exports both standards' functions: the same file for linux64 and
    // x86_64-linux, for win64 and x86_64-windows; macOS's FMI 3.0 folders take the thin slices.
    // (platform, folder, bytes) of every binary, FMI 2.0's and FMI 3.0's, named per archive below.
    let (mut library_files, mut library_files_fmi3) = (vec![], vec![]);
    for b in &built {
        if let (Some(folder), Some(path)) = (b.platform.fmi2_folder(), &b.fmi2) {
            library_files.push((b.platform, folder.to_string(), read(path)?));
        }
        for (folder, path) in &b.fmi3 {
            library_files_fmi3.push((b.platform, folder.to_string(), read(path)?));
        }
    }
    let named = |files: &[(Platform, String, Vec<u8>)], id: &str| -> Vec<(String, Vec<u8>)> {
        files
            .iter()
            .map(|(p, folder, bytes)| (format!("binaries/{folder}/{}", p.binary_name(id)), bytes.clone()))
            .collect()
    };
    let (ref_csv, ref_opt) = reference_results(&Library::load(&library)?)?;
    let doc = fmu_page::index_html(id);
    let ls = "extra/org.fmi-standard.fmi-ls-ref";
    // The table's reference result of its default experiment (FMI-LS-REF), in both its archives.
    let reference: Vec<(String, &[u8])> = vec![
        (format!("{ls}/fmi-ls-manifest.xml"), MANIFEST.as_bytes()),
        (format!("{ls}/{id}_ref.csv"), ref_csv.as_bytes()),
        (format!("{ls}/{id}_ref.opt"), ref_opt.as_bytes()),
        (format!("{ls}/README.md"), REF_README.as_bytes()),
    ];
    // Every FMU in both standards: the same library under each one's model identifier (a
    // companion's fmiXInstantiate picks the model by the archive's GUID), with its own
    // description and page.
    for fmu in Fmu::all() {
        let (fid, page) = match fmu {
            Fmu::Table => (id, doc.clone()),
            Fmu::Companion(kind) => (kind.model().interface().identifier, fmu_page::component_html(kind)),
        };
        let ropts = description::RenderOptions { model_identifier: fid, generated_at: Some(&generated_at) };
        for (fmi3, files) in [(false, &library_files), (true, &library_files_fmi3)] {
            let xml = description::render(fmu, fmi3, &ropts);
            let bins = named(files, fid);
            let mut entries: Vec<(String, &[u8])> = vec![("modelDescription.xml".into(), xml.as_bytes())];
            entries.extend(bins.iter().map(|(name, bytes)| (name.clone(), bytes.as_slice())));
            if fmi3 && chosen.contains(&Platform::Wasm) {
                // The draft names its manifest manifest.xml; FMI 3.0's layered standards use
                // fmi-ls-manifest.xml (as this archive's fmi-ls-ref folder does). Both, the same text, until
                // the draft settles.
                for name in ["manifest.xml", "fmi-ls-manifest.xml"] {
                    let path = platforms::WASM_MANIFEST_PATH.replace("manifest.xml", name);
                    entries.push((path, WASM_MANIFEST.as_bytes()));
                }
            }
            entries.push(("documentation/index.html".into(), page.as_bytes()));
            let path = match fmu {
                Fmu::Table if fmi3 => fmi3_path(&opts.out),
                Fmu::Table => opts.out.clone(),
                Fmu::Companion(_) => companion_path(&opts.out, fid, fmi3),
            };
            if fmu == Fmu::Table {
                entries.extend(reference.iter().cloned());
            }
            write_zip(&path, &entries)?;
            println!("FMU written: {}{}", path.display(), if fmi3 { " (FMI 3.0)" } else { "" });
        }
    }
    // The plant as SSP packages of these FMUs (issue 22).
    let fmu_dir = opts.out.parent().unwrap_or(Path::new("."));
    for package in ssp::packages() {
        let entries = ssp::entries(&package, &opts.out)?;
        let refs: Vec<(String, &[u8])> = entries.iter().map(|(n, b)| (n.clone(), b.as_slice())).collect();
        let path = fmu_dir.join(format!("{}.ssp", package.name));
        write_zip(&path, &refs)?;
        println!("SSP package written: {}", path.display());
    }
    // The component for JavaScript hosts (node's tests, the book's page), from the packaged file.
    if let Some(component) = built.iter().find(|b| b.platform == Platform::Wasm).map(|b| &b.fmi3[0].1) {
        match platforms::transpile(&root, component) {
            Ok(dir) => {
                write_if_changed(&dir.join("variables.json"), &variables_json())?;
                println!("component transpiled for JavaScript: {}", dir.display());
            }
            Err(missing) => {
                println!("leaving out the component for JavaScript (node, the book's page): missing {missing}")
            }
        }
    }
    let doc_copy = opts.out.with_file_name("documentation").join("index.html");
    std::fs::create_dir_all(doc_copy.parent().unwrap()).map_err(|e| e.to_string())?;
    std::fs::write(&doc_copy, &doc).map_err(|e| e.to_string())?;
    println!("documentation (also inside the FMU): {}", doc_copy.display());
    let cross = opts
        .out
        .with_file_name("crosscheck")
        .join(format!("2.0/cs/linux64/vibtable-fmu/{}/{id}", env!("CARGO_PKG_VERSION")));
    std::fs::create_dir_all(&cross).map_err(|e| e.to_string())?;
    for (name, bytes) in [
        (format!("{id}_ref.csv"), ref_csv.as_bytes()),
        (format!("{id}_ref.opt"), ref_opt.as_bytes()),
        ("README.md".to_string(), REF_README.as_bytes()),
    ] {
        std::fs::write(cross.join(name), bytes).map_err(|e| e.to_string())?;
    }
    std::fs::copy(&opts.out, cross.join(format!("{id}.fmu"))).map_err(|e| e.to_string())?;
    println!("cross-check folder: {}", cross.display());
    if !opts.skip_main_job {
        main_job(&opts, &chosen, &library, id, &root)?;
    }
    // The manual, rendered beside the archives (the FMU's own page stays the in-archive one).
    match book::render(&root, &opts.out.with_file_name("book"))? {
        book::Rendered::Book(index) => println!("book (the manual): {}", index.display()),
        book::Rendered::Skipped(why) => println!("book: not rendered: {why}"),
    }
    Ok(())
}

/// The main job: the paper's 2 s start-up through the packaged library's C API, its CSV and the
/// figures of model-notes section 5; with the default step and model, the figures also go into
/// the book's source (docs/book/src/generated/main_job.txt), which includes them.
fn main_job(opts: &Options, chosen: &[Platform], library: &Path, id: &str, root: &Path) -> Result<(), String> {
    let scratch = opts.out.with_extension("unpacked");
    // The main job runs what was packaged; without linux64 in the archive, the library built here.
    let binary = if chosen.contains(&Platform::Linux64) {
        extract_binary(&opts.out, &scratch, id)?
    } else {
        library.to_path_buf()
    };
    let lib = Library::load(&binary)?;
    let start = std::time::Instant::now();
    let run = main_job::simulate(&lib, opts.step, 2.0, &[], 0.0)?;
    let wall = start.elapsed();
    let csv = opts.out.with_file_name("startup.csv");
    std::fs::write(&csv, &run.csv).map_err(|e| e.to_string())?;
    println!(
        "main job: 2 s start-up from rest, {} communication steps of {} s, {:.3} s wall time",
        run.steps,
        opts.step,
        wall.as_secs_f64()
    );
    println!("result: {}", csv.display());
    let figures = Figures::of(&run.series, vibtable::model::Params::default().g);
    // The steady figures for other tools (the Python side's analysis is tested against them).
    let figures_csv = opts.out.with_file_name("startup_figures.csv");
    let rows = [
        ("shaft_speed", figures.shaft_speed),
        ("y1_amplitude", figures.y1_amplitude),
        ("x1_amplitude", figures.x1_amplitude),
        ("phi1_amplitude", figures.phi1_amplitude),
        ("overload", figures.overload),
        ("torque", figures.torque),
        ("motor_power", figures.motor_power),
    ];
    let text: String = rows.iter().map(|(name, v)| format!("{name},{v:e}\n")).collect();
    std::fs::write(&figures_csv, format!("name,value\n{text}")).map_err(|e| e.to_string())?;
    println!("\nFigures of model-notes section 5 (last {} s of the run):\n", analysis::STEADY_WINDOW);
    let table = figures.render_table();
    print!("{table}");
    if opts.step == DEFAULT_STEP && id == MODEL_IDENTIFIER {
        write_if_changed(&root.join(book::MAIN_JOB_FIGURES), &table)?;
    }
    Ok(())
}

/// The table's instantiation token and variables (value reference, unit, start, range) for the
/// book's page, which runs the component: read from the one variable table, as the XML is.
fn variables_json() -> String {
    let number = |v: Option<f64>| v.filter(|x| x.is_finite()).map_or("null".to_string(), |x| format!("{x:e}"));
    let entries: Vec<String> = variables::variables()
        .iter()
        .map(|v| {
            format!(
                "    \"{}\": {{\"vr\": {}, \"unit\": \"{}\", \"start\": {}, \"min\": {}, \"max\": {}}}",
                v.name,
                v.vr,
                v.unit,
                number(v.start),
                number(v.min),
                number(v.max)
            )
        })
        .collect();
    format!("{{\n  \"token\": \"{}\",\n  \"variables\": {{\n{}\n  }}\n}}\n", variables::guid(), entries.join(",\n"))
}

/// Writes `text` to the committed generated file `path` unless it already holds exactly that (a
/// generated file changes only when its content does), and says so.
fn write_if_changed(path: &Path, text: &str) -> Result<(), String> {
    if std::fs::read_to_string(path).ok().as_deref() == Some(text) {
        return Ok(());
    }
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    }
    std::fs::write(path, text).map_err(|e| format!("writing {}: {e}", path.display()))?;
    println!("updated {}", path.display());
    Ok(())
}

/// A companion's archive beside the table's: out/InductionMotorDrive.fmu, out/InductionMotorDrive-fmi3.fmu.
fn companion_path(table: &Path, id: &str, fmi3: bool) -> PathBuf {
    table.with_file_name(format!("{id}{}.fmu", if fmi3 { "-fmi3" } else { "" }))
}

/// The FMI 3.0 archive beside the FMI 2.0 one: out/VibrationTable.fmu -> out/VibrationTable-fmi3.fmu.
fn fmi3_path(fmi2: &Path) -> PathBuf {
    let stem = fmi2.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "fmu".into());
    fmi2.with_file_name(format!("{stem}-fmi3.fmu"))
}

fn main() {
    if let Err(e) = run() {
        eprintln!("build_fmu: error: {e}");
        std::process::exit(1);
    }
}
