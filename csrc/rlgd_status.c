#define RLGD_BUILDING_CORE /* the library's own calls use the unchecked inits (rlgd_build.h) */
#include "rlgd_types.h"

const char *rlgd_status_string(rlgd_status status)
{
    switch (status) {
    case RLGD_OK: return "ok";
    case RLGD_ERR_NULL: return "a required pointer is NULL";
    case RLGD_ERR_RANGE: return "a setting is outside its range";
    case RLGD_ERR_CAPACITY: return "more taps or sections than the compiled capacity";
    case RLGD_ERR_DESIGN: return "the coefficients break a requirement (a band-pass must block DC and be stable)";
    case RLGD_ERR_BUILD: return "the caller was compiled with another scalar type, capacities or version than the library";
    }
    return "unknown status";
}
