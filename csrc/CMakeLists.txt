# The rlgdemod C core: a static library in double (rlgdemod) and in float (rlgdemod_f32), and their
# tests. Builds on its own:  cmake -S csrc -B build && cmake --build build && ctest --test-dir build
cmake_minimum_required(VERSION 3.15)
project(rlgdemod_core C)

option(RLGD_BUILD_TESTS "Build the C tests" ON)
option(RLGD_PYTHON "Build the shared libraries the Python package loads" OFF)
# Every target under AddressSanitizer + UndefinedBehaviorSanitizer, stopping at the first report
# (gcc or clang; tests/csrc/test_sanitizers.py runs ctest so, and .ci/run with it).
option(RLGD_SANITIZE "Build with -fsanitize=address,undefined -fno-sanitize-recover=all" OFF)
# The fuzz harness of the C API (csrc/fuzz/README.md): a seeded random driver with any compiler,
# and a libFuzzer target when the compiler is clang and has libFuzzer.
option(RLGD_FUZZ "Build the fuzz harness (csrc/fuzz)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

set(RLGD_SOURCES
  rlgd_status.c rlgd_sizes.c rlgd_fir.c rlgd_bandpass.c rlgd_kalman.c rlgd_pipeline.c
  rlgd_lms.c rlgd_rls.c rlgd_notch.c rlgd_moving_average.c rlgd_demod.c rlgd_iqkf.c rlgd_unwrap.c rlgd_build.c
  rlgd_guard.c)
set(RLGD_HEADERS
  rlgdemod.h rlgd_types.h rlgd_fir.h rlgd_bandpass.h rlgd_kalman.h rlgd_pipeline.h
  rlgd_lms.h rlgd_rls.h rlgd_hp_regressor.h rlgd_notch.h rlgd_moving_average.h rlgd_demod.h
  rlgd_iqkf.h rlgd_unwrap.h rlgd_build.h rlgd_guard.h)

if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  # -fno-math-errno lets sqrt and friends vectorise; no -ffast-math: results stay IEEE.
  # -fno-tree-slp-vectorize: the straight-line vectoriser packs the per-sample recursions' scalars
  # into vectors and back (shuffles, spills, a 16-byte store read back in halves), which cost
  # instructions in every method and most in float; loops (the FIR's taps) still vectorise.
  set(RLGD_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
  set(RLGD_OPT -O3 -fno-math-errno -fno-tree-slp-vectorize)
endif()

if(RLGD_SANITIZE)
  set(RLGD_SAN_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  # the float-cast and divide checks: the core must never convert an out-of-range float to an int
  if(CMAKE_C_COMPILER_ID MATCHES "Clang")
    list(APPEND RLGD_SAN_FLAGS -fsanitize=float-cast-overflow)
  endif()
  add_compile_options(${RLGD_SAN_FLAGS})
  add_link_options(${RLGD_SAN_FLAGS})
endif()

function(rlgd_add_core name type scalar_define)
  add_library(${name} ${type} ${RLGD_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${RLGD_WARNINGS} $<$<CONFIG:Release>:${RLGD_OPT}>)
  if(scalar_define)
    target_compile_definitions(${name} PUBLIC ${scalar_define})
    if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
      # The float build computes in float: no float value silently widened to double.
      target_compile_options(${name} PRIVATE -Wdouble-promotion)
    endif()
  endif()
  if(NOT WIN32)
    target_link_libraries(${name} PUBLIC m)
  endif()
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

rlgd_add_core(rlgdemod STATIC "")
rlgd_add_core(rlgdemod_f32 STATIC RLGD_USE_FLOAT)

if(RLGD_PYTHON)
  # Shared libraries for ctypes: the package's compiled core, double and float.
  rlgd_add_core(rlgdemod_core SHARED "")
  rlgd_add_core(rlgdemod_core_f32 SHARED RLGD_USE_FLOAT)
  # The metrics' per-sample analysis kernel (the Allan variance's sums): in double in both, and in
  # neither firmware library. Its block sums are four independent chains, so here the straight-line
  # vectoriser that RLGD_OPT turns off for the recursions packs them into one vector.
  foreach(lib rlgdemod_core rlgdemod_core_f32)
    target_sources(${lib} PRIVATE rlgd_allan.c)
  endforeach()
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    set_source_files_properties(rlgd_allan.c PROPERTIES COMPILE_OPTIONS
                                "$<$<CONFIG:Release>:-ftree-slp-vectorize>")
  endif()
endif()

if(RLGD_BUILD_TESTS)
  enable_testing()
  foreach(t fir bandpass kalman pipeline lms rls notch moving_average demod iqkf wrap unwrap build blocks robustness guard)
    foreach(variant "" "_f32")
      add_executable(test_${t}${variant} tests/test_${t}.c)
      target_link_libraries(test_${t}${variant} PRIVATE rlgdemod${variant})
      target_compile_options(test_${t}${variant} PRIVATE ${RLGD_WARNINGS})
      add_test(NAME ${t}${variant} COMMAND test_${t}${variant})
    endforeach()
  endforeach()
  # A caller compiled with other settings than the library: every init refuses (RLGD_ERR_BUILD).
  # Linked to the library's file, without its usage requirements (its RLGD_USE_FLOAT).
  foreach(mismatch "taps:rlgdemod:RLGD_FIR_MAX_TAPS=101" "float:rlgdemod:RLGD_USE_FLOAT"
                   "double:rlgdemod_f32:" "tones:rlgdemod_f32:RLGD_USE_FLOAT;RLGD_IQ_MAX_TONES=4")
    string(REPLACE ":" ";" parts "${mismatch}")
    list(GET parts 0 what)
    list(GET parts 1 lib)
    list(SUBLIST parts 2 -1 defs)
    add_executable(test_build_mismatch_${what} tests/test_build.c)
    target_include_directories(test_build_mismatch_${what} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(test_build_mismatch_${what} PRIVATE RLGD_EXPECT_MISMATCH ${defs})
    target_link_libraries(test_build_mismatch_${what} PRIVATE $<TARGET_FILE:${lib}>)
    add_dependencies(test_build_mismatch_${what} ${lib})
    if(NOT WIN32)
      target_link_libraries(test_build_mismatch_${what} PRIVATE m)
    endif()
    add_test(NAME build_mismatch_${what} COMMAND test_build_mismatch_${what})
  endforeach()
  # Every header from C++, linked against both libraries (only where a C++ compiler exists: the
  # core itself needs none).
  include(CheckLanguage)
  check_language(CXX)
  if(CMAKE_CXX_COMPILER)
    enable_language(CXX)
    foreach(variant "" "_f32")
      add_executable(test_cxx${variant} tests/test_cxx.cpp)
      target_link_libraries(test_cxx${variant} PRIVATE rlgdemod${variant})
      if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
        target_compile_options(test_cxx${variant} PRIVATE -Wall -Wextra -pedantic)
      endif()
      add_test(NAME cxx${variant} COMMAND test_cxx${variant})
    endforeach()
  else()
    message(STATUS "rlgdemod: no C++ compiler, the C++ header test is not built")
  endif()
endif()

if(RLGD_FUZZ)
  add_subdirectory(fuzz)
endif()
