//! Physical parameters of the vibration table (model-notes section 2, the paper's section 3.1).
//!
//! One macro invocation declares each parameter once: the struct field, its default, unit,
//! description and admissible range. The FMI variable table and the modelDescription.xml read
//! [`PARAMETERS`], so a parameter added here appears everywhere with the same name and unit.

/// Admissible range of a parameter: `lower <= value <= upper`, with `lower` excluded when
/// `lower_open` (a mass must be positive, a stiffness may be zero).
#[derive(Debug, Clone, Copy)]
pub struct Range {
    pub lower: f64,
    pub lower_open: bool,
    pub upper: f64,
}

impl Range {
    pub fn contains(&self, value: f64) -> bool {
        value.is_finite()
            && value <= self.upper
            && if self.lower_open { value > self.lower } else { value >= self.lower }
    }

    /// Why `name = value` is refused, in words a user reads: "must be positive" where the
    /// range has no upper bound (f64::MAX as a bound says nothing, printed it is 309 digits).
    pub fn refusal(&self, name: &str, value: f64) -> String {
        if !value.is_finite() {
            return format!("{name} = {value} is not a finite number");
        }
        let lower = if self.lower_open { "(" } else { "[" };
        match (self.upper == f64::MAX, self.lower == 0.0, self.lower_open) {
            (true, true, true) => format!("{name} = {value} is outside its admissible range: it must be positive"),
            (true, true, false) => format!("{name} = {value} is outside its admissible range: it must not be negative"),
            (true, _, true) => {
                format!("{name} = {value} is outside its admissible range: it must exceed {}", self.lower)
            }
            (true, _, false) => {
                format!("{name} = {value} is outside its admissible range: it must be at least {}", self.lower)
            }
            (false, ..) => {
                format!("{name} = {value} is outside its admissible range {lower}{}, {}]", self.lower, self.upper)
            }
        }
    }
}

/// Strictly positive, finite.
const POSITIVE: Range = Range { lower: 0.0, lower_open: true, upper: f64::MAX };
/// Zero or positive, finite.
const NON_NEGATIVE: Range = Range { lower: 0.0, lower_open: false, upper: f64::MAX };
/// A share between 0 and 1.
const SHARE: Range = Range { lower: 0.0, lower_open: false, upper: 1.0 };

/// Description of one real parameter, for tables, validation and documentation.
#[derive(Debug)]
pub struct ParamInfo {
    pub name: &'static str,
    pub default: f64,
    pub unit: &'static str,
    pub description: &'static str,
    pub range: Range,
    pub get: fn(&Params) -> f64,
    pub set: fn(&mut Params, f64),
}

macro_rules! declare_params {
    ($($name:ident = $default:expr, $unit:expr, $range:expr, $desc:expr;)*) => {
        /// The real parameters of the model. Field names are the paper's symbols.
        #[allow(non_snake_case)]
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct Params {
            $(#[doc = $desc] pub $name: f64,)*
            /// Use the paper's printed gravity terms (2.20) instead of the consistent ones.
            pub gravity_as_printed: bool,
            /// Shaft driven by the input torque `M_ext` instead of the built-in induction motor.
            pub external_torque: bool,
            /// Un-linearised kinematics (2.3) instead of the small-angle mass matrix.
            pub exact_kinematics: bool,
        }

        impl Default for Params {
            fn default() -> Self {
                Params { $($name: $default,)* gravity_as_printed: false, external_torque: false, exact_kinematics: false }
            }
        }

        /// Every real parameter, in declaration order.
        pub const PARAMETERS: &[ParamInfo] = &[
            $(ParamInfo {
                name: stringify!($name),
                default: $default,
                unit: $unit,
                description: $desc,
                range: $range,
                get: |p| p.$name,
                set: |p, v| p.$name = v,
            },)*
        ];
    };
}

declare_params! {
    cx = 17500.0, "N/m", NON_NEGATIVE, "Horizontal stiffness of each of the two vibration isolators";
    cy = 22500.0, "N/m", NON_NEGATIVE, "Vertical stiffness of each of the two vibration isolators";
    mux = 15000.0, "N.s/m", NON_NEGATIVE, "Horizontal viscous damping of each isolator";
    muy = 15000.0, "N.s/m", NON_NEGATIVE, "Vertical viscous damping of each isolator";
    mu2 = 0.007, "N.m.s/rad", NON_NEGATIVE, "Bearing friction between table and eccentric shaft";
    mu3 = 0.0035, "N.m.s/rad", NON_NEGATIVE, "Bearing friction between eccentric shaft and pendulum";
    eps = 0.001, "m", NON_NEGATIVE, "Eccentricity of the shaft";
    H12 = 0.125, "m", NON_NEGATIVE, "Distance from the table's centre of mass down to the shaft axis";
    H23 = 0.41, "m", NON_NEGATIVE, "Distance from the eccentric down to the pendulum's centre of mass";
    Hi3 = 0.32, "m", NON_NEGATIVE, "Horizontal distance of each isolator from the table's centre of mass";
    m1 = 293.0, "kg", POSITIVE, "Mass of the working body (table) without load";
    m2 = 20.0, "kg", POSITIVE, "Mass of the eccentric shaft";
    m3 = 153.8, "kg", POSITIVE, "Mass of the pendulum";
    J1 = 13.54, "kg.m2", POSITIVE, "Moment of inertia of the working body";
    J2 = 0.03, "kg.m2", POSITIVE, "Moment of inertia of the shaft including the motor rotor";
    J3 = 7.8, "kg.m2", POSITIVE, "Moment of inertia of the pendulum";
    g = 9.81, "m/s2", POSITIVE, "Gravitational acceleration";
    Mmax = 18.7, "N.m", NON_NEGATIVE, "Breakdown (maximum) torque of the induction motor";
    T_D = 0.0072, "s", POSITIVE, "Electromagnetic time constant of the motor";
    // model-notes 4b: 1/(omega_nom T_D) = 1/(314 * 0.0072) to full double precision.
    s_k = 0.44232130219391363, "1", POSITIVE, "Critical slip of the motor (Kloss) at rated frequency; default 1/(omega_nom*T_D)";
    m_load = 0.0, "kg", NON_NEGATIVE, "Mass of the load on the table";
    k_load = 1.0, "1", SHARE, "Share of the load mass that moves with the table";
    omega_nom = 314.0, "rad/s", POSITIVE, "Rated synchronous speed of the motor (rated supply frequency times 2 pi for 2 poles): s_k, Mmax and the rated flux refer to it";
}

impl Params {
    /// Mass that moves with the table: m1 + k_load * m_load (the paper's section 3.2).
    pub fn table_mass(&self) -> f64 {
        self.m1 + self.k_load * self.m_load
    }

    /// The first parameter outside its admissible range, with a readable reason.
    pub fn validate(&self) -> Result<(), String> {
        for info in PARAMETERS {
            let value = (info.get)(self);
            if !info.range.contains(value) {
                return Err(format!("parameter {}", info.range.refusal(info.name, value)));
            }
        }
        Ok(())
    }

    pub fn find(name: &str) -> Option<&'static ParamInfo> {
        PARAMETERS.iter().find(|info| info.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_papers_values_and_valid() {
        let p = Params::default();
        assert_eq!(p.cx, 17500.0);
        assert_eq!(p.m3, 153.8);
        assert!(p.validate().is_ok());
        // s_k default is 1/(omega_nom T_D) with omega_nom = 314 (model-notes 4b), to the last bit
        // (one rounding of the division apart at most), and the digits.
        assert_eq!(p.omega_nom, 314.0);
        assert!((p.s_k - 1.0 / (314.0 * p.T_D)).abs() <= f64::EPSILON * p.s_k);
        assert_eq!(p.s_k.to_string(), "0.44232130219391363");
    }

    #[test]
    fn validation_names_the_bad_parameter() {
        let p = Params { m2: 0.0, ..Params::default() };
        let err = p.validate().unwrap_err();
        assert!(err.contains("m2"), "{err}");
        let p = Params { cy: f64::NAN, ..Params::default() };
        assert!(p.validate().unwrap_err().contains("cy"));
        let p = Params { k_load: 1.5, ..Params::default() };
        assert!(p.validate().unwrap_err().contains("k_load"));
    }

    #[test]
    fn table_lookup_reads_and_writes_fields() {
        let mut p = Params::default();
        let info = Params::find("Hi3").unwrap();
        (info.set)(&mut p, 0.5);
        assert_eq!(p.Hi3, 0.5);
        assert_eq!((info.get)(&p), 0.5);
        assert!(Params::find("nonexistent").is_none());
    }
}
