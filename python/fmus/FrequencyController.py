"""A PI frequency controller FMU (pythonfmu): it sets the supply's synchronous speed omega0 so
that the table's vertical acceleration amplitude reaches a target, and the voltage as a V/f
converter does: u_supply = omega0/omega_nominal below the rated frequency (rated flux, so the
motor keeps its breakdown torque), u_supply = 1 above it (the converter's voltage limit: field
weakening).

The amplitude is estimated from the measured acceleration a(t) as sqrt(2 <a^2>), with <.> a
first-order low-pass of time constant `tau` (a few shaft revolutions). The PI law acts on the
error target - amplitude; omega0 is limited to [omega_min, omega_max] and the integrator stops
while the output is limited (anti-windup). The controller holds omega0 at `omega_nominal` until
`t_on`, so the table runs up on the nominal supply first."""

import math

from pythonfmu import Fmi2Causality, Fmi2Variability, Fmi2Slave, Real


class FrequencyController(Fmi2Slave):
    author = "vibtable-fmu developers"
    description = "PI controller of the vibration amplitude through the supply frequency"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.acceleration = 0.0
        self.omega0 = 314.0
        self.u_supply = 1.0
        self.amplitude = 0.0
        self.target = 24.5
        self.kp = 2.0
        self.ki = 20.0
        self.tau = 0.1
        self.t_on = 1.0
        self.omega_nominal = 314.0
        self.omega_min = 150.0
        self.omega_max = 340.0
        self.mean_square = 0.0
        self.integral = 0.0
        self.register_variable(Real("acceleration", causality=Fmi2Causality.input,
                                    description="measured vertical acceleration [m/s2]"))
        self.register_variable(Real("omega0", causality=Fmi2Causality.output,
                                    description="synchronous speed command [rad/s]"))
        self.register_variable(Real("u_supply", causality=Fmi2Causality.output,
                                    description="supply voltage ratio command (V/f, at most 1)"))
        self.register_variable(Real("amplitude", causality=Fmi2Causality.output,
                                    description="estimated acceleration amplitude [m/s2]"))
        for name in ("target", "kp", "ki", "tau", "t_on", "omega_nominal", "omega_min", "omega_max"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))

    def do_step(self, current_time, step_size):
        alpha = 1.0 - math.exp(-step_size / self.tau)
        self.mean_square += alpha * (self.acceleration ** 2 - self.mean_square)
        self.amplitude = math.sqrt(2.0 * self.mean_square)
        t = current_time + step_size
        if t < self.t_on:
            self.omega0 = self.omega_nominal
            self.u_supply = 1.0
            return True
        error = self.target - self.amplitude
        unclamped = self.omega_nominal + self.kp * error + self.ki * (self.integral + error * step_size)
        if self.omega_min < unclamped < self.omega_max:
            self.integral += error * step_size
        self.omega0 = min(max(self.omega_nominal + self.kp * error + self.ki * self.integral, self.omega_min),
                          self.omega_max)
        self.u_supply = min(1.0, self.omega0 / self.omega_nominal)
        return True
