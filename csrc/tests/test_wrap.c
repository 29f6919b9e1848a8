/* The counter wraps modulo 2^64: a record that starts at INT64_MAX - 5000 and steps through
 * INT64_MAX -> INT64_MIN gives, in every object, the same relative outputs (zero_lag, fir, stripped,
 * gains, phasor, frequency: to the last bit) as the same record started at 0, and origins that are
 * the wrapped counts. Two records: a slow one (the dither swings the counter back and forth across
 * the wrap) and a fast one (the FIR re-bases across the wrap). Run under -fsanitize=undefined, any
 * signed overflow in a difference of counts aborts. */
#include <stdint.h>
#include <string.h>

#include "rlgd_test.h"

#define NTAPS 81
#define NSAMP 12000
#define START (INT64_MAX - 5000)

static rlgd_pipeline pl0, plw;
static rlgd_demod dm0, dmw;
static rlgd_iqpipe iq0, iqw;
static rlgd_bandpass bp0, bpw;
static rlgd_count z0[NSAMP], zw[NSAMP];
static double pk[NSAMP];

/* a and b hold the same bits (so -0 != +0, and a NaN equals only the same NaN) */
static int same(rlgd_real a, rlgd_real b) { return memcmp(&a, &b, sizeof a) == 0; }

/* z0: the record from 0 (z0[0] = 0); zw: the same record from START, wrapping. */
static void make_record(double rate)
{
    const double pi = 3.14159265358979323846;
    rlgd_count first = 0;
    int i, crossed = 0;
    for (i = 0; i < NSAMP; ++i) {
        const double t = i / 4000.0;
        const double body = rate * i + 300.0 * sin(2 * pi * 1.3 * t);
        const rlgd_count c = (rlgd_count)floor(body + 500.0 * sin(2 * pi * 343.0 * t + 1.0) + 0.37);
        if (i == 0) first = c;
        z0[i] = c - first;
        zw[i] = rlgd_count_add(START, z0[i]);
        crossed |= zw[i] < 0;
        pk[i] = 0.01 * 500.0 * sin(2 * pi * 343.0 * t + 0.7);
    }
    CHECK(zw[0] == START && crossed && zw[NSAMP - 1] < 0);
}

static void run_pipeline(const double *h)
{
    rlgd_kalman_config kc = rlgd_kalman_default_config;
    rlgd_pipeline_output a, b;
    int i, ok = 1;
    CHECK(rlgd_pipeline_init(&pl0, h, NTAPS, &rlgd_test_sos[0][0], 4, &kc) == RLGD_OK);
    CHECK(rlgd_pipeline_init(&plw, h, NTAPS, &rlgd_test_sos[0][0], 4, &kc) == RLGD_OK);
    for (i = 0; i < NSAMP; ++i) {
        rlgd_pipeline_step(&pl0, z0[i], &a);
        rlgd_pipeline_step(&plw, zw[i], &b);
        ok &= b.origin == zw[i] && rlgd_count_diff(b.origin, START) == a.origin;
        ok &= same(a.zero_lag, b.zero_lag) && same(a.fir, b.fir) && same(a.stripped, b.stripped) &&
              same(a.w1, b.w1) && same(a.w2, b.w2);
    }
    CHECK(ok);
}

static void run_demod(const double *h)
{
    int m, zlag;
    for (m = RLGD_METHOD_FIR; m <= RLGD_METHOD_NOTCH; ++m) {
        for (zlag = 0; zlag <= 2; ++zlag) {
            const int strips = m >= RLGD_METHOD_KALMAN;
            const int pickoff = zlag == 2;
            rlgd_demod_config cfg = rlgd_demod_default_config;
            rlgd_demod_output a, b;
            int i, ok = 1;
            if (!strips && zlag) continue;
            if (pickoff && m == RLGD_METHOD_NOTCH) continue;
            cfg.method = m;
            cfg.zero_lag = zlag == 1;
            cfg.pickoff = pickoff;
            if (pickoff) cfg.lms.mu /= 0.01 * 0.01;
            CHECK(rlgd_demod_init(&dm0, &cfg, h, NTAPS, &rlgd_test_sos[0][0], 4) == RLGD_OK);
            CHECK(rlgd_demod_init(&dmw, &cfg, h, NTAPS, &rlgd_test_sos[0][0], 4) == RLGD_OK);
            for (i = 0; i < NSAMP; ++i) {
                rlgd_demod_step(&dm0, z0[i], (rlgd_real)pk[i], &a);
                rlgd_demod_step(&dmw, zw[i], (rlgd_real)pk[i], &b);
                ok &= b.origin == zw[i] && rlgd_count_diff(b.origin, START) == a.origin;
                ok &= same(a.zero_lag, b.zero_lag) && same(a.fir, b.fir) &&
                      same(a.stripped, b.stripped) && same(a.g1, b.g1) && same(a.g2, b.g2);
            }
            if (!ok) printf("method %d zero_lag %d pickoff %d differs across the wrap\n", m,
                            zlag == 1, pickoff);
            CHECK(ok);
        }
    }
}

static void run_iqpipe(const double *h)
{
    const rlgd_iqkf_config cfg = rlgd_test_iq_config();
    rlgd_iqpipe_output a, b;
    int i, ok = 1;
    CHECK(rlgd_iqpipe_init(&iq0, h, NTAPS, &cfg, rlgd_test_iq_gain8(), 8) == RLGD_OK);
    CHECK(rlgd_iqpipe_init(&iqw, h, NTAPS, &cfg, rlgd_test_iq_gain8(), 8) == RLGD_OK);
    for (i = 0; i < NSAMP; ++i) {
        rlgd_iqpipe_step(&iq0, z0[i], &a);
        rlgd_iqpipe_step(&iqw, zw[i], &b);
        ok &= b.origin == zw[i] && rlgd_count_diff(b.origin, START) == a.origin;
        ok &= same(a.zero_lag, b.zero_lag) && same(a.fir, b.fir) && same(a.stripped, b.stripped) &&
              same(a.pI, b.pI) && same(a.pQ, b.pQ) && same(a.omega, b.omega);
    }
    CHECK(ok);
}

static void run_bandpass(void)
{
    int i, ok = 1;
    CHECK(rlgd_bandpass_init(&bp0, &rlgd_test_sos[0][0], 4) == RLGD_OK);
    CHECK(rlgd_bandpass_init(&bpw, &rlgd_test_sos[0][0], 4) == RLGD_OK);
    for (i = 0; i < NSAMP; ++i)
        ok &= same(rlgd_bandpass_step(&bp0, z0[i]), rlgd_bandpass_step(&bpw, zw[i]));
    CHECK(ok);
}

int main(void)
{
    double h[NTAPS];
    int r;

    /* the helpers */
    CHECK(rlgd_count_diff(INT64_MIN, INT64_MAX) == 1);
    CHECK(rlgd_count_diff(INT64_MAX, INT64_MIN) == -1);
    CHECK(rlgd_count_diff(INT64_MIN + 2, INT64_MAX - 3) == 6);
    CHECK(rlgd_count_diff(-7, 5) == -12 && rlgd_count_diff(5, -7) == 12);
    CHECK(rlgd_count_add(INT64_MAX, 1) == INT64_MIN);
    CHECK(rlgd_count_add(INT64_MIN, -1) == INT64_MAX);
    CHECK(rlgd_count_add(START, 5001) == INT64_MIN && rlgd_count_add(-3, 10) == 7);

    rlgd_test_lowpass(h, NTAPS, 100.0 / 4000.0);
    /* slow: 0.8 pulses/sample, crosses the wrap near sample 6250, the dither swinging across it;
     * fast: 250 pulses/sample, crosses at once, and the FIR's first re-base (2^20 pulses from its
     * base at START) spans the wrap */
    for (r = 0; r < 2; ++r) {
        make_record(r == 0 ? 0.8 : 250.0);
        run_pipeline(h);
        run_demod(h);
        run_iqpipe(h);
        run_bandpass();
    }
    return rlgd_test_report("test_wrap");
}
