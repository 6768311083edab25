"""The one error the Dempster–Shafer layer raises for bad input.

It is an :class:`intent.errors.IntentError` (so the CLI prints it as one line) and a
:class:`ValueError` (so numeric code that catches ``ValueError`` keeps working).
"""
from intent.errors import IntentError


class EvidenceError(IntentError, ValueError):
    """Masses, intervals, probabilities or reliabilities that are not valid evidence,
    or evidence in total conflict."""
