"""Physics settings of every simulated scene (DESIGN.md section 6), as one typed config."""

from __future__ import annotations

from dataclasses import dataclass

from sim.errors import SimError

__all__ = ["PhysicsConfig"]


@dataclass(frozen=True)
class PhysicsConfig:
    """MuJoCo settings. Units: seconds, metres, N. Defaults are DESIGN.md's."""

    timestep: float = 0.002  # [s]
    integrator: str = "implicitfast"
    cone: str = "elliptic"
    impratio: float = 10.0
    condim: int = 4
    sliding_friction: float = 0.6
    torsional_friction: float = 0.02
    rolling_friction: float = 0.0001
    noslip_iterations: int = 0
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)  # [m/s^2]

    def validate(self) -> PhysicsConfig:
        if not 0 < self.timestep <= 0.01:
            raise SimError(f"timestep must be in (0, 0.01] s; got {self.timestep}")
        if self.integrator not in ("Euler", "implicit", "implicitfast", "RK4"):
            raise SimError(f"integrator must be Euler, implicit, implicitfast or RK4; got {self.integrator!r}")
        if self.cone not in ("pyramidal", "elliptic"):
            raise SimError(f"cone must be pyramidal or elliptic; got {self.cone!r}")
        if self.condim not in (1, 3, 4, 6):
            raise SimError(f"condim must be 1, 3, 4 or 6; got {self.condim}")
        return self

    def option_xml(self) -> str:
        g = " ".join(f"{v:g}" for v in self.gravity)
        return (
            f'<option timestep="{self.timestep:g}" integrator="{self.integrator}" cone="{self.cone}" '
            f'impratio="{self.impratio:g}" noslip_iterations="{self.noslip_iterations}" gravity="{g}"/>'
        )

    @property
    def friction_attr(self) -> str:
        return f"{self.sliding_friction:g} {self.torsional_friction:g} {self.rolling_friction:g}"
