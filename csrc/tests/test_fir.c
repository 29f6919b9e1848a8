/* rlgd_fir: exactness at any counter value, agreement with a direct convolution, block = steps. */
#include "rlgd_test.h"

#define NTAPS 81
#define NSAMP 4000

static rlgd_fir fir, fir2;
static rlgd_count x[NSAMP];
static double out[NSAMP];

int main(void)
{
    double h[NTAPS];
    int i, j;
    rlgd_test_lowpass(h, NTAPS, 30.0 / 4000.0 * 4);

    /* init validates */
    CHECK(rlgd_fir_init(&fir, h, 80) == RLGD_ERR_RANGE);
    CHECK(rlgd_fir_init(&fir, h, 1) == RLGD_ERR_RANGE);
    CHECK(rlgd_fir_init(&fir, h, RLGD_FIR_MAX_TAPS + 2) == RLGD_ERR_CAPACITY);
    CHECK(rlgd_fir_init(0, h, NTAPS) == RLGD_ERR_NULL);
    {
        double bad[3] = {0.25, NAN, 0.25};
        CHECK(rlgd_fir_init(&fir, bad, 3) == RLGD_ERR_RANGE);
    }
    CHECK(rlgd_fir_init(&fir, h, NTAPS) == RLGD_OK);
    CHECK(fir.delay == 40);

    /* A constant counter at 2^40 passes exactly, whatever the taps' DC gain. */
    for (i = 0; i < 200; ++i) x[i] = ((rlgd_count)1 << 40) + 12345;
    rlgd_fir_process(&fir, x, 200, out);
    for (i = 0; i < 200; ++i) CHECK(out[i] == (double)x[i]);

    /* A ramp from 2^40 at ~100 deg/s (193 pulses/sample) for 10^5 samples, through many re-bases:
     * a symmetric unit-gain FIR returns the ramp delayed by D. */
    rlgd_fir_reset(&fir);
    {
        int bad = 0;
        double worst = 0;
        for (i = 0; i < 100000; ++i) {
            const rlgd_count xi = ((rlgd_count)1 << 40) + (rlgd_count)193 * i;
            const double l = (double)xi +
                             (double)rlgd_fir_step(&fir, xi) + (double)rlgd_fir_centre_minus_newest(&fir);
            if (i >= NTAPS) {
                const double e = fabs(l - (double)(xi - 193 * 40));
                if (e > worst) worst = e;
                if (e > TOL_PULSES) ++bad;
            }
        }
        CHECK(bad == 0);
        CHECK(worst <= TOL_PULSES);
        printf("ramp from 2^40: worst error %.3g pulses\n", worst);
    }

    /* Against a direct convolution (long double), with the history filled by the first sample. */
    {
        double worst = 0;
        long double acc;
        x[0] = 1000000;
        for (i = 1; i < NSAMP; ++i)
            x[i] = x[i - 1] + (rlgd_count)floor(500.0 * sin(0.54 * i) - 500.0 * sin(0.54 * (i - 1)) +
                                                 20 * rlgd_test_uniform() + 40);
        rlgd_fir_reset(&fir);
        rlgd_fir_process(&fir, x, NSAMP, out);
        for (i = 0; i < NSAMP; ++i) {
            acc = 0;
            for (j = 0; j < NTAPS; ++j) acc += (long double)h[j] * (long double)x[i - j >= 0 ? i - j : 0];
            {
                /* the reference has the taps' own DC gain; ours is exactly unit: compare deviations */
                const long double centre = (long double)x[i - 40 >= 0 ? i - 40 : 0];
                long double sum_h = 0;
                for (j = 0; j < NTAPS; ++j) sum_h += h[j];
                acc = centre + (acc - centre * sum_h);
            }
            if (fabs(out[i] - (double)acc) > worst) worst = fabs(out[i] - (double)acc);
        }
        CHECK(worst <= TOL_PULSES);
        printf("vs direct convolution: worst %.3g pulses\n", worst);
    }

    /* Block = loop of steps, in any split. */
    {
        double out2[NSAMP];
        int ok = 1;
        rlgd_fir_init(&fir2, h, NTAPS);
        rlgd_fir_process(&fir2, x, 7, out2);
        rlgd_fir_process(&fir2, x + 7, 1000, out2 + 7);
        rlgd_fir_process(&fir2, x + 1007, NSAMP - 1007, out2 + 1007);
        for (i = 0; i < NSAMP; ++i) ok &= (out2[i] == out[i]);
        CHECK(ok);
    }
    return rlgd_test_report("test_fir");
}
