"""An external induction-motor drive FMU (pythonfmu), with the same equations as the built-in
motor of the vibration table (model-notes sections 4 and 4b, rotor-flux form, variable supply):

    psi = u omega_nom / omega0,  a = (omega0 - w) / (s_k omega_nom),
    T_D X' = psi - X + a Y,  T_D Y' = -Y - a X,  M = -2 Mmax psi Y

The shaft speed w is the input (held over a communication step); for held w the flux equations
are linear with constant coefficients, so each step is integrated exactly (matrix exponential):
the only error of a coupled run is the master's holding of w and M."""

import math

from pythonfmu import Fmi2Causality, Fmi2Variability, Fmi2Slave, Real


class InductionMotor(Fmi2Slave):
    author = "vibtable-fmu developers"
    description = "Induction motor (Kloss, rotor-flux form) as an external drive"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.w = 0.0
        self.M = 0.0
        self.omega0 = 314.0
        self.u_supply = 1.0
        self.Mmax = 18.7
        self.T_D = 0.0072
        self.s_k = 1.0 / (314.0 * 0.0072)  # 1/(omega_nom T_D), full precision (notes 4b)
        self.omega_nom = 314.0
        self.X = 0.0
        self.Y = 0.0
        self.register_variable(Real("w", causality=Fmi2Causality.input, description="shaft speed [rad/s]"))
        self.register_variable(Real("omega0", causality=Fmi2Causality.input, description="synchronous speed [rad/s]"))
        self.register_variable(Real("u_supply", causality=Fmi2Causality.input, description="voltage ratio"))
        self.register_variable(Real("M", causality=Fmi2Causality.output, description="torque [N m]"))
        for name in ("Mmax", "T_D", "s_k", "omega_nom"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        self.register_variable(Real("X", causality=Fmi2Causality.local))
        self.register_variable(Real("Y", causality=Fmi2Causality.local))

    def do_step(self, current_time, step_size):
        a = (self.omega0 - self.w) / (self.s_k * self.omega_nom)
        psi = self.u_supply * self.omega_nom / self.omega0
        # Steady state for the held speed, and the exact decay/rotation towards it.
        xs, ys = psi / (1 + a * a), -a * psi / (1 + a * a)
        decay = math.exp(-step_size / self.T_D)
        c, s = math.cos(a * step_size / self.T_D), math.sin(a * step_size / self.T_D)
        dx, dy = self.X - xs, self.Y - ys
        self.X = xs + decay * (c * dx + s * dy)
        self.Y = ys + decay * (-s * dx + c * dy)
        self.M = -2.0 * self.Mmax * psi * self.Y
        return True
