#include "rlgdemod.h"

int64_t rlgd_sizeof_pipeline(void) { return (int64_t)sizeof(rlgd_pipeline); }
int64_t rlgd_sizeof_demod(void) { return (int64_t)sizeof(rlgd_demod); }
int rlgd_real_size(void) { return (int)sizeof(rlgd_real); }
