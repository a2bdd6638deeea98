cmake_minimum_required(VERSION 3.22)
project(isocast VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ISOCAST_WERROR "Treat warnings as errors (CI)" OFF)
option(ISOCAST_BUILD_TESTS "Build the test suite" ON)
option(ISOCAST_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" OFF)
option(ISOCAST_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

# Every a*b+c as written, never an fma: GCC contracts in C++ even with -std=c++20 where the
# target has fma (-march=x86-64-v3, aarch64), and the kernels' results, bit for bit the same
# between methods and against GL (where `precise` forbids it), must not rest on the target.
add_compile_options(-ffp-contract=off)
# The kernels' hot functions (ISOCAST_CLONED, shaders/shim.h) in two versions on x86-64 with GCC,
# for x86-64-v3 (AVX2, BMI2) and for any x86-64, the one the CPU runs picked when the program
# loads: 3-4% off pass 2 and 10% off pass 1 (docs/design.md). Both give the same floats (no fma:
# above). OFF builds the baseline version alone, as the sanitizer suite does, whose images
# scripts/test_sanitizers.sh compares with this build's.
option(ISOCAST_ISA_CLONES "Kernels also built for x86-64-v3, picked at load time (x86-64, GCC)" ON)
if(NOT ISOCAST_ISA_CLONES)
  add_compile_definitions(ISOCAST_NO_ISA_CLONES)
endif()
# GLM's functions always inlined: the kernels index vectors (v[a]) and combine them in their
# inner loops, and where GCC's inliner runs out of budget in a large function (the exact walk,
# some voxel types' instances and not others) it calls them instead: a call per component
# read, pass 2 1.5-1.9x slower (docs/design.md).
add_compile_definitions(GLM_FORCE_INLINE)

set(ISOCAST_WARNINGS -Wall -Wextra -Wshadow)
if(ISOCAST_WERROR)
  list(APPEND ISOCAST_WARNINGS -Werror)
endif()
# The sanitizer suite (scripts/test_sanitizers.sh) instruments what users run, the library and
# the CLI (ISOCAST_CODE_OPTIONS), and not the test harness: the GoogleTest, nlohmann-json and
# regex templates of the tests took most of its build under UBSan (cli_render_test.cpp: 174 s
# instrumented, 60 s plain). Every executable links the runtimes.
set(ISOCAST_SANITIZE "" CACHE STRING "Sanitizers for the library and the CLI (address,undefined)")
set(ISOCAST_CODE_OPTIONS ${ISOCAST_WARNINGS})
if(ISOCAST_SANITIZE)
  list(APPEND ISOCAST_CODE_OPTIONS -fsanitize=${ISOCAST_SANITIZE} -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ISOCAST_SANITIZE})
endif()

# The web build (bindings/web/, configured with emcmake): the core, the CPU backend and the
# readers that need no native library, as WebAssembly for the page in web/. It finds none of
# the native packages below.
option(ISOCAST_WEB "Build the WebAssembly module of the page in web/ (emcmake only)" OFF)
if(ISOCAST_WEB)
  add_subdirectory(bindings/web)
  return()
endif()

include(GNUInstallDirs)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)            # Debian libjpeg62-turbo-dev: JPEG output
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(NiftiLib REQUIRED)       # Debian libnifti2-dev: NIfTI-1 and NIfTI-2
find_package(GDCM 3 REQUIRED CONFIG)  # Debian libgdcm-dev: DICOM (targets gdcmMSFF, ...)
find_package(CLI11 REQUIRED CONFIG)   # command-line parsing, header-only
find_package(nlohmann_json 3 REQUIRED)
find_package(glm REQUIRED CONFIG)     # Debian libglm-dev: GLSL's types and functions in C++
# Debian libopenmpi-dev: `isocast render --distributed` (apps/isocast/distributed/); optional.
find_package(MPI COMPONENTS CXX QUIET)

# Fuzzers: the library is instrumented for libFuzzer's coverage and with ASan + UBSan, so a
# finding anywhere in the readers stops the run (fuzz/, scripts/fuzz.sh).
if(ISOCAST_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ISOCAST_BUILD_FUZZERS needs clang (CXX=clang++), not "
                        "${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src)
add_subdirectory(apps)
if(ISOCAST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ISOCAST_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(ISOCAST_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/bindings/python/CMakeLists.txt)  # the Python module
  add_subdirectory(bindings/python)
endif()

# Installed package: find_package(isocast) gives isocast::isocast.
include(CMakePackageConfigHelpers)
install(DIRECTORY include/isocast DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT isocastTargets NAMESPACE isocast:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isocast)
configure_package_config_file(cmake/isocastConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/isocastConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isocast)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/isocastConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/isocastConfig.cmake cmake/FindNiftiLib.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/isocastConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isocast)
