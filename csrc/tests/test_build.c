/* The build check: the library's build info is the caller's view (same build), and a caller
 * compiled with another scalar type or capacity (RLGD_EXPECT_MISMATCH) gets RLGD_ERR_BUILD from
 * every init, with its memory untouched. */
#include <string.h>

#include "rlgd_test.h"

static const double taps[3] = {0.25, 0.5, 0.25};
static const double sos[6] = {1.0, 0.0, -1.0, 1.0, -1.7, 0.95};
static const double gain8[8] = {0.26, 0.028, 0.0018, 5.6e-05, 0.45, -0.43, 0.019, -0.018};

static union {
    rlgd_fir fir;
    rlgd_bandpass bp;
    rlgd_kalman kf;
    rlgd_lms lms;
    rlgd_rls rls;
    rlgd_notch notch;
    rlgd_moving_average ma;
    rlgd_pipeline pipe;
    rlgd_demod demod;
    rlgd_iqkf iqkf;
    rlgd_iqpipe iq;
    rlgd_unwrap uw;
} obj;
static unsigned char pattern[sizeof obj];

#ifdef RLGD_EXPECT_MISMATCH
#define EXPECTED RLGD_ERR_BUILD
#else
#define EXPECTED RLGD_OK
#endif

/* The init's status, and (on a mismatch) that it left the memory as it was. */
#define TRY(call)                                                         \
    do {                                                                  \
        memset(&obj, 0xAB, sizeof obj);                                   \
        memset(pattern, 0xAB, sizeof pattern);                            \
        CHECK((call) == EXPECTED);                                        \
        if (EXPECTED != RLGD_OK) CHECK(memcmp(&obj, pattern, sizeof obj) == 0); \
    } while (0)

int main(void)
{
    const rlgd_build_info *info = rlgd_get_build_info();
    rlgd_moving_average_config mac = {10.5};
    rlgd_iqkf_config iqc;
    memset(&iqc, 0, sizeof iqc);
    iqc.omega = 0.54;
    iqc.body_order = 4;
    iqc.track_block = 1;

    TRY(rlgd_fir_init(&obj.fir, taps, 3));
    TRY(rlgd_bandpass_init(&obj.bp, sos, 1));
    TRY(rlgd_kalman_init(&obj.kf, &rlgd_kalman_default_config));
    TRY(rlgd_lms_init(&obj.lms, &rlgd_lms_default_config));
    TRY(rlgd_rls_init(&obj.rls, &rlgd_rls_default_config));
    TRY(rlgd_notch_init(&obj.notch, &rlgd_notch_default_config));
    TRY(rlgd_moving_average_init(&obj.ma, &mac));
    TRY(rlgd_pipeline_init(&obj.pipe, taps, 3, sos, 1, &rlgd_kalman_default_config));
    TRY(rlgd_demod_init(&obj.demod, &rlgd_demod_default_config, taps, 3, sos, 1));
    TRY(rlgd_iqkf_init(&obj.iqkf, &iqc, gain8, 8));
    TRY(rlgd_iqpipe_init(&obj.iq, taps, 3, &iqc, gain8, 8));
    TRY(rlgd_unwrap_init(&obj.uw, 16));
    CHECK(RLGD_BUILD_CHECK() == EXPECTED);
    CHECK(info->info_size == (int32_t)sizeof(rlgd_build_info));
    CHECK(info->version == RLGD_VERSION && info->abi_version == RLGD_ABI_VERSION);
#ifndef RLGD_EXPECT_MISMATCH
    /* the same build: the info is what this translation unit sees */
    CHECK(info->build_key == RLGD_BUILD_KEY);
    CHECK(info->real_size == (int32_t)sizeof(rlgd_real));
    CHECK(info->fir_max_taps == RLGD_FIR_MAX_TAPS && info->sos_max_sections == RLGD_SOS_MAX_SECTIONS);
    CHECK(info->ma_max_period == RLGD_MA_MAX_PERIOD && info->iq_max_tones == RLGD_IQ_MAX_TONES);
    CHECK(info->sizeof_fir == (int64_t)sizeof(rlgd_fir));
    CHECK(info->sizeof_bandpass == (int64_t)sizeof(rlgd_bandpass));
    CHECK(info->sizeof_kalman == (int64_t)sizeof(rlgd_kalman));
    CHECK(info->sizeof_lms == (int64_t)sizeof(rlgd_lms));
    CHECK(info->sizeof_rls == (int64_t)sizeof(rlgd_rls));
    CHECK(info->sizeof_notch == (int64_t)sizeof(rlgd_notch));
    CHECK(info->sizeof_moving_average == (int64_t)sizeof(rlgd_moving_average));
    CHECK(info->sizeof_pipeline == (int64_t)sizeof(rlgd_pipeline));
    CHECK(info->sizeof_demod == (int64_t)sizeof(rlgd_demod));
    CHECK(info->sizeof_iqkf == (int64_t)sizeof(rlgd_iqkf));
    CHECK(info->sizeof_iqpipe == (int64_t)sizeof(rlgd_iqpipe));
    CHECK(info->sizeof_unwrap == (int64_t)sizeof(rlgd_unwrap));
    {
        int count = 0, i, found = 0;
        const rlgd_layout_entry *e = rlgd_get_layout(&count);
        CHECK(count > 30);
        for (i = 0; i < count; ++i) {
            if (strcmp(e[i].name, "rlgd_iqkf_config.track_limit") == 0) {
                found = 1;
                CHECK(e[i].offset == (int64_t)offsetof(rlgd_iqkf_config, track_limit));
                CHECK(e[i].size == 8);
            }
        }
        CHECK(found);
    }
    CHECK(strstr(rlgd_status_string(RLGD_ERR_BUILD), "compiled") != 0);
#else
    CHECK(info->build_key != RLGD_BUILD_KEY);
#endif
    return rlgd_test_report("test_build");
}
