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
 * `track_block` samples, so a drifting dither stays locked while K stays the design's.
 *
 * The angle state is held relative to the newest count (re-origined every sample by the exact
 * integer increment), so nothing depends on the counter's absolute value, in float as in double.
 *
 * Memory: the caller owns an rlgd_iqkf (under 1 kB) or an rlgd_iqpipe (the same plus the FIR).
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
} rlgd_iqkf_config;

typedef struct {
    rlgd_iqkf_config config;
    int n;                                    /* number of states */
    int itone;                                /* index of the first tone state */
    int count;                                /* samples since the last frequency update */
    int n_padded;                             /* n rounded up to a multiple of 4 */
    rlgd_real omega;                          /* tracked dither frequency, rad/sample */
    /* the configuration's numbers in the build's type, converted once in init (the tracker runs
     * in the per-sample path) */
    rlgd_real omega_start, omega_lo, omega_hi; /* rad/sample: omega's start and tracking range */
    rlgd_real track_gain;                     /* dimensionless */
    rlgd_real tone_mult[RLGD_IQ_MAX_TONES];   /* as config.tone_mult */
    rlgd_real tone_omega[RLGD_IQ_MAX_TONES];  /* rad/sample */
    rlgd_real gain[RLGD_IQ_PADDED_STATES];    /* K (0 past n) */
    rlgd_real x[RLGD_IQ_PADDED_STATES];       /* state; x[0] = theta(k) - Z(k), pulses */
    rlgd_real rot[1 + RLGD_IQ_MAX_TONES][2];  /* cos, sin of each rotation */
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

/* Back to the initial state: every state 0, the frequency the configuration's. */
void rlgd_iqkf_reset(rlgd_iqkf *kf);

/* One predict + update. dz = Z(k) - Z(k-1), pulses (0 on the first sample). Returns
 * theta(k) - Z(k), pulses: the zero-latency angle relative to the newest count. When that or the
 * dither estimate is not finite or beyond RLGD_DITHER_LIMIT (gains unstable at the frequency the
 * tracker reached, a spike of 2^62 pulses), the state is reset (every state 0: the angle at the
 * newest count; the frequency the configuration's), 0 returned and one recovery counted. */
rlgd_real rlgd_iqkf_step(rlgd_iqkf *kf, rlgd_real dz);

/* Block form, a loop of rlgd_iqkf_step: dz (n) in, theta(k) - Z(k) (n) out, pulses. */
void rlgd_iqkf_process(rlgd_iqkf *kf, const double *dz, int64_t n, double *theta_rel);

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
