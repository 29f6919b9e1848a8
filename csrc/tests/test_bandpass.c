/* rlgd_bandpass: exactly zero at DC at any counter value, the designed gain at the dither frequency,
 * agreement with a direct-form reference, block = steps. */
#include "rlgd_test.h"

#define NSAMP 8000

static rlgd_bandpass bp;
static rlgd_count x[NSAMP];
static double y[NSAMP];

int main(void)
{
    const double pi = 3.14159265358979323846;
    int i;

    CHECK(rlgd_bandpass_init(0, &rlgd_test_sos[0][0], 4) == RLGD_ERR_NULL);
    CHECK(rlgd_bandpass_init(&bp, &rlgd_test_sos[0][0], 0) == RLGD_ERR_RANGE);
    CHECK(rlgd_bandpass_init(&bp, &rlgd_test_sos[0][0], RLGD_SOS_MAX_SECTIONS + 1) == RLGD_ERR_CAPACITY);
    {
        /* a low-pass section passes DC: refused */
        const double lowpass[6] = {0.25, 0.5, 0.25, 1.0, -0.5, 0.1};
        CHECK(rlgd_bandpass_init(&bp, lowpass, 1) == RLGD_ERR_DESIGN);
    }
    {
        /* a DC-blocking section with poles outside the unit circle (a2 = 1.5), or on it (a2 = 1),
         * or a real pole outside it (a1 = -2.2, a2 = 0.5 -> z = 1.89 and 0.31): refused */
        const double outside[6] = {1.0, 0.0, -1.0, 1.0, -0.5, 1.5};
        const double on[6] = {1.0, 0.0, -1.0, 1.0, -0.5, 1.0};
        const double real_out[6] = {1.0, 0.0, -1.0, 1.0, -2.2, 0.5};
        const double scaled_ok[6] = {2.0, 0.0, -2.0, 2.0, -1.0, 1.6};   /* a0 = 2: a2 = 0.8 */
        CHECK(rlgd_bandpass_init(&bp, outside, 1) == RLGD_ERR_DESIGN);
        CHECK(rlgd_bandpass_init(&bp, on, 1) == RLGD_ERR_DESIGN);
        CHECK(rlgd_bandpass_init(&bp, real_out, 1) == RLGD_ERR_DESIGN);
        CHECK(rlgd_bandpass_init(&bp, scaled_ok, 1) == RLGD_OK);
    }
    CHECK(rlgd_bandpass_init(&bp, &rlgd_test_sos[0][0], 4) == RLGD_OK);

    /* DC and a ramp from 2^40 leave nothing at all once the transient of the ramp's start has gone */
    for (i = 0; i < NSAMP; ++i) x[i] = ((rlgd_count)1 << 40) + (rlgd_count)193 * i;
    rlgd_bandpass_process(&bp, x, NSAMP, y);
    {
        double worst = 0;
        for (i = NSAMP / 2; i < NSAMP; ++i) worst = fmax(worst, fabs(y[i]));
        CHECK(worst < 1e-3);
        printf("ramp from 2^40, second half: max |y| = %.3g pulses\n", worst);
    }

    /* A 343 Hz sine of 500 pulses comes out with the designed gain (|H| ~ 1 at the centre). */
    rlgd_bandpass_reset(&bp);
    for (i = 0; i < NSAMP; ++i) x[i] = (rlgd_count)llround(500.0 * sin(2 * pi * 343.0 * i / 4000.0));
    rlgd_bandpass_process(&bp, x, NSAMP, y);
    {
        double peak = 0;
        for (i = NSAMP / 2; i < NSAMP; ++i) peak = fmax(peak, fabs(y[i]));
        CHECK_NEAR(peak, 500.0, 10.0);
        printf("343 Hz, 500 pulses in: peak out %.2f pulses\n", peak);
    }

    /* Against the sections run in long double on the counts themselves (direct form). */
    {
        long double s[4][2] = {{0}}, v, o;
        double worst = 0;
        int k, sec;
        for (k = 0; k < NSAMP; ++k) {
            v = (long double)(x[k] - x[0]);
            for (sec = 0; sec < 4; ++sec) {
                const double *r = rlgd_test_sos[sec];
                o = r[0] * v + s[sec][0];
                s[sec][0] = r[1] * v - r[4] * o + s[sec][1];
                s[sec][1] = r[2] * v - r[5] * o;
                v = o;
            }
            worst = fmax(worst, fabs((double)v - y[k]));
        }
        CHECK(worst < (sizeof(rlgd_real) == 4 ? 0.05 : 1e-8));
        printf("vs long double reference: worst %.3g pulses\n", worst);
    }

    /* Block = loop of steps */
    {
        double y2[NSAMP];
        int ok = 1;
        rlgd_bandpass_reset(&bp);
        rlgd_bandpass_process(&bp, x, 333, y2);
        rlgd_bandpass_process(&bp, x + 333, NSAMP - 333, y2 + 333);
        for (i = 0; i < NSAMP; ++i) ok &= (y2[i] == y[i]);
        CHECK(ok);
    }
    return rlgd_test_report("test_bandpass");
}
