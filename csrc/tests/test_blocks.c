/* The block functions of the parts (one shape: object, inputs, n, outputs) are loops of their
 * steps: the same numbers, to the bit, split anywhere. */
#include <string.h>

#include "rlgd_test.h"

#define NSAMP 3000

static double a[NSAMP], a1[NSAMP], dz[NSAMP], out[NSAMP], ref[NSAMP];
static rlgd_count z[NSAMP];

static int same_block(const double *x, const double *y)
{
    return memcmp(x, y, sizeof(double) * NSAMP) == 0;
}

int main(void)
{
    static rlgd_kalman kf;
    static rlgd_lms lms;
    static rlgd_rls rls;
    static rlgd_notch notch;
    static rlgd_moving_average ma;
    static rlgd_iqkf iq;
    const rlgd_moving_average_config mac = {11.66};
    const rlgd_iqkf_config iqc = rlgd_test_iq_config();
    static const double gain8[8] = {0.26, 0.028, 0.0018, 5.6e-05, 0.45, -0.43, 0.019, -0.018};
    const double pi = 3.14159265358979323846;
    int i;
    for (i = 0; i < NSAMP; ++i) {
        const double th = 0.3 * i + 500.0 * sin(2 * pi * 343.0 * i / 4000.0);
        z[i] = (rlgd_count)floor(th) + ((rlgd_count)1 << 40);
        a[i] = 5.0 * sin(2 * pi * 343.0 * i / 4000.0 + 0.3);
        a1[i] = i ? a[i - 1] : 0;
        dz[i] = i ? (double)(z[i] - z[i - 1]) : 0;
    }
    CHECK(rlgd_kalman_init(&kf, &rlgd_kalman_default_config) == RLGD_OK);
    for (i = 0; i < NSAMP; ++i)
        ref[i] = (double)rlgd_kalman_step(&kf, (rlgd_real)a[i], (rlgd_real)a1[i], (rlgd_real)dz[i]);
    rlgd_kalman_reset(&kf);
    rlgd_kalman_process(&kf, a, a1, dz, 1000, out);
    rlgd_kalman_process(&kf, a + 1000, a1 + 1000, dz + 1000, NSAMP - 1000, out + 1000);
    CHECK(same_block(out, ref));

    CHECK(rlgd_lms_init(&lms, &rlgd_lms_default_config) == RLGD_OK);
    for (i = 0; i < NSAMP; ++i) ref[i] = (double)rlgd_lms_step(&lms, (rlgd_real)a[i], (rlgd_real)dz[i]);
    rlgd_lms_reset(&lms);
    rlgd_lms_process(&lms, a, dz, 7, out);
    rlgd_lms_process(&lms, a + 7, dz + 7, NSAMP - 7, out + 7);
    CHECK(same_block(out, ref));

    CHECK(rlgd_rls_init(&rls, &rlgd_rls_default_config) == RLGD_OK);
    for (i = 0; i < NSAMP; ++i) ref[i] = (double)rlgd_rls_step(&rls, (rlgd_real)a[i], (rlgd_real)dz[i]);
    rlgd_rls_reset(&rls);
    rlgd_rls_process(&rls, a, dz, 2999, out);
    rlgd_rls_process(&rls, a + 2999, dz + 2999, NSAMP - 2999, out + 2999);
    CHECK(same_block(out, ref));

    CHECK(rlgd_notch_init(&notch, &rlgd_notch_default_config) == RLGD_OK);
    for (i = 0; i < NSAMP; ++i) ref[i] = (double)rlgd_notch_step(&notch, (rlgd_real)dz[i]);
    rlgd_notch_reset(&notch);
    rlgd_notch_process(&notch, dz, 100, out);
    rlgd_notch_process(&notch, dz + 100, NSAMP - 100, out + 100);
    CHECK(same_block(out, ref));

    CHECK(rlgd_moving_average_init(&ma, &mac) == RLGD_OK);
    for (i = 0; i < NSAMP; ++i) ref[i] = (double)z[i] + (double)rlgd_moving_average_step(&ma, z[i]);
    rlgd_moving_average_reset(&ma);
    rlgd_moving_average_process(&ma, z, 5, out);
    rlgd_moving_average_process(&ma, z + 5, NSAMP - 5, out + 5);
    CHECK(same_block(out, ref));

    CHECK(rlgd_iqkf_init(&iq, &iqc, gain8, 8) == RLGD_OK);
    for (i = 0; i < NSAMP; ++i) ref[i] = (double)rlgd_iqkf_step(&iq, (rlgd_real)dz[i]);
    rlgd_iqkf_reset(&iq);
    rlgd_iqkf_process(&iq, dz, 1500, out);
    rlgd_iqkf_process(&iq, dz + 1500, NSAMP - 1500, out + 1500);
    CHECK(same_block(out, ref));
    return rlgd_test_report("test_blocks");
}
