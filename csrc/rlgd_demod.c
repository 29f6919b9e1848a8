#define RLGD_BUILDING_CORE /* the library's own calls use the unchecked inits (rlgd_build.h) */
#include "rlgd_demod.h"

#include <math.h>
#include <string.h>

#define RLGD_PI 3.14159265358979323846

const rlgd_demod_config rlgd_demod_default_config = {
    RLGD_METHOD_FIR, 0, 0, 1,
    4000.0, 343.0,
    {3e-4, 3e-4, 0.05, 0.1, 1.0, 1e4, 1e4}, /* = rlgd_kalman_default_config */
    {3e-6, 70.0},                            /* = rlgd_lms_default_config at 4 kHz */
    {0.95, 1e-2, 70.0},                      /* = rlgd_rls_default_config at 4 kHz */
    {20.0, 1e-2, 20.0},                      /* = rlgd_notch_default_config */
    {0.0},                                   /* one dither period */
    {4, 0, 0, {0}, {0}, 0.0, 0.008, 0.0, 0, {0}} /* KALMAN_IQ: no tracking, no gain */
};

static int finite_positive(double v) { return isfinite(v) && v > 0.0; }

/* The settings, in Hz and seconds, converted into the parts' per-sample configurations. fs and
 * the dither frequency are checked where the method uses them (FIR and KALMAN do not). */
static rlgd_status convert(const rlgd_demod_config *c, rlgd_lms_config *lms, rlgd_rls_config *rls,
                           rlgd_notch_config *notch, rlgd_moving_average_config *ma,
                           rlgd_iqkf_config *iq)
{
    const double fs = c->fs_hz;
    const int m = c->method;
    const int uses_dither = m == RLGD_METHOD_NOTCH || m == RLGD_METHOD_KALMAN_IQ ||
                            (m == RLGD_METHOD_INTEGER_PERIOD && c->moving_average.period_s == 0.0);
    int h;
    if (m == RLGD_METHOD_FIR || m == RLGD_METHOD_KALMAN) return RLGD_OK;
    if (!finite_positive(fs)) return RLGD_ERR_RANGE;
    if (uses_dither && (!finite_positive(c->dither_hz) || !(c->dither_hz < fs / 2)))
        return RLGD_ERR_RANGE;
    switch (m) {
    case RLGD_METHOD_LMS:
    case RLGD_METHOD_RLS: {
        const double hp = c->method == RLGD_METHOD_LMS ? c->lms.hp_hz : c->rls.hp_hz;
        double pole;
        if (!finite_positive(hp) || !(hp < fs / 2)) return RLGD_ERR_RANGE;
        pole = exp(-2.0 * RLGD_PI * hp / fs);
        lms->mu = c->lms.mu;
        lms->hp_pole = pole;
        rls->lambda = c->rls.lambda;
        rls->p0 = c->rls.p0;
        rls->hp_pole = pole;
        break;
    }
    case RLGD_METHOD_NOTCH:
        notch->fs_hz = fs;
        notch->dither_hz = c->dither_hz;
        notch->bandwidth_hz = c->notch.bandwidth_hz;
        notch->mu = c->notch.mu;
        notch->track_hz = c->notch.track_hz;
        break;
    case RLGD_METHOD_INTEGER_PERIOD:
        if (!isfinite(c->moving_average.period_s) || c->moving_average.period_s < 0.0)
            return RLGD_ERR_RANGE;
        ma->period_samples = c->moving_average.period_s > 0.0 ? c->moving_average.period_s * fs
                                                               : fs / c->dither_hz;
        break;
    case RLGD_METHOD_KALMAN_IQ: {
        const double block = floor(c->iqkf.track_interval_s * fs + 0.5);
        if (!isfinite(block) || block < 1.0 || block > 1e9) return RLGD_ERR_RANGE;
        if (c->iqkf.num_tones < 0) return RLGD_ERR_RANGE;
        if (c->iqkf.num_tones > RLGD_IQ_MAX_TONES) return RLGD_ERR_CAPACITY;
        iq->omega = 2.0 * RLGD_PI * c->dither_hz / fs;
        iq->body_order = c->iqkf.body_order;
        iq->num_tones = c->iqkf.num_tones;
        for (h = 0; h < RLGD_IQ_MAX_TONES; ++h) {
            const int used = h < c->iqkf.num_tones;
            iq->tone_mult[h] = used ? c->iqkf.tone_mult[h] : 0.0;
            iq->tone_omega[h] = used ? 2.0 * RLGD_PI * c->iqkf.tone_hz[h] / fs : 0.0;
        }
        iq->track_gain = c->iqkf.track_gain;
        iq->track_block = (int)block;
        iq->track_limit = 2.0 * RLGD_PI * c->iqkf.track_limit_hz / fs;
        iq->num_body_tones = c->iqkf.num_body_tones; /* rlgd_iqkf_init checks it */
        break;
    }
    default: break;
    }
    return RLGD_OK;
}

/* Methods that estimate the dither and strip it (KALMAN_IQ estimates the angle directly). */
static int is_stripper(int method)
{
    return method == RLGD_METHOD_KALMAN || method == RLGD_METHOD_LMS ||
           method == RLGD_METHOD_RLS || method == RLGD_METHOD_NOTCH;
}

rlgd_status rlgd_demod_init(rlgd_demod *p, const rlgd_demod_config *config, const double *fir_taps,
                            int num_taps, const double *sos, int num_sections)
{
    rlgd_status st = RLGD_OK;
    rlgd_lms_config lms = {0, 0};
    rlgd_rls_config rls = {0, 0, 0};
    rlgd_notch_config notch = {0, 0, 0, 0, 0};
    rlgd_moving_average_config ma = {0};
    rlgd_iqkf_config iq;
    int m, i;
    if (p == 0 || config == 0) return RLGD_ERR_NULL;
    memset(&iq, 0, sizeof iq);
    m = config->method;
    if (m < RLGD_METHOD_FIR || m > RLGD_METHOD_KALMAN_IQ) return RLGD_ERR_RANGE;
    if ((config->zero_lag != 0 && config->zero_lag != 1) ||
        (config->pickoff != 0 && config->pickoff != 1) ||
        (config->yardstick != 0 && config->yardstick != 1))
        return RLGD_ERR_RANGE;
    if (config->pickoff && (!is_stripper(m) || m == RLGD_METHOD_NOTCH)) return RLGD_ERR_RANGE;
    if ((st = convert(config, &lms, &rls, &notch, &ma, &iq)) != RLGD_OK) return st;
    p->config = *config;
    p->use_fir_of_dither = (m == RLGD_METHOD_NOTCH && !config->zero_lag);
    p->use_delay_line = is_stripper(m) && config->zero_lag;
    p->use_fir = config->yardstick || m == RLGD_METHOD_FIR || p->use_delay_line ||
                 p->use_fir_of_dither;
    p->use_bandpass = is_stripper(m) && m != RLGD_METHOD_NOTCH && !config->pickoff;
    p->delay = 0;
    if (p->use_fir) {
        if ((st = rlgd_fir_init(&p->fir, fir_taps, num_taps)) != RLGD_OK) return st;
        p->delay = p->fir.delay;
    }
    if (p->use_bandpass && (st = rlgd_bandpass_init(&p->bandpass, sos, num_sections)) != RLGD_OK)
        return st;
    switch (m) {
    case RLGD_METHOD_KALMAN: st = rlgd_kalman_init(&p->part.kalman, &config->kalman); break;
    case RLGD_METHOD_LMS: st = rlgd_lms_init(&p->part.lms, &lms); break;
    case RLGD_METHOD_RLS: st = rlgd_rls_init(&p->part.rls, &rls); break;
    case RLGD_METHOD_NOTCH: st = rlgd_notch_init(&p->part.notch, &notch); break;
    case RLGD_METHOD_INTEGER_PERIOD:
        st = rlgd_moving_average_init(&p->part.moving_average, &ma);
        break;
    case RLGD_METHOD_KALMAN_IQ:
        if (config->iqkf.num_gains < 0 || config->iqkf.num_gains > RLGD_IQ_MAX_STATES)
            return RLGD_ERR_RANGE;
        st = rlgd_iqkf_init(&p->part.iqkf, &iq, config->iqkf.gain, config->iqkf.num_gains);
        break;
    default: break;
    }
    if (st != RLGD_OK) return st;
    for (i = 0; i < RLGD_FIR_MAX_TAPS; ++i) p->dither_hist[i] = 0;
    rlgd_demod_reset(p);
    return RLGD_OK;
}

void rlgd_demod_reset(rlgd_demod *p)
{
    int i;
    if (p->use_fir) rlgd_fir_reset(&p->fir);
    if (p->use_bandpass) rlgd_bandpass_reset(&p->bandpass);
    switch (p->config.method) {
    case RLGD_METHOD_KALMAN: rlgd_kalman_reset(&p->part.kalman); break;
    case RLGD_METHOD_LMS: rlgd_lms_reset(&p->part.lms); break;
    case RLGD_METHOD_RLS: rlgd_rls_reset(&p->part.rls); break;
    case RLGD_METHOD_NOTCH: rlgd_notch_reset(&p->part.notch); break;
    case RLGD_METHOD_INTEGER_PERIOD: rlgd_moving_average_reset(&p->part.moving_average); break;
    case RLGD_METHOD_KALMAN_IQ: rlgd_iqkf_reset(&p->part.iqkf); break;
    default: break;
    }
    p->started = 0;
    p->dpos = 0;
    p->fpos = 0;
    p->last = 0;
    p->ref_prev = 0;
    rlgd_recovery_log_reset(&p->recovery_log);
    for (i = 0; i < p->delay; ++i) p->dither_hist[i] = 0;
    for (i = 0; i < 2 * RLGD_FIR_MAX_TAPS; ++i) p->dither_fir_hist[i] = 0;
}

/* The recovery count of method m's part (m a constant where inlined: one field read). */
static inline int64_t recoveries_of(const rlgd_demod *p, int m)
{
    switch (m) {
    case RLGD_METHOD_KALMAN: return p->part.kalman.recoveries;
    case RLGD_METHOD_LMS: return p->part.lms.recoveries;
    case RLGD_METHOD_RLS: return p->part.rls.recoveries;
    case RLGD_METHOD_NOTCH: return p->part.notch.recoveries;
    case RLGD_METHOD_KALMAN_IQ: return p->part.iqkf.recoveries;
    default: return 0;
    }
}

int64_t rlgd_demod_recoveries(const rlgd_demod *p) { return recoveries_of(p, p->config.method); }

void rlgd_demod_recovery_burst(const rlgd_demod *p, int64_t *first, int64_t *last)
{
    *first = p->recovery_log.burst_first;
    *last = p->recovery_log.burst_last;
}

/* sum_j h_j d(k-j) over the FIR's taps, d(k) pushed first (the dither is 0 before the record). */
static rlgd_real fir_of_dither(rlgd_demod *p, rlgd_real d)
{
    const int n = p->fir.num_taps;
    const rlgd_real *w;
    rlgd_real acc0 = 0, acc1 = 0;
    int j;
    p->dither_fir_hist[p->fpos] = d;
    p->dither_fir_hist[p->fpos + n] = d;
    w = &p->dither_fir_hist[p->fpos + 1]; /* oldest first, as rlgd_fir's taps */
    if (p->fir.symmetric) { /* folded, as rlgd_fir_step: h_j (d_j + d_{N-1-j}) */
        const int half = p->fir.delay;
        const rlgd_real *r = &w[n - 1];
        rlgd_real acc2 = 0, acc3 = 0;
        j = 0;
        if (half >= 4) { /* r[0] is d, just stored: from the register, as rlgd_fir_step does */
            acc0 += p->fir.taps[0] * (w[0] + d);
            acc1 += p->fir.taps[1] * (w[1] + r[-1]);
            acc2 += p->fir.taps[2] * (w[2] + r[-2]);
            acc3 += p->fir.taps[3] * (w[3] + r[-3]);
            j = 4;
        }
        for (; j + 3 < half; j += 4) {
            acc0 += p->fir.taps[j] * (w[j] + r[-j]);
            acc1 += p->fir.taps[j + 1] * (w[j + 1] + r[-j - 1]);
            acc2 += p->fir.taps[j + 2] * (w[j + 2] + r[-j - 2]);
            acc3 += p->fir.taps[j + 3] * (w[j + 3] + r[-j - 3]);
        }
        for (; j < half; ++j) acc0 += p->fir.taps[j] * (w[j] + r[-j]);
        acc0 += p->fir.taps[half] * w[half];
        p->fpos = (p->fpos + 1 == n) ? 0 : p->fpos + 1;
        return (acc0 + acc1) + (acc2 + acc3);
    }
    for (j = 0; j + 1 < n; j += 2) {
        acc0 += p->fir.taps[j] * w[j];
        acc1 += p->fir.taps[j + 1] * w[j + 1];
    }
    for (; j < n; ++j) acc0 += p->fir.taps[j] * w[j];
    p->fpos = (p->fpos + 1 == n) ? 0 : p->fpos + 1;
    return acc0 + acc1;
}

#if defined(__GNUC__) || defined(__clang__)
#define RLGD_INLINE static inline __attribute__((always_inline))
#else
#define RLGD_INLINE static inline
#endif

/* The gains of method m after a step, read from its part (KALMAN, LMS, RLS: w1, w2; NOTCH: c,
 * rho; KALMAN_IQ: the phasor), 0 for the others. The block form reads them when it writes them,
 * from the object: not kept in registers across the step's calls. */
RLGD_INLINE void gains_of(const rlgd_demod *p, int m, rlgd_real *g1, rlgd_real *g2)
{
    switch (m) {
    case RLGD_METHOD_KALMAN: *g1 = p->part.kalman.x[0]; *g2 = p->part.kalman.x[1]; break;
    case RLGD_METHOD_LMS: *g1 = p->part.lms.w[0]; *g2 = p->part.lms.w[1]; break;
    case RLGD_METHOD_RLS: *g1 = p->part.rls.w[0]; *g2 = p->part.rls.w[1]; break;
    case RLGD_METHOD_NOTCH: *g1 = p->part.notch.c; *g2 = p->part.notch.rho; break;
    case RLGD_METHOD_KALMAN_IQ:
        *g1 = p->part.iqkf.x[p->part.iqkf.config.body_order];
        *g2 = p->part.iqkf.x[p->part.iqkf.config.body_order + 1];
        break;
    default: *g1 = *g2 = 0; break;
    }
}

/* rlgd_demod_step's body for method m, inlined into the block form's loops too, one per method (m a
 * constant there: no switch per sample, the outputs in registers instead of going through the
 * output struct, and the gains read by the loop when it writes them: with_gains 0). */
RLGD_INLINE void demod_step(rlgd_demod *p, rlgd_count z, rlgd_real pickoff,
                            rlgd_demod_output *out, const int m, const int with_gains)
{
    const rlgd_real dz = p->started ? (rlgd_real)rlgd_count_diff(z, p->last) : 0;
    rlgd_real low = 0, centre = 0, ref = 0, d = 0, zl = 0;
    if (with_gains) out->g1 = out->g2 = 0;

    if (p->use_fir) {
        low = rlgd_fir_step(&p->fir, z); /* L(k) - Z(k-D) */
        centre = rlgd_fir_centre_minus_newest(&p->fir);
    }
    if (m == RLGD_METHOD_KALMAN || m == RLGD_METHOD_LMS || m == RLGD_METHOD_RLS)
        ref = p->config.pickoff ? pickoff : rlgd_bandpass_step_increment(&p->bandpass, dz);

    switch (m) {
    case RLGD_METHOD_FIR: zl = centre + low; break;
    case RLGD_METHOD_INTEGER_PERIOD:
        zl = rlgd_moving_average_step(&p->part.moving_average, z);
        break;
    case RLGD_METHOD_KALMAN:
        d = rlgd_kalman_step(&p->part.kalman, ref, p->ref_prev, dz);
        if (with_gains) gains_of(p, RLGD_METHOD_KALMAN, &out->g1, &out->g2);
        break;
    case RLGD_METHOD_LMS:
        d = rlgd_lms_step(&p->part.lms, ref, dz);
        if (with_gains) gains_of(p, RLGD_METHOD_LMS, &out->g1, &out->g2);
        break;
    case RLGD_METHOD_RLS:
        d = rlgd_rls_step(&p->part.rls, ref, dz);
        if (with_gains) gains_of(p, RLGD_METHOD_RLS, &out->g1, &out->g2);
        break;
    case RLGD_METHOD_NOTCH:
        d = rlgd_notch_step(&p->part.notch, dz);
        if (with_gains) gains_of(p, RLGD_METHOD_NOTCH, &out->g1, &out->g2);
        break;
    case RLGD_METHOD_KALMAN_IQ:
        zl = rlgd_iqkf_step_dither(&p->part.iqkf, dz, &d); /* d: its dither estimate */
        if (with_gains) gains_of(p, RLGD_METHOD_KALMAN_IQ, &out->g1, &out->g2);
        break;
    default: break;
    }
    if (is_stripper(m) || m == RLGD_METHOD_KALMAN_IQ)
        rlgd_recovery_log_step(&p->recovery_log, recoveries_of(p, m));
    if (is_stripper(m)) {
        if (p->use_delay_line) {
            const rlgd_real d_late = p->dither_hist[p->dpos]; /* d(k-D) */
            p->dither_hist[p->dpos] = d;
            p->dpos = (p->dpos + 1 == p->delay) ? 0 : p->dpos + 1;
            zl = low - d + d_late;
        } else if (p->use_fir_of_dither) {
            zl = centre + low - fir_of_dither(p, d);
        } else {
            zl = -d;
        }
        out->stripped = -d;
    } else if (m == RLGD_METHOD_KALMAN_IQ) {
        out->stripped = -d;
    } else {
        out->stripped = zl;
    }
    p->ref_prev = ref;
    p->last = z;
    p->started = 1;

    out->origin = z;
    out->zero_lag = zl;
    out->fir = centre + low;
}

RLGD_X86_CLONES /* rlgd_types.h */
void rlgd_demod_step(rlgd_demod *p, rlgd_count z, rlgd_real pickoff, rlgd_demod_output *out)
{
    demod_step(p, z, pickoff, out, p->config.method, 1);
}

/* rlgd_demod_process's loop for method m; `same` is rlgd_demod_same_outputs, the outputs that are
 * one value converted and offset once (both constants: one loop per case). */
RLGD_INLINE void demod_block(rlgd_demod *p, const rlgd_count *z, const double *pickoff, int64_t n,
                             double *zero_lag, double *fir, double *stripped, double *gains,
                             const int m, const int same)
{
    const int has_gains = is_stripper(m) || m == RLGD_METHOD_KALMAN_IQ;
    rlgd_demod_output o;
    int64_t i;
    for (i = 0; i < n; ++i) {
        const double origin = (double)z[i];
        double zl;
        demod_step(p, z[i], pickoff ? (rlgd_real)pickoff[i] : 0, &o, m, 0);
        zl = origin + (double)o.zero_lag;
        if (zero_lag) zero_lag[i] = zl;
        if (fir) fir[i] = same == 2 ? zl : p->use_fir ? origin + (double)o.fir : (double)NAN;
        if (stripped) stripped[i] = same ? zl : origin + (double)o.stripped;
        if (gains) {
            rlgd_real g1, g2;
            gains_of(p, m, &g1, &g2);
            gains[2 * i] = has_gains ? (double)g1 : (double)NAN;
            gains[2 * i + 1] = has_gains ? (double)g2 : (double)NAN;
        }
    }
}

RLGD_X86_CLONES /* rlgd_types.h */
void rlgd_demod_process(rlgd_demod *p, const rlgd_count *z, const double *pickoff, int64_t n,
                        double *zero_lag, double *fir, double *stripped, double *gains)
{
    const int same = rlgd_demod_same_outputs(p);
    int64_t i;
#define RLGD_BLOCK(M, SAME) demod_block(p, z, pickoff, n, zero_lag, fir, stripped, gains, M, SAME)
    switch (p->config.method) {
    case RLGD_METHOD_FIR: RLGD_BLOCK(RLGD_METHOD_FIR, 2); break;
    case RLGD_METHOD_INTEGER_PERIOD: RLGD_BLOCK(RLGD_METHOD_INTEGER_PERIOD, 1); break;
    case RLGD_METHOD_KALMAN:
        if (same) RLGD_BLOCK(RLGD_METHOD_KALMAN, 1);
        else RLGD_BLOCK(RLGD_METHOD_KALMAN, 0);
        break;
    case RLGD_METHOD_LMS:
        if (same) RLGD_BLOCK(RLGD_METHOD_LMS, 1);
        else RLGD_BLOCK(RLGD_METHOD_LMS, 0);
        break;
    case RLGD_METHOD_RLS:
        if (same) RLGD_BLOCK(RLGD_METHOD_RLS, 1);
        else RLGD_BLOCK(RLGD_METHOD_RLS, 0);
        break;
    case RLGD_METHOD_NOTCH: RLGD_BLOCK(RLGD_METHOD_NOTCH, 0); break;
    case RLGD_METHOD_KALMAN_IQ:
        if (!p->use_fir) {
            /* The estimator alone: rlgd_demod_step's numbers without its switch per sample. */
            rlgd_iqkf_process_counts(&p->part.iqkf, z, n, &p->last, &p->started, zero_lag,
                                     stripped, gains);
            if (fir)
                for (i = 0; i < n; ++i) fir[i] = (double)NAN;
        } else {
            RLGD_BLOCK(RLGD_METHOD_KALMAN_IQ, 0);
        }
        break;
    default: break;
    }
#undef RLGD_BLOCK
}
