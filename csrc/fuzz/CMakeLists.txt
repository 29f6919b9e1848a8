# The fuzz harness of the C core (README.md here): fuzz_random[_f32] with any compiler; with clang
# and libFuzzer also fuzz_api[_f32], libFuzzer targets. Configure with -DRLGD_FUZZ=ON (and
# -DRLGD_SANITIZE=ON to have the sanitizers report).
include(CheckCSourceCompiles)

set(RLGD_HAVE_LIBFUZZER OFF)
if(CMAKE_C_COMPILER_ID MATCHES "Clang")
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer")
  check_c_source_compiles("
    #include <stddef.h>
    #include <stdint.h>
    int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }"
    RLGD_LIBFUZZER_LINKS)
  unset(CMAKE_REQUIRED_FLAGS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(RLGD_LIBFUZZER_LINKS)
    set(RLGD_HAVE_LIBFUZZER ON)
  endif()
endif()
message(STATUS "rlgdemod fuzz: libFuzzer ${RLGD_HAVE_LIBFUZZER}")

foreach(variant "" "_f32")
  add_executable(fuzz_random${variant} fuzz_api.c driver_random.c)
  target_link_libraries(fuzz_random${variant} PRIVATE rlgdemod${variant})
  if(RLGD_HAVE_LIBFUZZER)
    add_executable(fuzz_api${variant} fuzz_api.c)
    target_link_libraries(fuzz_api${variant} PRIVATE rlgdemod${variant})
    target_compile_options(fuzz_api${variant} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_api${variant} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
