/* rlgd_iqkf / rlgd_iqpipe: validation, zero latency on a synthetic dithered spin-up, independence of
 * the counter's absolute value, block = steps in any split, frequency tracking of an offset dither.
 * The gain is the steady-state Kalman gain rlgdemod.iqkf.design_iqkf(4000, 343, iq_max_harmonic=1,
 * iq_q_body=3e-5) computes (body order 4, no tones: 8 states). */
#include "rlgd_test.h"

#define NTAPS 81
#define NSAMP 16000

static const double gain8[8] = {
    0.26267440381639096, 0.0278806902963503, 0.0017700553595946784, 5.618756104543081e-05,
    0.4450068909767605, -0.4312322431237034, 0.019021263275709303, -0.01843248317217508};

static rlgd_iqpipe p;
static rlgd_count z[NSAMP], z_far[NSAMP];
static double truth[NSAMP], zl[NSAMP], fir[NSAMP], st[NSAMP], ph[2 * NSAMP], om[NSAMP];
static double zl2[NSAMP], fir2[NSAMP], st2[NSAMP], ph2[2 * NSAMP];

int main(void)
{
    const double pi = 3.14159265358979323846;
    double h[NTAPS], bad[8];
    int i;
    rlgd_iqkf_config cfg = rlgd_test_iq_config();

    rlgd_test_lowpass(h, NTAPS, 100.0 / 4000.0);
    /* validation */
    CHECK(rlgd_iqpipe_init(0, h, NTAPS, &cfg, gain8, 8) == RLGD_ERR_NULL);
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, gain8, 7) == RLGD_ERR_RANGE);
    cfg.omega = pi;
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, gain8, 8) == RLGD_ERR_RANGE);
    cfg = rlgd_test_iq_config();
    cfg.body_order = 5;
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, gain8, 9) == RLGD_ERR_RANGE);
    cfg = rlgd_test_iq_config();
    cfg.num_tones = RLGD_IQ_MAX_TONES + 1;
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, gain8, 8) == RLGD_ERR_CAPACITY);
    cfg = rlgd_test_iq_config();
    cfg.num_tones = -1;   /* a negative count is out of range, not over capacity */
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, gain8, 8) == RLGD_ERR_RANGE);
    cfg = rlgd_test_iq_config();
    cfg.num_tones = 1; /* a fixed tone needs a frequency in (0, pi) */
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, gain8, 10) == RLGD_ERR_RANGE);
    cfg = rlgd_test_iq_config();
    for (i = 0; i < 8; ++i) bad[i] = gain8[i];
    bad[3] = NAN;
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, bad, 8) == RLGD_ERR_RANGE);
    CHECK(rlgd_iqpipe_init(&p, h, NTAPS, &cfg, gain8, 8) == RLGD_OK);
    CHECK(rlgd_iqkf_num_states(&cfg) == 8);

    /* 2 s static, then a 0.25 s spin-up to 2 pulses/sample, dither 500 pulses at 343 Hz. */
    for (i = 0; i < NSAMP; ++i) {
        const double t = i / 4000.0, ramp = 1000.0;
        const double body = t < 2.0 ? 0.0
                            : (i - 8000 < ramp) ? (i - 8000.0) * (i - 8000.0) / ramp
                                                : 2.0 * (i - 8000 - ramp) + ramp;
        truth[i] = body;
        z[i] = (rlgd_count)floor(body + 500.0 * sin(2 * pi * 343.0 * t + 1.0) + 0.5);
        z_far[i] = z[i] + ((rlgd_count)1 << 40);
    }
    rlgd_iqpipe_process(&p, z, NSAMP, zl, fir, st, ph, om);
    {
        double sum2 = 0, worst = 0, fir_worst = 0;
        int n = 0;
        for (i = 4000; i < NSAMP; ++i) {
            const double e = zl[i] - truth[i];
            sum2 += e * e;
            ++n;
            worst = fmax(worst, fabs(e));
            fir_worst = fmax(fir_worst, fabs(fir[i] - truth[i]));
        }
        printf("zero-lag error after 1 s: rms %.3f, max %.3f pulses; FIR alone max %.1f\n",
               sqrt(sum2 / n), worst, fir_worst);
        CHECK(sqrt(sum2 / n) < 0.3);
        CHECK(worst < 1.5);
        CHECK(fir_worst > 70.0);
        /* the dither estimate and the phasor: amplitude 500 */
        CHECK_NEAR(hypot(ph[2 * (NSAMP - 1)], ph[2 * (NSAMP - 1) + 1]), 500.0, 2.0);
        CHECK_NEAR(st[NSAMP - 1], truth[NSAMP - 1], 2.0);
    }

    /* 2^40 pulses higher: the same output, 2^40 higher, to the last bit of a double (2^-12). */
    rlgd_iqpipe_reset(&p);
    rlgd_iqpipe_process(&p, z_far, NSAMP, zl2, fir2, st2, ph2, 0);
    {
        double worst = 0;
        const double off = (double)((rlgd_count)1 << 40);
        int same = 1;
        for (i = 0; i < NSAMP; ++i) {
            worst = fmax(worst, fabs((zl2[i] - off) - zl[i]));
            worst = fmax(worst, fabs((fir2[i] - off) - fir[i]));
            same &= (ph2[2 * i] == ph[2 * i]);
        }
        printf("offset by 2^40: worst difference %.3g\n", worst);
        CHECK(worst <= 1.0 / 4096);
        CHECK(same);
    }

    /* Block = loop of steps, any split. */
    {
        int ok = 1;
        rlgd_iqpipe_output o;
        rlgd_iqpipe_reset(&p);
        rlgd_iqpipe_process(&p, z, 1, zl2, fir2, st2, ph2, 0);
        rlgd_iqpipe_process(&p, z + 1, 4999, zl2 + 1, 0, st2 + 1, 0, 0);
        for (i = 5000; i < 6000; ++i) {
            rlgd_iqpipe_step(&p, z[i], &o);
            zl2[i] = (double)o.origin + (double)o.zero_lag;
        }
        rlgd_iqpipe_process(&p, z + 6000, NSAMP - 6000, zl2 + 6000, 0, 0, 0, 0);
        for (i = 0; i < NSAMP; ++i) ok &= (zl2[i] == zl[i]);
        CHECK(ok);
    }

    /* A dither 1.5 Hz above the design frequency: the tracker locks to it. */
    for (i = 0; i < NSAMP; ++i)
        z[i] = (rlgd_count)floor(300.0 * sin(2 * pi * 344.5 * i / 4000.0) + 0.3 * i + 0.5);
    rlgd_iqpipe_reset(&p);
    rlgd_iqpipe_process(&p, z, NSAMP, zl, 0, 0, 0, om);
    printf("tracked frequency %.4f Hz (dither 344.5 Hz)\n", om[NSAMP - 1] * 4000.0 / (2 * pi));
    CHECK_NEAR(om[NSAMP - 1] * 4000.0 / (2 * pi), 344.5, 0.05);
    {
        double worst = 0;
        for (i = 8000; i < NSAMP; ++i) worst = fmax(worst, fabs(zl[i] - 0.3 * i));
        CHECK(worst < 1.5);
    }
    return rlgd_test_report("test_iqkf");
}
