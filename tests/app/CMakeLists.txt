# App tests: the real main window offscreen (no display: the 3D view shows its placeholder)
# and the headless CLI with DISPLAY unset.
add_executable(test_main_window test_main_window.cpp)
set_target_properties(test_main_window PROPERTIES AUTOMOC ON)
target_link_libraries(test_main_window PRIVATE s4d_app s4d_testsupport Qt6::Test)
add_test(NAME test_main_window COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY QT_QPA_PLATFORM=offscreen
         XDG_CONFIG_HOME=${CMAKE_BINARY_DIR}/test-tmp/xdg-config ${S4D_GUI_TEST_ENV} $<TARGET_FILE:test_main_window>)
set_tests_properties(test_main_window PROPERTIES LABELS "gui;app" TIMEOUT 600)

add_test(NAME test_headless_cli COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY
         bash ${CMAKE_CURRENT_SOURCE_DIR}/test_headless_cli.sh $<TARGET_FILE:sloper4d-studio> ${CMAKE_BINARY_DIR}/test-tmp/cli)
set_tests_properties(test_headless_cli PROPERTIES LABELS "app;cli" TIMEOUT 600)

# The batch example's whole chain on a generated capture (scripts/batch_example.sh).
add_test(NAME test_batch_chain COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY
         bash ${CMAKE_CURRENT_SOURCE_DIR}/test_batch_chain.sh $<TARGET_FILE:sloper4d-studio>
         ${CMAKE_BINARY_DIR}/test-tmp/chain ${CMAKE_SOURCE_DIR})
set_tests_properties(test_batch_chain PROPERTIES LABELS "app;cli" TIMEOUT 900)

add_executable(test_review_panes test_review_panes.cpp)
set_target_properties(test_review_panes PROPERTIES AUTOMOC ON)
target_link_libraries(test_review_panes PRIVATE s4d_app s4d_testsupport Qt6::Test)
add_test(NAME test_review_panes COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY QT_QPA_PLATFORM=offscreen
         XDG_CONFIG_HOME=${CMAKE_BINARY_DIR}/test-tmp/xdg-config ${S4D_GUI_TEST_ENV} $<TARGET_FILE:test_review_panes>)
set_tests_properties(test_review_panes PROPERTIES LABELS "gui;app" TIMEOUT 600)

add_executable(test_eval_export test_eval_export.cpp)
set_target_properties(test_eval_export PROPERTIES AUTOMOC ON)
target_link_libraries(test_eval_export PRIVATE s4d_app s4d_testsupport Qt6::Test)
add_test(NAME test_eval_export COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY QT_QPA_PLATFORM=offscreen
         XDG_CONFIG_HOME=${CMAKE_BINARY_DIR}/test-tmp/xdg-config ${S4D_GUI_TEST_ENV} $<TARGET_FILE:test_eval_export>)
set_tests_properties(test_eval_export PROPERTIES LABELS "gui;app" TIMEOUT 600)
