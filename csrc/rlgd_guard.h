/* rlgd_guard.h: the read-error guard, in front of every demodulation method.
 *
 * A count the model cannot have produced must not move any method's state. The guard screens each
 * count Z(k) before the method sees it, against a one-step prediction of the count from a
 * dither-aware model (the kalman-iq filter's own prediction, or a kalman-iq predictor run beside
 * the method): the innovation e(k) = Z(k) - O - Zhat(k), with O the offset of the jumps accepted
 * so far.
 *
 *   |e| <= T              the count is fed to the method (Z - O)
 *   |e| > T and           HELD: the method is fed the predicted count instead (rounded to whole
 *   |e - e(k-1)| > T      pulses: counts stay exact integers), so its output for this sample is
 *                         the prediction (but see PROVISIONAL below). The second condition asks
 *                         for a sudden jump: when motion
 *                         outruns the model, the innovation builds up over several samples
 *                         instead; and |e| must be 6x the recent mean |innovation| (over ~16
 *                         samples): a burst of innovations is the model's trouble, not a bad
 *                         count. The next sample decides:
 *     next |e'| <= T      the counter came back: a READ ERROR (the held sample was wrong alone)
 *     next |e' - e| <= T  the counter stayed: a JUMP (slip, re-sync). O += round((e + e') / 2),
 *                         (within T of both, a jump of less than 2 T: the nearer of the two)
 *                         and from this sample on the method is fed Z - O: it never sees the step,
 *                         and every output is given back + O, so the output follows the counter at
 *                         once. The delayed (FIR) output, the angle of sample k - D, gets the
 *                         offset of sample k - D.
 *     otherwise           RELEASED: the model is wrong (a manoeuvre it did not expect): the count
 *                         is fed as it is, and the guard stands down until `arm_samples`
 *                         consecutive innovations are back within T (during a shock it never holds
 *                         every other sample).
 *   PROVISIONAL           a held count whose |e| is at most RLGD_GUARD_MOTION_PULSES (what a body
 *                         can do in the sample its innovation leaves T: a shock's onset) is held
 *                         as above, and the method is also stepped, in the guard's spare copy of
 *                         it, with the count as read; this sample's outputs are that copy's. The
 *                         next sample's verdict picks the state: a read error or a jump keeps the
 *                         held one (the method never saw the count), RELEASED takes the copy (the
 *                         method continues as if nothing had been held, its agility triggered at
 *                         the onset). At sample k only samples <= k are used: the count of k
 *                         cannot yet say whether it comes back, only its size can, and a read
 *                         error of 100 pulses and more is beyond what a body does in one sample.
 * T = max(k_sigma * sigma, floor), sigma = max(the design's innovation std, a running RMS of the
 * innovations clipped at T). The guard arms itself once `arm_samples` consecutive innovations were
 * within T (the predictor has converged).
 *
 * Missing samples (a logger's gap, the counter counting on): rlgd_guard_bridge gives the count to
 * feed for each missing sample (the prediction, rounded), so that the method steps through the gap
 * keeping its dither phase; after a gap the guard stands down until it is quiet again (what the
 * prediction missed over the gap comes in with the next counts).
 *
 * STEP                  a slip smaller than T (3-5 pulses inside the innovations of a loose dither
 *                         model) is not held, and the filter takes it in over many samples. With a
 *                         step signature set (rlgd_guard_set_step: the innovations the method's
 *                         steady-state filter gives after a unit step of the counts, s(0) = 1), an
 *                         innovation not held beyond max(3 x the innovations' own running RMS,
 *                         1.5 pulses; beyond T too, when it was not sudden enough to hold),
 *                         and sudden (beyond 3 x the recent mean |innovation| and at least half
 *                         its size from the previous one: not a manoeuvre the model lags), opens
 *                         a candidate (RLGD_GUARD_STEP_OPEN: the caller keeps a copy of the
 *                         method as it was before this sample; the block forms also a quiet twin
 *                         of the predictor, agility off, whose innovations the window uses: the
 *                         slip may fire the method's agility, and the agile filter's innovations
 *                         have no longer the signature s). Over the next W - 1 samples the
 *                         innovations are correlated with s (the generalized likelihood ratio
 *                         of a measurement step in a Kalman filter, Willsky and Jones 1976): the
 *                         step's size m = round(sum s e / sum s^2), accepted when m != 0, the
 *                         samples after the onset alone show it (sum_{j>=1} s e / sqrt(sum_{j>=1}
 *                         s^2) of m's sign and at least STEP_Z = 4 running RMS) and what is
 *                         left once m s is taken out is noise (the means of neighbouring
 *                         samples, the top of the band left out: mean square at most STEP_CHI =
 *                         1.2 times white noise's, half the running variance). Failing that,
 *                         with a nuisance set
 *                         (rlgd_guard_set_step_nuisance: a drive change, the dither envelope rate's
 *                         jump), the same tests on the step fitted jointly with it, where the
 *                         running RMS is within the design's std and the joint size within a
 *                         pulse of the plain one. Found (RLGD_GUARD_STEP_FOUND):
 *                         O += m from the onset on, a jump as above, and the caller steps its
 *                         copy again through the window with the counts less m (step_fed), which
 *                         is the method as if the counter had not slipped. Until then the outputs
 *                         are the method's with the counts as read (causal: sample k's output uses
 *                         samples <= k). A hold, a gap or a release closes a candidate unfound.
 *                         Cost: nothing but a compare while no candidate is open.
 *
 * Cost per sample: one prediction (about 20 flops beside kalman-iq), a compare, and for the
 * counters and the offset a few integer operations. The per-sample path (rlgd_guard_screen,
 * rlgd_guard_bridge) computes in rlgd_real: in the float build no double at all (a Cortex-M4F
 * emulates double in software); the settings (rlgd_guard_config, the step signature and nuisance)
 * are given in double and converted once, at init and in rlgd_guard_set_step*. The block forms
 * write double outputs, as every *_process does.
 */
#ifndef RLGD_GUARD_H
#define RLGD_GUARD_H

#include "rlgd_demod.h"
#include "rlgd_iqkf.h"
#include "rlgd_pipeline.h"
#include "rlgd_types.h"

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A held innovation up to this size may be the onset of motion (PROVISIONAL above), pulses: a
 * 200 deg/s shock with a 2 ms rise at 4 kHz (0.466 arcsec/pulse) leaves T by up to 33 pulses in
 * one sample; the read errors the guard is for are 100 pulses and more. */
#ifndef RLGD_GUARD_MOTION_PULSES
#define RLGD_GUARD_MOTION_PULSES 50.0
#endif

/* The step detector's longest window, samples. */
#ifndef RLGD_GUARD_MAX_STEP_WINDOW
#define RLGD_GUARD_MAX_STEP_WINDOW 32
#endif

/* The step detector's nuisance directions at most (rlgd_guard_set_step_nuisance). */
#ifndef RLGD_GUARD_MAX_STEP_NUISANCE
#define RLGD_GUARD_MAX_STEP_NUISANCE 2
#endif

/* Jumps remembered for the delayed output (those within the last D samples). */
#ifndef RLGD_GUARD_MAX_PENDING
#define RLGD_GUARD_MAX_PENDING 8
#endif

typedef struct {
    double sigma;        /* the predictor's steady-state innovation std, pulses, > 0 */
    double k_sigma;      /* threshold in innovation stds, > 0 (0 with floor 0: the guard is off) */
    double floor;        /* threshold at least this, pulses, >= 0 */
    double rms_samples;  /* time constant of the running innovation RMS, samples, >= 1 */
    int arm_samples;     /* consecutive innovations within the threshold before it acts, >= 1 */
    int delay;           /* D: the delayed output is the angle of sample k - D, 0 .. 4096 */
    int enabled;         /* 0: every count passes (the guard only re-origins; for comparison) */
} rlgd_guard_config;

/* sigma 0.35, k_sigma 7, floor 2.4 pulses, rms over 4000 samples, armed after 400, D = 40, on. */
extern const rlgd_guard_config rlgd_guard_default_config;

/* What the guard did with one sample (flags of rlgd_guard_screen; several may be set). */
enum {
    RLGD_GUARD_HELD = 1,        /* this sample's count was not used (the method got the prediction) */
    RLGD_GUARD_READ_ERROR = 2,  /* the previous held sample was a read error */
    RLGD_GUARD_JUMP = 4,        /* the previous held sample began a jump, followed from this one */
    RLGD_GUARD_RELEASED = 8,    /* the previous held sample was motion: this count fed as read */
    RLGD_GUARD_BRIDGED = 16,    /* a missing sample (rlgd_guard_bridge) */
    RLGD_GUARD_PROVISIONAL = 32, /* held, and small enough to be motion: the outputs are those of
                                    the method stepped with the count (in the spare copy) */
    RLGD_GUARD_REPLAY = 64,     /* released after provisional samples: the method continues from
                                   the spare copy, which was fed their counts */
    RLGD_GUARD_STEP_OPEN = 128, /* a step candidate opened at this sample: keep a copy of the
                                   method as it was before this sample's step */
    RLGD_GUARD_STEP_FOUND = 256 /* the candidate was a slip: the offset moved by it from its onset
                                   on; step the copy through step_fed[0 .. step_window - 2], then
                                   this sample's count, and continue from it */
};

typedef struct {
    rlgd_guard_config config;
    /* The per-sample path computes in rlgd_real (float in the float build): the settings it reads,
     * converted once at init, and every innovation, threshold and running statistic below. Counts
     * and their differences stay int64; only small differences are converted. */
    rlgd_real sigma;           /* config.sigma, pulses */
    rlgd_real k_sigma;         /* config.k_sigma */
    rlgd_real t_floor;         /* config.floor, pulses */
    rlgd_real var_lo, var_hi;  /* the running variance's bounds: sigma^2, (4 sigma)^2, pulses^2 */
    int started;
    int held;                  /* how many samples in a row have been held (0: none) */
    int after_gap;             /* the next sample follows a gap: fed unscreened */
    int quiet;                 /* consecutive innovations within the threshold */
    int armed;
    rlgd_count last_fed;       /* what the method got last, pulses (Z - O, or a prediction) */
    int64_t offset;            /* O: the accepted jumps, pulses */
    int64_t held_base;         /* whole pulses taken out of the held innovations below: those of
                                  the first held one when beyond 4096 (a re-sync of 2^30 pulses
                                  would lose 64 in a float), else 0 */
    rlgd_real held_e;          /* innovation of the first held sample less held_base, pulses */
    rlgd_real held_sum;        /* sum of the held samples' innovations, each less held_base */
    rlgd_real last_e;          /* innovation the previous sample left, pulses */
    rlgd_real mean_abs;        /* recent mean |innovation| (clipped at T), pulses */
    int64_t offset_step;       /* the last jump, pulses */
    rlgd_real var;             /* running innovation variance, pulses^2 */
    rlgd_real var_alpha;       /* 1 / rms_samples */
    rlgd_real t;               /* the threshold, pulses (refreshed from var every 16 samples) */
    rlgd_real clip;            /* innovations enter var clipped at this, pulses */
    int tick;                  /* samples since the last refresh */
    int64_t sample;            /* samples screened (bridged ones included) */
    int64_t rejected, read_errors, jumps, released, bridged;
    int npend;                 /* jumps not yet D samples old */
    int64_t pend_at[RLGD_GUARD_MAX_PENDING];     /* sample of each */
    int64_t pend_amount[RLGD_GUARD_MAX_PENDING]; /* its size, pulses */
    int64_t delayed_offset;    /* O as it was at sample k - D (the older jumps' sum) */
    /* one kalman-iq filter's room, used one way or the other (rlgd_guard_set_step refuses a guard
     * with a predictor of its own): that predictor, for methods without a prediction of their own
     * (rlgd_guard_init_predictor), or, where the prediction is the method's, the step detector's
     * quiet twin (below) */
    union {
        rlgd_iqkf predictor;
        rlgd_iqkf step_kf;
    } kf;
    int own_predictor;
    int provisional;           /* the held run is provisional: the spare holds the method fed it */
    /* the step detector (rlgd_guard_set_step; step_window 0: off) */
    int step_window;           /* W, samples */
    int step_open;             /* samples of the open candidate seen so far (0: none open) */
    int step_mark;             /* the block forms mark a found slip's window in `rejected` (2) */
    rlgd_real step_sig[RLGD_GUARD_MAX_STEP_WINDOW]; /* the innovations' response to a unit step */
    rlgd_real step_g2;         /* sum of step_sig^2 */
    rlgd_real step_sum, step_sum2, step_e0, step_sd; /* sum s e, sum e^2, the onset's e, the RMS */
    rlgd_real step_e[RLGD_GUARD_MAX_STEP_WINDOW];      /* the window's innovations */
    /* the nuisance (rlgd_guard_set_step_nuisance): the innovations' responses u_i to a unit jump
     * of other states at the onset (a drive change: the dither envelope's rate), fitted with the
     * step; the precomputed normal equations of the fit, with the onset and without it (inverted
     * in double once, stored in rlgd_real) */
    int step_nuis;             /* how many (0: the step alone) */
    rlgd_real step_u[RLGD_GUARD_MAX_STEP_NUISANCE][RLGD_GUARD_MAX_STEP_WINDOW];
    rlgd_real step_usum[RLGD_GUARD_MAX_STEP_NUISANCE]; /* sum u_i e while open */
    rlgd_real step_gs[RLGD_GUARD_MAX_STEP_NUISANCE];   /* sum u_i s */
    rlgd_real step_uinv[RLGD_GUARD_MAX_STEP_NUISANCE][RLGD_GUARD_MAX_STEP_NUISANCE]; /* (U'U)^-1 */
    rlgd_real step_ginv[RLGD_GUARD_MAX_STEP_NUISANCE + 1];  /* first row of ([s U]'[s U])^-1 */
    rlgd_real step_g1inv[RLGD_GUARD_MAX_STEP_NUISANCE + 1]; /* the same without the onset's row */
    rlgd_count step_fed[RLGD_GUARD_MAX_STEP_WINDOW]; /* the counts fed in the window (less the
                                                        step once found) */
    rlgd_real free_var;        /* running innovation variance, not floored at the design's */
    rlgd_real free_clip, free_sd; /* innovations enter free_var clipped at free_clip; its std */
    rlgd_real step_open_t;     /* a candidate opens beyond this, pulses (with free_sd, refresh) */
    /* the quiet twin (kf.step_kf) the open candidate's innovations are taken from (the block
     * forms: the predictor as it was before the onset, agility off, stepped with the counts fed):
     * a slip fires the method's agility, whose innovations no longer have the steady-state
     * filter's step signature */
    int step_twin;             /* kf.step_kf is set for the open candidate */
    /* the spare copy of the method for provisional samples (the block forms below; a caller that
     * screens with rlgd_guard_screen itself handles RLGD_GUARD_PROVISIONAL its own way) */
    union {
        rlgd_iqpipe iqpipe;
        rlgd_pipeline pipeline;
        rlgd_demod demod;
    } spare;
} rlgd_guard;

/* Validates and resets: the caller gives each prediction (rlgd_guard_screen). As every init, a
 * macro passing the caller's build key and sizeof to the checked form (rlgd_build.h). */
rlgd_status rlgd_guard_init(rlgd_guard *g, const rlgd_guard_config *config);
rlgd_status rlgd_guard_init_checked(uint64_t build_key, size_t object_size, rlgd_guard *g,
                                    const rlgd_guard_config *config);

/* The same, with a kalman-iq predictor of its own (its configuration and steady-state gain, as
 * rlgd_iqkf_init), for methods that have no dither-aware prediction (rlgd_guard_pipeline_process,
 * rlgd_guard_demod_process). */
rlgd_status rlgd_guard_init_predictor(rlgd_guard *g, const rlgd_guard_config *config,
                                      const rlgd_iqkf_config *predictor, const double *gain,
                                      int num_gains);
rlgd_status rlgd_guard_init_predictor_checked(uint64_t build_key, size_t object_size,
                                              rlgd_guard *g, const rlgd_guard_config *config,
                                              const rlgd_iqkf_config *predictor,
                                              const double *gain, int num_gains);
#ifndef RLGD_BUILDING_CORE
#define rlgd_guard_init(g, config) \
    rlgd_guard_init_checked(RLGD_BUILD_KEY, sizeof(rlgd_guard), g, config)
#define rlgd_guard_init_predictor(g, config, predictor, gain, num_gains)                        \
    rlgd_guard_init_predictor_checked(RLGD_BUILD_KEY, sizeof(rlgd_guard), g, config, predictor, \
                                      gain, num_gains)
#endif

void rlgd_guard_reset(rlgd_guard *g);

/* Sets the step detector (STEP above): `signature` the innovations of the method's steady-state
 * filter after a unit step of the counts from a converged state, signature[0] = 1, `window` of
 * them (2 .. RLGD_GUARD_MAX_STEP_WINDOW; 0 turns it off). Only for a guard whose prediction is the
 * method's own (rlgd_guard_init, rlgd_guard_iqpipe_process): the copy it replays is the method.
 * `mark_window` 1: the block forms also write 2 into `rejected` for the samples of a found slip's
 * window before its last (their outputs were the method's with the slip: tuning leaves them
 * unscored, as it does held samples); 0: `rejected` stays 1 for held samples only. Kept across
 * resets. */
rlgd_status rlgd_guard_set_step(rlgd_guard *g, const double *signature, int window,
                                int mark_window);

/* Sets the step detector's nuisance (after rlgd_guard_set_step, which clears it): `columns` holds
 * `num` rows of the window's length, each the innovations of the method's steady-state filter
 * after a unit jump of some other state at the onset (the dither envelope's rate: a drive change
 * under noise injection, which inside the window would otherwise read as a misfit, or as part of
 * the step). The step is fitted jointly with them (the GLR test with nuisance parameters): its
 * size and the later samples' statistic from the joint fit, the residue (as STEP: the means of
 * neighbours) with the rounded size and the nuisance refitted, against (W - 1 - num) / 2 running
 * variances. num 0 .. RLGD_GUARD_MAX_STEP_NUISANCE; the
 * step must not lie in their span (with the onset and without it); an error leaves the nuisance
 * off. Kept across resets. */
rlgd_status rlgd_guard_set_step_nuisance(rlgd_guard *g, const double *columns, int num);

/* Screens count z, given the predicted increment over the last fed count, pulses. Returns the count
 * to feed the method; *flags (may be NULL) gets the RLGD_GUARD_* flags of this sample. */
rlgd_count rlgd_guard_screen(rlgd_guard *g, rlgd_count z, rlgd_real predicted_dz, int *flags);

/* A missing sample: the count to feed the method (the prediction, rounded). */
rlgd_count rlgd_guard_bridge(rlgd_guard *g, rlgd_real predicted_dz);

/* What it has done since the reset: samples held (rejected), held samples found to be read errors,
 * jumps followed, held samples released as motion, missing samples bridged. Any pointer may be
 * NULL. */
void rlgd_guard_stats(const rlgd_guard *g, int64_t *rejected, int64_t *read_errors, int64_t *jumps,
                      int64_t *released, int64_t *bridged);

/* The current threshold, pulses. */
double rlgd_guard_threshold(const rlgd_guard *g);

/* O now, and O as it was at sample k - D (for the delayed output), pulses; after a screen. */
int64_t rlgd_guard_offset(const rlgd_guard *g);
int64_t rlgd_guard_delayed_offset(const rlgd_guard *g);

/* ---------------------------------------------------------------------------------------------
 * The guard in front of each method, block form: as the method's *_process, plus
 *   gaps      n counts (may be NULL): gaps[i] samples are missing before z[i] (0 .. 4096), each
 *             bridged by the prediction (the method steps through it, nothing is written for it);
 *   rejected  n bytes (may be NULL): 1 where the sample's count was not used.
 * Outputs are absolute angles of the counter as read (the accepted jumps included). A provisional
 * sample (RLGD_GUARD_PROVISIONAL) steps the method twice (the spare copy with the count, the method
 * with the prediction) and copies it once: the cost of a copy of the method (up to 29 kB) on the
 * rare held samples, none on the others. The guard's own predictor (rlgd_guard_pipeline_process,
 * rlgd_guard_demod_process) is not replayed: it only screens, and the guard stands down after a
 * release. */
void rlgd_guard_iqpipe_process(rlgd_guard *g, rlgd_iqpipe *p, const rlgd_count *z,
                               const int64_t *gaps, int64_t n, double *zero_lag, double *fir,
                               double *stripped, double *phasor, double *omega,
                               unsigned char *rejected);

/* The paper's pipeline behind a guard with its own predictor. */
void rlgd_guard_pipeline_process(rlgd_guard *g, rlgd_pipeline *p, const rlgd_count *z,
                                 const int64_t *gaps, int64_t n, double *zero_lag, double *fir,
                                 double *stripped, double *gains, unsigned char *rejected);

/* Any method of rlgd_demod behind the guard; `pickoff` as rlgd_demod_process (a bridged sample
 * gets a pickoff of 0). The guard screens with its own predictor (rlgd_guard_init_predictor), or,
 * for KALMAN_IQ with a guard made by rlgd_guard_init, with the estimator's own prediction, as
 * rlgd_guard_iqpipe_process does (the step detector needs this one). */
void rlgd_guard_demod_process(rlgd_guard *g, rlgd_demod *p, const rlgd_count *z,
                              const double *pickoff, const int64_t *gaps, int64_t n,
                              double *zero_lag, double *fir, double *stripped, double *gains,
                              unsigned char *rejected);

/* The same, one sample: the sample interrupt's form (no double in the float build). `missing`
 * samples (0 .. 4096) were lost before z (a timer overrun, a read skipped), each bridged by the
 * prediction. *out as rlgd_demod_step's, its origin the counter as read (the accepted jumps
 * included): the delayed outputs (fir, and the FIR method's zero_lag) are relative to it too.
 * Returns the RLGD_GUARD_* flags of z (RLGD_GUARD_HELD: out is the prediction, or with
 * RLGD_GUARD_PROVISIONAL the method stepped with the count as read). Cost: as rlgd_demod_step and
 * the screen (rlgd_guard_screen), and on the rare held samples a copy of the method. */
int rlgd_guard_demod_step(rlgd_guard *g, rlgd_demod *p, rlgd_count z, rlgd_real pickoff,
                          int64_t missing, rlgd_demod_output *out);

#ifdef __cplusplus
}
#endif

#endif /* RLGD_GUARD_H */
