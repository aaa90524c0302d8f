//! documentation/index.html of the FMU: what the machine is, a sketch of the bodies and
//! coordinates, the equations with the corrections to the paper, every variable, the motor modes,
//! the solver, and the start-up plot, all generated from the code's own tables and a run of the
//! model, so the page cannot drift from the FMU it ships in.

use vibtable::model::{idx, Inputs, State, VibrationTable};
use vibtable::simulation::{Simulation, SolverSettings};
use vibtable::table::variables;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Sketch of the bodies and coordinates (not to scale; the eccentricity is exaggerated).
pub const SKETCH_SVG: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 520 360" width="520" height="360" role="img" aria-label="Sketch of the vibration table">
<defs><marker id="arr" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" markerHeight="7" orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="#333"/></marker></defs>
<rect x="0" y="330" width="520" height="30" fill="#ddd"/><text x="10" y="350" font-size="12">foundation</text>
<rect x="110" y="60" width="300" height="50" fill="#9cc3e6" stroke="#234"/><text x="120" y="80" font-size="14">working body m1, J1</text>
<circle cx="260" cy="85" r="3" fill="#000"/><text x="266" y="100" font-size="11">C1</text>
<g stroke="#555" fill="none" stroke-width="2">
<polyline points="150,110 150,130 140,140 160,160 140,180 160,200 150,210 150,330"/>
<polyline points="370,110 370,130 360,140 380,160 360,180 380,200 370,210 370,330"/></g>
<text x="72" y="215" font-size="12">cx, cy, mux, muy</text><text x="385" y="215" font-size="12">isolators</text>
<line x1="150" y1="300" x2="260" y2="300" stroke="#888" stroke-dasharray="4 3"/><text x="185" y="295" font-size="12">Hi3</text>
<line x1="260" y1="85" x2="260" y2="160" stroke="#888" stroke-dasharray="4 3"/><text x="266" y="130" font-size="12">H12</text>
<circle cx="260" cy="160" r="16" fill="#f4c28f" stroke="#642"/><text x="282" y="158" font-size="13">shaft m2, J2 (motor)</text>
<circle cx="272" cy="152" r="3" fill="#c00"/><text x="276" y="146" font-size="11" fill="#c00">eps</text>
<line x1="272" y1="152" x2="300" y2="270" stroke="#642" stroke-width="3"/>
<circle cx="300" cy="270" r="20" fill="#b5d99c" stroke="#363"/><text x="326" y="275" font-size="13">pendulum m3, J3</text>
<text x="275" y="215" font-size="12">H23</text>
<line x1="430" y1="85" x2="490" y2="85" stroke="#333" marker-end="url(#arr)"/><text x="470" y="78" font-size="13">x1</text>
<line x1="430" y1="85" x2="430" y2="35" stroke="#333" marker-end="url(#arr)"/><text x="436" y="42" font-size="13">y1</text>
<path d="M 95 70 A 30 30 0 0 1 95 100" fill="none" stroke="#333" marker-end="url(#arr)"/><text x="62" y="90" font-size="13">phi1</text>
<path d="M 236 170 A 26 26 0 1 1 244 182" fill="none" stroke="#333" marker-end="url(#arr)"/><text x="205" y="195" font-size="13">phi2</text>
<path d="M 330 240 A 40 40 0 0 1 318 262" fill="none" stroke="#333" marker-end="url(#arr)"/><text x="336" y="246" font-size="13">phi3</text>
</svg>"##;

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
        if sim.advance_to(k as f64 * step).is_err() {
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

fn variable_rows() -> String {
    rows_of(variables::variables())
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
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{model_identifier}: eccentric-pendulum vibration table FMU</title>
<style>body{{font-family:sans-serif;max-width:62em;margin:2em auto;padding:0 1em;line-height:1.45;color:#222}}
table{{border-collapse:collapse;font-size:0.9em}}td,th{{border:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}}
pre{{background:#f6f6f6;padding:0.6em;overflow-x:auto}}code{{font-size:0.95em}}h2{{border-bottom:1px solid #ddd}}</style></head>
<body>
<h1>{model_identifier}: eccentric-pendulum vibration table</h1>
<p>An FMI 2.0 FMU (Co-Simulation with its own Rosenbrock stepper, and Model Exchange) of the two-mass
above-resonance vibration table of Lanets, Dmytriv, Borovets, Derevenko and Horodetskyy,
<i>Analytical model of the two-mass above resonance system of the eccentric-pendulum type vibration
table</i>, Int. J. of Applied Mechanics and Engineering, 2020. Version {version}.</p>

<h2>The machine</h2>
<p>The working body (m1, J1) rests on two vibration isolators at &plusmn;Hi3 from its centre of mass
(stiffness cx, cy and viscous damping mux, muy each). An eccentric shaft (m2, J2 including the motor
rotor) turns in bearings H12 below the table's centre, driven by an induction motor; a pendulum
(m3, J3) hangs on the eccentric (eccentricity eps), its centre of mass H23 below it. The shaft runs
above the isolators' resonance, so the table oscillates with the shaft frequency (about 300 rad/s)
at amplitudes of a few tenths of a millimetre. Coordinates: table translation x1, y1 and rocking
phi1, absolute shaft angle phi2 (grows without bound), pendulum swing phi3.</p>
{sketch}

<h2>Equations</h2>
<p>Mass(q) q'' = rhs(q, q', M) with q = (x1, y1, phi1, phi2, phi3), from Lagrange's equations with
the paper's kinetic energy (2.10), potential (2.15), dissipation (2.18) and forces (2.20). With
m = m1 + k_load m_load + m2 + m3, m23 = m2 + m3, s2 = sin phi2, c2 = cos phi2:</p>
<pre>M11 = M22 = m          M13 = -m23 H12        M14 = m3 eps s2       M15 = m3 H23
M24 = -m3 eps c2       M33 = J1 + m23 H12^2  M34 = -m3 H12 eps s2  M35 = -m3 H12 H23
M44 = J2 + m3 eps^2    M45 = m3 H23 eps s2   M55 = J3 + m3 H23^2   M12 = M23 = M25 = 0
rhs1 = -2cx x1 - 2mux x1' - m3 eps phi2'^2 c2
rhs2 = -2cy y1 - 2muy y1' - m3 eps phi2'^2 s2
rhs3 =  m3 H12 eps phi2'^2 c2 - 2cy Hi3^2 phi1 - 2muy Hi3^2 phi1' - mu2 (phi1' - phi2') + Fg1
rhs4 =  M - mu2 (phi2' - phi1') - mu3 (phi2' - phi3') + Fg2
rhs5 = -m3 H23 eps phi2'^2 c2 - mu3 (phi3' - phi2') - m3 g H23 sin phi3</pre>
<p>Gravity: consistent (default, from the potential g (m2 y2 + m3 y3)): Fg1 = -(m2+m3) g H12 sin phi1,
Fg2 = -m3 g eps c2. With <code>gravity_as_printed</code> the paper's (2.20):
Fg1 = -m3 g H12 sin phi1 - m3 g eps c2 cos phi3, Fg2 = -m3 g eps c2 cos phi3 (no potential; m2 missing).</p>
<p>The centrifugal and Coriolis terms (the phi2'^2 terms above) are computed from the mass matrix
itself, c = M' q' - 1/2 d(q'^T M q')/dq. With <code>exact_kinematics</code> (beyond the paper) the mass
matrix is that of the un-linearised coordinates (2.3): M13 = -m23 H12 cos phi1, M23 = -m23 H12 sin phi1,
M15 = m3 H23 cos phi3, M25 = -m3 H23 sin phi3, M34 = m3 eps H12 sin(phi1 - phi2),
M35 = -m3 H12 H23 cos(phi1 + phi3), M45 = m3 eps H23 sin(phi2 + phi3), and c gains the terms in
phi1'^2 and phi3'^2.</p>
<h3>Corrections to the paper</h3>
<ul>
<li>The OCR of (2.21) dropped the double dots of the accelerations; restored, it is the system above.</li>
<li>The printed torque equation is dimensionally wrong (T_D M'' must be T_D^2 M''), singular at
phi2' = omega0 and, taken literally, unstable. The consistent model behind it is the first-order
rotor-flux equation used here (no singularity; zero initial state gives M(0) = M'(0) = 0).</li>
<li>The printed slip (omega0 - phi2')/omega0 means s_k = 1 and gives 284 rad/s instead of the
reported 305; the default s_k = 1/(omega_nom T_D) = 0.44232130219391363 gives 300.19 rad/s. s_k stays a parameter.</li>
<li>The isolator damping unit is N s/m (printed as N m/s).</li>
</ul>

<h2>Motor, supply and external drives</h2>
<p>A frequency converter sets the synchronous speed <code>omega0</code> (2 pi f for the 2-pole motor) and
the voltage ratio <code>u = u_supply</code> (1 rated, 0 off). The motor keeps its own constants: T_D, the
breakdown torque Mmax at rated flux and the critical slip frequency s_k omega_nom, with the fixed
parameter <code>omega_nom</code> (rated synchronous speed, 314 rad/s; model-notes 4b):</p>
<pre>psi    = u omega_nom / omega0                 stator flux ratio
a      = (omega0 - phi2') / (s_k omega_nom)   slip frequency / critical slip frequency
T_D X' = psi - X + a Y
T_D Y' =     - Y - a X
M      = -2 Mmax psi Y         steady state: M = 2 Mmax psi^2 a / (1 + a^2)</pre>
<table>
<tr><th>operation</th><th>omega0</th><th>u_supply</th><th>breakdown torque</th></tr>
<tr><td>rated supply (the paper)</td><td>314</td><td>1</td><td>Mmax at slip speed s_k omega_nom = 138.9 rad/s</td></tr>
<tr><td>V/f drive below rated frequency</td><td>2 pi f</td><td>omega0/omega_nom</td><td>Mmax at the same slip speed (psi = 1)</td></tr>
<tr><td>full voltage below rated frequency</td><td>2 pi f</td><td>1</td><td>Mmax psi^2, over-fluxed (psi &gt; 1)</td></tr>
<tr><td>field weakening above rated frequency</td><td>2 pi f</td><td>1</td><td>Mmax (omega_nom/omega0)^2</td></tr>
<tr><td>supply cut</td><td>any</td><td>0</td><td>none: torque zero at once, flux decays with T_D</td></tr>
</table>
<p>Set both inputs in one fmi2SetReal call when both change. A supply beyond twice rated flux
(psi &gt; 2) is refused: the model has no magnetic saturation. With <code>external_torque = true</code> the
input <code>M_ext</code> is the shaft torque and the built-in motor is off: connect a drive FMU's torque to
<code>M_ext</code> and feed it <code>phi2_dot</code> (and <code>phi2</code>); that is the way for a drive with its own
control or motor model. Inputs are held over a communication step, or
ramped with <code>fmi2SetRealInputDerivatives</code> (order 1); a changed input restarts the stepper's
error history (the step size carries over).
<code>m_load</code> and <code>k_load</code> are tunable: a load can be put on during the run.</p>

<h2>On a moving foundation</h2>
<p>The isolators stand on the foundation; a foundation or building model gives its motion under
them through six inputs (start 0: the fixed foundation of the paper): <code>x_found</code>,
<code>y_found</code>, <code>phi_found</code> and their rates <code>x_found_dot</code>, <code>y_found_dot</code>,
<code>phi_found_dot</code> (absolute coordinates like x1, y1, phi1; the rates are the foundation model's,
not differentiated here). The isolators act on the relative motion (model-notes 3b):</p>
<pre>rhs1 += 2cx x0 + 2mux x0'        rhs2 += 2cy y0 + 2muy y0'        rhs3 += 2cy Hi3^2 phi0 + 2muy Hi3^2 phi0'
F_found_x = 2cx (x1 - x0) + 2mux (x1' - x0')      F_found_y = 2cy (y1 - y0) + 2muy (y1' - y0')
M_found   = 2cy Hi3^2 (phi1 - phi0) + 2muy Hi3^2 (phi1' - phi0')</pre>
<p>Connect the foundation's x, y, phi and rates to these inputs and <code>F_found_x</code>,
<code>F_found_y</code>, <code>M_found</code> to its load inputs. The loads depend on the base motion without
delay (declared in ModelStructure); a foundation without mass that feeds its motion through
directly closes an algebraic loop, which the master breaks by its communication step.</p>

<h2>In a plant: companion FMUs and SSP packages</h2>
<p>The same release builds the table's partners as FMUs of their own from this same library (it
picks the model by the archive's GUID): <code>InductionMotorDrive</code> (this motor with the shaft
speed and the supply as inputs, torque out, and a load torque step), <code>FrequencyConverter</code>
(V/f with a PI speed controller, ramp limit and anti-windup), <code>Foundation</code> (the block on
soil above) and <code>AmplitudeController</code> (the outer loop that sets the converter's speed for a
target acceleration amplitude). Two SSP 1.0 packages put them together:
<code>VibrationTablePlant-drive.ssp</code> (this FMU with <code>external_torque = true</code>, the drive and
the converter: start-up to 290 rad/s, a 1.5 N m load from 4 s) and
<code>VibrationTablePlant-foundation.ssp</code> (this FMU on the foundation, both ways). Open one in any
SSP 1.0 tool: OMEdit (<i>File &gt; Open Model</i>, then <i>Simulate</i>), OMSimulator
(<code>oms.importFile(...)</code>), Ecos (<code>EcosSimulation(ssp_path=...)</code>, <code>init(0, "default")</code>:
every parameter set is named <code>default</code>) or libcosim (<code>CosimExecution.from_ssp_file</code>), with a
communication step of 1e-3 s or less. The packages sit beside this FMU in the build's
<code>out/</code> folder; the archive itself carries only this FMU.</p>

<h2>Solver</h2>
<p>Adaptive Rosenbrock method, Rodas5P by default (order 5(4), 8 stages, dense output of order 4;
Steinebach 2023), or Rodas4 / Rodas4P (Hairer and Wanner) with <code>solver_method</code> 1 / 2, or
<code>auto</code> (3): the explicit DOP853 (order 8) while the problem is not stiff, switching to Rodas5P
where it is (at the paper's parameters it is not, and <code>auto</code> is the fastest). Exact
Jacobian of the mechanics and the motor; the time-derivative term carries ramped inputs. Error
control per component with weights tol (nominal + |y|), nominals at the amplitudes of the running
table; the shaft angle is weighted absolutely (tol &times; 1 rad), since it grows without bound.
The tolerance comes from fmi2SetupExperiment (FMI 3.0: fmi3EnterInitializationMode), else the
parameter <code>tolerance</code> (1e-6). Steps land
exactly on every communication point and the step size carries over; with
<code>interpolate_communication_points</code> the stepper takes its natural steps and answers at
communication points from its dense output. The counters <code>solver_*</code> report its work.</p>

<h2>Start-up from rest</h2>
<p>The paper's experiment (default parameters, all states zero, motor on at t = 0), computed by
this model when the FMU was packaged. Steady operation: shaft speed 300.19 rad/s, vertical
amplitude 0.3225 mm, horizontal 0.0949 mm, rocking 2.166e-4 rad, overload 2.96 g.</p>
{plot}

<h2>FMI 2.0 and FMI 3.0</h2>
<p>The same library, instance core and stepper ship in two archives: <code>VibrationTable.fmu</code>
(FMI 2.0: <code>binaries/linux64</code>, <code>win64</code>, <code>darwin64</code>) and
<code>VibrationTable-fmi3.fmu</code> (FMI 3.0: <code>binaries/x86_64-linux</code>, <code>x86_64-windows</code>,
<code>x86_64-darwin</code>, <code>aarch64-darwin</code>), both with Co-Simulation and Model Exchange; their
results agree bit for bit. Take FMI 3.0 where the tool reads it; FMI 2.0 for older tools and where
the master ramps inputs (FMI 3.0 has no input derivatives).</p>
<table><tr><th>FMI 2.0</th><th>FMI 3.0</th></tr>
<tr><td>fmi2Instantiate</td><td>fmi3InstantiateCoSimulation (eventModeUsed false, no intermediate variables) / fmi3InstantiateModelExchange</td></tr>
<tr><td>fmi2SetupExperiment + fmi2EnterInitializationMode</td><td>fmi3EnterInitializationMode (tolerance, start and stop time)</td></tr>
<tr><td>fmi2GetReal / fmi2SetReal</td><td>fmi3GetFloat64 / fmi3SetFloat64; <code>time</code> is 76 (every value reference is the same in both archives and unique across types)</td></tr>
<tr><td>fmi2GetInteger / fmi2SetInteger</td><td>fmi3GetInt32 (<code>solver_method</code>), fmi3GetUInt64 (the counters)</td></tr>
<tr><td>fmi2GetBoolean / fmi2SetBoolean</td><td>fmi3GetBoolean / fmi3SetBoolean</td></tr>
<tr><td>fmi2DoStep; fmi2GetRealStatus(fmi2LastSuccessfulTime)</td><td>fmi3DoStep with its out-arguments; a failed step is fmi3Discard with the FMU as before the call</td></tr>
<tr><td>fmi2SetRealInputDerivatives</td><td>none in FMI 3.0: inputs are held over a step</td></tr>
<tr><td>fmi2GetRealOutputDerivatives</td><td>fmi3GetOutputDerivatives (order 1)</td></tr>
<tr><td>fmi2GetDirectionalDerivative</td><td>fmi3GetDirectionalDerivative, fmi3GetAdjointDerivative (its transpose)</td></tr>
<tr><td>fmi2GetFMUstate ... fmi2DeSerializeFMUstate</td><td>fmi3GetFMUState ... fmi3DeserializeFMUState (the same bytes)</td></tr>
<tr><td>fmi2NewDiscreteStates, fmi2GetDerivatives</td><td>fmi3UpdateDiscreteStates, fmi3GetContinuousStateDerivatives</td></tr>
</table>
<p>Not offered in FMI 3.0 (answered with fmi3Error and the reason): Scheduled Execution (its
instantiation returns NULL), Event Mode in Co-Simulation (<code>hasEventMode="false"</code>),
intermediate update, Configuration Mode (no structural parameters), clocks, and variable
dependencies at run time (they are in the model description).</p>

<h2>Variables</h2>
<table><tr><th>name</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>description</th></tr>
{rows}</table>

<h2>Reference results</h2>
<p><code>extra/org.fmi-standard.fmi-ls-ref/</code> holds the reference result of the default experiment
(<code>{model_identifier}_ref.csv</code>, settings in <code>{model_identifier}_ref.opt</code>), computed at tolerance
1e-10, for importers to compare against.</p>
<p>Generated by vibtable-fmu {version}.</p>
</body></html>
"#,
        sketch = SKETCH_SVG,
        rows = variable_rows(),
        version = env!("CARGO_PKG_VERSION"),
    )
}

/// A companion FMU's documentation page: what it is, its equations (the module documentation of
/// its model, where they are written once), how it connects to the table, and its variables.
pub fn component_html(kind: vibtable::companions::Kind) -> String {
    let model = kind.model();
    let id = model.identifier();
    let equations = match kind {
        vibtable::companions::Kind::Drive => vibtable::companions::drive::EQUATIONS,
        vibtable::companions::Kind::Converter => vibtable::companions::converter::EQUATIONS,
        vibtable::companions::Kind::Foundation => vibtable::companions::foundation::EQUATIONS,
        vibtable::companions::Kind::Amplitude => vibtable::companions::amplitude::EQUATIONS,
    };
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{id}: a companion of the vibration-table FMU</title>
<style>body{{font-family:sans-serif;max-width:62em;margin:2em auto;padding:0 1em;line-height:1.45;color:#222}}
table{{border-collapse:collapse;font-size:0.9em}}td,th{{border:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}}
pre{{background:#f6f6f6;padding:0.6em;overflow-x:auto}}h2{{border-bottom:1px solid #ddd}}</style></head>
<body>
<h1>{id}</h1>
<p>{description}. Version {version}, from the same library as the VibrationTable FMU (one shared
library answers every model identifier of the plant; it picks the model by this archive's GUID).
FMI 2.0 and FMI 3.0, Co-Simulation (its own Rodas5P stepper, inputs held over a communication
step) and Model Exchange.</p>
<h2>Equations</h2>
<pre>{equations}</pre>
<h2>In a plant</h2>
<p>The SSP 1.0 packages <code>VibrationTablePlant-drive.ssp</code> (table, drive, converter) and
<code>VibrationTablePlant-foundation.ssp</code> (table, foundation), which the same build writes, connect
this FMU as the connections above say. Open one in any SSP 1.0 tool (OMEdit: <i>File &gt; Open
Model</i>; Ecos: <code>init(0, "default")</code>, the name of every parameter set; libcosim:
<code>from_ssp_file</code>) with a communication step of 1e-3 s or less.</p>
<h2>Variables</h2>
<table><tr><th>name</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>description</th></tr>
{rows}</table>
</body></html>
"#,
        description = escape(model.description()),
        version = env!("CARGO_PKG_VERSION"),
        equations = escape(equations),
        rows = rows_of(kind.variables()),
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
