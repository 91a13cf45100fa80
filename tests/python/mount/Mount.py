"""A resilient engine mount as a pythonfmu co-simulation FMU: a mass on an isotropic spring and
damper to a hull point, for the worked system test (test_ports.py).

Ports (in the names Mount_OspModelDescription.xml gives them to OSP):
- inputs mount.displacement[1..3] (m) and mount.velocity[1..3] (m/s): the hull point's motion;
- outputs mount.force[1..3] (N): the force the mount exerts on the hull,
  k (x - x_h) + c (v - v_h), x the mass's displacement from its rest position;
- outputs mass.displacement[1..3] (m) for observation.

The mass obeys m x'' = -k (x - x_h) - c (v - v_h); one classical Runge-Kutta step per
communication step with the inputs held (the master's zero-order hold). Its truncation error per
step, (omega h)^5 / 120 ~ 1e-16 at omega = 20 rad/s and h = 1e-4 s, is far below what the test
checks; the coupling's hold of the inputs is the error that matters (see test_ports.py).
"""

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class Mount(Fmi2Slave):
    author = "wetmodes tests"
    description = "mass on a spring and damper to a hull point (3 axes)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.mass = 1.0
        self.stiffness = 1.0
        self.damping = 0.0
        self.x = [0.0, 0.0, 0.0]
        self.v = [0.0, 0.0, 0.0]
        self.x_hull = [0.0, 0.0, 0.0]
        self.v_hull = [0.0, 0.0, 0.0]
        for name, unit in (("mass", "kg"), ("stiffness", "N/m"), ("damping", "N.s/m")):
            self.register_variable(
                Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable)
            )
        for i in range(3):
            self.register_variable(
                Real(f"start_displacement[{i + 1}]", causality=Fmi2Causality.parameter,
                     variability=Fmi2Variability.tunable,
                     getter=lambda i=i: self.x[i], setter=lambda v, i=i: self.x.__setitem__(i, v))
            )
            self.register_variable(
                Real(f"mount.displacement[{i + 1}]", causality=Fmi2Causality.input,
                     getter=lambda i=i: self.x_hull[i],
                     setter=lambda v, i=i: self.x_hull.__setitem__(i, v))
            )
            self.register_variable(
                Real(f"mount.velocity[{i + 1}]", causality=Fmi2Causality.input,
                     getter=lambda i=i: self.v_hull[i],
                     setter=lambda v, i=i: self.v_hull.__setitem__(i, v))
            )
            self.register_variable(
                Real(f"mount.force[{i + 1}]", causality=Fmi2Causality.output,
                     getter=lambda i=i: self.force(i))
            )
            self.register_variable(
                Real(f"mass.displacement[{i + 1}]", causality=Fmi2Causality.output,
                     getter=lambda i=i: self.x[i])
            )

    def force(self, i):
        return self.stiffness * (self.x[i] - self.x_hull[i]) + self.damping * (self.v[i] - self.v_hull[i])

    def do_step(self, current_time, step_size):
        k, c, m, h = self.stiffness, self.damping, self.mass, step_size
        for i in range(3):
            xh, vh = self.x_hull[i], self.v_hull[i]

            def rate(x, v):
                return v, -(k * (x - xh) + c * (v - vh)) / m

            x, v = self.x[i], self.v[i]
            k1 = rate(x, v)
            k2 = rate(x + 0.5 * h * k1[0], v + 0.5 * h * k1[1])
            k3 = rate(x + 0.5 * h * k2[0], v + 0.5 * h * k2[1])
            k4 = rate(x + h * k3[0], v + h * k3[1])
            self.x[i] = x + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            self.v[i] = v + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        return True
