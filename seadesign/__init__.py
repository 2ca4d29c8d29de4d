"""seadesign: convex spring design for energy-efficient series elastic actuators.

A reproduction of Bolívar-Nieto, Thomas, Rouse and Gregg, "Convex optimization
for spring design in series elastic actuators: from theory to practice"
(IROS 2021), and a design toolkit built on it.
"""

from .parameters import ActuatorParams, ThermalParams, viscous_from_no_load
from .trajectories import LoadTrajectory, OpenCycleWarning
from .springs import LinearSpring, PiecewiseLinearSpring
from .energy import energy_convex, energy_exact, energy_frictionless

__version__ = "0.1.0"

__all__ = [
    "ActuatorParams",
    "ThermalParams",
    "viscous_from_no_load",
    "LoadTrajectory",
    "OpenCycleWarning",
    "LinearSpring",
    "PiecewiseLinearSpring",
    "energy_convex",
    "energy_exact",
    "energy_frictionless",
]
