# Crash safety (issue 10): a child that edits a project until it is SIGKILLed, and the test
# that kills it again and again and checks what survives.
add_library(s4d_crash_script STATIC editing_script.cpp)
target_link_libraries(s4d_crash_script PUBLIC s4d_project nlohmann_json::nlohmann_json)

add_executable(s4d_crash_session crash_session_main.cpp)
target_link_libraries(s4d_crash_session PRIVATE s4d_crash_script)

add_executable(test_reliability test_sigkill_session.cpp)
target_link_libraries(test_reliability PRIVATE s4d_crash_script s4d_testsupport GTest::gtest
                                               GTest::gtest_main)
target_compile_definitions(test_reliability PRIVATE
                           S4D_CRASH_CHILD="$<TARGET_FILE:s4d_crash_session>")
add_dependencies(test_reliability s4d_crash_session)
# ~30 s on a quiet machine (ASan included); the timeout leaves room for a loaded one.
gtest_discover_tests(test_reliability DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS "reliability" TIMEOUT 900)
