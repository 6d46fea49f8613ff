"""A rigid plate on a spring, written in Python as a gannet target (README, "Python").

The plate is a rectangle of mass m (kg/m) that moves vertically on a spring of stiffness k
(N/m^2): m u'' + k u = F, integrated by the implicit midpoint rule. Its frequency in vacuum is
sqrt(k/m) / (2 pi). bird_on_spring.py runs the bird on it.
"""
import struct

import numpy as np

import gannet


class SpringPlate(gannet.Target):
    def __init__(self, name, x0, x1, top, thickness, mass, stiffness, spacing, u0=0.0):
        self._name, self.m, self.k = name, mass, stiffness
        corners = [(x0, top), (x1, top), (x1, top - thickness), (x0, top - thickness)]  # clockwise
        sides = zip(corners, corners[1:] + corners[:1])
        nodes = [np.linspace(a, b, max(1, round(np.hypot(*np.subtract(b, a)) / spacing)),
                             endpoint=False) for a, b in sides]
        self.x, self.y = np.concatenate(nodes).T
        self.u, self.v, self.fx, self.fy, self.saved = u0, 0.0, 0.0, 0.0, None

    def name(self):
        return self._name

    def wall(self):
        n = len(self.x)
        return gannet.Wall(self.x, self.y + self.u, np.zeros(n), np.full(n, self.v), closed=True)

    def set_loads(self, fx, fy):
        self.fx, self.fy = float(np.sum(fx)), float(np.sum(fy))

    def recover_penetration(self, x0, y0, x, y, clearance):
        return gannet.Outline(self.x, self.y + self.u, closed=True).push_out_inside(x, y, clearance)

    def advance(self, dt):
        m, k = self.m, self.k
        v = ((m / dt - k * dt / 4) * self.v - k * self.u + self.fy) / (m / dt + k * dt / 4)
        self.u, self.v = self.u + dt * (self.v + v) / 2, v

    def save_state(self):
        self.saved = (self.u, self.v)

    def restore_state(self):
        self.u, self.v = self.saved

    def write_state(self):
        return struct.pack("<4d", self.u, self.v, self.fx, self.fy)

    def read_state(self, data):
        self.u, self.v, self.fx, self.fy = struct.unpack("<4d", data)

    def report(self):
        return {"fx": self.fx, "fy": self.fy, "uy": self.u, "vy": self.v}
