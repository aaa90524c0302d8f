//! documentation/index.html of the FMU: what the machine is, a sketch of the bodies and
//! coordinates, the equations with the corrections to the paper, every variable, the motor modes,
//! the solver, and the start-up plot, all generated from the code's own tables and a run of the
//! model, so the page cannot drift from the FMU it ships in.

use vibtable::companions::Kind;
use vibtable::model::{idx, Inputs, State, VibrationTable};
use vibtable::simulation::{Simulation, SolverSettings};
use vibtable::table::variables;

/// A page template (build_fmu/pages/) with each `{{name}}` replaced by its value.
fn fill(template: &str, values: &[(&str, &str)]) -> String {
    let page =
        values.iter().fold(template.to_string(), |page, (name, value)| page.replace(&format!("{{{{{name}}}}}"), value));
    assert!(!page.contains("{{"), "a placeholder of the page template has no value");
    page
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Sketch of the bodies and coordinates (not to scale; the eccentricity is exaggerated).
pub const SKETCH_SVG: &str = include_str!("pages/sketch.svg");

/// A start-up run sampled for the plot: (t, [x1, y1, phi1, phi2, phi3, phi2_dot]).
pub fn startup_samples(step: f64) -> Vec<(f64, [f64; 6])> {
    let mut sim =
        Simulation::new(VibrationTable::default(), Inputs::default(), &SolverSettings::default(), 0.0, State::zeros());
    let sample = |s: &Simulation| {
        let y = s.state();
        (s.time(), [y[idx::X1], y[idx::Y1], y[idx::PHI1], y[idx::PHI2], y[idx::PHI3], y[idx::PHI2_DOT]])
    };
    let mut out = vec![sample(&sim)];
    let n = (2.0 / step).round() as usize;
    for k in 1..=n {
        if sim.run_to(k as f64 * step).is_err() {
            break;
        }
        out.push(sample(&sim));
    }
    out
}

/// Six stacked panels like the paper's Figure 4: the five coordinates and the shaft speed.
pub fn startup_svg(samples: &[(f64, [f64; 6])]) -> String {
    let panels = [
        ("x1 [mm]", 1e3),
        ("y1 [mm]", 1e3),
        ("phi1 [1e-4 rad]", 1e4),
        ("phi2 [rad]", 1.0),
        ("phi3 [1e-3 rad]", 1e3),
        ("phi2' [rad/s]", 1.0),
    ];
    let (w, ph, left, top) = (640.0, 90.0, 70.0, 10.0);
    let height = top + panels.len() as f64 * (ph + 14.0) + 30.0;
    let t_end = samples.last().map(|s| s.0).unwrap_or(2.0);
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {} {height}\" width=\"{}\" height=\"{height}\" \
         role=\"img\" aria-label=\"Start-up transient\" font-family=\"sans-serif\" font-size=\"11\">\n",
        w + left + 10.0,
        w + left + 10.0
    );
    for (p, (label, scale)) in panels.iter().enumerate() {
        let y0 = top + p as f64 * (ph + 14.0);
        let values: Vec<f64> = samples.iter().map(|s| s.1[p] * scale).collect();
        let (lo, hi) = values.iter().fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
        let span = if hi > lo { hi - lo } else { 1.0 };
        let mut points = String::new();
        for (s, v) in samples.iter().zip(&values) {
            let x = left + s.0 / t_end * w;
            let y = y0 + ph - (v - lo) / span * ph;
            points += &format!("{x:.1},{y:.1} ");
        }
        svg += &format!(
            "<rect x=\"{left}\" y=\"{y0}\" width=\"{w}\" height=\"{ph}\" fill=\"none\" stroke=\"#bbb\"/>\n\
             <polyline fill=\"none\" stroke=\"#1f5fa8\" stroke-width=\"0.7\" points=\"{points}\"/>\n\
             <text x=\"4\" y=\"{:.1}\">{}</text><text x=\"4\" y=\"{:.1}\" fill=\"#666\">{hi:.3}</text>\
             <text x=\"4\" y=\"{:.1}\" fill=\"#666\">{lo:.3}</text>\n",
            y0 + ph / 2.0,
            escape(label),
            y0 + 10.0,
            y0 + ph
        );
    }
    let axis_y = height - 14.0;
    for k in 0..=4 {
        let t = k as f64 * t_end / 4.0;
        svg +=
            &format!("<text x=\"{:.1}\" y=\"{axis_y}\" text-anchor=\"middle\">{t:.1} s</text>\n", left + t / t_end * w);
    }
    svg += "</svg>";
    svg
}

fn rows_of(vars: &[variables::Variable]) -> String {
    let mut rows = String::new();
    for v in vars {
        rows += &format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(v.name),
            v.causality.name(),
            v.variability.name(),
            escape(v.unit),
            v.start_text().unwrap_or_else(|| "-".into()),
            escape(v.description)
        );
    }
    rows
}

/// The complete page.
pub fn index_html(model_identifier: &str) -> String {
    let plot = startup_svg(&startup_samples(2e-3));
    fill(
        include_str!("pages/table.html"),
        &[
            ("model_identifier", model_identifier),
            ("sketch", SKETCH_SVG.trim_end()),
            ("rows", &rows_of(variables::variables())),
            ("version", env!("CARGO_PKG_VERSION")),
            ("plot", &plot),
        ],
    )
}

/// A companion FMU's documentation page: what it is, its equations and how it connects to the
/// table (build_fmu/pages/equations/, beside the page's template), and its variables.
pub fn component_html(kind: Kind) -> String {
    let model = kind.model();
    let id = model.interface().identifier;
    let equations = match kind {
        Kind::Drive => include_str!("pages/equations/InductionMotorDrive.txt"),
        Kind::Converter => include_str!("pages/equations/FrequencyConverter.txt"),
        Kind::Foundation => include_str!("pages/equations/Foundation.txt"),
        Kind::Amplitude => include_str!("pages/equations/AmplitudeController.txt"),
    };
    fill(
        include_str!("pages/companion.html"),
        &[
            ("id", id),
            ("description", &escape(model.interface().description)),
            ("version", env!("CARGO_PKG_VERSION")),
            ("equations", &escape(equations)),
            ("rows", &rows_of(kind.variables())),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn page_has_the_sections_and_every_variable() {
        let page = index_html("VibrationTable");
        for heading in [
            "<h2>The machine</h2>",
            "<h2>Equations</h2>",
            "<h2>In a plant: companion FMUs and SSP packages</h2>",
            "<h2>Solver</h2>",
            "<h2>FMI 2.0 and FMI 3.0</h2>",
            "<h2>Variables</h2>",
        ] {
            assert!(page.contains(heading), "{heading}");
        }
        for v in variables::variables() {
            assert!(page.contains(&format!("<code>{}</code>", v.name)), "{}", v.name);
        }
        assert_eq!(page.matches("<svg").count(), 2);
        // The in-archive page stays self-contained (issue 23): no link out of the archive (the
        // manual lives beside the FMU, in out/book/), no resource loaded from anywhere.
        assert!(!page.contains("href=") && !page.contains("src="), "links or loads something");
    }

    #[test]
    fn every_companion_page_lists_its_variables_and_links_nowhere() {
        for kind in vibtable::companions::KINDS {
            let page = component_html(kind);
            for v in kind.variables() {
                assert!(page.contains(&format!("<code>{}</code>", v.name)), "{}", v.name);
            }
            assert!(page.contains("<h2>Equations</h2>") && page.contains("<h2>In a plant</h2>"));
            assert!(!page.contains("href=") && !page.contains("src=\"http"), "self-contained");
        }
    }
}
