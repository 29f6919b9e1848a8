/* rlgd_pipeline: zero latency on a synthetic dithered ramp, independence of the counter's absolute
 * value, block = steps in any split. */
#include "rlgd_test.h"

#define NTAPS 81
#define NSAMP 16000

static rlgd_pipeline p;
static rlgd_count z[NSAMP], z_far[NSAMP];
static double truth[NSAMP], zl[NSAMP], fir[NSAMP], st[NSAMP], g[2 * NSAMP];
static double zl2[NSAMP], fir2[NSAMP], st2[NSAMP], g2[2 * NSAMP];

int main(void)
{
    double h[NTAPS];
    int i;
    rlgd_kalman_config cfg = rlgd_kalman_default_config;

    rlgd_test_lowpass(h, NTAPS, 100.0 / 4000.0);
    CHECK(rlgd_pipeline_init(&p, h, 80, &rlgd_test_sos[0][0], 4, &cfg) == RLGD_ERR_RANGE);
    cfg.q3 = -1;
    CHECK(rlgd_pipeline_init(&p, h, NTAPS, &rlgd_test_sos[0][0], 4, &cfg) == RLGD_ERR_RANGE);
    cfg = rlgd_kalman_default_config;
    CHECK(rlgd_pipeline_init(&p, h, NTAPS, &rlgd_test_sos[0][0], 4, &cfg) == RLGD_OK);
    CHECK(p.delay == 40);

    rlgd_test_spin_up(z, z_far, truth, NSAMP, 0.37); /* rlgd_test.h */
    rlgd_pipeline_process(&p, z, NSAMP, zl, fir, st, g);
    {
        double rms, worst, fir_worst;
        rlgd_test_error_after(zl, fir, truth, 4000, NSAMP, &rms, &worst, &fir_worst);
        CHECK(rms < 1.0);
        CHECK(worst < 3.0);
        CHECK(fir_worst > 70.0); /* the FIR lags 40 samples of 2 pulses */
    }

    /* The same record 2^40 pulses higher: the same output, 2^40 higher, to the last bit of a double
     * at 2^40 (2^-12 pulse); the gains exactly the same. */
    rlgd_pipeline_reset(&p);
    rlgd_pipeline_process(&p, z_far, NSAMP, zl2, fir2, st2, g2);
    {
        double worst = 0;
        const double off = (double)((rlgd_count)1 << 40);
        for (i = 0; i < NSAMP; ++i) {
            worst = fmax(worst, fabs((zl2[i] - off) - zl[i]));
            worst = fmax(worst, fabs((fir2[i] - off) - fir[i]));
            CHECK(g2[2 * i] == g[2 * i]);
        }
        printf("offset by 2^40: worst difference %.3g\n", worst);
        CHECK(worst <= 1.0 / 4096);
    }

    /* Block = loop of steps, any split. */
    {
        int ok = 1;
        rlgd_pipeline_output o;
        rlgd_pipeline_reset(&p);
        rlgd_pipeline_process(&p, z, 1, zl2, fir2, st2, g2);
        rlgd_pipeline_process(&p, z + 1, 4999, zl2 + 1, fir2 + 1, 0, g2 + 2);
        for (i = 5000; i < 6000; ++i) {
            rlgd_pipeline_step(&p, z[i], &o);
            zl2[i] = (double)o.origin + (double)o.zero_lag;
        }
        rlgd_pipeline_process(&p, z + 6000, NSAMP - 6000, zl2 + 6000, 0, 0, 0);
        for (i = 0; i < NSAMP; ++i) ok &= (zl2[i] == zl[i]);
        CHECK(ok);
    }
    return rlgd_test_report("test_pipeline");
}
