# One static library per core/ folder (one concept each). Sources are globbed so a new
# file in a folder joins its module without editing CMake.
#
#   s4d_core_module(NAME [DEPENDS s4d_x ... other targets])
# creates target s4d_NAME from core/NAME/*.cpp. Include paths are rooted at the source
# tree, so code includes "core/NAME/file.h".
function(s4d_core_module name)
  cmake_parse_arguments(ARG "" "" "DEPENDS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/${name}/*.cpp)
  file(GLOB _hdr CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/${name}/*.h)
  if(_src)
    add_library(s4d_${name} STATIC ${_src} ${_hdr})
    target_include_directories(s4d_${name} PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
    target_link_libraries(s4d_${name} PUBLIC ${ARG_DEPENDS})
  else()
    add_library(s4d_${name} INTERFACE ${_hdr})
    target_include_directories(s4d_${name} INTERFACE ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
    target_link_libraries(s4d_${name} INTERFACE ${ARG_DEPENDS})
  endif()
endfunction()

# s4d_gtest(NAME DEPENDS ...): tests/core/NAME/*.cpp -> executable test_NAME, each test
# registered with ctest. Tests find shared data through S4D_TESTDATA_DIR and cross-check
# files with Debian's /usr/bin/python3 (it has numpy; the python3 first on PATH may not).
function(s4d_gtest name)
  cmake_parse_arguments(ARG "" "" "DEPENDS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/core/${name}/*.cpp)
  if(NOT _src)
    return()
  endif()
  add_executable(test_${name} ${_src})
  target_link_libraries(test_${name} PRIVATE ${ARG_DEPENDS} s4d_testsupport GTest::gtest GTest::gmock GTest::gtest_main)
  gtest_discover_tests(test_${name} DISCOVERY_MODE PRE_TEST
                       PROPERTIES LABELS "core\\;${name}" TIMEOUT 300)
endfunction()
