/* rlgd_iqkf.h: the resonator-IQ Kalman demodulator ("kalman-iq"), a zero-latency estimator of the
 * body angle that models the dither instead of correlating against a delayed reference.
 *
 * Model (one sample per step, angles in pulses, time in samples; docs/zero_latency_estimator.md
 * derives it):
 *
 *     Z(k) = theta(k) + Re p(k) + sum_h Re t_h(k) + v(k),          var(v) = r (quantisation: 1/12)
 *
 *   body   theta, theta', ..., theta^(nb-1): a polynomial whose highest derivative is a random walk
 *          (nb = body_order, 2..4): theta_i(k+1) = sum_{j>=i} theta_j(k) / (j-i)!
 *   dither p = pI + i pQ, a phasor rotating by omega per sample whose envelope has its own rate
 *          p' (in the rotating frame):  p(k+1) = R(omega) (p(k) + p'(k)),  p'(k+1) = R(omega) p'(k)
 *          (both with random-walk noise): the in-phase and quadrature parts of a resonator whose
 *          amplitude and phase wander;
 *   tones  t_h = tI + i tQ rotating by omega_h (the dither's 3rd and 5th harmonics, the other gyros'
 *          coupled dither), random walks.
 *
 * The gain K is the model's steady-state Kalman gain (the discrete algebraic Riccati equation,
 * solved by the designer: rlgdemod.iqkf.design_iqkf in Python); the per-sample step is then
 *     x <- F x;  e = Z - H x;  x <- x + K e
 * a few dozen multiply-adds. A frequency tracker (a phase-locked loop closed through the envelope
 * rate p', which reads the phase slope of the dither) moves omega and the harmonics' rotations every
 * `track_block` samples, so a drifting dither stays locked while K stays the design's; it learns
 * the drift's rate too and moves omega on by it, so that a steady drift leaves no phase lag.
 *
 * The angle state is held relative to the newest count (re-origined every sample by the exact
 * integer increment), so nothing depends on the counter's absolute value, in float as in double.
 *
 * Memory: the caller owns an rlgd_iqkf (about 2 (RLGD_IQ_MAX_STATES)^2 reals: 9.4 kB in double with
 * the default 8 tones; compile with a smaller RLGD_IQ_MAX_TONES for less) or an rlgd_iqpipe (the
 * same plus the FIR).
 */
#ifndef RLGD_IQKF_H
#define RLGD_IQKF_H

#include "rlgd_fir.h"
#include "rlgd_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* RLGD_IQ_MAX_TONES, the most extra tones, is set in rlgd_types.h. */
/* body (up to 4) + dither phasor and its rate (4) + 2 per tone */
#define RLGD_IQ_MAX_STATES (8 + 2 * RLGD_IQ_MAX_TONES)
/* ... rounded up to a multiple of 4: the update runs four states at a time */
#define RLGD_IQ_PADDED_STATES ((RLGD_IQ_MAX_STATES + 3) / 4 * 4)
/* an agile episode also ends when no gain moved by more than its tolerance times this since the
 * sample before (rlgd_iqkf.c, gains_settled) */
#define RLGD_IQ_SETTLED_FRACTION 1e-3
/* the frequency tracker learns the dither's drift over no fewer samples than this (rlgd_iqkf.c) */
#define RLGD_IQ_DRIFT_SAMPLES 2048
/* longest innovation window of agility's trigger (whole dither periods: 35 samples at 343 Hz) */
#define RLGD_IQ_MAX_WINDOW 64

typedef struct {
    double omega;        /* dither frequency at the start, rad/sample, in (0, pi) */
    int body_order;      /* nb: body states theta .. theta^(nb-1), 2 to 4 */
    int num_tones;       /* extra tones, 0 to RLGD_IQ_MAX_TONES */
    /* tone h: tone_mult[h] > 0 makes it that multiple of the (tracked) dither frequency; 0 makes it
     * the fixed frequency tone_omega[h], rad/sample, in (0, pi) */
    double tone_mult[RLGD_IQ_MAX_TONES];
    double tone_omega[RLGD_IQ_MAX_TONES];
    double track_gain;   /* frequency-tracking loop gain per update, 0 (off) to 1, dimensionless */
    int track_block;     /* samples between frequency updates, >= 1 */
    double track_limit;  /* largest |omega - omega_start| the tracker may reach, rad/sample, >= 0 */
    /* the last num_body_tones tones (0 to num_tones) are body vibration, not dither: fixed tones
     * (tone_mult 0) whose in-phase part is angle, in the zero-lag output and not in the dither
     * estimate (a vibration line found in the record, modelled as a mode of the body) */
    int num_body_tones;
} rlgd_iqkf_config;

typedef struct {
    rlgd_iqkf_config config;
    int n;                                    /* number of states */
    int itone;                                /* index of the first tone state */
    int count;                                /* samples since the last frequency update */
    int n_padded;                             /* n rounded up to a multiple of 4 */
    rlgd_real omega;                          /* tracked dither frequency, rad/sample */
    rlgd_real drift_step;                     /* the tracker's learned drift of omega per update,
                                                 rad/sample (its second integrator: a ramp) */
    /* the configuration's numbers in the build's type, converted once in init (the tracker runs
     * in the per-sample path) */
    rlgd_real omega_start, track_limit;       /* rad/sample: omega's start, and how far it may go */
    rlgd_real track_gain;                     /* dimensionless */
    rlgd_real tone_mult[RLGD_IQ_MAX_TONES];   /* as config.tone_mult */
    rlgd_real tone_omega[RLGD_IQ_MAX_TONES];  /* rad/sample */
    rlgd_real gain[RLGD_IQ_PADDED_STATES];    /* K (0 past n) */
    rlgd_real x[RLGD_IQ_PADDED_STATES];       /* state; x[0] = theta(k) - Z(k), pulses */
    rlgd_real rot[1 + RLGD_IQ_MAX_TONES][2];  /* cos, sin of each rotation */
    /* Agility (rlgd_iqkf_set_agility): while `agile`, the Kalman covariance p runs beside the state
     * and its gain replaces K; off (agile_on = 0) the step is the fixed-gain one alone. */
    int agile_on;                             /* agility configured */
    int agile;                                /* an episode is running */
    int agile_len;                            /* samples of the running episode */
    int agile_max;                            /* longest episode, samples */
    int agile_holdoff;                        /* samples after a reset before agility arms */
    int agile_max_triggers;                   /* triggers in one episode beyond which it is no shock */
    int agile_triggers;                       /* triggers in the running episode */
    int eq_count;                             /* the twin's innovations summed in eq2 */
    rlgd_real eq2;                            /* sum of the fixed-gain twin's squared innovations */
    rlgd_real twin_limit2;                    /* twin_sigma^2 S_quiet, pulses^2 */
    int window;                               /* innovations summed by the trigger */
    rlgd_real spike2;                         /* ... or one innovation: e^2 > spike2 S */
    int wpos;                                 /* next slot of ebuf */
    rlgd_real esum;                           /* sum of ebuf */
    rlgd_real ebuf[RLGD_IQ_MAX_WINDOW];       /* the last `window` innovations, pulses */
    int arm_in;                               /* samples until agility arms (again); here, beside
                                                 ebuf: no padding before the int64s */
    int64_t agile_aborts;                     /* episodes abandoned (as no shock, or refit) */
    int64_t agile_events;                     /* episodes begun since the last reset */
    int64_t agile_samples;                    /* samples spent agile since the last reset */
    rlgd_real sigma2;                         /* trigger: e^2 > sigma2 S */
    rlgd_real s_quiet;                        /* steady-state innovation variance, pulses^2 */
    rlgd_real r;                              /* measurement noise variance, pulses^2 */
    rlgd_real gain_tol;                       /* episode ends when every |K_i - gain_i| <= this */
    rlgd_real q[RLGD_IQ_MAX_STATES];          /* process noise variances (Q is diagonal) */
    rlgd_real inflate[RLGD_IQ_MAX_STATES];    /* variances added to p at each trigger */
    rlgd_real manoeuvre[RLGD_IQ_MAX_STATES];  /* added to q for `window` samples after a trigger */
    rlgd_real ph[RLGD_IQ_MAX_STATES];         /* scratch: p H' */
    rlgd_real xq[RLGD_IQ_MAX_STATES];         /* while agile: the fixed-gain filter's state beside */
    rlgd_real p_quiet[RLGD_IQ_MAX_STATES * RLGD_IQ_MAX_STATES]; /* steady-state prior covariance */
    rlgd_real p[RLGD_IQ_MAX_STATES * RLGD_IQ_MAX_STATES];       /* running prior covariance */
    /* The rewind (rlgd_iqkf_set_agility_onset): a trigger re-does the sample before it, inflated,
     * when that sample's innovation was already beyond onset2 of its predicted variance. */
    rlgd_real onset2;                         /* onset_sigma^2; 0: no rewind */
    rlgd_real prov2;                          /* provisional_sigma^2; 0: none */
    rlgd_real prov_gain;                      /* a provisional output's gain minus K[0] */
    int prev_ok;                              /* the sample before can be re-done */
    int prev_agile;                           /* ... and it took the running covariance's gain */
    rlgd_real e_prev, s_prev;                 /* its innovation and predicted variance, pulses^2 */
    rlgd_real ph_prev[RLGD_IQ_MAX_STATES];    /* its p H' (when agile; else K s_quiet) */
    /* The episode's dither model (rlgd_iqkf_set_agility_dither): for episode_len samples after a
     * trigger the covariance's process noise is q_episode instead of q. */
    int episode_len;                          /* samples; 0: q throughout */
    rlgd_real q_episode[RLGD_IQ_MAX_STATES];  /* process noise variances then (diagonal) */
    /* The manoeuvre noise held past its window (rlgd_iqkf_set_agility_hold) */
    rlgd_real hold2;                          /* hold_sigma^2; 0: the window alone */
    int holding;                              /* held since the last trigger (off once the body rests) */
    /* The refit (rlgd_iqkf_set_agility_refit): at a trigger, the episode's squared innovations
     * since its last trigger against the twin's over the same samples. */
    rlgd_real refit_ratio;                    /* abandoned when ew2 > refit_ratio eqw2; 0: off */
    int refit_after;                          /* ... at a trigger after this many of the episode's */
    rlgd_real ew2, eqw2;                      /* the episode's and the twin's, pulses^2 */
    int no_shock_aborts;                      /* abandoned by the twin_sigma test (the holdoff's doubling) */
    /* The spike test of an episode's quiet part (rlgd_iqkf_set_agility_quiet_spike) */
    rlgd_real quiet_spike2;                   /* quiet_spike_sigma^2; 0: spike2 throughout */
    rlgd_real onset_rate;                     /* the body's rate at the first trigger, pulses/sample */
    rlgd_real peak_away;                      /* its largest distance from it since, pulses/sample */
    int64_t recoveries;                       /* times the state blew up and was reset (step) */
} rlgd_iqkf;

/* Number of states for a configuration: body_order + 4 + 2 num_tones (no validation). */
int rlgd_iqkf_num_states(const rlgd_iqkf_config *config);

/* Validates the configuration and the n = rlgd_iqkf_num_states() gains (finite, |gain| * 2^68 at most
 * the largest rlgd_real: K e with |e| <= RLGD_COUNT_SPAN and 16 to spare; float |gain| <= 1.1e18),
 * and resets.
 * Not checked: that the gains make a stable filter (the closed loop (I - K H) F inside the unit
 * circle), which needs an eigenvalue solver; design them with rlgdemod.iqkf.design_iqkf (the
 * Riccati solution, stable by construction). */
rlgd_status rlgd_iqkf_init(rlgd_iqkf *kf, const rlgd_iqkf_config *config, const double *gain,
                           int num_gains);
rlgd_status rlgd_iqkf_init_checked(uint64_t build_key, size_t object_size, rlgd_iqkf *kf,
                                   const rlgd_iqkf_config *config, const double *gain, int num_gains);
#ifndef RLGD_BUILDING_CORE
#define rlgd_iqkf_init(kf, config, gain, num_gains) \
    rlgd_iqkf_init_checked(RLGD_BUILD_KEY, sizeof(rlgd_iqkf), kf, config, gain, num_gains)
#endif

/* Back to the initial state: every state 0, the frequency the configuration's, no agile episode
 * running (the agility settings are kept). */
void rlgd_iqkf_reset(rlgd_iqkf *kf);

/* Agility: when the body does what the quiet model does not expect (a shock, a manoeuvre), the
 * estimator becomes a full Kalman filter for a while and then the fixed-gain one again.
 * Every sample the sum E of the last `window` innovations (a dither period: what the dither, its
 * harmonics or a jump of its amplitude leave in the innovations averages out over it, a body that
 * moved does not) is tested against the variance the filter predicts for it (window S, S = H P H'
 * + r: the steady state's while quiet, the running covariance's while agile): E^2 > sigma^2
 * window S, or one innovation beyond spike_sigma (a shock's first samples, before the window has
 * seen enough of it: e^2 > spike_sigma^2 S), starts an episode, or renews the running one: the covariance P (the steady-state
 * prior p_quiet when an episode starts) gets `inflate` added to its diagonal, and from then on
 * P <- F P F' + Q, K = P H' / S, x += K e, P <- P - K S K' run every sample, this sample's update
 * already with K; for `window` samples after each trigger (and the body's part past them while
 * held, rlgd_iqkf_set_agility_hold) Q has `manoeuvre` added (the body's
 * acceleration and jerk may go on changing: a shock's edge is longer than one trigger's worth;
 * its entries beyond the body's states only after the episode's first trigger: a drive jump at
 * the onset, docs/zero_latency_estimator.md 5.2). The episode ends (the fixed gain K_q again, the same state) when every
 * |K_i - K_q,i| <= tol max_i |K_q,i|, or when, past the window, no K_i moved by more than
 * RLGD_IQ_SETTLED_FRACTION of that since the sample before (settled: off the design's frequency the
 * running gain settles away from K_q), or after max_len samples since the last trigger. The fixed-gain
 * filter runs on beside it from its state at the start: an episode that needs more than
 * max_triggers triggers while that filter's innovations stay within twin_sigma sqrt(S_quiet) RMS
 * is no shock (a dither the model does not describe, which the inflated body would take; a body
 * that moved leaves the fixed-gain filter far behind): it is abandoned, the fixed-gain filter's
 * state taken back, and agility waits
 * holdoff samples as after a reset, twice as long after each abandoned episode (up to 64 times). The frequency tracker runs on while agile. The inflation only ever adds uncertainty to a consistent covariance, so x' P^-1 x of the
 * error never grows (docs/zero_latency_estimator.md, section 5.2, the stability argument).
 *   p_quiet: n x n, row-major (the design's steady-state prior covariance, whose gain K_q the
 *            filter holds); q: n process noise variances (the model's Q, diagonal); inflate: n
 *            variances >= 0, pulses^2 (per sample^i for derivative i); manoeuvre: n variances
 *            >= 0 per sample, the same units (NULL: none); r > 0, pulses^2; sigma > 0;
 *            tol >= 0; max_len >= 1 samples. n = rlgd_iqkf_num_states. Cost while agile: about
 *            4 n^2 multiply-adds a sample (n = 12: ~600), otherwise one comparison.
 * enable = 0 turns agility off (the other arguments are then not read). Ends a running episode. */
rlgd_status rlgd_iqkf_set_agility(rlgd_iqkf *kf, int enable, const double *p_quiet, int num_p,
                                  const double *q, const double *inflate,
                                  const double *manoeuvre, int n, double r,
                                  double sigma, double tol, int max_len, int holdoff,
                                  int max_triggers, double twin_sigma, int window,
                                  double spike_sigma);

/* Agility off, as rlgd_iqkf_set_agility with enable 0, without the setter's double arguments: the
 * read-error guard's quiet twin, made per sample (no double in the float build). Ends a running
 * episode. */
void rlgd_iqkf_agility_off(rlgd_iqkf *kf);

/* The rewind at a trigger (docs/zero_latency_estimator.md, section 5.2): when the sample before the
 * trigger already had an innovation beyond onset_sigma of its predicted spread (a shock's first
 * sample, below the trigger's threshold), it is re-done with the inflated covariance, as if the
 * trigger had fired there: the state and covariance of the sample before are recovered exactly
 * (F is invertible: x_post = F^-1 x_prior + dz, P_post = F^-1 (P - Q) F^-T, the prior from the
 * posterior and the stored P H'), and only this sample's output comes from the re-run (the one
 * before was given already: zero latency). onset_sigma = 0 (the default) turns it off.
 * provisional_sigma > 0 (0: off): a sample whose innovation is beyond it but which does not trigger
 * (armed, off an episode) keeps the fixed-gain update of its state, but its output is the angle a
 * trigger there would have given (the inflated covariance's gain on the angle instead of K[0]):
 * if the next sample triggers, the rewind makes the state agree with that output; if not (a
 * stray innovation), nothing but that one output changed. Call after rlgd_iqkf_set_agility (it
 * reads its covariance and inflation); kept by reset, ended by rlgd_iqkf_set_agility. */
rlgd_status rlgd_iqkf_set_agility_onset(rlgd_iqkf *kf, double onset_sigma,
                                        double provisional_sigma);

/* The manoeuvre noise held past its window (docs/zero_latency_estimator.md, section 5.2): after a
 * trigger's window the body's manoeuvre noise goes on while any of its estimated derivatives from
 * the acceleration up is beyond hold_sigma standard deviations of its own manoeuvre noise per
 * sample (the body is still on an edge: a shock without a hold, a long rise), and stops, until
 * the next trigger, at the first sample where none is. Without it a loose dither phasor (a design
 * for drive noise injection) takes the rest of the edge when the window ends, and rings at the
 * dither frequency. hold_sigma = 0 (the default) turns it off. Only ever adds process noise while
 * agile (the stability argument holds). Call after rlgd_iqkf_set_agility (which turns it off);
 * kept by reset. */
rlgd_status rlgd_iqkf_set_agility_hold(rlgd_iqkf *kf, double hold_sigma);

/* The refit (docs/zero_latency_estimator.md, section 5.2): at a trigger after at least
 * after_triggers (>= 1) of the episode's (a shock's edges take 4 to 7: while the episode adapts to
 * them its prior innovations may exceed the twin's; after a bridged gap they did at the second),
 * when the episode's prior innovations since its last trigger sum to more than ratio times the
 * fixed-gain twin's over the same samples (squared), the episode explains the samples worse than
 * the quiet filter beside it: its own triggers are its doing (a loose body re-inflated at every
 * half dither period takes the dither's residue, and the split of body and dither runs away), not
 * the body's. It is abandoned: the twin's state taken back, agility armed again one trigger window
 * later (no doubled holdoff: a shock was there), and counted with the abandoned episodes. The twin
 * is a stable fixed-gain filter, so taking its state only ever ends the episode's divergence.
 * ratio = 0 (the default) turns it off; ratio >= 1 (below it the twin would have to explain the
 * samples better than the episode to keep it). */
rlgd_status rlgd_iqkf_set_agility_refit(rlgd_iqkf *kf, double ratio, int after_triggers);

/* The spike test in an episode's quiet part (docs/zero_latency_estimator.md, section 5.2): past a
 * trigger's manoeuvre window and its hold, while the episode runs on with the body's quiet noise
 * and the body's rate is still away from its rate at the episode's first trigger by at least half
 * the most it has been (a shock's hold, before its fall edge; not the shock's aftermath, where a
 * drive jump of noise injection would trigger), one innovation beyond spike_sigma (> 0) of its
 * predicted spread triggers, instead of rlgd_iqkf_set_agility's spike_sigma. Why: there the body's
 * jerk is frozen and a loose dither model's covariance is still the quiet prior's, so the first
 * samples of an edge too small for the 8-sigma spike (a 50 deg/s shock's fall, which triggered at
 * its sixth sample) go into the dither estimate, which then rings at the dither frequency. It only
 * re-inflates the body of an episode already running (no episode starts on it). 0 (the default)
 * turns it off. */
rlgd_status rlgd_iqkf_set_agility_quiet_spike(rlgd_iqkf *kf, double spike_sigma);

/* The episode's dither model (docs/zero_latency_estimator.md, section 5.2): for len samples after
 * each trigger the running covariance's process noise is q_episode (n variances >= 0, the model's
 * states in order) instead of the quiet model's q (the manoeuvre noise is added to either). A tuned
 * design under drive noise injection lets its dither phasor random-walk loosely (what its fixed
 * gain needs to follow the drive's changes); within a shock that loose phasor takes the body's
 * edges for dither and rings. The resonator changes its phasor only through the envelope rate, so
 * q_episode moves the phasor's random walk there. len = 0 (the default) turns it off. Any
 * q_episode >= 0 keeps the episode a Kalman filter of a model (the stability argument holds);
 * after len samples q is back and the gain returns to the steady state's. Call after
 * rlgd_iqkf_set_agility (which turns it off); kept by reset. */
rlgd_status rlgd_iqkf_set_agility_dither(rlgd_iqkf *kf, const double *q_episode, int n, int len);

/* One predict + update. dz = Z(k) - Z(k-1), pulses (0 on the first sample). Returns
 * theta(k) - Z(k), pulses: the zero-latency angle relative to the newest count (with body tones,
 * config.num_body_tones, plus their in-phase parts: the vibration is angle). When that or the
 * dither estimate is not finite or beyond RLGD_DITHER_LIMIT (gains unstable at the frequency the
 * tracker reached, a spike of 2^62 pulses), the state is reset (every state 0: the angle at the
 * newest count; the frequency the configuration's), 0 returned and one recovery counted. */
rlgd_real rlgd_iqkf_step(rlgd_iqkf *kf, rlgd_real dz);

/* rlgd_iqkf_step, and the dither estimate after it (rlgd_iqkf_dither's value) in *dither, from
 * the same pass: for a caller that needs both each sample. */
rlgd_real rlgd_iqkf_step_dither(rlgd_iqkf *kf, rlgd_real dz, rlgd_real *dither);

/* Block form, a loop of rlgd_iqkf_step: dz (n) in, theta(k) - Z(k) (n) out, pulses. */
void rlgd_iqkf_process(rlgd_iqkf *kf, const double *dz, int64_t n, double *theta_rel);

/* Block form on counts (rlgd_demod's estimator alone): n steps with dz = z[k] - the count before
 * (*last; dz = 0 on the very first sample, *started 0), writing absolute angles, pulses:
 * zero_lag[k] = z[k] + theta(k) - Z(k), stripped[k] = z[k] - the dither estimate, and n pairs
 * (pI, pQ) into phasor (any may be NULL); *last and *started follow. The numbers of a loop of
 * rlgd_iqkf_step, bit for bit; without agility configured, the state is kept in registers. */
void rlgd_iqkf_process_counts(rlgd_iqkf *kf, const rlgd_count *z, int64_t n, rlgd_count *last,
                              int *started, double *zero_lag, double *stripped, double *phasor);

/* The current dither estimate (phasor plus tones, in-phase parts), pulses. */
rlgd_real rlgd_iqkf_dither(const rlgd_iqkf *kf);

/* The predicted next increment Z(k+1) - Z(k), pulses: H F x, without moving the state (the
 * read-error guard's prediction, rlgd_guard.h). */
rlgd_real rlgd_iqkf_predict_dz(const rlgd_iqkf *kf);

/* ---------------------------------------------------------------------------------------------
 * rlgd_iqpipe: the estimator beside the linear-phase FIR, so that one object gives the zero-lag
 * angle, the FIR's exact but delayed angle (for the record and for tuning against it) and the
 * stripped counts. */
typedef struct {
    rlgd_fir fir;
    rlgd_iqkf kf;
    int started;
    int fir_on;      /* 1 (init's): the FIR runs beside the estimator; 0: rlgd_iqpipe_set_fir */
    rlgd_count last; /* Z(k-1), pulses */
    rlgd_recovery_log recovery_log; /* where the estimator's recoveries happened */
} rlgd_iqpipe;

typedef struct {
    rlgd_count origin;   /* Z(k), pulses */
    rlgd_real zero_lag;  /* theta(k) - Z(k), pulses */
    rlgd_real fir;       /* L(k) - Z(k), pulses (L(k): the FIR's angle of sample k - D) */
    rlgd_real stripped;  /* -(dither estimate), pulses: Z(k) minus the dither, relative to Z(k) */
    rlgd_real pI, pQ;    /* dither phasor, pulses */
    rlgd_real omega;     /* tracked dither frequency, rad/sample */
} rlgd_iqpipe_output;

rlgd_status rlgd_iqpipe_init(rlgd_iqpipe *p, const double *fir_taps, int num_taps,
                             const rlgd_iqkf_config *config, const double *gain, int num_gains);
rlgd_status rlgd_iqpipe_init_checked(uint64_t build_key, size_t object_size, rlgd_iqpipe *p,
                                     const double *fir_taps, int num_taps,
                                     const rlgd_iqkf_config *config, const double *gain,
                                     int num_gains);
#ifndef RLGD_BUILDING_CORE
#define rlgd_iqpipe_init(p, fir_taps, num_taps, config, gain, num_gains)                           \
    rlgd_iqpipe_init_checked(RLGD_BUILD_KEY, sizeof(rlgd_iqpipe), p, fir_taps, num_taps, config,   \
                             gain, num_gains)
#endif
void rlgd_iqpipe_reset(rlgd_iqpipe *p);
/* on = 0: the FIR is not run and its output is 0, the estimator's the same bit for bit (it never
 * reads the FIR); on = 1 (init's) runs it again from a reset. For a caller that has the FIR's
 * output already: tuning scores every candidate against one FIR, and the FIR costs three times
 * the estimator (rlgdemod.methods.kalman_iq_tuning). Kept across rlgd_iqpipe_reset. */
rlgd_status rlgd_iqpipe_set_fir(rlgd_iqpipe *p, int on);
/* rlgd_iqkf_set_agility on the pipeline's estimator; the agile episodes begun, the samples spent
 * agile and the episodes abandoned since the last reset. */
rlgd_status rlgd_iqpipe_set_agility(rlgd_iqpipe *p, int enable, const double *p_quiet, int num_p,
                                    const double *q, const double *inflate,
                                    const double *manoeuvre, int n, double r,
                                    double sigma, double tol, int max_len, int holdoff,
                                  int max_triggers, double twin_sigma, int window,
                                  double spike_sigma);
rlgd_status rlgd_iqpipe_set_agility_onset(rlgd_iqpipe *p, double onset_sigma,
                                         double provisional_sigma);
rlgd_status rlgd_iqpipe_set_agility_hold(rlgd_iqpipe *p, double hold_sigma);
rlgd_status rlgd_iqpipe_set_agility_refit(rlgd_iqpipe *p, double ratio, int after_triggers);
rlgd_status rlgd_iqpipe_set_agility_quiet_spike(rlgd_iqpipe *p, double spike_sigma);
rlgd_status rlgd_iqpipe_set_agility_dither(rlgd_iqpipe *p, const double *q_episode, int n, int len);
int64_t rlgd_iqpipe_agile_events(const rlgd_iqpipe *p);
int64_t rlgd_iqpipe_agile_samples(const rlgd_iqpipe *p);
int64_t rlgd_iqpipe_agile_aborts(const rlgd_iqpipe *p);
void rlgd_iqpipe_step(rlgd_iqpipe *p, rlgd_count z, rlgd_iqpipe_output *out);

/* How many times the estimator's state blew up and was reset (rlgd_iqkf_step) since init or reset. */
int64_t rlgd_iqpipe_recoveries(const rlgd_iqpipe *p);

/* The latest burst of recoveries (as rlgd_demod_recovery_burst). */
void rlgd_iqpipe_recovery_burst(const rlgd_iqpipe *p, int64_t *first, int64_t *last);

/* Block form, a loop of rlgd_iqpipe_step writing absolute angles as double. Any output pointer may be
 * NULL; `phasor` holds n pairs (pI, pQ), `omega` n frequencies (rad/sample). */
void rlgd_iqpipe_process(rlgd_iqpipe *p, const rlgd_count *z, int64_t n, double *zero_lag,
                         double *fir, double *stripped, double *phasor, double *omega);

#ifdef __cplusplus
}
#endif

#endif /* RLGD_IQKF_H */
