/* rlgd_pipeline.h: the zero-latency demodulator of the seed paper.
 *
 *     L(k)  = FIR low-pass of Z, the exact angle of sample k - D          (rlgd_fir)
 *     y(k)  = band-pass of Z around the dither frequency                   (rlgd_bandpass)
 *     d(k)  = w1 y(k) + w2 y(k-1), gains tracked by a Kalman filter        (rlgd_kalman)
 *     s(k)  = Z(k) - d(k)                                                  stripped, zero lag
 *     zl(k) = L(k) + s(k) - s(k-D)  =  Z(k) + (L(k) - Z(k-D)) - d(k) + d(k-D)
 *
 * The FIR is exact but late; the stripper only bridges the last D samples, so its errors never
 * accumulate. Every field is computed relative to the newest count, so nothing depends on the
 * counter's absolute value.
 *
 * Memory: the caller owns an rlgd_pipeline (sizeof(rlgd_pipeline), about 9 kB in double at the
 * default capacities, whatever the record's length).
 */
#ifndef RLGD_PIPELINE_H
#define RLGD_PIPELINE_H

#include "rlgd_bandpass.h"
#include "rlgd_fir.h"
#include "rlgd_kalman.h"
#include "rlgd_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    rlgd_fir fir;
    rlgd_bandpass bandpass;
    rlgd_kalman kalman;
    int delay;                                /* D, samples */
    int started;
    int dpos;                                 /* ring index into dither_hist */
    rlgd_count last;                          /* Z(k-1), pulses */
    rlgd_real y_prev;                         /* y(k-1), pulses */
    rlgd_recovery_log recovery_log;           /* where the Kalman stripper's recoveries happened */
    rlgd_real dither_hist[RLGD_FIR_MAX_TAPS]; /* d(k-D) .. d(k-1), pulses */
} rlgd_pipeline;

/* One output sample. The angles are relative to `origin` (= the input count Z(k)), so that they keep
 * full precision in a float build; the absolute angle is origin + field. */
typedef struct {
    rlgd_count origin;    /* pulses */
    rlgd_real zero_lag;   /* zl(k) - Z(k), pulses */
    rlgd_real fir;        /* L(k) - Z(k), pulses (L(k) is the angle of sample k - D) */
    rlgd_real stripped;   /* s(k) - Z(k) = -d(k), pulses */
    rlgd_real w1, w2;     /* stripping gains, dimensionless */
} rlgd_pipeline_output;

/* Validates every part and resets. `fir_taps`: num_taps doubles (odd count); `sos`: num_sections
 * rows of b0 b1 b2 a0 a1 a2, the band-pass (first section with a zero at z = 1); `kalman`: settings. */
rlgd_status rlgd_pipeline_init(rlgd_pipeline *p, const double *fir_taps, int num_taps,
                               const double *sos, int num_sections,
                               const rlgd_kalman_config *kalman);
/* (the checked init, reset, step and process: every object's shape, rlgdemod.h) */
rlgd_status rlgd_pipeline_init_checked(uint64_t build_key, size_t object_size, rlgd_pipeline *p,
                                       const double *fir_taps, int num_taps, const double *sos,
                                       int num_sections, const rlgd_kalman_config *kalman);
#ifndef RLGD_BUILDING_CORE
#define rlgd_pipeline_init(p, fir_taps, num_taps, sos, num_sections, kalman)                      \
    rlgd_pipeline_init_checked(RLGD_BUILD_KEY, sizeof(rlgd_pipeline), p, fir_taps, num_taps, sos, \
                               num_sections, kalman)
#endif

void rlgd_pipeline_reset(rlgd_pipeline *p);

/* How many times the Kalman stripper blew up and was re-initialised (rlgd_kalman_step) since init
 * or reset. */
int64_t rlgd_pipeline_recoveries(const rlgd_pipeline *p);

/* The latest burst of recoveries (as rlgd_demod_recovery_burst). */
void rlgd_pipeline_recovery_burst(const rlgd_pipeline *p, int64_t *first, int64_t *last);

/* Processes one count. */
void rlgd_pipeline_step(rlgd_pipeline *p, rlgd_count z, rlgd_pipeline_output *out);

/* Block form, a loop of rlgd_pipeline_step writing absolute angles as double. Any output pointer may
 * be NULL; `gains` holds n pairs (w1, w2). */
void rlgd_pipeline_process(rlgd_pipeline *p, const rlgd_count *z, int64_t n, double *zero_lag,
                           double *fir, double *stripped, double *gains);

#ifdef __cplusplus
}
#endif

#endif /* RLGD_PIPELINE_H */
