"""The metrics a scenario expectation can name, and how each is read over a window.

Every metric is one of the ``btstudio sim`` report's figures, made readable over a time
window of one run (see :mod:`btstudio.scenario.probe` for how they are sampled):

========================  ===========================================================
``food_eaten``            pellets eaten in the window (also ``flee_events``,
                          ``chases``, ``feints``, ``displays``, ``courtships``: counts
                          of started flights, chases, feint attacks, threat displays,
                          courtship displays)
``share_in_branch``       share of the fish-ticks spent in top-level branch ``branch``
``seconds_in_branch``     fish-seconds spent in ``branch`` (summed over the fish)
``polarization``          mean school polarization ``|sum v_hat| / N``
``nnd_body_lengths``      mean nearest-neighbour distance within the species, in
                          body lengths (sampled every 10 ticks)
``depth_band_share``      share of fish-ticks inside the species' depth band
``hunger`` / ``stress``   mean need level over fish and ticks (0..1)
/ ``fatigue``
``outside_tank``          fish-ticks with the body poking through glass, bottom or
                          surface (all fish only)
``obstacle_penetrations`` fish-ticks with the body inside decoration (all fish only)
``nan_count``             fish-ticks with a non-finite position or velocity (all fish)
``max_corner_stuck_s``    the longest continuous time a fish stayed in a corner zone
``count``                 fish of the species (or all fish)
========================  ===========================================================
"""

from __future__ import annotations

from dataclasses import dataclass

#: How a metric combines the ticks of a window.
#: ``delta``: a cumulative count, value at the end minus value before the window;
#: ``ratio``: cumulative numerator / cumulative denominator over the window;
#: ``fish_seconds``: cumulative fish-ticks times dt; ``max_run``: longest streak;
#: ``constant``: does not depend on the window.
KINDS = ("delta", "ratio", "fish_seconds", "max_run", "constant")


@dataclass(frozen=True)
class MetricSpec:
    """One metric: its name, how windows read it, and what it needs."""

    name: str
    kind: str
    doc: str
    needs_branch: bool = False
    all_fish_only: bool = False


METRICS: dict[str, MetricSpec] = {
    m.name: m
    for m in (
        MetricSpec("food_eaten", "delta", "pellets eaten in the window"),
        MetricSpec("flee_events", "delta", "flights started in the window"),
        MetricSpec("chases", "delta", "chases started in the window"),
        MetricSpec("feints", "delta", "feint attacks started in the window"),
        MetricSpec("displays", "delta", "threat displays started in the window"),
        MetricSpec("courtships", "delta", "courtship displays started in the window"),
        MetricSpec(
            "share_in_branch", "ratio", "share of fish-ticks in the branch", needs_branch=True
        ),
        MetricSpec(
            "seconds_in_branch",
            "fish_seconds",
            "fish-seconds spent in the branch (summed over the fish)",
            needs_branch=True,
        ),
        MetricSpec("polarization", "ratio", "mean school polarization |sum v_hat| / N"),
        MetricSpec("nnd_body_lengths", "ratio", "mean nearest-neighbour distance in body lengths"),
        MetricSpec("depth_band_share", "ratio", "share of fish-ticks inside the depth band"),
        MetricSpec("hunger", "ratio", "mean hunger over fish and ticks"),
        MetricSpec("stress", "ratio", "mean stress over fish and ticks"),
        MetricSpec("fatigue", "ratio", "mean fatigue over fish and ticks"),
        MetricSpec(
            "outside_tank", "delta", "fish-ticks poking out of the tank", all_fish_only=True
        ),
        MetricSpec(
            "obstacle_penetrations",
            "delta",
            "fish-ticks inside decoration",
            all_fish_only=True,
        ),
        MetricSpec("nan_count", "delta", "fish-ticks with non-finite state", all_fish_only=True),
        MetricSpec("max_corner_stuck_s", "max_run", "longest continuous stay in a corner, s"),
        MetricSpec("count", "constant", "number of fish"),
    )
}
