"""Independent implementations of the vibration-table equations, written with numpy from
`model-notes.md` and the paper, not from the Rust code, for reference runs with scipy.

Two derivations:
- `rhs_factory`: the notes' equations as printed there (section 3, small-angle mass matrix and
  right-hand side term by term; gravity consistent or as printed (2.20)).
- `rhs_lagrange`: the same mechanics derived afresh from the bodies' positions (2.3) (or their
  small-angle form (2.4)): point masses m2, m3 with position Jacobians J_i(q), so that
  Mass = sum m_i J_i' J_i + diag(J1, J2, J3) and the velocity terms are sum m_i J_i' c_i, with
  c_i = d^2 r_i/dt^2 at zero acceleration (Lagrange's equations for a sum of particle kinetic
  energies). This covers the exact kinematics (`exact_kinematics`), which the notes only sketch.
Both use the motor of notes 4b: psi = u omega_nom/omega0, a = (omega0 - phi2')/(s_k omega_nom).
"""

import numpy as np

DEFAULTS = dict(
    cx=17500.0, cy=22500.0, mux=15000.0, muy=15000.0, mu2=0.007, mu3=0.0035, eps=0.001,
    H12=0.125, H23=0.41, Hi3=0.32, m1=293.0, m2=20.0, m3=153.8, J1=13.54, J2=0.03, J3=7.8,
    g=9.81, Mmax=18.7, T_D=0.0072, s_k=1.0 / (314.0 * 0.0072), m_load=0.0, k_load=1.0,
    omega_nom=314.0, omega0=314.0, u_supply=1.0, gravity_as_printed=False, exact_kinematics=False,
)


def _parameters(overrides):
    unknown = set(overrides) - set(DEFAULTS)
    if unknown:
        raise KeyError(f"not a reference-model parameter: {sorted(unknown)}")
    return dict(DEFAULTS, **overrides)


def _motor(p, dphi2, X, Y):
    """Notes 4b: torque and flux rates."""
    psi = p["u_supply"] * p["omega_nom"] / p["omega0"]
    a = (p["omega0"] - dphi2) / (p["s_k"] * p["omega_nom"])
    torque = -2.0 * p["Mmax"] * psi * Y
    return torque, (psi - X + a * Y) / p["T_D"], (-Y - a * X) / p["T_D"]


def _gravity_as_printed(p, m3, phi1, c2, phi3):
    """(2.20) as printed: (Fg1, Fg2); the pendulum's own term is the same in both versions."""
    g, eps, H12 = p["g"], p["eps"], p["H12"]
    return (-m3 * g * H12 * np.sin(phi1) - m3 * g * eps * c2 * np.cos(phi3),
            -m3 * g * eps * c2 * np.cos(phi3))


def rhs_factory(**overrides):
    """Notes section 3 as printed there (small-angle kinematics only)."""
    table = _table_factory(**overrides)
    fixed = np.zeros(6)
    return lambda t, y: table(y, fixed)


def _table_factory(**overrides):
    """The table of notes section 3 on a foundation moving with base = (x0, y0, phi0, x0', y0',
    phi0'): notes 3b's terms added to rhs1..rhs3 as printed there."""
    p = _parameters(overrides)
    if p["exact_kinematics"]:
        raise ValueError("rhs_factory is the small-angle model; use rhs_lagrange")
    m1 = p["m1"] + p["k_load"] * p["m_load"]
    m2, m3, eps, H12, H23, Hi3, g = p["m2"], p["m3"], p["eps"], p["H12"], p["H23"], p["Hi3"], p["g"]
    m23 = m2 + m3
    m = m1 + m23

    def rhs(y, base, supply=None, load=0.0):
        """`supply`: (omega0, u_supply) when a converter sets them, else the parameters';
        `load`: a load torque on the shaft."""
        x1, y1, phi1, phi2, phi3 = y[0:5]
        dx1, dy1, dphi1, dphi2, dphi3 = y[5:10]
        X, Y = y[10], y[11]
        x0, y0, phi0, dx0, dy0, dphi0 = base
        s2, c2 = np.sin(phi2), np.cos(phi2)
        M = np.zeros((5, 5))
        M[0, 0] = M[1, 1] = m
        M[0, 2] = -m23 * H12
        M[0, 3] = m3 * eps * s2
        M[0, 4] = m3 * H23
        M[1, 3] = -m3 * eps * c2
        M[2, 2] = p["J1"] + m23 * H12 ** 2
        M[2, 3] = -m3 * H12 * eps * s2
        M[2, 4] = -m3 * H12 * H23
        M[3, 3] = p["J2"] + m3 * eps ** 2
        M[3, 4] = m3 * H23 * eps * s2
        M[4, 4] = p["J3"] + m3 * H23 ** 2
        M = np.triu(M) + np.triu(M, 1).T
        motor_p = p if supply is None else dict(p, omega0=supply[0], u_supply=supply[1])
        torque, dX, dY = _motor(motor_p, dphi2, X, Y)
        torque -= load
        w2 = dphi2 ** 2
        if p["gravity_as_printed"]:
            Fg1, Fg2 = _gravity_as_printed(p, m3, phi1, c2, phi3)
        else:
            Fg1, Fg2 = -m23 * g * H12 * np.sin(phi1), -m3 * g * eps * c2
        r = np.array([
            -2 * p["cx"] * x1 - 2 * p["mux"] * dx1 - m3 * eps * w2 * c2,
            -2 * p["cy"] * y1 - 2 * p["muy"] * dy1 - m3 * eps * w2 * s2,
            m3 * H12 * eps * w2 * c2 - 2 * p["cy"] * Hi3 ** 2 * phi1 - 2 * p["muy"] * Hi3 ** 2 * dphi1
            - p["mu2"] * (dphi1 - dphi2) + Fg1,
            torque - p["mu2"] * (dphi2 - dphi1) - p["mu3"] * (dphi2 - dphi3) + Fg2,
            -m3 * H23 * eps * w2 * c2 - p["mu3"] * (dphi3 - dphi2) - m3 * g * H23 * np.sin(phi3),
        ])
        # Notes 3b: the foundation's motion.
        r[0] += 2 * p["cx"] * x0 + 2 * p["mux"] * dx0
        r[1] += 2 * p["cy"] * y0 + 2 * p["muy"] * dy0
        r[2] += 2 * p["cy"] * Hi3 ** 2 * phi0 + 2 * p["muy"] * Hi3 ** 2 * dphi0
        qdd = np.linalg.solve(M, r)
        return np.concatenate([y[5:10], qdd, [dX, dY]])

    return rhs


def _kinematics(p, q, qd, exact):
    """Position Jacobians (2 x 5) and velocity-product accelerations of m2's and m3's centres,
    from (2.3) (exact) or (2.4) (small angles): x2 = -x1 + H12 sin phi1, y2 = -y1 - H12 cos phi1,
    x3 = x2 + eps cos phi2 - H23 sin phi3, y3 = y2 + eps sin phi2 - H23 cos phi3."""
    _, _, phi1, phi2, phi3 = q
    _, _, w1, w2, w3 = qd
    eps, H12, H23 = p["eps"], p["H12"], p["H23"]
    s2, c2 = np.sin(phi2), np.cos(phi2)
    if exact:
        s1, c1, s3, c3 = np.sin(phi1), np.cos(phi1), np.sin(phi3), np.cos(phi3)
        w1sq, w3sq = w1 ** 2, w3 ** 2
    else:
        # (2.4): sin -> angle, cos -> 1, so the positions are linear in phi1 and phi3: slopes
        # H12, H23 in x, none in y, and no velocity-product terms of phi1, phi3.
        s1, c1, s3, c3 = 0.0, 1.0, 0.0, 1.0
        w1sq, w3sq = 0.0, 0.0
    J2 = np.array([[-1.0, 0.0, H12 * c1, 0.0, 0.0], [0.0, -1.0, H12 * s1, 0.0, 0.0]])
    a2 = np.array([-H12 * s1 * w1sq, H12 * c1 * w1sq])
    J3 = J2 + np.array([[0.0, 0.0, 0.0, -eps * s2, -H23 * c3], [0.0, 0.0, 0.0, eps * c2, H23 * s3]])
    a3 = a2 + np.array([-eps * c2 * w2 ** 2 + H23 * s3 * w3sq, -eps * s2 * w2 ** 2 + H23 * c3 * w3sq])
    return J2, a2, J3, a3


def rhs_lagrange(**overrides):
    """The mechanics from the positions (2.3)/(2.4) by Lagrange's equations (see module text)."""
    p = _parameters(overrides)
    m1 = p["m1"] + p["k_load"] * p["m_load"]
    m2, m3, g, Hi3 = p["m2"], p["m3"], p["g"], p["Hi3"]
    J_table = np.array([[-1.0, 0.0, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0, 0.0]])
    rotary = np.diag([0.0, 0.0, p["J1"], p["J2"], p["J3"]])

    def rhs(t, y):
        q, qd = y[0:5], y[5:10]
        X, Y = y[10], y[11]
        J2, a2, J3, a3 = _kinematics(p, q, qd, p["exact_kinematics"])
        mass = m1 * J_table.T @ J_table + m2 * J2.T @ J2 + m3 * J3.T @ J3 + rotary
        inertial = m2 * J2.T @ a2 + m3 * J3.T @ a3
        torque, dX, dY = _motor(p, qd[3], X, Y)
        x1, y1, phi1, phi2, phi3 = q
        dx1, dy1, dphi1, dphi2, dphi3 = qd
        forces = np.array([
            -2 * p["cx"] * x1 - 2 * p["mux"] * dx1,
            -2 * p["cy"] * y1 - 2 * p["muy"] * dy1,
            -2 * p["cy"] * Hi3 ** 2 * phi1 - 2 * p["muy"] * Hi3 ** 2 * dphi1 - p["mu2"] * (dphi1 - dphi2),
            torque - p["mu2"] * (dphi2 - dphi1) - p["mu3"] * (dphi2 - dphi3),
            -p["mu3"] * (dphi3 - dphi2),
        ])
        if p["gravity_as_printed"]:
            Fg1, Fg2 = _gravity_as_printed(p, m3, phi1, np.cos(phi2), phi3)
            gravity = np.array([0.0, 0.0, Fg1, Fg2, -m3 * g * p["H23"] * np.sin(phi3)])
        else:
            # -grad of g (m2 y2 + m3 y3) with the exact heights (2.3); the constant weight on y1 is
            # carried by the isolators' static deflection (y1 is measured from it).
            J2e, _, J3e, _ = _kinematics(p, q, qd, True)
            gravity = -g * (m2 * J2e[1] + m3 * J3e[1])
            gravity[1] = 0.0
        qdd = np.linalg.solve(mass, forces + gravity - inertial)
        return np.concatenate([qd, qdd, [dX, dY]])

    return rhs


# ---- the table on a foundation block, as one system -------------------------------------------

FOUNDATION = dict(M_f=2000.0, J_f=2000.0 * (1.5 ** 2 + 1.0 ** 2) / 12.0, k_soil=1.0e6, zeta=0.05,
                  rocking_arm2=1.5 ** 2 / 12.0)


def foundation_axes(f):
    """(inertia, stiffness, damping) of the block's x, y and rocking axes: soil springs k_soil
    (rocking k_soil * rocking_arm2) with damping ratio zeta."""
    k_phi = f["k_soil"] * f["rocking_arm2"]
    c = lambda inertia, k: 2.0 * f["zeta"] * np.sqrt(k * inertia)
    return [(f["M_f"], f["k_soil"], c(f["M_f"], f["k_soil"])), (f["M_f"], f["k_soil"], c(f["M_f"], f["k_soil"])),
            (f["J_f"], k_phi, c(f["J_f"], k_phi))]


def isolator_loads(p, y, base):
    """Notes 3b: forces and moment of the isolators on the foundation."""
    x1, y1, phi1 = y[0:3]
    dx1, dy1, dphi1 = y[5:8]
    x0, y0, phi0, dx0, dy0, dphi0 = base
    h2 = p["Hi3"] ** 2
    return np.array([2 * p["cx"] * (x1 - x0) + 2 * p["mux"] * (dx1 - dx0),
                     2 * p["cy"] * (y1 - y0) + 2 * p["muy"] * (dy1 - dy0),
                     2 * p["cy"] * h2 * (phi1 - phi0) + 2 * p["muy"] * h2 * (dphi1 - dphi0)])


def rhs_on_foundation(foundation=None, **overrides):
    """The table (small-angle model, notes 3 and 3b) and the foundation block as one system of
    18 states: the table's 12, then (x0, y0, phi0, x0', y0', phi0')."""
    f = dict(FOUNDATION, **(foundation or {}))
    p = _parameters(overrides)
    table = _table_factory(**overrides)
    axes = foundation_axes(f)

    def rhs(t, z):
        y, base = z[:12], z[12:18]
        loads = isolator_loads(p, y, base)
        acc = [(loads[k] - stiffness * base[k] - damping * base[3 + k]) / inertia
               for k, (inertia, stiffness, damping) in enumerate(axes)]
        return np.concatenate([table(y, base), base[3:6], acc])

    return rhs


# ---- the table with its drive: converter, motor and a load step, as one system ----------------

CONVERTER = dict(kp=2.0, ki=10.0, T_f=0.02, ramp_rate=300.0, omega_min=10.0, omega_max=360.0, omega_nom=314.0,
                 speed_setpoint=0.0, omega0_start=10.0)
LOAD = dict(M_load=0.0, t_load=0.0, t_rise=0.01)


def _windup_share(excess, band):
    """0 below the limit, 1 past it by `band`, linear between (the converters' anti-windup band)."""
    return min(max(excess / band, 0.0), 1.0)


def converter_law(c, speed, omega0, z):
    """The V/f converter with a PI speed controller as its documentation page states it (the
    FrequencyConverter FMU, issue 22): (omega0', z', u_supply). The integral stops as the command
    passes the frequency range by 0 to 1 rad/s, or the rate passes the ramp by 0 to 5 %, in the
    direction the error drives it."""
    e = c["speed_setpoint"] - speed
    command = c["speed_setpoint"] + c["kp"] * e + c["ki"] * z
    r = min(max(command, c["omega_min"]), c["omega_max"])
    rate = (r - omega0) / c["T_f"]
    d_omega0 = min(max(rate, -c["ramp_rate"]), c["ramp_rate"])
    if e >= 0:
        s_range = _windup_share(command - c["omega_max"], 1.0)
        s_ramp = _windup_share(rate - c["ramp_rate"], 0.05 * c["ramp_rate"])
    else:
        s_range = _windup_share(c["omega_min"] - command, 1.0)
        s_ramp = _windup_share(-rate - c["ramp_rate"], 0.05 * c["ramp_rate"])
    d_z = e * (1.0 - s_range) * (1.0 - s_ramp)
    return d_omega0, d_z, min(max(omega0 / c["omega_nom"], 0.0), 1.0)


def rhs_with_drive(converter=None, load=None, **overrides):
    """The table (small-angle model), its motor (notes 4b) on the converter's supply, the
    converter's two states and a load torque M_load r(t) on the shaft (r rising linearly from
    t_load over t_rise): one system of 14 states, the table's 12 then (omega0, z)."""
    c = dict(CONVERTER, **(converter or {}))
    ld = dict(LOAD, **(load or {}))
    table = _table_factory(**overrides)
    fixed = np.zeros(6)

    def rhs(t, y):
        omega0, z = y[12], y[13]
        d_omega0, d_z, u = converter_law(c, y[8], omega0, z)
        rise = min(max((t - ld["t_load"]) / ld["t_rise"], 0.0), 1.0)
        return np.concatenate([table(y[:12], fixed, supply=(omega0, u), load=ld["M_load"] * rise), [d_omega0, d_z]])

    return rhs
