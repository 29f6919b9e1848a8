/* rlgd_build.h: what the library was compiled with, so that a caller (C, C++ or another language)
 * and the library cannot disagree on a struct's layout unnoticed.
 *
 * The scalar type (-DRLGD_USE_FLOAT) and the capacity macros (RLGD_FIR_MAX_TAPS, ...) change the
 * size and layout of every object, and the double and float libraries export the same symbols. So
 * every `*_init` in the headers is a macro that passes the caller's RLGD_BUILD_KEY (rlgd_types.h)
 * and the caller's sizeof of the object to `*_init_checked`, which returns RLGD_ERR_BUILD on any
 * difference before touching the memory:
 *
 *     rlgd_fir_init(&fir, taps, 81)
 *       -> rlgd_fir_init_checked(RLGD_BUILD_KEY, sizeof(rlgd_fir), &fir, taps, 81)
 *
 * Bindings that cannot expand C macros (Python's ctypes) read rlgd_get_build_info() and check their
 * mirrors of the configuration structs field by field against rlgd_get_layout().
 */
#ifndef RLGD_BUILD_H
#define RLGD_BUILD_H

#include "rlgd_types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int32_t info_size;        /* sizeof(rlgd_build_info), bytes: read this first */
    int32_t version;          /* RLGD_VERSION: major * 10000 + minor * 100 + patch */
    int32_t abi_version;      /* RLGD_ABI_VERSION */
    int32_t real_size;        /* sizeof(rlgd_real): 8 (double) or 4 (float), bytes */
    int32_t fir_max_taps;     /* RLGD_FIR_MAX_TAPS */
    int32_t sos_max_sections; /* RLGD_SOS_MAX_SECTIONS */
    int32_t ma_max_period;    /* RLGD_MA_MAX_PERIOD, samples */
    int32_t iq_max_tones;     /* RLGD_IQ_MAX_TONES */
    uint64_t build_key;       /* RLGD_BUILD_KEY */
    /* sizeof each object, bytes */
    int64_t sizeof_fir, sizeof_bandpass, sizeof_kalman, sizeof_lms, sizeof_rls, sizeof_notch,
        sizeof_moving_average, sizeof_pipeline, sizeof_demod, sizeof_iqkf, sizeof_iqpipe,
        sizeof_unwrap;
} rlgd_build_info;

/* The library's own build info (static storage). */
const rlgd_build_info *rlgd_get_build_info(void);

/* RLGD_OK when `build_key` (the caller's RLGD_BUILD_KEY) is the library's, RLGD_ERR_BUILD if not.
 * Firmware may call RLGD_BUILD_CHECK() once at start-up; every init checks anyway. */
rlgd_status rlgd_build_check(uint64_t build_key);
#define RLGD_BUILD_CHECK() rlgd_build_check(RLGD_BUILD_KEY)

/* One field of a configuration struct as the library lays it out: name "struct.field" (or
 * "struct" alone for the whole struct, offset 0), its offset and size in bytes. */
typedef struct {
    const char *name;
    int64_t offset;
    int64_t size;
} rlgd_layout_entry;

/* Every field of the configuration structs a caller fills in (rlgd_kalman_config, rlgd_lms_config,
 * rlgd_rls_config, rlgd_notch_config, rlgd_moving_average_config, rlgd_iqkf_config,
 * rlgd_demod_config and its rlgd_demod_*_settings, rlgd_guard_config), and the counters a binding
 * reads from an object's bytes after each block instead of calling an accessor per counter (the
 * recovery log of rlgd_pipeline, rlgd_demod and rlgd_iqpipe, rlgd_guard's counts and threshold,
 * rlgd_iqkf's agility counts: read-only, the accessors return the same); *count gets the number of
 * entries. */
const rlgd_layout_entry *rlgd_get_layout(int *count);

#ifdef __cplusplus
}
#endif

#endif /* RLGD_BUILD_H */
