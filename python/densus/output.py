"""What a run writes besides its snapshots and observables: the in-run profile sums
(core.ProfileSampler, /observables/profile_sums) and the precision of the per-particle series.
Used by densus.scenes.run and the scripts' options (densus.cli)."""
from . import _densus as core
from . import parameters as table


def profile_interval(profile_every, rate, dt):
    """Steps between in-run profile sums: the given interval (0: none), else one sample per
    0.01 strain, the default snapshot interval (whatever the snapshot interval is, so that a
    run with sparse snapshots keeps its profiles' statistics)."""
    if profile_every is None:
        return max(1, int(round(0.01 / (rate * dt))))
    table.check("profile_every", profile_every, "profile_every")
    return int(profile_every)


def recorded(profile_every, profile_bin_width, profile_delta, precision):
    """The run parameters of the output settings (checked against the table's ranges)."""
    table.check("profile_bin_width", profile_bin_width, "profile_bin_width")
    table.check("profile_delta", profile_delta, "profile_delta")
    table.check("precision", precision, "precision")
    return dict(profile_every=int(profile_every), profile_bin_width=float(profile_bin_width),
                profile_delta=float(profile_delta), precision=precision)


def writer_options(recorded_parameters):
    """The H5MDWriter keyword arguments of recorded()'s output settings."""
    r = recorded_parameters
    return dict(precision=r["precision"], profile_every=r["profile_every"],
                profile_bin_width=r["profile_bin_width"], profile_delta=r["profile_delta"])


def add_sampler(scene, writer):
    """Adds the in-run profile sampler of `writer` to the scene (None without in-run sums)."""
    if writer.profile_nbins == 0:
        return None
    sampler = core.ProfileSampler(writer)
    scene.add_operation(sampler, sampler.trigger)
    return sampler


def plan(profile_every, writer, precision, total_steps):
    """The start line's words for the in-run sums and the precision."""
    if not profile_every:
        sums = "no in-run profile sums"
    elif profile_every > total_steps:
        sums = f"in-run profile sums ({writer.profile_nbins} bins) at the first and last step"
    else:
        sums = f"in-run profile sums ({writer.profile_nbins} bins) every {profile_every} steps"
    return f"{sums}; particle series in {precision}"
