//! The manual (docs/book, mdBook): the files build_fmu generates into its source, and its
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

/// Writes `text` to `path` unless it already holds exactly that (a committed generated file
/// changes only when its content does).
pub fn write_if_changed(path: &Path, text: &str) -> Result<(), String> {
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

/// The mdBook executable: $MDBOOK, else `mdbook` on PATH, else cargo's bin directory.
fn mdbook() -> PathBuf {
    if let Some(p) = std::env::var_os("MDBOOK") {
        return PathBuf::from(p);
    }
    let on_path = std::env::var_os("PATH")
        .map(|paths| std::env::split_paths(&paths).map(|d| d.join("mdbook")).find(|p| p.is_file()))
        .unwrap_or_default();
    on_path.unwrap_or_else(|| {
        let home = std::env::var_os("CARGO_HOME")
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")))
            .unwrap_or_default();
        home.join("bin").join("mdbook")
    })
}

/// Renders docs/book into `dest` (replaced) with the pinned mdBook; a book that mdBook reports
/// warnings or errors for is an error.
pub fn render(root: &Path, dest: &Path) -> Result<Rendered, String> {
    let exe = mdbook();
    let version = match Command::new(&exe).arg("--version").output() {
        Ok(out) if out.status.success() => String::from_utf8_lossy(&out.stdout).trim().to_string(),
        _ => {
            return Ok(Rendered::Skipped(format!(
                "mdBook {MDBOOK_VERSION} not found (`bash scripts/setup_book.sh` installs it)"
            )))
        }
    };
    if version != format!("mdbook v{MDBOOK_VERSION}") {
        return Ok(Rendered::Skipped(format!(
            "{} is {version}, the book is written for mdBook {MDBOOK_VERSION} (`bash scripts/setup_book.sh`)",
            exe.display()
        )));
    }
    if dest.exists() {
        std::fs::remove_dir_all(dest).map_err(|e| format!("removing {}: {e}", dest.display()))?;
    }
    let out = Command::new(&exe)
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
