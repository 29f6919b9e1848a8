#define RLGD_BUILDING_CORE /* the library's own calls use the unchecked inits (rlgd_build.h) */
#include "rlgd_pipeline.h"

rlgd_status rlgd_pipeline_init(rlgd_pipeline *p, const double *fir_taps, int num_taps,
                               const double *sos, int num_sections,
                               const rlgd_kalman_config *kalman)
{
    rlgd_status st;
    if (p == 0) return RLGD_ERR_NULL;
    if ((st = rlgd_fir_init(&p->fir, fir_taps, num_taps)) != RLGD_OK) return st;
    if ((st = rlgd_bandpass_init(&p->bandpass, sos, num_sections)) != RLGD_OK) return st;
    if ((st = rlgd_kalman_init(&p->kalman, kalman)) != RLGD_OK) return st;
    p->delay = p->fir.delay;
    rlgd_pipeline_reset(p);
    return RLGD_OK;
}

void rlgd_pipeline_reset(rlgd_pipeline *p)
{
    int i;
    rlgd_fir_reset(&p->fir);
    rlgd_bandpass_reset(&p->bandpass);
    rlgd_kalman_reset(&p->kalman);
    p->started = 0;
    p->dpos = 0;
    p->last = 0;
    p->y_prev = 0;
    rlgd_recovery_log_reset(&p->recovery_log);
    for (i = 0; i < p->delay; ++i) p->dither_hist[i] = 0;
}

int64_t rlgd_pipeline_recoveries(const rlgd_pipeline *p) { return p->kalman.recoveries; }

void rlgd_pipeline_recovery_burst(const rlgd_pipeline *p, int64_t *first, int64_t *last)
{
    *first = p->recovery_log.burst_first;
    *last = p->recovery_log.burst_last;
}

RLGD_X86_CLONES /* rlgd_types.h */
void rlgd_pipeline_step(rlgd_pipeline *p, rlgd_count z, rlgd_pipeline_output *out)
{
    const rlgd_real dz = p->started ? (rlgd_real)rlgd_count_diff(z, p->last) : 0;
    const rlgd_real low = rlgd_fir_step(&p->fir, z);        /* L(k) - Z(k-D) */
    const rlgd_real centre = rlgd_fir_centre_minus_newest(&p->fir);
    const rlgd_real y = rlgd_bandpass_step_increment(&p->bandpass, dz);
    const rlgd_real d = rlgd_kalman_step(&p->kalman, y, p->y_prev, dz);
    const rlgd_real d_late = p->dither_hist[p->dpos];        /* d(k-D) */

    rlgd_recovery_log_step(&p->recovery_log, p->kalman.recoveries);

    p->dither_hist[p->dpos] = d;
    p->dpos = (p->dpos + 1 == p->delay) ? 0 : p->dpos + 1;
    p->y_prev = y;
    p->last = z;
    p->started = 1;

    out->origin = z;
    out->zero_lag = low - d + d_late;
    out->fir = centre + low;
    out->stripped = -d;
    out->w1 = p->kalman.x[0];
    out->w2 = p->kalman.x[1];
}

void rlgd_pipeline_process(rlgd_pipeline *p, const rlgd_count *z, int64_t n, double *zero_lag,
                           double *fir, double *stripped, double *gains)
{
    rlgd_pipeline_output o;
    int64_t i;
    for (i = 0; i < n; ++i) {
        const double origin = (double)z[i];
        rlgd_pipeline_step(p, z[i], &o);
        if (zero_lag) zero_lag[i] = origin + (double)o.zero_lag;
        if (fir) fir[i] = origin + (double)o.fir;
        if (stripped) stripped[i] = origin + (double)o.stripped;
        if (gains) {
            gains[2 * i] = (double)o.w1;
            gains[2 * i + 1] = (double)o.w2;
        }
    }
}
