include(GoogleTest)

# In the sanitizer tree (S4D_SANITIZE) the tests' own code may be compiled without the
# instrumentation and only linked with the runtime: every call into the instrumented core is
# still checked, and the tree builds in much less time (the tests are a third of its compile).
option(S4D_SANITIZE_TEST_CODE "Instrument the tests' own code too in a S4D_SANITIZE tree" ON)
if(S4D_SANITIZE AND NOT S4D_SANITIZE_TEST_CODE)
  get_directory_property(_s4d_opts COMPILE_OPTIONS)
  list(REMOVE_ITEM _s4d_opts -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  set_directory_properties(PROPERTIES COMPILE_OPTIONS "${_s4d_opts}")
endif()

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
# The module lists are written once here: every core module's tests, and the modules whose
# tests run on generated captures (they link the generator and the per-executable cache).
set(s4d_test_modules base model pickle npz pointcloud formats labels video body project sequence
    points synth sync calib track eval overlay mocap detect mapping fit export pipeline commands)
set(s4d_generated_capture_modules synth sequence sync points calib track eval overlay detect
    mapping fit export mocap pipeline commands)
foreach(_m IN LISTS s4d_test_modules)
  s4d_gtest(${_m} DEPENDS s4d_${_m})
endforeach()
# Tests that use the synthetic generator as their oracle.
target_link_libraries(test_sequence PRIVATE s4d_synth)
# Sync accuracy tests run on generated captures.
if(TARGET test_sync)
  target_link_libraries(test_sync PRIVATE s4d_synth)
endif()

# Generated captures shared by the test processes of one executable (support/cached_capture.h).
add_library(s4d_testcapture STATIC support/cached_capture.cpp)
target_link_libraries(s4d_testcapture PUBLIC s4d_synth s4d_testsupport)
foreach(_m IN LISTS s4d_generated_capture_modules)
  if(TARGET test_${_m})
    target_link_libraries(test_${_m} PRIVATE s4d_synth s4d_testcapture)
  endif()
endforeach()

# The track editor's measured quality is scored with the MOT metrics.
target_link_libraries(test_track PRIVATE s4d_eval)

# Crash safety: the SIGKILL session test and its child program.
add_subdirectory(reliability)
if(S4D_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# The GUI tests run with LeakSanitizer preloaded, so an object still allocated at exit (a
# leaked vtkObject included) fails the test, as 3D Slicer's tests fail on VTK leak reports
# (Debian's VTK is built without VTK_DEBUG_LEAKS). The Release build stays as it is: only
# liblsan's allocator is swapped in. S4D_GUI_TEST_ENV is what each GUI test's command sets.
option(S4D_GUI_LEAK_CHECK "Run the GUI tests with LeakSanitizer preloaded" ON)
set(S4D_GUI_TEST_ENV "")
# Mesa's software GL driver is loaded with the first GL context and unloaded at exit, before
# the leak check runs: its globals would vanish as roots and what they hold would be reported
# as leaked. Preloaded, it stays mapped to the end.
find_file(S4D_MESA_SWRAST_DRI swrast_dri.so
          PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/dri /usr/lib/dri NO_DEFAULT_PATH)
set(s4d_gui_lsan_options
    "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/sanitizers/lsan_gui.supp:print_suppressions=0")
if(S4D_BUILD_GUI AND S4D_GUI_LEAK_CHECK AND NOT S4D_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=liblsan.so
                  OUTPUT_VARIABLE s4d_lsan OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(s4d_lsan AND EXISTS "${s4d_lsan}")
    get_filename_component(s4d_lsan "${s4d_lsan}" REALPATH)
    if(S4D_MESA_SWRAST_DRI)
      string(APPEND s4d_lsan " ${S4D_MESA_SWRAST_DRI}")
    endif()
    set(S4D_GUI_TEST_ENV "LD_PRELOAD=${s4d_lsan}" "${s4d_gui_lsan_options}")
  else()
    message(WARNING "liblsan not found (Debian: liblsan0): GUI tests run without the leak check")
  endif()
elseif(S4D_BUILD_GUI AND S4D_SANITIZE AND S4D_MESA_SWRAST_DRI)
  # ASan's own leak check runs at exit. gcc's ASan runtime is a shared library and must come
  # first in the preload list; clang's is linked into each executable.
  set(s4d_preload "${S4D_MESA_SWRAST_DRI}")
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE s4d_asan OUTPUT_STRIP_TRAILING_WHITESPACE)
    get_filename_component(s4d_asan "${s4d_asan}" REALPATH)
    set(s4d_preload "${s4d_asan} ${s4d_preload}")
  endif()
  set(S4D_GUI_TEST_ENV "LD_PRELOAD=${s4d_preload}" "${s4d_gui_lsan_options}")
endif()

if(S4D_BUILD_GUI)
  add_subdirectory(widgets)
  add_subdirectory(app)
  add_subdirectory(soak)
  add_subdirectory(plugins)
  add_subdirectory(packaging)
endif()
if(S4D_BUILD_BENCH AND benchmark_FOUND)
  add_subdirectory(bench)
endif()
