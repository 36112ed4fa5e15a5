"""A planar two-link robot arm carrying the vibratory wrist, as an FMI 2.0 co-simulation FMU
built with pythonfmu (`pythonfmu build -f robot_arm.py`).

The arm's joints are position servos (PD with velocity feed-forward, bandwidth `omega`)
tracking the inverse kinematics of a circle of the tip. A servo without acceleration
feed-forward lags: the tip misses the circle by about |p''| / omega^2. The wrist, mounted at
the tip with its x and y axes along the world axes, is asked to make up for that miss, and
it feels the tip's acceleration as an inertial load on its moving masses:

- `x.ref`, `y.ref` (m): the arm's tracking error (desired tip - actual tip), clipped to the
  wrist's +-4 mm (times `follow_error`, so 0 leaves the wrist at mid-stroke);
- `x.load`, `y.load` (N): -M a_tip per axis (d'Alembert force in the tip's frame);
- `x.position`, `y.position` (inputs, m): the wrist's piston positions, so that the arm can
  report where the end effector is: `effector.x = tip.x + x.position`.
"""

import math

from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real


class RobotArm(Fmi2Slave):
    author = "vibratory-wrist"
    description = "Two-link planar arm whose tip carries the vibratory wrist"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        # Parameters.
        self.l1, self.l2 = 0.4, 0.3  # link lengths, m
        self.omega, self.zeta = 60.0, 0.8  # joint servo bandwidth (rad/s) and damping
        self.cx, self.cy, self.radius = 0.45, 0.25, 0.05  # circle of the tip, m
        self.frequency = 1.5  # Hz
        self.mass_x, self.mass_y = 2.15, 1.7  # moving masses of the wrist axes, kg
        self.follow_error = 1.0
        self.limit = 4e-3  # the wrist's usable stroke, m
        for name in ["l1", "l2", "omega", "zeta", "cx", "cy", "radius", "frequency",
                     "mass_x", "mass_y", "follow_error", "limit"]:
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.fixed))
        # Inputs from the wrist.
        self.wrist = [0.0, 0.0]
        for i, axis in enumerate("xy"):
            self.register_variable(Real(f"{axis}.position", causality=Fmi2Causality.input,
                                        getter=lambda i=i: self.wrist[i],
                                        setter=lambda v, i=i: self.wrist.__setitem__(i, v)))
        # Outputs.
        self.out = {name: 0.0 for name in ["x.ref", "y.ref", "x.load", "y.load", "tip.x",
                                            "tip.y", "desired.x", "desired.y",
                                            "effector.x", "effector.y"]}
        for name in self.out:
            # initial = exact: the outputs at t = 0 are known from the parameters alone.
            self.register_variable(Real(name, causality=Fmi2Causality.output,
                                        initial=Fmi2Initial.exact,
                                        getter=lambda name=name: self.out[name]))
        self.q = None

    # --- kinematics ---------------------------------------------------------------------

    def tip(self, q):
        a, b = q
        return (self.l1 * math.cos(a) + self.l2 * math.cos(a + b),
                self.l1 * math.sin(a) + self.l2 * math.sin(a + b))

    def jacobian(self, q):
        a, b = q
        return ((-self.l1 * math.sin(a) - self.l2 * math.sin(a + b), -self.l2 * math.sin(a + b)),
                (self.l1 * math.cos(a) + self.l2 * math.cos(a + b), self.l2 * math.cos(a + b)))

    def inverse(self, x, y):
        c = (x * x + y * y - self.l1 ** 2 - self.l2 ** 2) / (2 * self.l1 * self.l2)
        b = math.acos(max(-1.0, min(1.0, c)))  # elbow up
        a = math.atan2(y, x) - math.atan2(self.l2 * math.sin(b), self.l1 + self.l2 * math.cos(b))
        return [a, b]

    def desired(self, t):
        w = 2 * math.pi * self.frequency
        p = (self.cx + self.radius * math.cos(w * t), self.cy + self.radius * math.sin(w * t))
        v = (-self.radius * w * math.sin(w * t), self.radius * w * math.cos(w * t))
        q = self.inverse(*p)
        j = self.jacobian(q)
        det = j[0][0] * j[1][1] - j[0][1] * j[1][0]
        qd = [(j[1][1] * v[0] - j[0][1] * v[1]) / det, (-j[1][0] * v[0] + j[0][0] * v[1]) / det]
        return p, q, qd

    # --- dynamics -----------------------------------------------------------------------

    def acceleration(self, t, q, qd):
        _, q_d, qd_d = self.desired(t)
        w, z = self.omega, self.zeta
        return [w * w * (q_d[i] - q[i]) + 2 * z * w * (qd_d[i] - qd[i]) for i in range(2)]

    def tip_acceleration(self, q, qd, qdd):
        # a = J qdd + dJ/dt qd, dJ/dt from the analytic derivative of J.
        a, b = q
        da, db = qd
        j = self.jacobian(q)
        s1, s12 = math.sin(a), math.sin(a + b)
        c1, c12 = math.cos(a), math.cos(a + b)
        ax = j[0][0] * qdd[0] + j[0][1] * qdd[1] - self.l1 * c1 * da * da - self.l2 * c12 * (da + db) ** 2
        ay = j[1][0] * qdd[0] + j[1][1] * qdd[1] - self.l1 * s1 * da * da - self.l2 * s12 * (da + db) ** 2
        return ax, ay

    def publish(self, t):
        p_d, _, _ = self.desired(t)
        tip = self.tip(self.q)
        qdd = self.acceleration(t, self.q, self.qd)
        ax, ay = self.tip_acceleration(self.q, self.qd, qdd)
        clip = lambda e: max(-self.limit, min(self.limit, e))
        self.out.update({
            "x.ref": self.follow_error * clip(p_d[0] - tip[0]),
            "y.ref": self.follow_error * clip(p_d[1] - tip[1]),
            "x.load": -self.mass_x * ax,
            "y.load": -self.mass_y * ay,
            "tip.x": tip[0], "tip.y": tip[1],
            "desired.x": p_d[0], "desired.y": p_d[1],
            "effector.x": tip[0] + self.wrist[0], "effector.y": tip[1] + self.wrist[1],
        })

    def exit_initialization_mode(self):
        _, q, qd = self.desired(0.0)
        self.q, self.qd = q, qd
        self.publish(0.0)

    def do_step(self, current_time, step_size):
        # RK4 in sub-steps of at most 0.5 ms.
        n = max(1, math.ceil(step_size / 5e-4 - 1e-9))
        h = step_size / n
        t = current_time
        for _ in range(n):
            y = self.q + self.qd
            f = lambda t, y: y[2:] + self.acceleration(t, y[:2], y[2:])
            k1 = f(t, y)
            k2 = f(t + h / 2, [y[i] + h / 2 * k1[i] for i in range(4)])
            k3 = f(t + h / 2, [y[i] + h / 2 * k2[i] for i in range(4)])
            k4 = f(t + h, [y[i] + h * k3[i] for i in range(4)])
            y = [y[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]) for i in range(4)]
            self.q, self.qd = y[:2], y[2:]
            t += h
        self.publish(current_time + step_size)
        return True
