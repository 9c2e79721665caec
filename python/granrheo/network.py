"""Contact-network analysis of a run's contact snapshots (SPEC §5, docs/network.md), as
`granrheo network` makes it."""
import os as _os

from ._granrheo.network import _analyse

__all__ = ["analyse"]


def analyse(run, snapshot="all", *, rattler_threshold=2, law=None, mu1=0.2, mu2=0.7, critical_force_pd2=1.0,
            transition_width_ratio=0.1):
    """The network observables of a run with contact snapshots (output.snapshot_contacts = true).

    run: a granrheo.Result or the path of a run file. snapshot: "all" (those after the
    transient) or an index. law: None (the run's own friction law) or "tanh"/"step", a trial
    law evaluated on the measured forces with mu1, mu2, critical_force_pd2 = F*/(P d^2) and
    transition_width_ratio = S*/F*.

    Returns a dict: values (name -> dict of mean, error, snapshots, unit: mean_force [N],
    mean_force_pd2, f0 [N], f0_pd2, coordination, fabric_anisotropy, ...), histograms
    (linear, logarithmic, rescaled_*: edges, centres, counts, density, density_error),
    friction (mu~_p: empirical, measured_forces, exponential, measured_shape and the mean
    field's mu, phi beside the run's), normal_forces [N] (the sampled contacts, all snapshots),
    fabric_tensor (3 x 3), snapshots, contacts, pressure [Pa], inertial_number, diameter [m].
    """
    path = run.path if hasattr(run, "path") and not isinstance(run, (str, bytes, _os.PathLike)) else _os.fspath(run)
    return _analyse(path, str(snapshot), rattler_threshold, law or "", mu1, mu2, critical_force_pd2,
                    transition_width_ratio)
