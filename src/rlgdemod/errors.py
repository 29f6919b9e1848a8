"""Errors raised by rlgdemod.

Every error a user can cause is an :class:`InputError` (a ``ValueError``) whose message names the
file, column or sample and says what is wrong; the command line prints that message as one line.
"""


class InputError(ValueError):
    """Bad input or settings: the message says where and what."""


class CoreError(RuntimeError):
    """The compiled core refused a configuration that Python had accepted (a bug: please report)."""


class UntunedWarning(UserWarning):
    """A demodulator that was to tune itself on the data could not (its first chunk too short)
    and runs on its untuned defaults: less accurate than a tuned run."""
