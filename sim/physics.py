"""Physics settings of every simulated scene (docs/harness.md), as one typed config."""

from __future__ import annotations

from dataclasses import dataclass

from sim.errors import SimError

__all__ = ["PhysicsConfig"]


@dataclass(frozen=True)
class PhysicsConfig:
    """MuJoCo settings. Units: seconds, metres, N. Defaults: docs/harness.md."""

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
    #: Every geom's contact reference (timeconst [s], dampratio) and impedance (dmin, dmax, width [m], midpoint,
    #: power), set on the hand, the objects and the scene together: stiff (the shortest timeconst MuJoCo allows at
    #: the 2 ms step, dmax 0.99), so that fingers pressing with tens of newtons do not sink into light objects
    #: (MuJoCo's defaults are (0.02, 1) and (0.9, 0.95, 0.001, 0.5, 2)). See docs/harness.md, "Contacts".
    contact_solref: tuple[float, float] = (0.004, 1.0)
    contact_solimp: tuple[float, float, float, float, float] = (0.95, 0.99, 0.001, 0.5, 2.0)

    def validate(self) -> PhysicsConfig:
        if not 0 < self.timestep <= 0.01:
            raise SimError(f"timestep must be in (0, 0.01] s; got {self.timestep}")
        if self.integrator not in ("Euler", "implicit", "implicitfast", "RK4"):
            raise SimError(f"integrator must be Euler, implicit, implicitfast or RK4; got {self.integrator!r}")
        if self.cone not in ("pyramidal", "elliptic"):
            raise SimError(f"cone must be pyramidal or elliptic; got {self.cone!r}")
        if self.condim not in (1, 3, 4, 6):
            raise SimError(f"condim must be 1, 3, 4 or 6; got {self.condim}")
        tc, ratio = self.contact_solref
        if not (tc >= 2 * self.timestep and ratio > 0):
            raise SimError(
                f"contact_solref (timeconst, dampratio) needs timeconst >= 2 x timestep ({2 * self.timestep:g} s) and "
                f"dampratio > 0; got {self.contact_solref}"
            )
        dmin, dmax, width, mid, power = self.contact_solimp
        if not (0 < dmin <= dmax < 1 and width > 0 and 0 < mid < 1 and power >= 1):
            raise SimError(
                "contact_solimp must be (dmin, dmax, width, midpoint, power) with 0 < dmin <= dmax < 1, width > 0 m, "
                f"0 < midpoint < 1, power >= 1; got {self.contact_solimp}"
            )
        return self

    def default_xml(self) -> str:
        """The ``<default>`` that gives every geom of a scene :attr:`contact_solref` and :attr:`contact_solimp`."""
        ref = " ".join(f"{v:g}" for v in self.contact_solref)
        imp = " ".join(f"{v:g}" for v in self.contact_solimp)
        return f'<default><geom solref="{ref}" solimp="{imp}"/></default>'

    def option_xml(self) -> str:
        g = " ".join(f"{v:g}" for v in self.gravity)
        return (
            f'<option timestep="{self.timestep:g}" integrator="{self.integrator}" cone="{self.cone}" '
            f'impratio="{self.impratio:g}" noslip_iterations="{self.noslip_iterations}" gravity="{g}"/>'
        )

    @property
    def friction_attr(self) -> str:
        return f"{self.sliding_friction:g} {self.torsional_friction:g} {self.rolling_friction:g}"
