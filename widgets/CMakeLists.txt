# Qt6 Widgets + VTK layer: panels, viewport, timeline, video pane. Depends on core only.
file(GLOB_RECURSE _widget_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(s4d_widgets STATIC ${_widget_src})
set_target_properties(s4d_widgets PROPERTIES AUTOMOC ON)
target_include_directories(s4d_widgets PUBLIC ${CMAKE_SOURCE_DIR})
find_package(X11 REQUIRED)
target_link_libraries(s4d_widgets PUBLIC
  s4d_model s4d_base
  Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets
  VTK::CommonCore VTK::CommonDataModel VTK::CommonColor VTK::FiltersSources VTK::FiltersCore
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingAnnotation VTK::RenderingFreeType
  VTK::InteractionStyle
  PRIVATE X11::X11)
vtk_module_autoinit(TARGETS s4d_widgets MODULES
  VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::RenderingFreeType)
