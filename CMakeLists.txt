cmake_minimum_required(VERSION 3.25)
# C is needed by Debian's VTK config (its MPI dependency); see cmake/S4DDependencies.cmake.
project(sloper4d_studio VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Annotation and review studio for scene-aware 4D human capture")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(S4D_BUILD_GUI "Build the Qt/VTK widgets and the studio executable" ON)
option(S4D_BUILD_TESTS "Build the test suite" ON)
option(S4D_BUILD_BENCH "Build the benchmarks (tests/bench)" ON)
option(S4D_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(S4D_BUILD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; scripts/fuzz.sh)" OFF)
option(S4D_USE_CCACHE "Compile through ccache when it is installed" ON)

# ccache: a rebuild of the same sources in another clone (CI's, after the session's) is mostly
# cache hits. Paths under the source tree are hashed relative to it (CCACHE_BASEDIR) and the
# build folder is not hashed, so two clones in different folders share their entries.
find_program(S4D_CCACHE_PROGRAM ccache)
if(S4D_USE_CCACHE AND S4D_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(_s4d_launcher ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1
                    ${S4D_CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${_s4d_launcher})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${_s4d_launcher})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

if(S4D_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen assumes glibc's malloc is not 16-byte aligned under ASan and then frees with its own
  # offset header; Debian's PCL allocates with plain malloc, so a PCL cloud freed in our code
  # read before its block (found in the NDT registration). Keep PCL's allocation ABI.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(S4D_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "S4D_BUILD_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  # Every library is instrumented for coverage; only the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(S4DDependencies)
include(S4DModules)

# Where the shared, read-only test data lives (beside the checkout).
get_filename_component(S4D_SHARED_TESTDATA "${CMAKE_SOURCE_DIR}/../shared/testdata" ABSOLUTE)

add_subdirectory(core)
if(S4D_BUILD_GUI)
  add_subdirectory(widgets)
  add_subdirectory(plugins)
  add_subdirectory(app)
  add_subdirectory(packaging)  # install layout, .deb (cpack)
endif()
if(S4D_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
