// test_cxx.cpp: every header of the C core from C++, each included on its own first (so that none
// leans on another's extern "C" guard), and one call into every object, so that a missing guard
// shows as an undefined (mangled) symbol at link time. Built against both libraries.
#include "rlgd_types.h"
#include "rlgd_fir.h"
#include "rlgd_bandpass.h"
#include "rlgd_kalman.h"
#include "rlgd_hp_regressor.h"
#include "rlgd_lms.h"
#include "rlgd_rls.h"
#include "rlgd_notch.h"
#include "rlgd_moving_average.h"
#include "rlgd_pipeline.h"
#include "rlgd_demod.h"
#include "rlgd_iqkf.h"
#include "rlgd_unwrap.h"
#include "rlgd_build.h"
#include "rlgd_guard.h"
#include "rlgd_allan.h" /* the metrics kernel: in the shared libraries only, not in the umbrella */
#include "rlgdemod.h"

#include <cstdio>

static int failures = 0;
static void check(bool ok, const char *what)
{
    if (!ok) {
        std::printf("FAIL %s\n", what);
        ++failures;
    }
}

int main()
{
    static const double taps[3] = {0.25, 0.5, 0.25};
    static const double sos[6] = {1.0, 0.0, -1.0, 1.0, -1.7, 0.95};
    static const double gain8[8] = {0.26, 0.028, 0.0018, 5.6e-05, 0.45, -0.43, 0.019, -0.018};
    static rlgd_fir fir;
    static rlgd_bandpass bp;
    static rlgd_kalman kf;
    static rlgd_lms lms;
    static rlgd_rls rls;
    static rlgd_notch notch;
    static rlgd_moving_average ma;
    static rlgd_pipeline pipe;
    static rlgd_demod demod;
    static rlgd_iqpipe iq;
    static rlgd_unwrap uw;
    static rlgd_guard guard;
    rlgd_moving_average_config mac = {10.5};
    rlgd_iqkf_config iqc = {};
    iqc.omega = 0.54;
    iqc.body_order = 4;
    iqc.track_block = 1;

    check(rlgd_fir_init(&fir, taps, 3) == RLGD_OK, "fir");
    check(rlgd_bandpass_init(&bp, sos, 1) == RLGD_OK, "bandpass");
    check(rlgd_kalman_init(&kf, &rlgd_kalman_default_config) == RLGD_OK, "kalman");
    check(rlgd_lms_init(&lms, &rlgd_lms_default_config) == RLGD_OK, "lms");
    check(rlgd_rls_init(&rls, &rlgd_rls_default_config) == RLGD_OK, "rls");
    check(rlgd_notch_init(&notch, &rlgd_notch_default_config) == RLGD_OK, "notch");
    check(rlgd_moving_average_init(&ma, &mac) == RLGD_OK, "moving average");
    check(rlgd_pipeline_init(&pipe, taps, 3, sos, 1, &rlgd_kalman_default_config) == RLGD_OK,
          "pipeline");
    check(rlgd_demod_init(&demod, &rlgd_demod_default_config, taps, 3, sos, 1) == RLGD_OK, "demod");
    check(rlgd_iqpipe_init(&iq, taps, 3, &iqc, gain8, 8) == RLGD_OK, "iqpipe");
    check(rlgd_iqkf_num_states(&iqc) == 8, "iqkf states");
    check(rlgd_unwrap_init(&uw, 16) == RLGD_OK, "unwrap");
    check(rlgd_unwrap_step(&uw, 0xFFFFu) == -1, "unwrap step");
    check(rlgd_guard_init(&guard, &rlgd_guard_default_config) == RLGD_OK, "guard");
    rlgd_guard_reset(&guard);
    check(rlgd_guard_offset(&guard) == 0, "guard offset");

    // one sample through each, a count far from zero
    const rlgd_count z = rlgd_count_add(INT64_C(1) << 40, 7);
    rlgd_pipeline_output po;
    rlgd_demod_output dout;
    rlgd_iqpipe_output io;
    (void)rlgd_fir_step(&fir, z);
    (void)rlgd_fir_centre_minus_newest(&fir);
    (void)rlgd_bandpass_step(&bp, z);
    (void)rlgd_kalman_step(&kf, 0, 0, 0);
    (void)rlgd_lms_step(&lms, 0, 0);
    (void)rlgd_rls_step(&rls, 0, 0);
    (void)rlgd_notch_step(&notch, 0);
    (void)rlgd_notch_frequency_hz(&notch);
    (void)rlgd_moving_average_step(&ma, z);
    rlgd_pipeline_step(&pipe, z, &po);
    rlgd_demod_step(&demod, z, 0, &dout);
    rlgd_iqpipe_step(&iq, z, &io);
    (void)rlgd_iqkf_dither(&iq.kf);
    check(po.origin == z && dout.origin == z && io.origin == z, "origins");
    check(rlgd_sizeof_pipeline() == (int64_t)sizeof(rlgd_pipeline), "sizeof pipeline");
    check(rlgd_real_size() == (int)sizeof(rlgd_real), "real size");
    check(rlgd_status_string(RLGD_OK)[0] == 'o', "status string");
    check(RLGD_BUILD_CHECK() == RLGD_OK, "build key");
    check(rlgd_get_build_info()->sizeof_demod == (int64_t)sizeof(rlgd_demod), "build info");
    std::printf("test_cxx (%s): %s\n", sizeof(rlgd_real) == 4 ? "float" : "double",
                failures ? "FAILED" : "ok");
    return failures ? 1 : 0;
}
