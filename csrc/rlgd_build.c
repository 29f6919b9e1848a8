/* rlgd_build.c: the build info, the configuration layout table and the checked inits. */
#define RLGD_BUILDING_CORE /* the library's own calls use the unchecked inits (rlgd_build.h) */
#include "rlgdemod.h"

static const rlgd_build_info build_info = {
    (int32_t)sizeof(rlgd_build_info), RLGD_VERSION, RLGD_ABI_VERSION, (int32_t)sizeof(rlgd_real),
    RLGD_FIR_MAX_TAPS, RLGD_SOS_MAX_SECTIONS, RLGD_MA_MAX_PERIOD, RLGD_IQ_MAX_TONES,
    RLGD_BUILD_KEY,
    (int64_t)sizeof(rlgd_fir), (int64_t)sizeof(rlgd_bandpass), (int64_t)sizeof(rlgd_kalman),
    (int64_t)sizeof(rlgd_lms), (int64_t)sizeof(rlgd_rls), (int64_t)sizeof(rlgd_notch),
    (int64_t)sizeof(rlgd_moving_average), (int64_t)sizeof(rlgd_pipeline),
    (int64_t)sizeof(rlgd_demod), (int64_t)sizeof(rlgd_iqkf), (int64_t)sizeof(rlgd_iqpipe),
    (int64_t)sizeof(rlgd_unwrap)};

const rlgd_build_info *rlgd_get_build_info(void) { return &build_info; }

rlgd_status rlgd_build_check(uint64_t build_key)
{
    return build_key == RLGD_BUILD_KEY ? RLGD_OK : RLGD_ERR_BUILD;
}

#define STRUCT(T) {#T, 0, (int64_t)sizeof(T)}
#define FIELD(T, f) {#T "." #f, (int64_t)offsetof(T, f), (int64_t)sizeof(((T *)0)->f)}

static const rlgd_layout_entry layout[] = {
    STRUCT(rlgd_kalman_config),
    FIELD(rlgd_kalman_config, q1), FIELD(rlgd_kalman_config, q2), FIELD(rlgd_kalman_config, q3),
    FIELD(rlgd_kalman_config, r), FIELD(rlgd_kalman_config, p_gain),
    FIELD(rlgd_kalman_config, p3), FIELD(rlgd_kalman_config, p4),
    STRUCT(rlgd_lms_config),
    FIELD(rlgd_lms_config, mu), FIELD(rlgd_lms_config, hp_pole),
    STRUCT(rlgd_rls_config),
    FIELD(rlgd_rls_config, lambda), FIELD(rlgd_rls_config, p0), FIELD(rlgd_rls_config, hp_pole),
    STRUCT(rlgd_notch_config),
    FIELD(rlgd_notch_config, fs_hz), FIELD(rlgd_notch_config, dither_hz),
    FIELD(rlgd_notch_config, bandwidth_hz), FIELD(rlgd_notch_config, mu),
    FIELD(rlgd_notch_config, track_hz),
    STRUCT(rlgd_moving_average_config),
    FIELD(rlgd_moving_average_config, period_samples),
    STRUCT(rlgd_demod_lms_settings),
    FIELD(rlgd_demod_lms_settings, mu), FIELD(rlgd_demod_lms_settings, hp_hz),
    STRUCT(rlgd_demod_rls_settings),
    FIELD(rlgd_demod_rls_settings, lambda), FIELD(rlgd_demod_rls_settings, p0),
    FIELD(rlgd_demod_rls_settings, hp_hz),
    STRUCT(rlgd_demod_notch_settings),
    FIELD(rlgd_demod_notch_settings, bandwidth_hz), FIELD(rlgd_demod_notch_settings, mu),
    FIELD(rlgd_demod_notch_settings, track_hz),
    STRUCT(rlgd_demod_moving_average_settings),
    FIELD(rlgd_demod_moving_average_settings, period_s),
    STRUCT(rlgd_demod_iqkf_settings),
    FIELD(rlgd_demod_iqkf_settings, body_order), FIELD(rlgd_demod_iqkf_settings, num_tones),
    FIELD(rlgd_demod_iqkf_settings, num_body_tones),
    FIELD(rlgd_demod_iqkf_settings, tone_mult), FIELD(rlgd_demod_iqkf_settings, tone_hz),
    FIELD(rlgd_demod_iqkf_settings, track_gain),
    FIELD(rlgd_demod_iqkf_settings, track_interval_s),
    FIELD(rlgd_demod_iqkf_settings, track_limit_hz), FIELD(rlgd_demod_iqkf_settings, num_gains),
    FIELD(rlgd_demod_iqkf_settings, gain),
    STRUCT(rlgd_demod_config),
    FIELD(rlgd_demod_config, method), FIELD(rlgd_demod_config, zero_lag),
    FIELD(rlgd_demod_config, pickoff), FIELD(rlgd_demod_config, yardstick),
    FIELD(rlgd_demod_config, fs_hz), FIELD(rlgd_demod_config, dither_hz),
    FIELD(rlgd_demod_config, kalman), FIELD(rlgd_demod_config, lms),
    FIELD(rlgd_demod_config, rls), FIELD(rlgd_demod_config, notch),
    FIELD(rlgd_demod_config, moving_average), FIELD(rlgd_demod_config, iqkf),
    STRUCT(rlgd_guard_config),
    FIELD(rlgd_guard_config, sigma), FIELD(rlgd_guard_config, k_sigma),
    FIELD(rlgd_guard_config, floor), FIELD(rlgd_guard_config, rms_samples),
    FIELD(rlgd_guard_config, arm_samples), FIELD(rlgd_guard_config, delay),
    FIELD(rlgd_guard_config, enabled),
    STRUCT(rlgd_iqkf_config),
    FIELD(rlgd_iqkf_config, omega), FIELD(rlgd_iqkf_config, body_order),
    FIELD(rlgd_iqkf_config, num_tones), FIELD(rlgd_iqkf_config, tone_mult),
    FIELD(rlgd_iqkf_config, tone_omega), FIELD(rlgd_iqkf_config, track_gain),
    FIELD(rlgd_iqkf_config, track_block), FIELD(rlgd_iqkf_config, track_limit),
    FIELD(rlgd_iqkf_config, num_body_tones),
    /* The counters a binding reads from an object's bytes after each block (no call per counter):
     * where the recoveries happened, the guard's counts and threshold, kalman-iq's agility counts.
     * Read-only; the *_recoveries, rlgd_guard_stats ... functions return the same values. */
    FIELD(rlgd_pipeline, recovery_log), FIELD(rlgd_demod, recovery_log),
    FIELD(rlgd_iqpipe, recovery_log), FIELD(rlgd_iqpipe, kf),
    FIELD(rlgd_recovery_log, steps), FIELD(rlgd_recovery_log, seen),
    FIELD(rlgd_recovery_log, burst_first), FIELD(rlgd_recovery_log, burst_last),
    FIELD(rlgd_iqkf, agile_events), FIELD(rlgd_iqkf, agile_samples),
    FIELD(rlgd_iqkf, agile_aborts),
    FIELD(rlgd_guard, rejected), FIELD(rlgd_guard, read_errors), FIELD(rlgd_guard, jumps),
    FIELD(rlgd_guard, released), FIELD(rlgd_guard, bridged), FIELD(rlgd_guard, t),
};

const rlgd_layout_entry *rlgd_get_layout(int *count)
{
    if (count) *count = (int)(sizeof layout / sizeof layout[0]);
    return layout;
}

/* The checked inits: the caller's key and sizeof against the library's, then the init itself.
 * They differ only in the object and the init's own parameters, so one macro writes each:
 * CHECKED_INIT(T, object, (parameters), (arguments)) defines T_init_checked, which calls T_init
 * (the unchecked one: RLGD_BUILDING_CORE). rlgd_guard's is in rlgd_guard.c. */
#define EXPAND(...) __VA_ARGS__
#define CHECKED_INIT(T, obj, PARAMS, ARGS)                                                        \
    rlgd_status T##_init_checked(uint64_t build_key, size_t object_size, T *obj, EXPAND PARAMS)  \
    {                                                                                             \
        if (build_key != RLGD_BUILD_KEY || object_size != sizeof(T)) return RLGD_ERR_BUILD;       \
        return T##_init(obj, EXPAND ARGS);                                                        \
    }

CHECKED_INIT(rlgd_fir, fir, (const double *taps, int num_taps), (taps, num_taps))
CHECKED_INIT(rlgd_bandpass, bp, (const double *sos, int num_sections), (sos, num_sections))
CHECKED_INIT(rlgd_kalman, kf, (const rlgd_kalman_config *config), (config))
CHECKED_INIT(rlgd_lms, s, (const rlgd_lms_config *config), (config))
CHECKED_INIT(rlgd_rls, s, (const rlgd_rls_config *config), (config))
CHECKED_INIT(rlgd_notch, s, (const rlgd_notch_config *config), (config))
CHECKED_INIT(rlgd_moving_average, m, (const rlgd_moving_average_config *config), (config))
CHECKED_INIT(rlgd_pipeline, p,
             (const double *fir_taps, int num_taps, const double *sos, int num_sections,
              const rlgd_kalman_config *kalman),
             (fir_taps, num_taps, sos, num_sections, kalman))
CHECKED_INIT(rlgd_demod, p,
             (const rlgd_demod_config *config, const double *fir_taps, int num_taps,
              const double *sos, int num_sections),
             (config, fir_taps, num_taps, sos, num_sections))
CHECKED_INIT(rlgd_iqkf, kf, (const rlgd_iqkf_config *config, const double *gain, int num_gains),
             (config, gain, num_gains))
CHECKED_INIT(rlgd_iqpipe, p,
             (const double *fir_taps, int num_taps, const rlgd_iqkf_config *config,
              const double *gain, int num_gains),
             (fir_taps, num_taps, config, gain, num_gains))
CHECKED_INIT(rlgd_unwrap, u, (int bits), (bits))
