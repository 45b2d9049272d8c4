include(GoogleTest)

add_library(s4d_testsupport STATIC support/test_support.cpp)
target_include_directories(s4d_testsupport PUBLIC ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(s4d_testsupport PRIVATE
  S4D_TESTDATA_DIR="${S4D_SHARED_TESTDATA}"
  S4D_TEST_TMP_DIR="${CMAKE_BINARY_DIR}/test-tmp"
  S4D_PYTHON="/usr/bin/python3")
# Tests see the same locations.
target_compile_definitions(s4d_testsupport PUBLIC
  S4D_TESTDATA_DIR="${S4D_SHARED_TESTDATA}"
  S4D_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  S4D_BINARY_DIR="${CMAKE_BINARY_DIR}")

# One test executable per core module: tests/core/<module>/*.cpp.
foreach(_m IN ITEMS base model pickle npz pointcloud formats labels video body project sequence
                    points synth sync calib track eval overlay mocap detect mapping fit export commands)
  s4d_gtest(${_m} DEPENDS s4d_${_m})
endforeach()
# Tests that use the synthetic generator as their oracle.
target_link_libraries(test_sequence PRIVATE s4d_synth)
# Sync accuracy tests run on generated captures.
if(TARGET test_sync)
  target_link_libraries(test_sync PRIVATE s4d_synth)
endif()

# Modules whose tests run on generated captures.
foreach(_m IN ITEMS points calib track eval overlay detect mapping fit export mocap commands)
  if(TARGET test_${_m})
    target_link_libraries(test_${_m} PRIVATE s4d_synth)
  endif()
endforeach()

# The track editor's measured quality is scored with the MOT metrics.
target_link_libraries(test_track PRIVATE s4d_eval)

# Crash safety: the SIGKILL session test and its child program.
add_subdirectory(reliability)
if(S4D_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

if(S4D_BUILD_GUI)
  add_subdirectory(widgets)
  add_subdirectory(app)
  add_subdirectory(plugins)
  add_subdirectory(packaging)
endif()
if(S4D_BUILD_BENCH AND benchmark_FOUND)
  add_subdirectory(bench)
endif()
