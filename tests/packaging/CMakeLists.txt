# The .deb end to end: cpack builds it from this build tree, dpkg -x unpacks it into a
# temporary root, and the installed studio runs from there (version, headless help, the
# plugins from the installed plugin folder); the desktop entry and metainfo validate.
add_test(NAME test_package_deb
         COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/test_package_deb.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_BINARY_DIR}/test-tmp/package ${PROJECT_VERSION})
set_tests_properties(test_package_deb PROPERTIES LABELS "packaging" TIMEOUT 300)
