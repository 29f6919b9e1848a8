"""The simulator's parameter table (defaults, units, meaning) and its named scenarios.

Private to :mod:`rlgdemod.sim.simulator`, which documents the physics. Every parameter name carries its
unit where it has one (``dither_hz``, ``arw_deg_rth``); dimensionless ones are listed in ``UNITS``.
A scenario is a plain dict of overrides on ``DEFAULTS``; the caller's own overrides win over it.
"""

from __future__ import annotations

#: Default dither frequencies of the axes of a block, Hz (kept apart so that they do not beat).
AXIS_DITHER_HZ = (343.0, 379.0, 411.0)

#: name -> (default, unit, per_axis, meaning). ``per_axis``: a list of one value per axis is accepted.
#: A table, one row a parameter: rows of one kind share their shape (read errors, slips and drops
#: each have a count, a [low, high], positions and values) by design, not by copying.
PARAMETERS: dict[str, tuple] = {
    # geometry of the block and the counter
    "axes": (1, "gyros", False, "number of gyro axes, 1 to 3"),
    "pulse_arcsec": (0.466, "arcsec", False, "angle of one counter pulse"),
    "counter_bits": (32, "bits", False, "counter width, 2 to 64; below 64 the counts wrap as two's "
                     "complement"),
    "counter_start": (0, "pulses", True, "counter reading at t = 0 (before the sub-pulse phase)"),
    "counter_phase_pulses": (None, "pulses", True, "sub-pulse phase of the angle at t = 0, in "
                             "[-0.5, 0.5); None draws it from the seed"),
    # dither
    "dither_hz": (None, "Hz", True, "dither frequency at t = 0; None: 343 Hz, or 343/379/411 Hz "
                  "for the axes of a block"),
    "dither_pulses": (500.0, "pulses", True, "peak dither amplitude the amplitude control holds; "
                      "0 turns the dither off"),
    "dither_phase_deg": (None, "deg", True, "phase of the dither at t = 0 (cosine); None draws it "
                         "from the seed"),
    "q_factor": (200.0, "1", True, "quality factor of the dither resonator, 5 or more"),
    "noise_injection": (0.0, "fraction", True, "drive noise injection: the drive level is "
                        "1 + noise_injection * U(-1, 1) of nominal, 0 turns it off"),
    "noise_hold_ms": ([50.0, 90.0], "ms", False, "each drive level is held U(low, high) ms"),
    "dither_drift_hz": (0.0, "Hz", True, "linear dither-frequency drift over the whole record (the "
                        "frequency at the end is dither_hz + dither_drift_hz)"),
    "dither_thermal_hz": (0.0, "Hz", True, "sinusoidal (thermal) drift: the frequency is "
                          "dither_hz + dither_thermal_hz sin(2 pi t / dither_thermal_period_s)"),
    "dither_thermal_period_s": (600.0, "s", True, "period of the sinusoidal drift"),
    "harmonic3": (0.0, "fraction", True, "3rd-harmonic amplitude, fraction of the fundamental"),
    "harmonic3_phase_deg": (0.0, "deg", True, "3rd-harmonic phase relative to 3x the fundamental's"),
    "harmonic5": (0.0, "fraction", True, "5th-harmonic amplitude, fraction of the fundamental"),
    "harmonic5_phase_deg": (0.0, "deg", True, "5th-harmonic phase relative to 5x the fundamental's"),
    "coupling": (0.005, "fraction", False, "each gyro's dither seen in the others' outputs: a "
                 "number, or an axes x axes matrix with a zero diagonal (row: the gyro that sees)"),
    # sensor errors
    "arw_deg_rth": (0.003, "deg/sqrt(h)", True, "angle random walk"),
    "bias_deg_h": (0.0, "deg/h", True, "constant rate bias"),
    "scale_factor_ppm": (0.0, "ppm", True, "scale-factor error on the body motion"),
    "lockin_deg_s": (0.0, "deg/s", True, "lock-in threshold; 0 turns lock-in off"),
    "lockin_model": ("adler", "", False, "'adler': phase kick at each zero crossing of the rate "
                     "(dithered gyro); 'deadzone': averaged Adler beat per sample (undithered)"),
    "lockin_phase_deg": (0.0, "deg", True, "backscatter phase of the lock-in coupling"),
    # body motion
    "motion": ("static", "", False, "static, rate, sine, sector_scan, turntable or user"),
    "axis_scale": (1.0, "1", True, "each axis's body motion is this multiple of the profile"),
    "rate_deg_s": (0.0, "deg/s", True, "constant rate (motion='rate'); a NumPy array of n samples "
                   "(or n x axes) is a user rate profile, linear between samples"),
    "angle_deg": (None, "deg", False, "a NumPy array of n samples (or n x axes): user body angle"),
    "amplitude_deg": (1.0, "deg", True, "sine: angle amplitude"),
    "freq_hz": (0.1, "Hz", True, "sine: frequency"),
    "phase_deg": (0.0, "deg", True, "sine: phase at t = 0 (the angle starts at 0 anyway)"),
    "scan_rate_deg_s": (90.0, "deg/s", True, "sector scan: cruise rate"),
    "sector_deg": (90.0, "deg", True, "sector scan: width of the sector"),
    "accel_deg_s2": (400.0, "deg/s^2", True, "sector scan and turntable: angular acceleration"),
    "static_s": (1.0, "s", True, "turntable: time at rest before the first rate step"),
    "turntable_rates_deg_s": ([20.0, 50.0, -50.0, 100.0], "deg/s", False,
                              "turntable: rate of each step; the last one is held to the end"),
    "turntable_step_s": (1.0, "s", True, "turntable: duration of each step, ramp included"),
    # field faults (rlgdemod.sim.faults): drawn ones lie after faults_after_s, at least ~50 ms apart;
    # sample indices are those of the whole record, before dropped samples are removed
    "faults_after_s": (1.0, "s", False, "drawn faults (read errors, slips, drops, shocks) lie "
                       "between this time and 0.1 s before the end (in a shorter record: its "
                       "middle half), each in its own slot, at least 50 ms apart"),
    "read_errors": (0, "", False, "single-sample counter read errors per axis: one sample's count "
                    "is wrong, the next one right again"),
    "read_error_pulses": ([100.0, 10000.0], "pulses", False, "[low, high] of the read errors' "
                          "size, drawn log-uniform, sign drawn"),
    "read_error_samples": (None, "samples", False, "sample index of each read error (with "
                           "read_error_values, every axis); None draws read_errors of them"),
    "read_error_values": (None, "pulses", False, "each read error's signed size, pulses (with "
                          "read_error_samples)"),
    "slips": (0, "", False, "counter slips per axis: from one sample on, the count carries an "
              "extra whole number of pulses, which stays; truth carries it too (what a "
              "demodulator follows: Record.slip_offset)"),
    "slip_pulses": ([1, 100], "pulses", False, "[low, high] of the slips' size, whole pulses "
                    "drawn uniform, sign drawn"),
    "slip_samples": (None, "samples", False, "first sample of each slip (with slip_values, every "
                     "axis); None draws slips of them"),
    "slip_values": (None, "pulses", False, "each slip's signed size, whole pulses (with "
                    "slip_samples)"),
    "drops": (0, "", False, "gaps where the logger dropped consecutive samples (the counter keeps "
              "counting: the next kept sample holds the whole increment); the record keeps "
              "sample_numbers"),
    "drop_length_samples": ([1, 20], "samples", False, "[low, high] of each gap's length, drawn "
                            "uniform"),
    "drop_samples": (None, "samples", False, "first missing sample of each gap (with "
                     "drop_lengths); None draws drops of them"),
    "drop_lengths": (None, "samples", False, "each gap's length (with drop_samples)"),
    "shocks": (0, "", False, "mechanical shocks: a rate pulse of shock_rate_deg_s on top of the "
               "motion (every axis, times axis_scale)"),
    "shock_rate_deg_s": (150.0, "deg/s", False, "shock: peak rate (its sign is the pulse's)"),
    "shock_rise_ms": (5.0, "ms", False, "shock: duration of each edge, 0 to 100 % of the peak "
                      "rate (the fall is the rise mirrored)"),
    "shock_hold_ms": (10.0, "ms", False, "shock: time held at the peak rate between the edges"),
    "shock_shape": ("half_sine", "", False, "shock edges: 'half_sine' (rate (1 - cos(pi u / "
                    "rise)) / 2, smooth) or 'ramp' (linear)"),
    "shock_at_s": (None, "s", False, "start time of each shock; None draws shocks of them"),
    "vibration_pulses": (0.0, "pulses", False, "angular vibration on top of the motion: each "
                         "tone's angle amplitude, or sqrt(2) x the RMS of band noise; 0 turns it "
                         "off"),
    "vibration_hz": ([80.0], "Hz", False, "vibration tones' frequencies"),
    "vibration_band_hz": (None, "Hz", False, "[low, high]: band-limited vibration noise (64 tones "
                          "of drawn frequency and phase in the band) instead of the tones"),
}

DEFAULTS = {name: spec[0] for name, spec in PARAMETERS.items()}
UNITS = {name: spec[1] for name, spec in PARAMETERS.items() if spec[1]}
PER_AXIS = frozenset(name for name, spec in PARAMETERS.items() if spec[2])

#: name -> (one-line description, overrides on DEFAULTS).
SCENARIOS: dict[str, tuple[str, dict]] = {
    "static": ("gyro at rest: dither, ARW 0.003 deg/sqrt(h), counter quantisation", {}),
    "slow_tracking": ("slow sine tracking: 1 deg at 0.1 Hz",
                      {"motion": "sine", "amplitude_deg": 1.0, "freq_hz": 0.1}),
    "fast_tracking": ("fast sine tracking: 5 deg at 1 Hz (31 deg/s peak)",
                      {"motion": "sine", "amplitude_deg": 5.0, "freq_hz": 1.0}),
    "high_rate": ("constant 100 deg/s, for long runs (a 32-bit counter wraps after ~46 min)",
                  {"motion": "rate", "rate_deg_s": 100.0}),
    "radar_scan": ("radar sector scan: 90 deg sector at 90 deg/s, 400 deg/s^2 turn-arounds",
                   {"motion": "sector_scan", "scan_rate_deg_s": 90.0, "sector_deg": 90.0,
                    "accel_deg_s2": 400.0}),
    "turntable": ("at rest 1 s, then turntable rate steps 20, 50, -50, 100 deg/s (1 s each, "
                  "200 deg/s^2)",
                  {"motion": "turntable", "static_s": 1.0, "turntable_step_s": 1.0,
                   "turntable_rates_deg_s": [20.0, 50.0, -50.0, 100.0], "accel_deg_s2": 200.0}),
    "noise_mild": ("drive noise injection +-20 %: ~5 % RMS dither-amplitude wander",
                   {"noise_injection": 0.2}),
    "noise_strong": ("drive noise injection +-80 %: ~20 % RMS dither-amplitude wander",
                     {"noise_injection": 0.8}),
    "far_dither": ("dither at 560 Hz (7 samples per period at 4 kHz)", {"dither_hz": 560.0}),
    "harmonics": ("dither with 1 % 3rd and 0.5 % 5th harmonics",
                  {"harmonic3": 0.01, "harmonic3_phase_deg": 30.0, "harmonic5": 0.005,
                   "harmonic5_phase_deg": 70.0}),
    "dither_drift": ("dither frequency drifting linearly by 3 Hz over the record",
                     {"dither_drift_hz": 3.0}),
    "three_axes": ("three gyros at 343, 379, 411 Hz, 0.5 % dither coupling, slow sine motion",
                   {"axes": 3, "dither_hz": list(AXIS_DITHER_HZ), "coupling": 0.005,
                    "motion": "sine", "amplitude_deg": 1.0, "freq_hz": 0.2,
                    "axis_scale": [1.0, -0.5, 0.25]}),
    "lock_in": ("lock-in 0.05 deg/s with +-43 % drive noise injection (firmware-like)",
                {"lockin_deg_s": 0.05, "noise_injection": 0.43}),
    "counter_wrap": ("16-bit counter starting near its top, 50 deg/s: wraps every ~0.17 s",
                     {"counter_bits": 16, "counter_start": 32000, "motion": "rate",
                      "rate_deg_s": 50.0}),
    # field faults (issue 10)
    "read_errors": ("4 single-sample counter read errors of 100 to 10000 pulses on slow sine "
                    "tracking (1 deg at 0.1 Hz)",
                    {"motion": "sine", "amplitude_deg": 1.0, "freq_hz": 0.1, "read_errors": 4}),
    "slips": ("4 counter slips of up to 100 pulses (they stay) on the turntable",
              {"motion": "turntable", "static_s": 1.0, "turntable_step_s": 1.0,
               "turntable_rates_deg_s": [20.0, 50.0, -50.0, 100.0], "accel_deg_s2": 200.0,
               "slips": 4, "slip_pulses": [20, 100]}),
    "shock": ("2 mechanical shocks at rest: 200 deg/s rate pulses, 5 ms edges, 10 ms at the peak",
              {"shocks": 2, "shock_rate_deg_s": 200.0, "shock_rise_ms": 5.0,
               "shock_hold_ms": 10.0}),
    "vibration": ("angular vibration 15 pulses at 60 and 140 Hz on fast sine tracking",
                  {"motion": "sine", "amplitude_deg": 5.0, "freq_hz": 1.0,
                   "vibration_pulses": 15.0, "vibration_hz": [60.0, 140.0]}),
    "vibration_band": ("band-limited vibration 50-150 Hz (30 pulses: sqrt 2 x RMS) on a 20 deg/s "
                       "turn",
                       {"motion": "rate", "rate_deg_s": 20.0, "vibration_pulses": 30.0,
                        "vibration_band_hz": [50.0, 150.0]}),
    "dropped_samples": ("4 gaps of 1 to 20 dropped samples (timestamps kept) on the turntable",
                        {"motion": "turntable", "static_s": 1.0, "turntable_step_s": 1.0,
                         "turntable_rates_deg_s": [20.0, 50.0, -50.0, 100.0],
                         "accel_deg_s2": 200.0, "drops": 4}),
    "field": ("a field day on the radar scan: 2 read errors, 2 slips, 2 drops, 1 shock, "
              "vibration 10 pulses at 90 Hz",
              {"motion": "sector_scan", "scan_rate_deg_s": 90.0, "sector_deg": 90.0,
               "accel_deg_s2": 400.0, "read_errors": 2, "slips": 2, "drops": 2, "shocks": 1,
               "vibration_pulses": 10.0, "vibration_hz": [90.0]}),
}
