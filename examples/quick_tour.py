"""A quick tour of eomgen on problem 4.4 (the hoist) and 4.9 (the car suspension).

Run from anywhere: ``python examples/quick_tour.py``. It prints the equation of
motion of the hoist, the torque for an acceleration of 0.1 g, and the figures
of merit of the car suspension, and saves a step-response plot.
"""

from __future__ import annotations

import sympy as sp

import eomgen as eg

# 4.4: derive by free-body diagrams; Lagrange agrees.
hoist = eg.problem("4.4")  # the library ships the problem files
newton = eg.derive(hoist, method=eg.newton)
assert newton.eom.equivalent(eg.derive(hoist, method=eg.lagrange).eom)
(eq,) = newton.eom.equations
print("4.4 equation of motion:", eq)

# solve the equation for the torque that gives X'' = 0.1 g, with the file's values
X = sp.Function("X")(eg.t)
tau = sp.Function("tau")(eg.t)
values = hoist.values()
g = sp.Symbol("g", positive=True)
torque = sp.solve(eq.subs(X.diff(eg.t, 2), sp.Rational(1, 10) * g), tau)[0]
print(f"4.4(c) torque for 0.1 g: {float(torque.subs(values)):.4g} N*m")

# 4.9: a transfer function, bound to the file's values, and its figures.
car = eg.problem("4.9")
H = eg.bind(eg.transfer(eg.linearize(eg.derive(car).eom), "F", "z"), car)
info = eg.step_info(H)
print(
    f"4.9 wn = {eg.natural_frequency(H):.4g} rad/s, zeta = {eg.damping_ratio(H):.3g}, "
    f"overshoot = {info.overshoot:.3g} %, 5 % settling = {info.settling_time_5pct:.3g} s"
)
fig, *_ = eg.plot(eg.step_response(H))
fig.savefig("quick_tour_step.png", dpi=80)
print("saved quick_tour_step.png")
