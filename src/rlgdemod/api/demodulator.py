"""The Demodulator (a stream of chunks) and demodulate() (a whole record)."""

from __future__ import annotations

import warnings

import numpy as np

from rlgdemod import settings as _settings
from rlgdemod import settings_file as _settings_file
from rlgdemod.api.channels import (NO_DITHER_YET, Configurator, GyroChannel, is_per_gyro,
                                   split_per_gyro)
from rlgdemod.api.checks import (DEFAULT_METHOD, check_chunk, check_n_gyros, check_out,
                                 check_pickoff, check_sample_rate, columns, deprecated, renamed,
                                 write_into)
from rlgdemod.api.stream import FastPath, Stream
from rlgdemod.core.counter import as_counts, check_layout
from rlgdemod.errors import InputError, UntunedWarning
from rlgdemod.methods import registry as _methods
from rlgdemod.result import DemodResult


class Demodulator:
    """Streaming zero-latency demodulator: feed chunks, get the same output as one pass.

    Parameters
    ----------
    fs : float
        Sample rate, Hz. Required: there is no default rate.
    method : str, optional
        One of :data:`METHODS` (default ``"kalman-iq"``, or a saved run's ``settings=``'s).
        ``"kalman-iq"`` (the default): the resonator-IQ Kalman estimator
        (docs/zero_latency_estimator.md): the dither as a phasor with its own amplitude and phase
        dynamics, its 3rd and 5th harmonics and the other gyros' coupled dither as tones, the body
        angle with rate, acceleration and jerk; zero latency by construction; its noise parameters
        tuned on the record. ``"kalman-paper"`` (alias ``"kalman"``): the seed paper's combination
        as published (FIR + two-tap Kalman stripper over the last D samples). The peers
        (docs/methods.md): ``"fir"`` (the FIR alone: its ``zero_lag`` is the delayed FIR output),
        ``"integer-period"`` (a moving average over one dither period), ``"lms"``, ``"rls"``
        (adaptive strippers), ``"notch"`` (an adaptive notch, then the FIR).
    n_gyros : int, optional
        Number of gyros (columns of the counts); by default taken from the settings (a per-gyro
        list) or the first chunk, never from reading :attr:`delay` or :attr:`settings`. Every
        chunk must have that many. (``n_axes=``: its deprecated name.)
    fir_combination : bool, optional
        For the strippers (kalman-paper, lms, rls, notch): True puts the stripper inside the
        paper's FIR combination ``zl(k) = L(k) + s(k) - s(k - D)``; False gives the stripper's own
        output (kalman-paper, lms, rls: the stripped angle, zero lag; notch: the FIR of the
        notched angle, D samples late). Default: True for kalman-paper, False for the others.
        kalman-iq, fir and integer-period have no stripper to combine (kalman-iq is zero-lag by
        itself): True is refused. (``zero_lag=``: its deprecated name.)
    pickoff : bool
        The reference of kalman-paper, lms or rls is an external dither pickoff, given with each
        chunk (``process(chunk, pickoff=...)``), instead of the band-pass of the counts.
    whole_record : bool
        The first chunk is the whole record (as in :func:`demodulate`): kalman-iq's tuning may then
        look at all of it, not only its start.
    settings : settings object or sequence of them, or a saved run's settings, optional
        Typed settings (:mod:`rlgdemod.settings`: ``FilterSettings``, ``KalmanSettings``,
        ``KalmanIQSettings``, ``LmsSettings``, ``RlsSettings``, ``NotchSettings``,
        ``IntegerPeriodSettings``, ``InputSettings``); their fields left at None are not given.
        Or what a run configured and tuned (:class:`rlgdemod.settings_file.SavedSettings`, as
        ``rlgdemod demod --save-settings FILE`` writes it: the file's path, its loaded JSON or
        :func:`~rlgdemod.settings_file.load_settings`'s result): its method, gyros and every
        setting, nothing found or tuned again, so that any split of a record gives that run's
        output bit for bit; ``fs`` must be the run's, ``method``, ``n_gyros``,
        ``fir_combination`` and ``pickoff`` may be left out (given, they must agree).
    **keywords
        The same settings as keywords (``dither_hz=343.0``, ``q3=0.05``...; the table in README.md
        and docs/methods.md, :data:`rlgdemod.settings.SETTINGS`). A list or tuple gives each gyro
        its own value. An unknown name is an :class:`InputError` naming it and its close matches.

    Notes
    -----
    Configuration from the data: without ``dither_hz``, each gyro's dither frequency is found in
    its first second (the first chunk must hold at least 0.1 s) and the filters are designed for it
    (:mod:`rlgdemod.design.autoconfig`); with ``tune`` (the default) "kalman-iq" also picks its noise
    parameters on the first chunk (up to 4 s of it; at least 1 s + the FIR delay, else its defaults,
    as ``settings["tuning"]`` says), scoring each candidate against the time-aligned FIR. What was
    found is in :attr:`settings` (``autoconfig``, ``tuning``, ``dither_hz_tracked``). Any split of a
    record whose first chunk holds the first 4 s gives exactly one :func:`demodulate` call's output;
    with ``dither_hz`` given and ``tune=False`` (or the ``iq_q_*`` values), any split at all does.

    A Demodulator deep-copies (``copy.deepcopy``) and pickles at any point of a stream, its C state
    included (plain bytes), and the copy continues bit for bit, in another process too (the
    library is loaded there again; a state from a core build of another size is refused).

    Examples
    --------
    >>> import numpy as np
    >>> from rlgdemod import Demodulator, demodulate
    >>> k = np.arange(4000)
    >>> counts = np.floor(400 * np.sin(2 * np.pi * 343 * k / 4000) + 0.3 * k).astype(np.int64)
    >>> demod = Demodulator(fs=4000.0, dither_hz=343.0, tune=False)
    >>> parts = [demod.process(c) for c in np.array_split(counts, 7)]
    >>> whole = demodulate(counts, fs=4000.0, dither_hz=343.0, tune=False)
    >>> bool(np.array_equal(np.concatenate([p.zero_lag for p in parts]), whole.zero_lag))
    True
    >>> whole.gain_names                               # kalman-iq's "gains": its dither phasor
    ('phasor_i', 'phasor_q')
    >>> auto = demodulate(counts, fs=4000.0)          # everything configured from the record
    >>> round(auto.settings[0]["autoconfig"]["dither_hz_found"], 1)
    343.0
    """

    def __init__(self, fs: float, method: str | None = None, *, n_gyros: int | None = None,
                 fir_combination: bool | None = None, pickoff: bool = False,
                 whole_record: bool = False, settings=None, **keywords):
        self.fs = check_sample_rate(fs)
        fir_combination = renamed(keywords, fir_combination, "zero_lag", "fir_combination")
        n_gyros = renamed(keywords, n_gyros, "n_axes", "n_gyros")
        # a saved run's settings (rlgdemod.settings_file): its method, its gyros, all it found
        saved = _settings_file.as_saved(settings)
        self._tuned_before: tuple = ()
        if saved is not None:
            method, fir_combination = saved.check_run(self.fs, method, fir_combination, pickoff,
                                                      check_n_gyros(n_gyros))
            n_gyros, self._tuned_before = saved.n_gyros, saved.tuned
            settings = None
        method = DEFAULT_METHOD if method is None else method
        spec = _methods.get(method)
        if fir_combination is not None and not isinstance(fir_combination, (bool, np.bool_)):
            raise InputError(f"fir_combination must be True, False or None, got {fir_combination!r}")
        if fir_combination and not spec.strips:
            why = " (it is zero-lag by itself)" if method == "kalman-iq" else ""
            raise InputError(f"fir_combination=True needs a stripper; method {method!r} has "
                             f"none{why} (strippers: "
                             f"{', '.join(m.name for m in _methods.REGISTRY.values() if m.strips)})")
        if pickoff and not spec.takes_pickoff:
            raise InputError(f"method {method!r} takes no pickoff reference (those that do: "
                             f"{', '.join(m.name for m in _methods.REGISTRY.values() if m.takes_pickoff)})")
        self.method = method
        self._spec = spec
        self.fir_combination = bool(spec.fir_combination_default if fir_combination is None
                                    else fir_combination)
        self.pickoff = bool(pickoff)
        objects = _settings.as_keywords(settings) if saved is None else saved.keywords()
        twice = sorted(set(objects) & set(keywords))
        if twice:
            raise InputError(f"setting(s) {', '.join(twice)} given both in settings= and as "
                             f"keywords")
        # a setting given as None is not given: found in the data, tuned, or its default
        given = {k: v for k, v in {**objects, **keywords}.items() if v is not None}
        self._config = Configurator(self.fs, method, given)
        lengths = {len(v) for k, v in given.items() if is_per_gyro(v, k)}
        if len(lengths) > 1:
            raise InputError(f"per-gyro settings disagree on the number of gyros: {sorted(lengths)}")
        n_gyros = check_n_gyros(n_gyros)
        if n_gyros is None and lengths:
            n_gyros = lengths.pop()
        # the number of gyros: given (n_gyros, per-gyro settings), else the first chunk's
        self._n_gyros = n_gyros
        self._channels: list[GyroChannel] | None = None
        self._stream = Stream()
        self._fast: FastPath | None = None  # made after the first chunk, when it applies
        self._whole_record = bool(whole_record)
        self._untuned_warned = False
        if self._n_gyros is not None and not self._config.finds_dither:
            self._build(self._n_gyros)  # the filters designed, and checked, now
        else:
            split_per_gyro(given, self._n_gyros or 1, method)  # an unknown setting: say so now

    @property
    def zero_lag(self) -> bool:
        """Deprecated: :attr:`fir_combination`."""
        deprecated("Demodulator.zero_lag", "Demodulator.fir_combination")
        return self.fir_combination

    @property
    def gain_names(self) -> tuple:
        """The names of the two gains of the results (``()`` for a method without gains)."""
        return tuple(self._spec.gain_names)

    @property
    def needs_data(self) -> bool:
        """True while the first chunk configures something, so that it matters where a record is
        split: without ``dither_hz`` each gyro's dither frequency is found in it; kalman-iq with
        ``tune`` (and none of ``iq_q_body``, ``iq_q_envelope``, ``iq_q_phasor`` given) is tuned on
        it; integer-period with ``period_samples="measure"`` measures its period in it. Give that
        chunk to :meth:`process` or :meth:`configure`; False once they have configured. False from
        the start when the settings say everything: then any split of a record, from its first
        sample on, gives exactly one :func:`demodulate` call's output."""
        if self._channels is not None:
            return any(c.core is None for c in self._channels)
        return self._config.needs_data(self._n_gyros or 1)

    @property
    def n_gyros(self) -> int | None:
        """How many gyros, when known before the first chunk (``n_gyros=`` or per-gyro settings);
        None until the first chunk says."""
        return self._n_gyros

    def configure(self, chunk, where: str | None = None, t=None) -> None:
        """Configure from the start of a record without demodulating it, as :meth:`process` would
        with the same first chunk: the dither frequency, kalman-iq's tuning, a measured period
        (see :attr:`needs_data`). Then :meth:`process` the record from its first sample; nothing
        is done when nothing needs the data. ``where`` (e.g. the file) starts error messages;
        ``t``: the chunk's times, as :meth:`process` takes them."""
        counts = as_counts(np.asarray(chunk), where=where or "counts")
        n_gyros = self._chunk_gyros(counts, where or "counts")
        gaps, _ = self._stream.check_times(t, counts.shape[0], where or "counts", self.fs)
        try:
            self._start(n_gyros, counts)
            for ch, col in zip(self._channels, columns(counts, n_gyros)):
                ch.configure(col, gaps)
        except InputError as e:  # e.g. no dither found: say in which file
            raise InputError(f"{where}: {e}" if where else str(e)) from None
        self._warn_untuned(where or "counts")

    def _warn_untuned(self, where: str) -> None:
        """An :class:`~rlgdemod.errors.UntunedWarning`, once per record, when the configuration
        wanted tuning (kalman-iq with ``tune``, no ``iq_q_*`` given) and a stream's first chunk
        was too short for it: the output is then the untuned defaults', not what a batch run
        gives. A whole record (``whole_record``) too short to tune on is not warned about: no
        split would tune it, and ``settings["tuning"]["skipped"]`` says so."""
        if self._untuned_warned or self._channels is None or self._whole_record:
            return
        skipped = [(i, c.settings["tuning"]["skipped"]) for i, c in enumerate(self._channels)
                   if isinstance(c.settings.get("tuning"), dict) and "skipped" in c.settings["tuning"]]
        if not skipped:
            return
        self._untuned_warned = True
        which = "" if len(self._channels) == 1 else f" (gyro {', '.join(str(i) for i, _ in skipped)})"
        warnings.warn(f"{where}: {self.method} not tuned{which}: {skipped[0][1]}; give a first "
                      f"chunk of at least 1 s + the FIR delay (or configure() with one), or the "
                      f"settings of a tuned run (settings=, saved by rlgdemod demod "
                      f"--save-settings), or tune=False to run on the defaults",
                      UntunedWarning, stacklevel=3)

    def _chunk_gyros(self, counts: np.ndarray, where: str) -> int:
        """The number of gyros of ``counts``, which must be the demodulator's when that is known."""
        n = 1 if counts.ndim == 1 else counts.shape[1]
        have = len(self._channels) if self._channels is not None else self._n_gyros
        if have is not None and n != have:
            raise InputError(f"{where}: {n} gyros (columns) given, the demodulator has {have}")
        return n

    def _build(self, n_gyros: int, counts: np.ndarray | None = None) -> None:
        given = self._config.given
        self._channels = [
            GyroChannel(self.fs, s, i, self._spec, self.fir_combination, self.pickoff,
                         given=given, coupled_hz=coupled, auto=auto,
                         tuned_before=i < len(self._tuned_before) and self._tuned_before[i])
            for i, (s, auto, coupled) in enumerate(self._config.configure(n_gyros, counts))]

    def _start(self, n_gyros: int, counts: np.ndarray) -> None:
        """Build the channels (from ``counts``, the first chunk, when it configures them) and tell
        them, at the record's start, whether that chunk is the whole record."""
        if self._channels is None:
            self._build(n_gyros, counts)
        if self._stream.samples_seen == 0:  # demodulate(): the first chunk is the whole record
            for ch in self._channels:
                ch.ctx.whole_record = self._whole_record

    @property
    def delay(self) -> int:
        """The FIR's delay, samples (gyro 0).

        Known before the first chunk when ``dither_hz`` is given: it is designed from the settings
        alone, without deciding the number of gyros (which the first chunk may still set). Without
        ``dither_hz`` the FIR is designed for the dither found in the first chunk: an
        :class:`InputError` until then.
        """
        if self._channels is not None:
            return self._channels[0].design.delay_samples
        if self._config.finds_dither:
            raise InputError(NO_DITHER_YET)
        return self._config.delay(self._n_gyros or 1)

    @property
    def settings(self) -> list[dict]:
        """Every setting used, one dict per gyro.

        Before the first chunk: known when the number of gyros is (``n_gyros``, or a per-gyro
        setting) and ``dither_hz`` is given; otherwise an :class:`InputError` says what is missing
        (reading a property never decides the number of gyros). What the data configures
        (``autoconfig``, ``tuning``) is there once a chunk has been seen.
        """
        if self._channels is None:
            if self._config.finds_dither:
                raise InputError(NO_DITHER_YET)
            if self._n_gyros is None:
                raise InputError("the settings are per gyro, and the number of gyros is not known "
                                 "before the first chunk: give n_gyros, or read them after "
                                 "process() (or configure())")
            self._build(self._n_gyros)
        return [c.settings for c in self._channels]

    def reset(self) -> None:
        """Forget the past: the next chunk starts a new record (at sample 0; a divergence is
        forgotten too). What was configured from the data (the dither frequency found,
        kalman-iq's tuning) is forgotten too, and found again in the next record's first chunk."""
        if self._channels is not None:
            if self._config.finds_dither or any(c.built_from_data for c in self._channels):
                self._channels = None
                self._untuned_warned = False
            else:
                for c in self._channels:
                    c.reset()
        self._stream.reset()
        self._fast = None  # the next chunk starts a record: the general path takes it

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        state["_fast"] = None  # kept buffers' addresses do not travel: a copy makes its own
        return state

    def process(self, chunk, *, pickoff=None, t=None, where: str = "counts",
                out: DemodResult | None = None) -> DemodResult:
        """Demodulate the next chunk: shape (n,) or (n, gyros); returns n output samples.

        ``out``: a result of an earlier call on a chunk of the same shape: its arrays are
        overwritten with this chunk's output and it is returned, so that a real-time loop on
        fixed-size chunks allocates nothing per call (with one gyro and int64 chunks of up to 4096
        samples the core writes straight into them: the fast path,
        :class:`rlgdemod.api.stream.FastPath`, one C call per chunk). A result whose arrays do not
        fit is an :class:`InputError`.

        ``pickoff``: the dither pickoff sampled with the counts, same shape (float, in pulses of
        dither angle or any scale the method's settings are tuned for); required when the
        demodulator was made with ``pickoff=True``, refused otherwise.

        ``t``: each sample's time, shape (n,): seconds (floats, on the grid ``t0 + k / fs`` of
        the first time ``t0``) or sample numbers (integers), for a record with missing samples.
        A gap of up to
        :data:`MAX_GAP_SAMPLES` is bridged by prediction (the estimator steps through the missing
        samples, keeping the dither's phase); the output is one sample for each given one, at its
        own time. Across chunks the times go on from the previous chunk's last. Time that does not
        increase, a gap longer than that or a time off the sample grid is an :class:`InputError`
        naming the first such sample. Once a stream has had ``t``, every chunk needs it.

        A stripper whose state blows up (one absurd sample, a counter glitch of 2^20 pulses, or
        settings unstable for the data) is re-initialised from the data by the core and goes on;
        each gyro's ``settings["recoveries"]`` counts those events (the output around them is not
        stripped). Should an output still not be finite, an :class:`InputError` names the gyro and
        the sample of the record (counted over every chunk since the start or :meth:`reset`) from
        which it is not; that chunk's output is not returned, and every later chunk is refused with
        the same sample number until :meth:`reset` starts a new record: nothing is dropped or made
        up between the chunks a stream has given it.
        """
        fast = self._fast
        if fast is not None and t is None and type(chunk) is np.ndarray:
            result = fast.process(chunk, pickoff, out, where)
            if result is not None:
                return result
        self._stream.check_open(where)
        counts = check_chunk(chunk, where, self._stream.samples_seen)
        if out is not None:
            check_out(out, counts.shape, where)
        n_gyros = self._chunk_gyros(counts, where)
        gaps, numbers = self._stream.check_times(t, counts.shape[0], where, self.fs)
        if self._channels is None:
            self._build(n_gyros, counts)
        pk = check_pickoff(pickoff, counts.shape, where, self.pickoff, self._stream.samples_seen)
        if gaps is not None and pk is not None and gaps.any():
            raise InputError(f"{where}: samples are missing (t) and the method takes a pickoff: a "
                             f"pickoff reference cannot be bridged; give the samples without gaps")
        self._start(n_gyros, counts)
        outs = [ch.process(c, p, gaps) for ch, c, p in
                zip(self._channels, columns(counts, n_gyros), columns(pk, n_gyros))]
        self._stream.advance(outs, self._channels, counts.shape[0], self.method, where,
                             self._whole_record, numbers)
        self._warn_untuned(where)
        zl, fir, st, gains, rejected = (np.stack([o[j] for o in outs], axis=1)
                                        if counts.ndim == 2 else outs[0][j] for j in range(5))
        if self._fast is None:
            self._fast = self._fast_path()
        result = DemodResult(zero_lag=zl, fir=fir, stripped=st, gains=gains, fs=self.fs,
                           delay=self._channels[0].design.delay_samples, method=self.method,
                           settings=[c.settings for c in self._channels],
                           gain_names=self.gain_names, rejected=rejected,
                           sample_numbers=numbers,
                           time_offset_s=0.0 if numbers is None else self._stream.time_offset_s)
        return result if out is None else write_into(out, result)

    def _fast_path(self) -> FastPath | None:
        """The fast path for the next chunks, when it applies: one gyro, on a built-in (guarded)
        core."""
        if self._whole_record or self._channels is None or len(self._channels) != 1:
            return None  # demodulate(): one chunk, no stream
        ch = self._channels[0]
        if ch.core is None or not hasattr(ch.core, "block_call"):
            return None
        fast = FastPath(ch, self._stream, {"fs": self.fs, "delay": ch.design.delay_samples,
                                           "method": self.method, "gain_names": self.gain_names},
                        self.pickoff)
        return fast if fast.run is not None else None


def demodulate(counts, fs: float, method: str | None = None, *,
               fir_combination: bool | None = None, pickoff=None, t=None, settings=None,
               **keywords) -> DemodResult:
    """Demodulate a whole record with zero latency.

    Parameters
    ----------
    counts : array_like
        The accumulated pulse counter, pulses: shape (n,) for one gyro or (n, gyros). Integers, or
        floats holding whole numbers; finite. With ``counter_bits`` set, the raw wrapping readings.
    fs : float
        Sample rate, Hz. Required: there is no default rate.
    method : str
        One of :data:`METHODS`; see :class:`Demodulator`.
    fir_combination : bool, optional
        Put the method's stripper inside the paper's FIR combination; see :class:`Demodulator`.
        (``zero_lag=``: its deprecated name.)
    pickoff : array_like, optional
        An external dither pickoff sampled with the counts, same shape: the reference of
        kalman-paper, lms and rls instead of the band-pass of the counts.
    t : array_like, optional
        Each sample's time, seconds (floats) or sample numbers (integers), for a record with missing
        samples: gaps of up to :data:`MAX_GAP_SAMPLES` are bridged by prediction, the output is
        given at the input's own times (see :meth:`Demodulator.process`).
    settings : settings object or sequence of them, optional
        See :class:`Demodulator`.
    **keywords
        The settings as keywords; see :class:`Demodulator`. ``guard`` (default True): the
        read-error guard in front of the method (docs/zero_latency_estimator.md, section 8);
        False lets every count in as read.

    Returns
    -------
    DemodResult
        ``.zero_lag`` (the method's real-time angle), ``.fir`` (the FIR of the counts, D samples
        late: the common yardstick), ``.stripped`` (pulses; for fir and integer-period the same as
        ``.zero_lag``) and ``.gains`` (the method's two coefficients, named by ``.gain_names``: w1,
        w2 for kalman-paper, lms and rls, c, rho for notch, kalman-iq's dither phasor; NaN for fir
        and integer-period), one sample per input sample, ``.rejected`` (True where the read-error
        guard held the sample's count: its output is the prediction) and ``.settings`` with the
        filters' reports and each gyro's guard counters (``settings[gyro]["read_error_guard"]``).

    Examples
    --------
    >>> import numpy as np
    >>> from rlgdemod import demodulate
    >>> k = np.arange(8000)
    >>> truth = 0.5 * k                                    # a slow constant rate, pulses
    >>> counts = np.round(truth + 500 * np.sin(2 * np.pi * 343 * k / 4000)).astype(np.int64)
    >>> out = demodulate(counts, fs=4000.0)
    >>> rms = lambda e: float(np.sqrt(np.mean(e[4000:] ** 2)))
    >>> rms(out.zero_lag - truth) < 0.5                   # sub-pulse, and no lag
    True
    >>> round(rms(out.fir - truth))                        # the FIR alone: 40 samples late
    20
    >>> demodulate(counts, fs=4000.0, method="kalman-paper", q33=0.1)
    Traceback (most recent call last):
    ...
    rlgdemod.errors.InputError: unknown setting q33 (did you mean q3?) for method 'kalman-paper'; ...
    """
    arr = np.asarray(counts)
    check_sample_rate(fs)
    if arr.size == 0 or (arr.ndim >= 1 and arr.shape[0] == 0):
        raise InputError("counts: the record is empty")
    check_layout(arr.shape, "counts")  # before building one filter set per (mistaken) gyro
    n_gyros = 1 if arr.ndim == 1 else (arr.shape[1] if arr.ndim == 2 else None)
    fir_combination = renamed(keywords, fir_combination, "zero_lag", "fir_combination")
    demod = Demodulator(fs=fs, method=method, n_gyros=n_gyros, fir_combination=fir_combination,
                        pickoff=pickoff is not None, whole_record=True, settings=settings,
                        **keywords)
    return demod.process(arr, pickoff=pickoff, t=t)
