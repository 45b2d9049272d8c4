# Plugin tests: the example plugins from the build tree on generated sequences, the headless
# plugin commands, and broken plugins (built here, never installed) that must be refused.
set(_broken ${CMAKE_BINARY_DIR}/test-plugins/broken)
# A plain shared library: no Qt plugin metadata, no instance symbol.
add_library(s4d_broken_no_metadata MODULE broken/no_metadata.cpp)
set_target_properties(s4d_broken_no_metadata PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${_broken})
s4d_add_plugin(s4d_broken_wrong_iid SOURCES broken/wrong_iid.cpp broken/broken.json OUTPUT_DIR ${_broken} NO_INSTALL)
s4d_add_plugin(s4d_broken_old_version SOURCES broken/old_version.cpp broken/broken.json OUTPUT_DIR ${_broken} NO_INSTALL)
# Valid metadata, but it calls a function no library defines (modules may link with
# undefined symbols; the studio must refuse it at load instead of crashing on first call).
s4d_add_plugin(s4d_broken_missing_symbol SOURCES broken/missing_symbol.cpp broken/broken.json OUTPUT_DIR ${_broken} NO_INSTALL)
s4d_add_plugin(s4d_broken_throws SOURCES broken/throws.cpp broken/broken.json OUTPUT_DIR ${_broken} NO_INSTALL)
s4d_add_plugin(s4d_broken_no_name SOURCES broken/no_name.cpp broken/no_name.json OUTPUT_DIR ${_broken} NO_INSTALL)

add_executable(test_plugins test_plugins_main.cpp test_plugin_loading.cpp test_openpose_import.cpp
               test_amass_export.cpp test_plugin_commands.cpp plugin_test_env.h)
# The plugin host is Qt Core only: the test links its sources, not the whole GUI app.
file(GLOB _plugin_host_src CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/app/plugins/*.cpp)
add_library(s4d_plugin_host_test STATIC ${_plugin_host_src})
target_include_directories(s4d_plugin_host_test PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(s4d_plugin_host_test PUBLIC sloper4d_core Qt6::Core)
target_link_libraries(test_plugins PRIVATE s4d_plugin_host_test s4d_synth s4d_testsupport GTest::gtest)
target_compile_definitions(test_plugins PRIVATE S4D_PLUGIN_BUILD_DIR="${S4D_PLUGIN_BUILD_DIR}"
                           S4D_BROKEN_PLUGIN_DIR="${_broken}")
add_dependencies(test_plugins s4d_openpose_import s4d_amass_export s4d_broken_no_metadata s4d_broken_wrong_iid
                 s4d_broken_old_version s4d_broken_missing_symbol s4d_broken_throws s4d_broken_no_name)
gtest_discover_tests(test_plugins DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS "plugins" TIMEOUT 300
                     ENVIRONMENT "QT_QPA_PLATFORM=offscreen;S4D_PLUGIN_PATH=${CMAKE_BINARY_DIR}/test-plugins/none")

# The plugins in the main window, offscreen: menus, action registry, dialog, project values
# written from a worker.
add_executable(test_plugin_gui test_plugin_gui.cpp)
set_target_properties(test_plugin_gui PROPERTIES AUTOMOC ON)
target_link_libraries(test_plugin_gui PRIVATE s4d_app s4d_synth s4d_testsupport Qt6::Test)
add_dependencies(test_plugin_gui s4d_openpose_import s4d_amass_export)
add_test(NAME test_plugin_gui COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY QT_QPA_PLATFORM=offscreen
         S4D_PLUGIN_PATH=${CMAKE_BINARY_DIR}/test-plugins/none XDG_CONFIG_HOME=${CMAKE_BINARY_DIR}/test-tmp/xdg-config-plugins
         ${S4D_GUI_TEST_ENV} $<TARGET_FILE:test_plugin_gui>)
set_tests_properties(test_plugin_gui PROPERTIES LABELS "gui;plugins" TIMEOUT 300)
