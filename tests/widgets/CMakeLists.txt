# Qt Test suites for the widgets. Offscreen ones run under QT_QPA_PLATFORM=offscreen with no
# display (the 3D view must show its placeholder there); GL ones run under xvfb-run on xcb.
# GL tests take turns (RESOURCE_LOCK xvfb) and each has a display number of its own
# (xvfb-run -n): `xvfb-run -a` alone starts at :99 for every test, and a test that started
# while the previous test's server on :99 was still going away found no server ("bad X server
# connection. DISPLAY=:99", seen in full parallel runs). That was not all: with its own display
# test_viewport_offscreen still failed so ("DISPLAY=:143") right after its first test, whose
# child process is the server's last client: Xvfb resets when its last client leaves, and a
# connection made during the reset is refused. -noreset keeps the server up.
set_property(GLOBAL PROPERTY S4D_NEXT_DISPLAY 140)
function(s4d_xvfb_test name)  # s4d_xvfb_test(NAME COMMAND...): the command under its own Xvfb
  get_property(display GLOBAL PROPERTY S4D_NEXT_DISPLAY)
  math(EXPR next "${display} + 1")
  set_property(GLOBAL PROPERTY S4D_NEXT_DISPLAY ${next})
  add_test(NAME ${name} COMMAND xvfb-run -a -n ${display} -s "-screen 0 1280x1024x24 -noreset" ${ARGN})
endfunction()

function(s4d_qtest name)
  cmake_parse_arguments(ARG "GL" "" "ENV" ${ARGN})
  add_executable(${name} ${name}.cpp)
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE s4d_app s4d_testsupport Qt6::Test)
  if(ARG_GL)
    s4d_xvfb_test(${name} ${CMAKE_COMMAND} -E env ${S4D_GUI_TEST_ENV} $<TARGET_FILE:${name}>)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb;${ARG_ENV}" LABELS "gui;gl" TIMEOUT 300 RESOURCE_LOCK xvfb)
  else()
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY QT_QPA_PLATFORM=offscreen ${ARG_ENV}
             ${S4D_GUI_TEST_ENV} $<TARGET_FILE:${name}>)
    set_tests_properties(${name} PROPERTIES LABELS "gui" TIMEOUT 300)
  endif()
endfunction()

s4d_qtest(test_playback_timeline)
s4d_qtest(test_viewport_gl GL)
s4d_xvfb_test(test_viewport_gl_dpr2 ${CMAKE_COMMAND} -E env ${S4D_GUI_TEST_ENV} $<TARGET_FILE:test_viewport_gl>)
set_tests_properties(test_viewport_gl_dpr2 PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb;QT_SCALE_FACTOR=2" LABELS "gui;gl" TIMEOUT 300 RESOURCE_LOCK xvfb)
# The QOpenGLWidget host, kept behind S4D_VIEWPORT=qopenglwidget for comparison: still tested.
s4d_xvfb_test(test_viewport_gl_qopenglwidget ${CMAKE_COMMAND} -E env ${S4D_GUI_TEST_ENV}
              $<TARGET_FILE:test_viewport_gl>)
set_tests_properties(test_viewport_gl_qopenglwidget PROPERTIES
                     ENVIRONMENT "QT_QPA_PLATFORM=xcb;S4D_VIEWPORT=qopenglwidget" LABELS "gui;gl" TIMEOUT 300 RESOURCE_LOCK xvfb)
s4d_qtest(test_job_runner)
# The offscreen backend needs an X display for VTK, but Qt's offscreen platform.
add_executable(test_viewport_offscreen test_viewport_offscreen.cpp)
set_target_properties(test_viewport_offscreen PROPERTIES AUTOMOC ON)
target_link_libraries(test_viewport_offscreen PRIVATE s4d_app s4d_testsupport Qt6::Test)
s4d_xvfb_test(test_viewport_offscreen ${CMAKE_COMMAND} -E env ${S4D_GUI_TEST_ENV}
              $<TARGET_FILE:test_viewport_offscreen>)
set_tests_properties(test_viewport_offscreen PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" LABELS "gui;gl" TIMEOUT 300 RESOURCE_LOCK xvfb)
s4d_qtest(test_scene_layers_gl GL)
target_sources(test_scene_layers_gl PRIVATE scene_layers_measure.cpp)
s4d_qtest(test_scene_layers_playhead)
s4d_qtest(test_timeline_lanes)
s4d_qtest(test_fit_controller)
s4d_qtest(test_track_editor)
s4d_qtest(test_box_drag)
s4d_qtest(test_sync_controller)
s4d_qtest(test_frame_step_gl GL)
s4d_qtest(test_capture_controller)
s4d_qtest(test_calibration_controller)
