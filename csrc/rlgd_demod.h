/* rlgd_demod.h: every demodulation method of rlgdemod behind one object, and the seed paper's
 * zero-latency combination generalised to any stripper.
 *
 * Methods (rlgd_method):
 *   KALMAN_IQ       zl(k) = the resonator-IQ Kalman estimator's angle (rlgd_iqkf, the default
 *                   method): zero latency, no reference, no FIR (the FIR only as the yardstick).
 *   FIR             zl(k) = L(k), the linear-phase FIR low-pass of Z: exact, D samples late.
 *   INTEGER_PERIOD  zl(k) = moving average of Z over one dither period (rlgd_moving_average).
 *   KALMAN, LMS, RLS, NOTCH: a stripper gives a dither estimate d(k), s(k) = Z(k) - d(k), and
 *     zero_lag = 1:  zl(k) = L(k) + s(k) - s(k-D)   the paper's combination (FIR + stripper over
 *                                                   the last D samples only)
 *     zero_lag = 0:  zl(k) = s(k)                   stripping alone (KALMAN, LMS, RLS)
 *                    zl(k) = FIR of s               NOTCH: strip first, then filter (D late)
 * The reference a(k) of KALMAN, LMS and RLS is the band-pass y(k) of Z (rlgd_bandpass), or an
 * external dither pickoff passed with each sample (pickoff = 1). NOTCH needs no reference.
 *
 * For rlgd_method KALMAN with zero_lag = 1 and the band-pass reference, the numbers are those of
 * rlgd_pipeline, bit for bit. Everything is computed relative to the newest count.
 *
 * Memory: the caller owns an rlgd_demod (sizeof(rlgd_demod), whatever the record's length): about
 * 21 kB in double at the desktop's default capacities (255 taps, a 1024-sample moving average);
 * firmware compiles with the capacities its configuration needs (`rlgdemod export-c` writes them),
 * e.g. 1 kB in float for kalman-iq.
 *
 * Settings are in Hz, seconds and pulses with the sample rate given once (fs_hz); init converts
 * them into each part's per-sample configuration.
 */
#ifndef RLGD_DEMOD_H
#define RLGD_DEMOD_H

#include "rlgd_bandpass.h"
#include "rlgd_fir.h"
#include "rlgd_iqkf.h"
#include "rlgd_kalman.h"
#include "rlgd_lms.h"
#include "rlgd_moving_average.h"
#include "rlgd_notch.h"
#include "rlgd_rls.h"
#include "rlgd_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    RLGD_METHOD_FIR = 0,
    RLGD_METHOD_INTEGER_PERIOD = 1,
    RLGD_METHOD_KALMAN = 2,
    RLGD_METHOD_LMS = 3,
    RLGD_METHOD_RLS = 4,
    RLGD_METHOD_NOTCH = 5,
    RLGD_METHOD_KALMAN_IQ = 6
} rlgd_method;

/* The methods' settings in rlgd_demod_config: in Hz, seconds, pulses or dimensionless, with the
 * sample rate given once (rlgd_demod_config.fs_hz); init converts them into each part's own
 * per-sample configuration (rlgd_lms_config, rlgd_iqkf_config, ...). */
typedef struct {
    double mu;    /* step size, 1/(reference unit)^2, > 0 */
    double hp_hz; /* corner of the high-pass on the increments, Hz, 0 < hp_hz < fs/2
                     (pole exp(-2 pi hp_hz / fs), rlgd_lms.h) */
} rlgd_demod_lms_settings;

typedef struct {
    double lambda; /* forgetting factor per sample, 0 < lambda <= 1, dimensionless */
    double p0;     /* initial covariance, 1/(reference unit)^2, > 0 */
    double hp_hz;  /* as the LMS's, Hz */
} rlgd_demod_rls_settings;

typedef struct {
    double bandwidth_hz; /* -3 dB width of the notch, Hz */
    double mu;           /* normalised frequency-tracking step, dimensionless, 0 <= mu < 1 */
    double track_hz;     /* the notch may move this far from dither_hz, Hz */
} rlgd_demod_notch_settings;

typedef struct {
    double period_s; /* averaging period, s (0: one dither period, 1 / dither_hz) */
} rlgd_demod_moving_average_settings;

typedef struct {
    int body_order;                       /* body states, 2 to 4 */
    int num_tones;                        /* extra tones, 0 to RLGD_IQ_MAX_TONES */
    int num_body_tones;                   /* the last num_body_tones tones (0 to num_tones) are
                                             vibration modes of the body, fixed (tone_mult 0):
                                             their in-phase part is angle, in zero_lag, not in
                                             the dither estimate (rlgd_iqkf_config) */
    double tone_mult[RLGD_IQ_MAX_TONES];  /* > 0: that multiple of the tracked dither frequency */
    double tone_hz[RLGD_IQ_MAX_TONES];    /* tone_mult 0: this fixed frequency, Hz */
    double track_gain;                    /* frequency-tracking loop gain, 0 (off) to 1 */
    double track_interval_s;              /* time between frequency updates, s (>= 1 sample) */
    double track_limit_hz;                /* largest move from dither_hz, Hz, >= 0 */
    int num_gains;                        /* body_order + 4 + 2 num_tones */
    double gain[RLGD_IQ_MAX_STATES];      /* the steady-state Kalman gain (rlgdemod.iqkf) */
} rlgd_demod_iqkf_settings;

typedef struct {
    int method;       /* an rlgd_method */
    int zero_lag;     /* strippers: 1 = the FIR + stripper combination, 0 = see above */
    int pickoff;      /* KALMAN, LMS, RLS: 1 = the reference is the pickoff given to step */
    int yardstick;    /* 1 = also compute L(k) (the .fir output) when the method does not need it;
                         0 = only what the method needs (for timing its cost); .fir is then 0 */
    double fs_hz;     /* sample rate, Hz (> 0): the one place it is given */
    double dither_hz; /* the dither frequency, Hz, 0 < dither_hz < fs/2: where the notch and
                         kalman-iq start, and the moving average's default period */
    rlgd_kalman_config kalman; /* KALMAN (pulses, dimensionless: no time unit) */
    rlgd_demod_lms_settings lms;
    rlgd_demod_rls_settings rls;
    rlgd_demod_notch_settings notch;
    rlgd_demod_moving_average_settings moving_average;
    rlgd_demod_iqkf_settings iqkf;   /* KALMAN_IQ */
} rlgd_demod_config;

/* method FIR, zero_lag 0, pickoff 0, yardstick 1, fs 4000 Hz, dither 343 Hz, and each part's
 * default settings (moving average: one dither period; KALMAN_IQ: no gain, one must be designed). */
extern const rlgd_demod_config rlgd_demod_default_config;

typedef struct {
    rlgd_demod_config config;
    int use_fir, use_bandpass, use_fir_of_dither, use_delay_line;
    rlgd_fir fir;
    rlgd_bandpass bandpass;
    union {
        rlgd_kalman kalman;
        rlgd_lms lms;
        rlgd_rls rls;
        rlgd_notch notch;
        rlgd_moving_average moving_average;
        rlgd_iqkf iqkf;
    } part;
    int delay;                                   /* D, samples */
    int started;
    int dpos;                                    /* ring index into dither_hist */
    int fpos;                                    /* ring index into dither_fir_hist */
    rlgd_count last;                             /* Z(k-1), pulses */
    rlgd_real ref_prev;                          /* a(k-1) */
    rlgd_recovery_log recovery_log;              /* where the stripper's recoveries happened */
    rlgd_real dither_hist[RLGD_FIR_MAX_TAPS];    /* d(k-D) .. d(k-1), pulses */
    rlgd_real dither_fir_hist[2 * RLGD_FIR_MAX_TAPS]; /* d, each twice (NOTCH, zero_lag 0) */
} rlgd_demod;

/* One output sample, relative to origin = Z(k) (as rlgd_pipeline_output). */
typedef struct {
    rlgd_count origin;  /* pulses */
    rlgd_real zero_lag; /* zl(k) - Z(k), pulses */
    rlgd_real fir;      /* L(k) - Z(k), pulses (0 without the yardstick) */
    rlgd_real stripped; /* s(k) - Z(k) = -d(k) for strippers; zl(k) - Z(k) for FIR, INTEGER_PERIOD */
    rlgd_real g1, g2;   /* KALMAN, LMS, RLS: w1, w2; NOTCH: c = -cos(w0), rho; KALMAN_IQ: the
                           dither phasor pI, pQ (pulses); else 0 */
} rlgd_demod_output;

/* Validates and resets. `fir_taps`/`num_taps`: the low-pass (needed by every method but a
 * stripper alone without the yardstick, may be NULL then); `sos`/`num_sections`: the band-pass
 * (needed for a band-pass reference only, may be NULL otherwise). */
rlgd_status rlgd_demod_init(rlgd_demod *p, const rlgd_demod_config *config, const double *fir_taps,
                            int num_taps, const double *sos, int num_sections);
rlgd_status rlgd_demod_init_checked(uint64_t build_key, size_t object_size, rlgd_demod *p,
                                    const rlgd_demod_config *config, const double *fir_taps,
                                    int num_taps, const double *sos, int num_sections);
#ifndef RLGD_BUILDING_CORE
#define rlgd_demod_init(p, config, fir_taps, num_taps, sos, num_sections)                          \
    rlgd_demod_init_checked(RLGD_BUILD_KEY, sizeof(rlgd_demod), p, config, fir_taps, num_taps, sos, \
                            num_sections)
#endif

void rlgd_demod_reset(rlgd_demod *p);

/* How many times the method's adaptive stripper (KALMAN, LMS, RLS, NOTCH) blew up and was
 * re-initialised since init or reset (see rlgd_lms_step); 0 for FIR and INTEGER_PERIOD. */
int64_t rlgd_demod_recoveries(const rlgd_demod *p);

/* The latest burst of recoveries: the samples (since init or reset) of its first and last, -1 before
 * any (rlgd_recovery_log). */
void rlgd_demod_recovery_burst(const rlgd_demod *p, int64_t *first, int64_t *last);

/* Processes one count; `pickoff` is a(k) with a pickoff reference, ignored otherwise. */
void rlgd_demod_step(rlgd_demod *p, rlgd_count z, rlgd_real pickoff, rlgd_demod_output *out);

/* Block form, a loop of rlgd_demod_step writing absolute angles as double (the one shape of every
 * block function: object, inputs, n, outputs). `pickoff` (n values)
 * may be NULL when not used (read as 0); any output may be NULL; `gains` holds n pairs. Without
 * the FIR (yardstick 0 and a method that does not need it) `fir` gets NaN; FIR and
 * INTEGER_PERIOD write NaN gains. */
void rlgd_demod_process(rlgd_demod *p, const rlgd_count *z, const double *pickoff, int64_t n,
                        double *zero_lag, double *fir, double *stripped, double *gains);

#ifdef RLGD_BUILDING_CORE
/* The core's own: which outputs of the configuration are one value at one origin, so that a block
 * form converts and offsets it once (in the float build a conversion to double saved besides the
 * addition): 2 (FIR) zero_lag = fir = stripped = L(k); 1 (INTEGER_PERIOD, and KALMAN, LMS, RLS
 * without the zero-lag combination: zl = s) zero_lag = stripped; 0 none. */
static inline int rlgd_demod_same_outputs(const rlgd_demod *p)
{
    const int m = p->config.method;
    if (m == RLGD_METHOD_FIR) return 2;
    if (m == RLGD_METHOD_INTEGER_PERIOD) return 1;
    return (m == RLGD_METHOD_KALMAN || m == RLGD_METHOD_LMS || m == RLGD_METHOD_RLS) &&
           !p->config.zero_lag;
}
#endif

#ifdef __cplusplus
}
#endif

#endif /* RLGD_DEMOD_H */
