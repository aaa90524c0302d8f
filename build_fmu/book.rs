//! The manual (docs/book, mdBook): where build_fmu writes into its source, and its
//! rendering into out/book/ when the pinned mdBook, the mdbook-katex preprocessor and KaTeX's
//! stylesheet are installed (`bash scripts/setup_book.sh`).

use std::path::{Path, PathBuf};
use std::process::Command;

/// The mdBook release the book is written for and tested with (scripts/setup_book.sh pins it).
pub const MDBOOK_VERSION: &str = "0.5.4";

/// The main job's figure table, included by the book's chapter on the model.
pub const MAIN_JOB_FIGURES: &str = "docs/book/src/generated/main_job.txt";

pub enum Rendered {
    /// The rendered book's front page.
    Book(PathBuf),
    /// Why the book was not rendered (no mdBook, or another version).
    Skipped(String),
}

/// Cargo's bin directory, where scripts/setup_book.sh installs mdBook and mdbook-katex.
fn cargo_bin() -> Option<PathBuf> {
    std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")))
        .map(|h| h.join("bin"))
}

/// Where the program `name` may be: ($MDBOOK for mdBook,) on PATH, cargo's bin directory.
fn candidates(name: &str) -> Vec<PathBuf> {
    let mut found: Vec<PathBuf> =
        std::env::var_os("MDBOOK").filter(|_| name == "mdbook").map(PathBuf::from).into_iter().collect();
    if let Some(paths) = std::env::var_os("PATH") {
        found.extend(std::env::split_paths(&paths).map(|d| d.join(name)).filter(|p| p.is_file()));
    }
    found.extend(cargo_bin().map(|b| b.join(name)).filter(|p| p.is_file()));
    found
}

fn version_of(exe: &Path) -> Option<String> {
    let out = Command::new(exe).arg("--version").output().ok()?;
    out.status.success().then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// Renders docs/book into `dest` (replaced) with the pinned mdBook; a book that mdBook reports
/// warnings or errors for is an error.
pub fn render(root: &Path, dest: &Path) -> Result<Rendered, String> {
    let wanted = format!("mdbook v{MDBOOK_VERSION}");
    let found: Vec<(PathBuf, String)> =
        candidates("mdbook").into_iter().filter_map(|exe| version_of(&exe).map(|v| (exe, v))).collect();
    let Some((exe, _)) = found.iter().find(|(_, v)| *v == wanted) else {
        return Ok(Rendered::Skipped(match found.first() {
            Some((exe, v)) => format!(
                "{} is {v}, the book is written for mdBook {MDBOOK_VERSION} (`bash scripts/setup_book.sh`)",
                exe.display()
            ),
            None => format!("mdBook {MDBOOK_VERSION} not found (`bash scripts/setup_book.sh` installs it)"),
        }));
    };
    // The equations' preprocessor (mdBook runs it by name, from PATH) and KaTeX's stylesheet.
    let Some(katex) = candidates("mdbook-katex").into_iter().next() else {
        return Ok(Rendered::Skipped("mdbook-katex not found (`bash scripts/setup_book.sh` installs it)".into()));
    };
    if !root.join("docs/book/src/katex/katex.css").is_file() {
        return Ok(Rendered::Skipped(
            "KaTeX's stylesheet is not in docs/book/src/katex/ (`bash scripts/setup_book.sh` copies it)".into(),
        ));
    }
    let mut path = vec![katex.parent().unwrap_or(Path::new(".")).to_path_buf()];
    path.extend(std::env::var_os("PATH").iter().flat_map(std::env::split_paths));
    let path = std::env::join_paths(path).map_err(|e| format!("PATH: {e}"))?;
    if dest.exists() {
        std::fs::remove_dir_all(dest).map_err(|e| format!("removing {}: {e}", dest.display()))?;
    }
    let out = Command::new(exe)
        .env("PATH", path)
        .arg("build")
        .arg(root.join("docs/book"))
        .arg("--dest-dir")
        .arg(dest)
        .output()
        .map_err(|e| format!("running {}: {e}", exe.display()))?;
    let log = String::from_utf8_lossy(&out.stderr);
    let complaints: Vec<&str> = log.lines().filter(|l| l.contains("WARN") || l.contains("ERROR")).collect();
    if !out.status.success() || !complaints.is_empty() {
        return Err(format!("mdbook build docs/book failed or warned:\n{log}"));
    }
    Ok(Rendered::Book(dest.join("index.html")))
}
