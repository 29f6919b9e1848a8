"""Simulated counter output of mechanically dithered ring laser gyros, with ground truth.

:func:`simulate` returns a :class:`Record`: the counter readings a demodulator sees, and the angle an
ideal demodulator would output. Named scenarios (:func:`list_scenarios`) set up typical cases; every
parameter can be overridden by keyword. :func:`unwrap_counts` and :func:`wrap_counts` convert between
a fixed-width counter and 64-bit counts.

The model, per gyro axis (angles in pulses; one pulse is ``pulse_arcsec`` of angle):

* Body motion ``b(t)`` (``motion``), times ``axis_scale``; every profile starts at angle 0 and is
  integrated analytically, so ``b`` is exact at every sample:

  - ``static``; ``rate``: ``rate_deg_s * t``;
  - ``sine``: ``amplitude_deg * (sin(2 pi freq_hz t + phase) - sin(phase))``;
  - ``sector_scan``: from rest, accelerate at ``accel_deg_s2`` to ``scan_rate_deg_s``, cruise,
    decelerate to rest at ``+sector_deg``, then the same back to 0, and again (a triangular rate
    profile, peak ``sqrt(accel_deg_s2 * sector_deg)``, if the sector is too short to reach the
    cruise rate);
  - ``turntable``: at rest for ``static_s``, then step ``i`` starts at ``static_s + i *
    turntable_step_s``: the rate ramps at ``accel_deg_s2`` from the previous step's rate to
    ``turntable_rates_deg_s[i]`` and holds it to the step's end; the last rate is held to the end;
  - ``user``: ``rate_deg_s`` as a NumPy array of per-sample rates (linear between samples, the angle
    their trapezoid integral) or ``angle_deg`` as a NumPy array of per-sample angles.
* Truth ``T(t) = counter_start + p0 + (1 + scale_factor_ppm 1e-6) b(t) + bias t + W(t)`` with ``p0``
  the sub-pulse phase at t = 0 and ``W`` the angle random walk (a Wiener process sampled exactly).
* Dither ``d(t)``: the position of a 2nd-order resonator (``dither_hz``, ``q_factor``), discretised
  exactly for a drive held constant over each sample (as a digital drive is), with its coefficients
  refreshed often enough to follow a drifting frequency. The drive is a sinusoid at the dither
  frequency whose nominal level holds the amplitude at ``dither_pulses``; noise injection multiplies it
  by ``1 + noise_injection * U(-1, 1)``, a new value every U(``noise_hold_ms``) ms, which the resonator
  smooths (time constant ``q_factor / (pi dither_hz)``) into a wandering amplitude. 3rd and 5th
  harmonics ride on the resonator's amplitude and phase; each axis also sees ``coupling`` times the
  other axes' dither.
* Lock-in (off by default): ``adler`` adds at each zero crossing of the total rate the phase kick of
  the Adler equation integrated through the crossing, ``-2 Omega_L / sqrt(|d rate/dt|) *
  sin(psi + sign pi/4)`` pulses (psi the Sagnac phase, pi/2 per pulse); ``deadzone`` replaces each
  sample's increment by the averaged Adler beat ``sign(x) sqrt(x^2 - (Omega_L/fs)^2)`` (0 inside the
  dead zone), which suits an undithered gyro.
* Counter: ``counts = floor(T + d + lock-in error + 1/2)``, wrapped to ``counter_bits`` as a signed
  two's-complement value. The half pulse makes the average count of a well-dithered gyro equal
  ``T + d``, so a perfect low-pass of ``counts - dither`` matches ``truth`` without offset.
* Field faults (all off by default; the ``read_errors``, ``slips``, ``shock``, ``vibration``,
  ``vibration_band``, ``dropped_samples`` and ``field`` scenarios turn them on). Drawn ones lie after
  ``faults_after_s``, each in its own time slot (at least 50 ms apart); where each one is, and how
  big, is in ``params`` (``read_error_samples``, ``slip_values``, ``drop_lengths``, ``shock_at_s``...).

  - *shocks* (body motion, in ``T``): a rate pulse of ``shock_rate_deg_s``, each edge
    ``shock_rise_ms`` long (``half_sine``: ``(1 - cos(pi u / rise)) / 2`` of the peak; ``ramp``:
    linear), ``shock_hold_ms`` at the peak, then back to the profile's rate; the angle is the exact
    integral, so the shock leaves the body turned by ``rate x (rise + hold)``;
  - *vibration* (body motion, in ``T``, pulses): tones ``vibration_pulses (sin(2 pi f t + phase) -
    sin(phase))`` at each ``vibration_hz``, or band-limited noise (``vibration_band_hz``): 64 tones of
    drawn frequency in the band whose total RMS is ``vibration_pulses / sqrt(2)``;
  - *read errors* (counter only): one sample's count is off by a drawn 100 to 10 000 pulses
    (log-uniform, either sign), the next one right: ``truth`` does not see them;
  - *slips* (counter): from one sample on the count carries a drawn whole number of pulses more or
    less, and keeps it. No counts can tell that offset from angle once it has stayed, so the angle
    a demodulator should output follows it: ``truth`` carries it too, ``Record.slip_offset`` says
    how much (``truth - slip_offset`` is the angle without slips);
  - *dropped samples* (the logger): ``drops`` gaps of 1 to 20 consecutive samples are missing from
    the record; the counter kept counting, so the next kept sample holds the whole increment.
    ``Record.sample_numbers`` numbers the kept samples (``Record.t`` their times); ``truth`` is the
    angle at each kept sample.

Records are generated in chunks with carried state and per-block random generators keyed by sample
index, so any length fits in bounded working memory and the same seed gives the same record bit for
bit, whatever the chunking.

This module is the driver (:func:`simulate` runs the axes chunk by chunk, couples them, applies the
counter and the logger) and the record; the parts it drives are :mod:`~rlgdemod.sim.parameters`
(merging and checking the parameters, the random streams), :mod:`~rlgdemod.sim.motion` (the body
motion profiles), :mod:`~rlgdemod.sim.gyro` (one gyro: dither, truth, lock-in) and
:mod:`~rlgdemod.sim.faults` (the field faults).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rlgdemod.core.counter import CounterUnwrapper
from rlgdemod.errors import InputError
from rlgdemod.lazy import lazy_module
from rlgdemod.sim.gyro import GyroAxis
from rlgdemod.sim.parameters import check_bits, check_integer, resolve
from rlgdemod.sim.parameters import MAX_FS_HZ, MAX_SAMPLES  # noqa: F401  (importable here, as before the split)
from rlgdemod.sim.scenarios import PARAMETERS, SCENARIOS

_signal = lazy_module("scipy.signal")  # Record.sensed() only

__all__ = ["Record", "list_scenarios", "simulate", "unwrap_counts", "wrap_counts"]

_CHUNK = 1 << 16  # samples generated per pass: bounds the working memory, not the result

# --------------------------------------------------------------------------------------------------
# The record and the public helpers


@dataclass
class Record:
    """A simulated gyro recording with its ground truth.

    For one axis the arrays have shape ``(n,)``, for several ``(n, axes)``.

    Attributes
    ----------
    counts : ndarray of int64
        What the counter shows at each sample, pulses: wrapped to ``counter_bits`` as a signed
        two's-complement value when ``counter_bits < 64``.
    truth : ndarray of float64
        The low-frequency angle an ideal demodulator would output, pulses: body angle (scale factor
        applied) + bias + angle random walk, on the scale of the unwrapped counts (not wrapped);
        on a lock-in gyro the counts carry the lock-in walk too (:meth:`sensed` adds it).
        Its resolution is that of float64 at the size of the angle: 2**-12 pulse at 2**40.
    fs : float
        Sample rate, Hz.
    params : dict
        Every parameter used (random draws resolved), JSON-serialisable; units in the key names and
        in ``params["units"]``.
    counter_bits : int
        Counter width, bits.
    dither : ndarray of float64
        The dither angle added to each axis (own dither, harmonics and coupled dither), pulses.
    slip_offset : ndarray of int64 or None
        The counter's slips summed up to each sample, pulses (None without slips): ``truth``
        carries them (a demodulator follows a slip), ``truth - slip_offset`` is the angle without.
    sample_numbers : ndarray of int64 or None
        The logger's number of each kept sample when samples were dropped (``drops``), None when
        every sample was kept; the sample times are ``t = sample_numbers / fs``.
    lock_error : ndarray of float64 or None
        The lock-in error in the counts at each sample, pulses (None without lock-in): the counter
        shows ``floor(truth + dither + lock_error + 1/2)`` (before its faults and wrap). It is the
        gyro's error, not the demodulator's: no counts can tell its low-frequency part (the random
        walk it adds) from angle, so an error against ``truth`` on a lock-in record includes it;
        :meth:`sensed` is the angle a demodulator can follow.
    """

    counts: np.ndarray
    truth: np.ndarray
    fs: float
    params: dict
    counter_bits: int
    dither: np.ndarray
    slip_offset: np.ndarray | None = None
    sample_numbers: np.ndarray | None = None
    lock_error: np.ndarray | None = None

    def sensed(self, cutoff_hz: float | None = None) -> np.ndarray:
        """The angle the counts carry below the dither, pulses: ``truth`` plus the lock-in error's
        part below ``cutoff_hz`` (default: half the lowest dither frequency), low-passed with zero
        phase (a Butterworth of order 4, forward and backward, over the kept samples as if they
        were contiguous), so that a zero-lag demodulator's output is judged against what the
        counter measured. Without lock-in, ``truth`` itself.

        >>> rec = simulate("lock_in", seconds=1.0, seed=1)
        >>> bool(np.abs(rec.sensed() - rec.truth).max() > 0)  # the lock-in walk is in the counts
        True
        >>> simulate("static", seconds=0.1).sensed() is not None
        True
        """
        if self.lock_error is None:
            return self.truth
        if cutoff_hz is None:  # params always hold the dither frequency (one, or one a gyro)
            cutoff_hz = 0.5 * float(np.min(self.params["dither_hz"]))
        sos = _signal.butter(4, cutoff_hz, fs=self.fs, output="sos")
        return self.truth + _signal.sosfiltfilt(sos, self.lock_error, axis=0)

    def __len__(self) -> int:
        return int(self.counts.shape[0])

    @property
    def n_axes(self) -> int:
        """Number of gyro axes."""
        return 1 if self.counts.ndim == 1 else int(self.counts.shape[1])

    @property
    def t(self) -> np.ndarray:
        """Sample times, s (of the kept samples when some were dropped)."""
        if self.sample_numbers is not None:
            return self.sample_numbers / self.fs
        return np.arange(len(self)) / self.fs

    def unwrapped(self) -> np.ndarray:
        """The counts unwrapped to 64 bits (starting from the first reading), pulses."""
        return unwrap_counts(self.counts, self.counter_bits)


def list_scenarios() -> dict[str, str]:
    """The named scenarios of :func:`simulate`, each with a one-line description.

    Returns
    -------
    dict of str to str
        Scenario name -> description.

    Examples
    --------
    >>> from rlgdemod.sim.simulator import list_scenarios
    >>> scenarios = list_scenarios()
    >>> "radar_scan" in scenarios
    True
    >>> scenarios["high_rate"]
    'constant 100 deg/s, for long runs (a 32-bit counter wraps after ~46 min)'
    """
    return {name: desc for name, (desc, _) in SCENARIOS.items()}


def _as_int_counts(counts, name: str) -> np.ndarray:
    c = np.asarray(counts)
    if c.dtype.kind not in "iu":
        raise InputError(f"{name}: counts must be integers, got dtype {c.dtype}")
    return c.astype(np.int64, copy=False)


def wrap_counts(counts, bits: int) -> np.ndarray:
    """Wrap 64-bit counts to a ``bits``-wide signed two's-complement counter.

    Parameters
    ----------
    counts : array_like of int
        Counts, pulses.
    bits : int
        Counter width, 2 to 64 bits.

    Returns
    -------
    ndarray of int64
        The counter readings, in ``[-2**(bits-1), 2**(bits-1))``, same shape.

    Examples
    --------
    >>> import numpy as np
    >>> from rlgdemod.sim.simulator import wrap_counts
    >>> wrap_counts(np.array([32767, 32768, 65536, -32769]), 16).tolist()
    [32767, -32768, 0, 32767]
    """
    bits = check_bits(bits)
    c = _as_int_counts(counts, "wrap_counts")
    if bits == 64:
        return c.copy()
    half = 1 << (bits - 1)
    return ((c + half) & ((1 << bits) - 1)) - half


def unwrap_counts(counts, bits: int) -> np.ndarray:
    """Undo a ``bits``-wide counter's wrap-around.

    Consecutive readings are differenced modulo ``2**bits`` into ``[-2**(bits-1), 2**(bits-1))`` (so
    the counter must move less than half its range between samples) and summed, starting from the
    first reading. A 2-D input is unwrapped along axis 0 (samples), each column on its own.

    Parameters
    ----------
    counts : array_like of int
        Counter readings, pulses, shape ``(n,)`` or ``(n, axes)``.
    bits : int
        Counter width, 2 to 64 bits.

    Returns
    -------
    ndarray of int64
        The 64-bit counts, pulses, same shape; ``out[0] == counts[0]``.

    Examples
    --------
    >>> import numpy as np
    >>> from rlgdemod.sim.simulator import unwrap_counts
    >>> unwrap_counts(np.array([32766, 32767, -32768, -32767, 32767]), 16).tolist()
    [32766, 32767, 32768, 32769, 32767]
    """
    bits = check_bits(bits)
    c = _as_int_counts(counts, "unwrap_counts")
    if c.ndim == 0:
        raise InputError("unwrap_counts: counts must be an array of samples, got a scalar")
    return CounterUnwrapper(bits).process(c)  # the demodulator's own (streaming) unwrapper


# --------------------------------------------------------------------------------------------------
# The simulator


def simulate(scenario: str = "static", seconds: float = 2.0, fs: float = 4000.0, seed: int = 0, *,
             _chunk_samples: int = _CHUNK, **overrides) -> Record:
    """Simulate the counter output of one or more dithered ring laser gyros, with ground truth.

    Parameters
    ----------
    scenario : str
        A named set of overrides (see :func:`list_scenarios`); ``"static"`` is the plain defaults.
    seconds : float
        Record length, s; the record has ``round(seconds * fs)`` samples.
    fs : float
        Sample rate, Hz.
    seed : int
        Seed of every random draw (``numpy.random.PCG64``): the same seed gives the same record bit
        for bit.
    **overrides
        Any model parameter, overriding the scenario's and the defaults (names carry their units;
        parameters marked *per axis* take one value, or a list of one value per axis):

        <<PARAMETERS>>

    Returns
    -------
    Record
        ``counts`` (int64, wrapped to ``counter_bits``), ``truth`` and ``dither`` (float64, pulses),
        ``fs`` (Hz), ``counter_bits`` and ``params``; shape ``(n,)`` for one axis, ``(n, axes)``.

    Raises
    ------
    rlgdemod.errors.InputError
        Unknown scenario or parameter (the message lists the valid ones), or a value out of range
        (a dither at or above fs/2, a ramp that does not fit its turntable step, a user array of the
        wrong length, ...).

    Examples
    --------
    >>> import numpy as np
    >>> from rlgdemod.sim.simulator import simulate
    >>> rec = simulate("radar_scan", seconds=0.5, seed=1)
    >>> rec.counts.shape, rec.counts.dtype, rec.fs
    ((2000,), dtype('int64'), 4000.0)
    >>> total = rec.truth + rec.dither  # the counter shows the whole pulses of this
    >>> bool(np.all((rec.counts <= total + 0.5) & (total + 0.5 < rec.counts + 1)))
    True
    >>> round(rec.params["dither_hz"]), rec.params["units"]["arw_deg_rth"]
    (343, 'deg/sqrt(h)')
    >>> three = simulate("three_axes", seconds=0.25, counter_bits=16, counter_start=32767)
    >>> three.counts.shape, int(three.counts.max()) < 2**15
    ((1000, 3), True)
    """
    chunk = check_integer("_chunk_samples", _chunk_samples, 1, 1 << 30)
    glob, settings, params = resolve(scenario, seconds, fs, seed, overrides)
    n, axes, fs = glob["n"], glob["axes"], glob["fs"]
    gyros = [GyroAxis(s, glob) for s in settings]
    need_rate = any(g.lockin > 0 for g in gyros)
    counts = np.empty((n, axes), dtype=np.int64)
    truth = np.empty((n, axes))
    dither = np.empty((n, axes))
    bits = glob["counter_bits"]
    plan = glob["faults"]
    slip_offset = np.zeros((n, axes), dtype=np.int64) if any(plan.slip_samples) else None
    lock_error = np.zeros((n, axes)) if need_rate else None
    for i0 in range(0, n, chunk):
        i1 = min(n, i0 + chunk)
        t = np.arange(i0, i1) / fs
        own = [g.dither(i0, i1, t, need_rate) for g in gyros]
        for a, g in enumerate(gyros):
            d, dr = own[a]
            for b in range(axes):  # coupling, summed in a fixed order (no BLAS)
                cab = g.s["coupling_row"][b]
                if cab != 0.0 and gyros[b].resonator is not None:
                    d = d + cab * own[b][0]
                    if need_rate:
                        dr = dr + cab * own[b][1]
            rel, body_rate = g.truth(i0, i1, t, need_rate)
            total = rel + d
            if g.lockin > 0:
                lock = g.lock_error(i0, total, body_rate + dr)
                total = total + lock
                lock_error[i0:i1, a] = lock
            start = g.s["counter_start"]
            c = np.floor(total + 0.5).astype(np.int64) + start
            truth[i0:i1, a] = rel + start
            if plan.any_counter_fault:  # the counter's faults: its count, not the angle, is wrong
                read, slip = plan.counter_faults(a, i0, i1)
                c = c + read + slip
                if slip_offset is not None:  # the counter measures it from the slip on (sim.faults)
                    truth[i0:i1, a] += slip
                    slip_offset[i0:i1, a] = slip
            counts[i0:i1, a] = wrap_counts(c, bits) if bits < 64 else c
            dither[i0:i1, a] = d
    kept = plan.kept()
    numbers = None
    if kept is not None:  # the logger's drops: the kept samples and their sample numbers
        counts, truth, dither = counts[kept], truth[kept], dither[kept]
        slip_offset = None if slip_offset is None else slip_offset[kept]
        lock_error = None if lock_error is None else lock_error[kept]
        numbers = kept.astype(np.int64)
    if axes == 1:
        counts, truth, dither = counts[:, 0], truth[:, 0], dither[:, 0]
        slip_offset = None if slip_offset is None else slip_offset[:, 0]
        lock_error = None if lock_error is None else lock_error[:, 0]
    return Record(counts=counts, truth=truth, fs=fs, params=params, counter_bits=bits, dither=dither,
                  slip_offset=slip_offset, sample_numbers=numbers, lock_error=lock_error)


def _parameter_doc() -> str:
    lines = []
    for name, (default, unit, per_axis, meaning) in PARAMETERS.items():
        unit_txt = f", {unit}" if unit and unit != "1" else ""
        axis_txt = ", per axis" if per_axis else ""
        lines.append(f"* ``{name}`` (default ``{default!r}``{unit_txt}{axis_txt}): {meaning}.")
    return "\n        ".join(lines)


if simulate.__doc__:
    simulate.__doc__ = simulate.__doc__.replace("<<PARAMETERS>>", _parameter_doc())
