# Studio plugins: the plugin interface (include/sloper4d/studio_plugin.h, Qt Core only) and
# the example plugins. Plugins build into <build>/lib/sloper4d-studio/plugins, which is
# <bin>/../lib/sloper4d-studio/plugins as in the install, so the studio finds them in both.
add_library(s4d_plugin_api INTERFACE)
target_include_directories(s4d_plugin_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(s4d_plugin_api INTERFACE Qt6::Core)

set(S4D_PLUGIN_INSTALL_DIR lib/sloper4d-studio/plugins CACHE INTERNAL "")
set(S4D_PLUGIN_BUILD_DIR ${CMAKE_BINARY_DIR}/lib/sloper4d-studio/plugins CACHE INTERNAL "")

# s4d_add_plugin(NAME SOURCES ... [LIBS ...] [OUTPUT_DIR dir] [NO_INSTALL])
function(s4d_add_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIR" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_OUTPUT_DIR)
    set(ARG_OUTPUT_DIR ${S4D_PLUGIN_BUILD_DIR})
  endif()
  add_library(${name} MODULE ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES AUTOMOC ON LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIR})
  target_link_libraries(${name} PRIVATE s4d_plugin_api ${ARG_LIBS})
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${name} LIBRARY DESTINATION ${S4D_PLUGIN_INSTALL_DIR})
  endif()
endfunction()

add_subdirectory(openpose_import)
add_subdirectory(amass_export)

# For plugins built out of tree (docs/plugins.md).
install(FILES include/sloper4d/studio_plugin.h DESTINATION include/sloper4d-studio/sloper4d)
