# The sloper4d-studio executable. Everything but main() is in a library so the app tests
# can drive the real main window and headless mode.
file(GLOB_RECURSE _app_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
list(REMOVE_ITEM _app_src ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(s4d_app STATIC ${_app_src})
set_target_properties(s4d_app PROPERTIES AUTOMOC ON)
target_include_directories(s4d_app PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(s4d_app PUBLIC s4d_widgets sloper4d_core Qt6::Widgets)

add_executable(sloper4d-studio main.cpp)
target_link_libraries(sloper4d-studio PRIVATE s4d_app)
install(TARGETS sloper4d-studio RUNTIME DESTINATION bin)
