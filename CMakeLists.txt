# Top-level build used by `pip install .` (scikit-build-core): the C core's shared libraries, installed
# into the Python package, where rlgdemod._core loads them with ctypes. The C core builds on its own
# from csrc/ (see csrc/CMakeLists.txt).
cmake_minimum_required(VERSION 3.15)
project(rlgdemod C)
add_subdirectory(csrc)
if(RLGD_PYTHON)
  install(TARGETS rlgdemod_core rlgdemod_core_f32
          LIBRARY DESTINATION rlgdemod RUNTIME DESTINATION rlgdemod)
endif()
