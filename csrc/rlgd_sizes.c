#define RLGD_BUILDING_CORE /* the library's own calls use the unchecked inits (rlgd_build.h) */
#include "rlgdemod.h"

int64_t rlgd_sizeof_pipeline(void) { return (int64_t)sizeof(rlgd_pipeline); }
int64_t rlgd_sizeof_demod(void) { return (int64_t)sizeof(rlgd_demod); }
int64_t rlgd_sizeof_iqpipe(void) { return (int64_t)sizeof(rlgd_iqpipe); }
int64_t rlgd_sizeof_guard(void) { return (int64_t)sizeof(rlgd_guard); }
int rlgd_real_size(void) { return (int)sizeof(rlgd_real); }
