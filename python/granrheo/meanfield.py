"""The mean-field model (seed paper Sec. V): mu~_p (Eqs. 6-8), the pressure-imposed laws
(Eqs. 2-3), the volume-imposed flow curves (rigid, or soft with Eq. 9) and the DST onset.

    from granrheo import meanfield
    model = meanfield.Model(mu1=0.2, mu2=0.7, critical_force=1.0, transition_width=0.1)
    mu = model.friction(numpy.logspace(-3, -0.5, 50), 0.5)   # I, F*/(P d^2)
    model.onset(soft=1e-5)["phi_dst"]

Model takes the options of `granrheo meanfield` (rheology='paper' or a rheology file,
forces=a force statistics file, forces_use='mean_force'|'shape'|'both'). The module-level
functions build a Model from keyword arguments for one call.
"""
from ._granrheo.meanfield import Model

__all__ = ["Model", "effective_friction", "friction", "volume_fraction", "pressure_imposed", "flow_curve", "onset"]


def effective_friction(inertial_number, force_ratio, **model):
    """[-] mu~_p(I, F*/(P d^2)), Eqs. (6)-(8), over numpy arrays; `model`: Model's keywords."""
    return Model(**model).effective_friction(inertial_number, force_ratio)


def friction(inertial_number, force_ratio, **model):
    """[-] mu(I, F*/(P d^2)) = tau/P, Eq. (2)."""
    return Model(**model).friction(inertial_number, force_ratio)


def volume_fraction(inertial_number, force_ratio, **model):
    """[-] phi(I, F*/(P d^2)), Eq. (3)."""
    return Model(**model).volume_fraction(inertial_number, force_ratio)


def pressure_imposed(inertial_number, force_ratio, **model):
    """Eqs. (2)-(3): a dict of arrays (inertial_number, force_ratio, effective_friction, friction, volume_fraction)."""
    return Model(**model).pressure_imposed(inertial_number, force_ratio)


def flow_curve(volume_fraction, *, soft=0.0, gamma_min=1e-3, gamma_max=10.0, points=200, **model):
    """Every branch of the volume-imposed flow curve at phi (see Model.flow_curve)."""
    return Model(**model).flow_curve(volume_fraction, soft=soft, gamma_min=gamma_min, gamma_max=gamma_max, points=points)


def onset(*, soft=0.0, phi_min=None, phi_max=None, **model):
    """phi_DST and Gamma_c with errors, as `granrheo meanfield onset` (see Model.onset)."""
    return Model(**model).onset(soft=soft, phi_min=phi_min, phi_max=phi_max)
