/* fuzz_api.c: a fuzz target for every object of the C core (issue 16).
 *
 * One input (any bytes) picks an object, its settings and a record:
 *   - settings: each value is either a wild double (any 64-bit pattern: NaN, inf, 1e308, denormals,
 *     negative zero) or a plausible one perturbed, so that init is reached with both; sizes (taps,
 *     sections, tones, periods) anywhere around their capacity;
 *   - the record: a dithered ramp with glitches (jumps and spikes up to 2^62 pulses), or raw counts
 *     anywhere in int64, fed whole, in random chunks or one step at a time;
 *   - rlgd_demod's methods also behind the read-error guard (random settings, its own predictor or
 *     kalman-iq's state with a step detector), block form with gaps or rlgd_guard_demod_step with
 *     missing samples.
 * It checks what the core promises:
 *   - no memory error and no undefined behaviour (the sanitizers of the build report and abort);
 *   - whenever init returned RLGD_OK, every output is finite, for any counts and any finite reference
 *     (the FIR's taps are bounded by init; the adaptive strippers re-initialise themselves when they
 *     blow up). Two exceptions, both documented in the headers: a bare band-pass of arbitrary
 *     coefficients (stable poles may sit 1e-12 inside the unit circle; its output is checked only
 *     for the reference design, with increments up to 2^40) and the IQ estimator's phasor output;
 *   - init never returns a status outside rlgd_status.
 * A failed check prints what failed and aborts (libFuzzer and the random driver keep the input).
 * Built in double and float (RLGD_USE_FLOAT), as fuzz_api and fuzz_api_f32.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rlgd_lms.h"
#include "rlgd_moving_average.h"
#include "rlgd_notch.h"
#include "rlgd_rls.h"
#include "rlgdemod.h"

#define MAX_SAMPLES 12000

typedef struct {
    const uint8_t *p;
    size_t n;
} reader;

static unsigned take_u8(reader *r)
{
    unsigned v = 0;
    if (r->n) {
        v = *r->p++;
        --r->n;
    }
    return v;
}

static uint64_t take_u64(reader *r)
{
    uint64_t v = 0;
    int i;
    for (i = 0; i < 8; ++i) v = (v << 8) | take_u8(r);
    return v;
}

static double take_wild(reader *r)
{
    const uint64_t bits = take_u64(r);
    double v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

/* uniform in [0, 1) from two bytes */
static double take_unit(reader *r) { return (double)((take_u8(r) << 8) | take_u8(r)) / 65536.0; }

/* A setting: usually the plausible value times a factor between 1/1000 and 1000 (or its negative,
 * or 0), sometimes a wild bit pattern or an edge value. */
static double take_setting(reader *r, double plausible)
{
    static const double edges[] = {0.0, -0.0, 1.0, -1.0, 1e-300, 1e-46, 1e-39, 1e38, 1e39,
                                   1e300, 1.7976931348623157e308, 4.9e-324};
    const unsigned kind = take_u8(r);
    if (kind < 160) return plausible * pow(10.0, 6.0 * take_unit(r) - 3.0);
    if (kind < 200) return plausible;
    if (kind < 215) return -plausible * (1 + take_unit(r));
    if (kind < 240) return edges[take_u8(r) % (sizeof edges / sizeof edges[0])];
    if (kind < 245) return INFINITY;
    if (kind < 250) return NAN;
    return take_wild(r);
}

/* A finite value within rlgd_real's range (a reference or increment passed as rlgd_real). */
static rlgd_real take_real_input(reader *r, double scale)
{
    double v = take_setting(r, scale);
    if (!isfinite(v)) v = 0;
    if (v > RLGD_REAL_MAX) v = RLGD_REAL_MAX;
    if (v < -RLGD_REAL_MAX) v = -RLGD_REAL_MAX;
    return (rlgd_real)v;
}

static void fail(const char *what, double value)
{
    fprintf(stderr, "fuzz_api (%s): %s (value %g)\n", sizeof(rlgd_real) == 4 ? "float" : "double",
            what, value);
    abort();
}

static void check_status(rlgd_status st)
{
    if (st != RLGD_OK && st != RLGD_ERR_NULL && st != RLGD_ERR_RANGE && st != RLGD_ERR_CAPACITY &&
        st != RLGD_ERR_DESIGN)
        fail("init returned a status outside rlgd_status", (double)st);
    if (rlgd_status_string(st) == 0) fail("no status string", (double)st);
}

static void check_finite(const char *what, double v)
{
    if (!isfinite(v)) fail(what, v);
}

static rlgd_count counts[MAX_SAMPLES];
static double pickoff[MAX_SAMPLES];
static double out_a[MAX_SAMPLES], out_b[MAX_SAMPLES], out_c[MAX_SAMPLES];
static double out_g[2 * MAX_SAMPLES], out_o[MAX_SAMPLES];

/* The record: n samples, and whether every increment is within 2^40 pulses (`bounded`). The pickoff
 * is a sinusoid at the dither (random scale and phase), with wild values when `kind` says so. */
static int64_t take_record(reader *r, int *bounded)
{
    const double pi = 3.14159265358979323846;
    const unsigned kind = take_u8(r) % 4;
    int64_t n = 1 + (int64_t)(take_unit(r) * (kind == 3 ? 64 : MAX_SAMPLES));
    const double w = 2 * pi * (0.02 + 0.45 * take_unit(r));
    const double pk_scale = take_setting(r, 5.0), pk_phase = 6.0 * take_unit(r);
    int64_t i;
    *bounded = 1;
    if (n > MAX_SAMPLES) n = MAX_SAMPLES;
    if (kind == 3) { /* raw counts anywhere in int64 */
        for (i = 0; i < n; ++i) counts[i] = (rlgd_count)take_u64(r);
        *bounded = 0;
    } else { /* a dithered ramp at a random offset, rate and dither, with glitches */
        const rlgd_count base = (rlgd_count)take_u64(r);
        const double rate = (take_unit(r) - 0.5) * 2000.0, amp = 1000.0 * take_unit(r);
        const unsigned glitches = kind == 0 ? 0 : take_u8(r) % 8;
        int64_t at[8];
        double size[8];
        int spike[8];
        unsigned g;
        for (g = 0; g < glitches; ++g) {
            at[g] = (int64_t)(take_unit(r) * (double)n);
            size[g] = (take_u8(r) & 1 ? -1.0 : 1.0) * ldexp(1.0, (int)(take_u8(r) % 63));
            spike[g] = take_u8(r) & 1;
            if (fabs(size[g]) > 1099511627776.0) *bounded = 0;
        }
        for (i = 0; i < n; ++i) {
            /* the offset in whole pulses, modulo 2^64 as the counter wraps */
            uint64_t off = (uint64_t)(int64_t)floor(rate * (double)i + amp * sin(w * (double)i));
            for (g = 0; g < glitches; ++g)
                if (i == at[g] || (!spike[g] && i > at[g])) off += (uint64_t)(int64_t)size[g];
            counts[i] = rlgd_count_add(base, (int64_t)off);
        }
    }
    for (i = 0; i < n; ++i) {
        double a = isfinite(pk_scale) ? pk_scale * sin(w * (double)i + pk_phase) : 0.0;
        if (fabs(a) > 1099511627776.0) a = a > 0 ? 1099511627776.0 : -1099511627776.0;
        pickoff[i] = a;
    }
    return n;
}

static void take_fir_taps(reader *r, double *h, int *n)
{
    const unsigned kind = take_u8(r);
    int i;
    *n = kind & 1 ? (int)(take_u8(r) + (take_u8(r) & 1)) : 2 * (int)(take_u8(r) % 60) + 1;
    if (*n > RLGD_FIR_MAX_TAPS + 1) *n = RLGD_FIR_MAX_TAPS + 1;
    if (*n < 1) *n = 1;
    for (i = 0; i < *n; ++i) h[i] = 0;
    if (kind & 2) {
        for (i = 0; i < *n; ++i) h[i] = take_setting(r, 1.0 / *n);
    } else { /* a symmetric low-pass, perhaps scaled */
        const double scale = take_setting(r, 1.0);
        const double pi = 3.14159265358979323846, cutoff = 0.01 + 0.2 * take_unit(r);
        double sum = 0;
        for (i = 0; i < *n; ++i) {
            const double m = i - (*n - 1) / 2.0;
            h[i] = (m == 0 ? 2 * cutoff : sin(2 * pi * cutoff * m) / (pi * m)) *
                   (*n > 1 ? 0.54 - 0.46 * cos(2 * pi * i / (*n - 1)) : 1.0);
            sum += h[i];
        }
        for (i = 0; i < *n; ++i) h[i] = h[i] / sum * scale;
    }
}

/* The reference band-pass (4 sections at 343 Hz / 4 kHz) or arbitrary sections. Returns 1 when the
 * design is the reference one (whose output must stay finite for increments within 2^40). */
static int take_sos(reader *r, double *sos, int *num)
{
    static const double ref[4][6] = {
        {3.728051643262291e-09, 7.456103286524582e-09, 3.728051643262291e-09, 1.0, -1.7012139171160323, 0.9855201802536642},
        {1.0, 2.0, 1.0, 1.0, -1.7074618044427625, 0.9856640523757234},
        {1.0, -2.0, 1.0, 1.0, -1.7040002676706623, 0.9939344981836797},
        {1.0, -2.0, 1.0, 1.0, -1.7189723872188347, 0.9940795619759806}};
    const unsigned kind = take_u8(r) % 3;
    int i, j;
    if (kind == 0) {
        *num = 4;
        for (i = 0; i < 4; ++i)
            for (j = 0; j < 6; ++j) sos[6 * i + j] = ref[i][j];
        return 1;
    }
    *num = (int)(take_u8(r) % (RLGD_SOS_MAX_SECTIONS + 2));
    for (i = 0; i < *num && i < RLGD_SOS_MAX_SECTIONS + 1; ++i)
        for (j = 0; j < 6; ++j)
            sos[6 * i + j] = kind == 1 ? take_setting(r, ref[i % 4][j] == 0 ? 1.0 : ref[i % 4][j])
                                       : ref[i % 4][j] * (1.0 + 1e-3 * (take_unit(r) - 0.5));
    if (take_u8(r) & 1) { /* make section 0 block DC exactly, so the design check is passed */
        sos[0] = 1.0;
        sos[1] = 0.0;
        sos[2] = -1.0;
    }
    return 0;
}

static rlgd_kalman_config take_kalman(reader *r)
{
    rlgd_kalman_config c = rlgd_kalman_default_config;
    c.q1 = take_setting(r, c.q1);
    c.q2 = take_setting(r, c.q2);
    c.q3 = take_setting(r, c.q3);
    c.r = take_setting(r, c.r);
    c.p_gain = take_setting(r, c.p_gain);
    c.p3 = take_setting(r, c.p3);
    c.p4 = take_setting(r, c.p4);
    return c;
}

static rlgd_lms_config take_lms(reader *r)
{
    rlgd_lms_config c = rlgd_lms_default_config;
    c.mu = take_setting(r, c.mu);
    c.hp_pole = take_u8(r) < 200 ? take_unit(r) : take_setting(r, c.hp_pole);
    return c;
}

static rlgd_rls_config take_rls(reader *r)
{
    rlgd_rls_config c = rlgd_rls_default_config;
    c.lambda = take_u8(r) < 200 ? 1.0 - 0.5 * take_unit(r) : take_setting(r, c.lambda);
    c.p0 = take_setting(r, c.p0);
    c.hp_pole = take_u8(r) < 200 ? take_unit(r) : take_setting(r, c.hp_pole);
    return c;
}

static rlgd_notch_config take_notch(reader *r)
{
    rlgd_notch_config c = rlgd_notch_default_config;
    c.fs_hz = take_setting(r, c.fs_hz);
    c.dither_hz = take_setting(r, c.dither_hz);
    c.bandwidth_hz = take_setting(r, c.bandwidth_hz);
    c.mu = take_u8(r) < 200 ? take_unit(r) : take_setting(r, c.mu);
    c.track_hz = take_setting(r, c.track_hz);
    return c;
}

/* Starts from the model of csrc/tests/rlgd_test.h's rlgd_test_iq_config, written again on purpose:
 * the fuzz harness builds on its own, without the test harness (its CHECK counters and printing). */
static rlgd_iqkf_config take_iq(reader *r, int *designed)
{
    const double pi = 3.14159265358979323846;
    rlgd_iqkf_config c;
    int i;
    c.omega = 2 * pi * 343.0 / 4000.0;
    c.body_order = 4;
    c.num_tones = 0;
    for (i = 0; i < RLGD_IQ_MAX_TONES; ++i) c.tone_mult[i] = c.tone_omega[i] = 0;
    c.track_gain = 0.05;
    c.track_block = 32;
    c.track_limit = 2 * pi * 20.0 / 4000.0;
    c.num_body_tones = 0;
    *designed = take_u8(r) < 128;
    if (*designed) { /* the designed gain's model; the tracker's settings free */
        c.track_gain = take_u8(r) < 200 ? take_unit(r) : take_setting(r, 0.05);
        c.track_block = (int)(take_u8(r) % 80) - 2;
        c.track_limit = take_setting(r, c.track_limit);
        return c;
    }
    c.omega = take_setting(r, c.omega);
    c.body_order = (int)(take_u8(r) % 7);
    c.num_tones = (int)(take_u8(r) % (RLGD_IQ_MAX_TONES + 3)) - 1;
    for (i = 0; i < RLGD_IQ_MAX_TONES; ++i) {
        c.tone_mult[i] = take_u8(r) < 128 ? (double)(take_u8(r) % 7) : take_setting(r, 3.0);
        c.tone_omega[i] = take_setting(r, 1.0);
    }
    c.track_gain = take_setting(r, 0.05);
    c.track_block = (int)(take_u8(r) % 80) - 2;
    c.track_limit = take_setting(r, c.track_limit);
    c.num_body_tones = (int)(take_u8(r) % 4) - 1;
    return c;
}

/* rlgdemod.methods.kalman_iq.design_iqkf(4000, 343, iq_max_harmonic=1, iq_q_body=3e-5): body order 4,
 * no tones; rlgd_test_iq_gain8() of the C tests, here again for the reason above take_iq. */
static const double iq_gain8[8] = {
    0.26267440381639096, 0.0278806902963503, 0.0017700553595946784, 5.618756104543081e-05,
    0.4450068909767605, -0.4312322431237034, 0.019021263275709303, -0.01843248317217508};

static rlgd_fir fir;
static rlgd_bandpass bandpass;
static rlgd_kalman kalman;
static rlgd_lms lms;
static rlgd_rls rls;
static rlgd_notch notch;
static rlgd_moving_average moving_average;
static rlgd_pipeline pipeline;
static rlgd_demod demod;
static rlgd_iqpipe iqpipe;
static rlgd_guard guard;
static int64_t gaps[MAX_SAMPLES];
static unsigned char held[MAX_SAMPLES];

/* Splits [0, n) into chunks (whole, random sizes, or one sample each) for the block calls. */
static int64_t next_chunk(reader *r, unsigned split, int64_t left)
{
    int64_t c;
    if (split == 0) return left;
    if (split == 1) return 1;
    c = 1 + (int64_t)(take_unit(r) * 3000.0);
    return c < left ? c : left;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    reader r;
    double h[RLGD_FIR_MAX_TAPS + 2], sos[6 * (RLGD_SOS_MAX_SECTIONS + 2)];
    int ntaps = 0, nsec = 0, reference_sos, bounded, designed, i, guarded = 0, step_form = 0;
    unsigned object, split;
    int64_t n, k, done;
    rlgd_status st;
    r.p = data;
    r.n = size;
    object = take_u8(&r) % 10;
    split = take_u8(&r) % 3;

    switch (object) {
    case 0: { /* FIR */
        take_fir_taps(&r, h, &ntaps);
        check_status(st = rlgd_fir_init(&fir, h, ntaps));
        if (st != RLGD_OK) return 0;
        n = take_record(&r, &bounded);
        for (done = 0; done < n; done += k) {
            k = next_chunk(&r, split, n - done);
            rlgd_fir_process(&fir, counts + done, k, out_a + done);
        }
        for (k = 0; k < n; ++k) check_finite("FIR output", out_a[k]);
        break;
    }
    case 1: { /* band-pass */
        reference_sos = take_sos(&r, sos, &nsec);
        check_status(st = rlgd_bandpass_init(&bandpass, sos, nsec));
        if (st != RLGD_OK) return 0;
        n = take_record(&r, &bounded);
        for (done = 0; done < n; done += k) {
            k = next_chunk(&r, split, n - done);
            rlgd_bandpass_process(&bandpass, counts + done, k, out_a + done);
        }
        if (reference_sos && bounded)
            for (k = 0; k < n; ++k) check_finite("band-pass output", out_a[k]);
        break;
    }
    case 2: case 3: case 4: case 5: { /* the strippers alone, fed arbitrary finite inputs */
        rlgd_kalman_config kc;
        rlgd_lms_config lc;
        rlgd_rls_config rc;
        rlgd_notch_config nc;
        rlgd_real y1 = 0;
        if (object == 2) check_status(st = rlgd_kalman_init(&kalman, (kc = take_kalman(&r), &kc)));
        else if (object == 3) check_status(st = rlgd_lms_init(&lms, (lc = take_lms(&r), &lc)));
        else if (object == 4) check_status(st = rlgd_rls_init(&rls, (rc = take_rls(&r), &rc)));
        else check_status(st = rlgd_notch_init(&notch, (nc = take_notch(&r), &nc)));
        if (st != RLGD_OK) return 0;
        n = 1 + (int64_t)(take_unit(&r) * 4000);
        for (k = 0; k < n; ++k) {
            /* mostly a dithered increment, sometimes an arbitrary finite value */
            const int wild = r.n > 0 && (k % 64) == 0;
            const rlgd_real a = wild ? take_real_input(&r, 500.0)
                                     : (rlgd_real)(500.0 * sin(0.54 * (double)k));
            const rlgd_real dz = wild ? take_real_input(&r, 100.0)
                                      : (rlgd_real)(3.0 + 270.0 * cos(0.54 * (double)k));
            rlgd_real d;
            if (object == 2) d = rlgd_kalman_step(&kalman, a, y1, dz);
            else if (object == 3) d = rlgd_lms_step(&lms, a, dz);
            else if (object == 4) d = rlgd_rls_step(&rls, a, dz);
            else d = rlgd_notch_step(&notch, dz);
            y1 = a;
            check_finite("stripper output", (double)d);
        }
        if (object == 2) for (i = 0; i < 4; ++i) check_finite("Kalman state", kalman.x[i]);
        if (object == 3) check_finite("LMS gains", (double)lms.w[0] + (double)lms.w[1]);
        if (object == 4) check_finite("RLS gains", (double)rls.w[0] + (double)rls.w[1]);
        if (object == 5) check_finite("notch frequency", rlgd_notch_frequency_hz(&notch));
        break;
    }
    case 6: { /* moving average */
        rlgd_moving_average_config mc;
        mc.period_samples = take_setting(&r, 4000.0 / 343.0);
        check_status(st = rlgd_moving_average_init(&moving_average, &mc));
        if (st != RLGD_OK) return 0;
        n = take_record(&r, &bounded);
        for (k = 0; k < n; ++k)
            check_finite("moving average output",
                         (double)rlgd_moving_average_step(&moving_average, counts[k]));
        break;
    }
    case 7: { /* the seed paper's pipeline */
        rlgd_kalman_config kc;
        take_fir_taps(&r, h, &ntaps);
        take_sos(&r, sos, &nsec);
        kc = take_kalman(&r);
        check_status(st = rlgd_pipeline_init(&pipeline, h, ntaps, sos, nsec, &kc));
        if (st != RLGD_OK) return 0;
        n = take_record(&r, &bounded);
        for (done = 0; done < n; done += k) {
            k = next_chunk(&r, split, n - done);
            rlgd_pipeline_process(&pipeline, counts + done, k, out_a + done, out_b + done,
                                  out_c + done, out_g + 2 * done);
        }
        for (k = 0; k < n; ++k) {
            check_finite("pipeline zero_lag", out_a[k]);
            check_finite("pipeline fir", out_b[k]);
            check_finite("pipeline stripped", out_c[k]);
            check_finite("pipeline gains", out_g[2 * k] + out_g[2 * k + 1]);
        }
        break;
    }
    case 8: { /* every method behind rlgd_demod */
        rlgd_demod_config c = rlgd_demod_default_config;
        const unsigned flags = take_u8(&r);
        c.method = (int)(take_u8(&r) % 9) - 1;
        c.fs_hz = take_setting(&r, 4000.0);
        c.dither_hz = take_setting(&r, 343.0);
        c.zero_lag = flags & 1;
        c.pickoff = (flags >> 1) & 1;
        c.yardstick = (flags >> 2) & 1;
        if (flags & 8) c.zero_lag = 2;
        if (take_u8(&r) & 1) c.kalman = take_kalman(&r);
        if (take_u8(&r) & 1) {
            c.lms.mu = take_setting(&r, c.lms.mu);
            c.lms.hp_hz = take_setting(&r, 70.0);
        }
        if (take_u8(&r) & 1) {
            c.rls.lambda = take_u8(&r) < 200 ? 1.0 - 0.5 * take_unit(&r) : take_setting(&r, 0.95);
            c.rls.p0 = take_setting(&r, c.rls.p0);
            c.rls.hp_hz = take_setting(&r, 70.0);
        }
        if (take_u8(&r) & 1) {
            c.notch.bandwidth_hz = take_setting(&r, 20.0);
            c.notch.mu = take_u8(&r) < 200 ? take_unit(&r) : take_setting(&r, 0.01);
            c.notch.track_hz = take_setting(&r, 20.0);
        }
        if (take_u8(&r) & 1) c.moving_average.period_s = take_u8(&r) & 1 ? 0.0 : take_setting(&r, 1.0 / 343.0);
        if (c.method == RLGD_METHOD_KALMAN_IQ) { /* the designed gain, or arbitrary ones */
            const int designed_iq = take_u8(&r) < 160;
            c.iqkf.body_order = designed_iq ? 4 : (int)(take_u8(&r) % 7);
            c.iqkf.num_tones = designed_iq ? 0 : (int)(take_u8(&r) % (RLGD_IQ_MAX_TONES + 3)) - 1;
            c.iqkf.num_body_tones = designed_iq ? 0 : (int)(take_u8(&r) % 4) - 1;
            c.iqkf.track_gain = take_u8(&r) < 200 ? take_unit(&r) : take_setting(&r, 0.05);
            c.iqkf.track_interval_s = take_setting(&r, 0.008);
            c.iqkf.track_limit_hz = take_setting(&r, 20.0);
            c.iqkf.num_gains = designed_iq ? 8 : (int)(take_u8(&r) % (RLGD_IQ_MAX_STATES + 2));
            for (i = 0; i < RLGD_IQ_MAX_STATES; ++i)
                c.iqkf.gain[i] = designed_iq ? (i < 8 ? iq_gain8[i] : 0.0) : take_setting(&r, 0.1);
            for (i = 0; i < RLGD_IQ_MAX_TONES; ++i) {
                c.iqkf.tone_mult[i] = (double)(take_u8(&r) % 7);
                c.iqkf.tone_hz[i] = take_setting(&r, 1000.0);
            }
        }
        take_fir_taps(&r, h, &ntaps);
        take_sos(&r, sos, &nsec);
        check_status(st = rlgd_demod_init(&demod, &c, (flags & 16) ? 0 : h, ntaps,
                                          (flags & 32) ? 0 : sos, nsec));
        if (st != RLGD_OK) return 0;
        /* behind the read-error guard (flags & 128): its own predictor, or kalman-iq's own state
         * (with a step detector), the block form with gaps or the per-sample form with missing
         * samples */
        guarded = (flags & 128) != 0;
        if (guarded) {
            rlgd_guard_config gc = rlgd_guard_default_config;
            const unsigned how = take_u8(&r);
            const int own_state = c.method == RLGD_METHOD_KALMAN_IQ && (how & 1);
            gc.sigma = take_setting(&r, 0.5);
            gc.k_sigma = take_setting(&r, 7.0);
            gc.floor = take_setting(&r, 2.4);
            gc.rms_samples = take_setting(&r, 400.0);
            gc.arm_samples = (int)(take_u8(&r) % 64) - 1;
            gc.delay = (int)(take_u8(&r) % 64) - 1;
            gc.enabled = (how & 2) ? (int)(take_u8(&r) % 3) : 1;
            if (own_state) {
                check_status(st = rlgd_guard_init(&guard, &gc));
                if (st == RLGD_OK && (how & 4)) {
                    double sig[RLGD_GUARD_MAX_STEP_WINDOW];
                    const int w = (int)(take_u8(&r) % (RLGD_GUARD_MAX_STEP_WINDOW + 2));
                    for (i = 0; i < RLGD_GUARD_MAX_STEP_WINDOW; ++i)
                        sig[i] = i == 0 ? 1.0 : take_setting(&r, 0.5 / (i + 1));
                    check_status(rlgd_guard_set_step(&guard, sig, w, (how >> 3) & 1));
                }
            } else {
                rlgd_iqkf_config pc = take_iq(&r, &designed);
                double pg[RLGD_IQ_MAX_STATES + 2];
                int npg = 8;
                if (designed) {
                    for (i = 0; i < 8; ++i) pg[i] = iq_gain8[i];
                } else {
                    npg = (int)(take_u8(&r) % (RLGD_IQ_MAX_STATES + 2));
                    for (i = 0; i < npg; ++i) pg[i] = take_setting(&r, 0.1);
                }
                check_status(st = rlgd_guard_init_predictor(&guard, &gc, &pc, pg, npg));
            }
            if (st != RLGD_OK) return 0;
            step_form = (how >> 4) & 1;
        }
        n = take_record(&r, &bounded);
        for (i = 0; i < n; ++i) gaps[i] = take_u8(&r) < 250 ? 0 : (int64_t)(take_u8(&r) % 21);
        for (done = 0; done < n; done += k) {
            k = next_chunk(&r, split, n - done);
            if (!guarded) {
                rlgd_demod_process(&demod, counts + done, (flags & 64) ? 0 : pickoff + done, k,
                                   out_a + done, out_b + done, out_c + done, out_g + 2 * done);
            } else if (!step_form) {
                rlgd_guard_demod_process(&guard, &demod, counts + done,
                                         (flags & 64) ? 0 : pickoff + done, gaps + done, k,
                                         out_a + done, out_b + done, out_c + done,
                                         out_g + 2 * done, held + done);
            } else {
                int64_t j;
                for (j = done; j < done + k; ++j) {
                    rlgd_demod_output o;
                    const int fl = rlgd_guard_demod_step(&guard, &demod, counts[j],
                                                         (flags & 64) ? 0 : (rlgd_real)pickoff[j],
                                                         gaps[j], &o);
                    if (fl < 0) fail("negative guard flags", fl);
                    out_a[j] = (double)o.origin + (double)o.zero_lag;
                    out_b[j] = (double)o.origin + (double)o.fir;
                    out_c[j] = (double)o.origin + (double)o.stripped;
                    out_g[2 * j] = (double)o.g1;
                    out_g[2 * j + 1] = (double)o.g2;
                }
            }
        }
        if (guarded) {
            int64_t rejected, read_errors, jumps, released, bridged;
            rlgd_guard_stats(&guard, &rejected, &read_errors, &jumps, &released, &bridged);
            if (rejected < 0 || read_errors < 0 || jumps < 0 || released < 0 || bridged < 0 ||
                read_errors > rejected)
                fail("guard counts", (double)rejected);
        }
        for (k = 0; k < n; ++k) {
            check_finite("demod zero_lag", out_a[k]);
            check_finite("demod stripped", out_c[k]);
            if (demod.use_fir) check_finite("demod fir", out_b[k]);
            if (c.method >= RLGD_METHOD_KALMAN && c.method != RLGD_METHOD_KALMAN_IQ)
                check_finite("demod gains", out_g[2 * k] + out_g[2 * k + 1]);
        }
        if (rlgd_demod_recoveries(&demod) < 0) fail("negative recoveries", 0);
        break;
    }
    default: { /* the resonator-IQ estimator with the FIR */
        rlgd_iqkf_config c = take_iq(&r, &designed);
        double gain[RLGD_IQ_MAX_STATES + 2];
        int ngain = 8;
        take_fir_taps(&r, h, &ntaps);
        if (designed) {
            for (i = 0; i < 8; ++i) gain[i] = iq_gain8[i];
        } else {
            ngain = (int)(take_u8(&r) % (RLGD_IQ_MAX_STATES + 2));
            for (i = 0; i < ngain; ++i) gain[i] = take_setting(&r, 0.1);
        }
        check_status(st = rlgd_iqpipe_init(&iqpipe, h, ntaps, &c, gain, ngain));
        if (st != RLGD_OK) return 0;
        n = take_record(&r, &bounded);
        for (done = 0; done < n; done += k) {
            k = next_chunk(&r, split, n - done);
            rlgd_iqpipe_process(&iqpipe, counts + done, k, out_a + done, out_b + done,
                                out_c + done, out_g + 2 * done, out_o + done);
        }
        for (k = 0; k < n; ++k) {
            check_finite("iqpipe fir", out_b[k]);
            check_finite("iqpipe zero_lag", out_a[k]);
            check_finite("iqpipe stripped", out_c[k]);
            check_finite("iqpipe omega", out_o[k]);
        }
        break;
    }
    }
    return 0;
}
