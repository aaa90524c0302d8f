//! The manual (docs/book, mdBook): where build_fmu writes into its source, and its
//! rendering into out/book/ when the pinned mdBook is installed (`bash scripts/setup_book.sh`).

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

/// Where mdBook may be: $MDBOOK, `mdbook` on PATH, cargo's bin directory (where
/// scripts/setup_book.sh installs it), in this order.
fn candidates() -> Vec<PathBuf> {
    let mut found: Vec<PathBuf> = std::env::var_os("MDBOOK").map(PathBuf::from).into_iter().collect();
    if let Some(paths) = std::env::var_os("PATH") {
        found.extend(std::env::split_paths(&paths).map(|d| d.join("mdbook")).filter(|p| p.is_file()));
    }
    let cargo_home = std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")));
    found.extend(cargo_home.map(|h| h.join("bin").join("mdbook")));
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
        candidates().into_iter().filter_map(|exe| version_of(&exe).map(|v| (exe, v))).collect();
    let Some((exe, _)) = found.iter().find(|(_, v)| *v == wanted) else {
        return Ok(Rendered::Skipped(match found.first() {
            Some((exe, v)) => format!(
                "{} is {v}, the book is written for mdBook {MDBOOK_VERSION} (`bash scripts/setup_book.sh`)",
                exe.display()
            ),
            None => format!("mdBook {MDBOOK_VERSION} not found (`bash scripts/setup_book.sh` installs it)"),
        }));
    };
    if dest.exists() {
        std::fs::remove_dir_all(dest).map_err(|e| format!("removing {}: {e}", dest.display()))?;
    }
    let out = Command::new(exe)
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
