"""A foundation FMU for two-way coupling tests (pythonfmu): a rigid block of mass M_f and
rocking inertia J_f on soil springs and dampers in x, y and rocking,

    M_f x0'' = F_x - k_x x0 - c_x x0',   M_f y0'' = F_y - k_y y0 - c_y y0',
    J_f phi0'' = M - k_phi phi0 - c_phi phi0',

driven by the forces the table's isolators put on it (the table's outputs F_found_x, F_found_y,
M_found), with its motion and rates as outputs (the table's inputs x_found ... phi_found_dot).
Coordinates are measured from static equilibrium, as the table's are. The forces are held over
a communication step; each axis is then a linear system with constant input, integrated
exactly (matrix exponential of the augmented system, computed once per step size), so the only
error of a coupled run is the master's holding of the signals. Also outputs the block's energy
(kinetic + soil springs) and the power the soil dampers dissipate, for the power balance."""

import numpy as np
from pythonfmu import Fmi2Causality, Fmi2Variability, Fmi2Slave, Real
from scipy.linalg import expm

AXES = ("x", "y", "phi")


class Foundation(Fmi2Slave):
    author = "vibtable-fmu developers"
    description = "Rigid foundation block on soil springs and dampers (x, y, rocking)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        # A 2000 kg block, 1.5 m x 1.0 m in the rocking plane; soil stiffness per axis and its
        # damping ratio. k_phi = k_y L^2 / 12 for springs spread evenly under a base of length L.
        self.M_f = 2000.0
        self.J_f = 2000.0 * (1.5 ** 2 + 1.0 ** 2) / 12.0
        self.k_soil = 1.0e6
        self.zeta = 0.05
        self.rocking_arm2 = 1.5 ** 2 / 12.0
        for name in ("M_f", "J_f", "k_soil", "zeta", "rocking_arm2"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable))
        self.F_x = self.F_y = self.M = 0.0
        for name in ("F_x", "F_y", "M"):
            self.register_variable(Real(name, causality=Fmi2Causality.input))
        self.x = self.y = self.phi = 0.0
        self.x_dot = self.y_dot = self.phi_dot = 0.0
        self.E = 0.0
        self.P_soil = 0.0
        for name in ("x", "y", "phi", "x_dot", "y_dot", "phi_dot", "E", "P_soil"):
            self.register_variable(Real(name, causality=Fmi2Causality.output))
        self._cache = {}

    def _axes(self):
        """(inertia, stiffness, damping) per axis."""
        k = self.k_soil
        k_phi = k * self.rocking_arm2
        damping = lambda inertia, stiffness: 2.0 * self.zeta * np.sqrt(stiffness * inertia)
        return [(self.M_f, k, damping(self.M_f, k)), (self.M_f, k, damping(self.M_f, k)),
                (self.J_f, k_phi, damping(self.J_f, k_phi))]

    def _transitions(self, h):
        key = (h, self.M_f, self.J_f, self.k_soil, self.zeta, self.rocking_arm2)
        if key not in self._cache:
            mats = []
            for inertia, stiffness, damping in self._axes():
                # d/dt (q, v, F) = [[0, 1, 0], [-k/m, -c/m, 1/m], [0, 0, 0]] (q, v, F): F held.
                a = np.array([[0.0, 1.0, 0.0], [-stiffness / inertia, -damping / inertia, 1.0 / inertia],
                              [0.0, 0.0, 0.0]])
                mats.append(expm(a * h))
            self._cache = {key: mats}
        return self._cache[key]

    def _outputs(self):
        energy, power = 0.0, 0.0
        for (inertia, stiffness, damping), axis in zip(self._axes(), AXES):
            q, v = getattr(self, axis), getattr(self, axis + "_dot")
            energy += 0.5 * inertia * v * v + 0.5 * stiffness * q * q
            power += damping * v * v
        self.E, self.P_soil = energy, power

    def exit_initialization_mode(self):
        self._outputs()

    def do_step(self, current_time, step_size):
        for axis, load, phi in zip(AXES, (self.F_x, self.F_y, self.M), self._transitions(step_size)):
            q, v, _ = phi @ np.array([getattr(self, axis), getattr(self, axis + "_dot"), load])
            setattr(self, axis, float(q))
            setattr(self, axis + "_dot", float(v))
        self._outputs()
        return True
