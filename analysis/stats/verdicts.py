"""One rule for the verdict words of the reproduction report.

Every claim of the paper is tested as a claim ``C`` (the paper's statement: a value, a law)
against an alternative ``A`` (what the measurement would show if the claim were wrong: the
law's broken form, another value), each with a p-value from the measurement with its full
error (the realisation scatter over seeds, the block error as a floor).  A p-value below
:data:`REJECT` rejects; one at or above :data:`ACCEPT` accepts (the data allow it); between
the two a hypothesis is neither.

=================  ===========================================================================
verdict            rule
=================  ===========================================================================
reproduced         C accepted and A rejected: the measurement could tell them apart and sides
                   with the paper
consistent         C accepted, A not rejected but not accepted either (or no alternative
                   stated): on the paper's side without excluding the rest
not resolved       C and A both accepted, or C neither accepted nor rejected: the errors
                   allow both
refuted            C rejected and A accepted: the paper's law fails and the alternative fits
not reproduced     C rejected, A not accepted (or none stated): the paper's number is not
                   what is measured, and no stated alternative explains it
partly             a claim of several parts whose parts get different verdicts
=================  ===========================================================================
"""

from __future__ import annotations

import math

from scipy import stats

#: p-value below which a hypothesis is rejected.
REJECT = 0.01
#: p-value at or above which a hypothesis is accepted (the data allow it).
ACCEPT = 0.05

VERDICTS = (
    "reproduced",
    "consistent",
    "not resolved",
    "refuted",
    "not reproduced",
    "partly",
)


def _state(p: float) -> str:
    if math.isnan(p):
        return "untested"
    if p < REJECT:
        return "rejected"
    return "accepted" if p >= ACCEPT else "open"


def verdict(p_claim: float, p_alternative: float = math.nan) -> str:
    """The verdict of one claim from the p-values of the claim and of its alternative.

    Parameters
    ----------
    p_claim : float
        p-value of the paper's claim given the measurement (NaN: untested).
    p_alternative : float, optional
        p-value of the stated alternative (NaN: none stated).

    Returns
    -------
    str
        One of :data:`VERDICTS` except ``partly`` (see :func:`combine`).

    Raises
    ------
    ValueError
        If the claim is untested (NaN) or a p-value lies outside [0, 1].
    """
    for p in (p_claim, p_alternative):
        if not (math.isnan(p) or 0.0 <= p <= 1.0):
            raise ValueError(f"p-values must lie in [0, 1], got {p}")
    c, a = _state(p_claim), _state(p_alternative)
    if c == "untested":
        raise ValueError("a verdict needs the claim's p-value")
    if c == "accepted":
        if a == "rejected":
            return "reproduced"
        return "not resolved" if a == "accepted" else "consistent"
    if c == "rejected":
        return "refuted" if a == "accepted" else "not reproduced"
    return "not resolved"


def combine(verdicts) -> str:
    """One verdict for a claim of several parts: the common verdict, or ``partly``."""
    verdicts = list(verdicts)
    if not verdicts:
        raise ValueError("no verdicts to combine")
    unknown = sorted(set(verdicts) - set(VERDICTS))
    if unknown:
        raise ValueError(f"unknown verdicts {unknown}; known: {VERDICTS}")
    return verdicts[0] if len(set(verdicts)) == 1 else "partly"


def p_value_of_z(z: float) -> float:
    """Two-sided Gaussian p-value of a difference of ``z`` standard errors."""
    return float(2.0 * stats.norm.sf(abs(z)))


def value_verdict(measured: float, error: float, claimed: float, alternative: float) -> str:
    """Verdict of a claimed value against an alternative value, from one measurement with its
    standard error: :func:`verdict` of the two Gaussian p-values."""
    if not error > 0:
        raise ValueError(f"error must be > 0, got {error}")
    return verdict(
        p_value_of_z((measured - claimed) / error), p_value_of_z((measured - alternative) / error)
    )


def interval_p(log_ratio: float, sigma: float, lo: float, hi: float) -> float:
    """Two-sided Gaussian p-value of ``|log_ratio|`` lying in ``[lo, hi]``: its distance from
    the interval in standard errors ``sigma`` (1 inside it)."""
    a = abs(log_ratio)
    distance = max(lo - a, a - hi, 0.0)
    return float(2.0 * stats.norm.sf(distance / sigma)) if sigma > 0 else float(distance == 0)


def difference_verdict(difference: float, error: float, within: float, beyond: float) -> str:
    """Verdict of "the two agree" for a difference of two measurements, as an equivalence
    question: the claim is a difference within ``within`` either way, the alternative one of
    at least ``beyond``, each tested with :func:`interval_p`.  ``not resolved`` for a
    difference that is not finite or has no error."""
    if not (math.isfinite(difference) and error > 0):
        return "not resolved"
    if not 0.0 < within <= beyond:
        raise ValueError(f"need 0 < within <= beyond, got {within}, {beyond}")
    return verdict(
        interval_p(difference, error, 0.0, within),
        interval_p(difference, error, beyond, math.inf),
    )


def ratio_verdict(ratio: float, ratio_err: float, within: float, beyond: float) -> str:
    """Verdict of "the two agree" for a ratio of two measurements, as an equivalence question:
    the claim is a ratio within a factor ``within`` either way, the alternative one of at least
    ``beyond`` either way, each tested on the log ratio (standard error ``ratio_err /
    ratio``) with :func:`interval_p`.  ``not resolved`` for a ratio that is not positive or
    has no error."""
    if not (ratio > 0 and ratio_err > 0):
        return "not resolved"
    if not 1.0 < within <= beyond:
        raise ValueError(f"need 1 < within <= beyond, got {within}, {beyond}")
    log_ratio, sigma = math.log(ratio), ratio_err / ratio
    return verdict(
        interval_p(log_ratio, sigma, 0.0, math.log(within)),
        interval_p(log_ratio, sigma, math.log(beyond), math.inf),
    )
