# Two traps of Debian 12's PCL and VTK packages, handled in one place.
#
# 1. find_package(VTK) needs the C language enabled (project(... C CXX)) and MPI's C
#    component found first, or its VTK::mpi target fails to configure.
# 2. Debian's PCL config finds VTK with GUISupportQt, which is built against Qt5. Every
#    target that links pcl_io, pcl_features, pcl_segmentation or pcl_registration (through
#    pcl_2d) then inherits Qt5::Core, and CMake stops with "INTERFACE_QT_MAJOR_VERSION of
#    Qt5::Core does not agree" as soon as a Qt6 target links it. We use no PCL
#    visualisation, so we drop every VTK entry from the pcl_* link interfaces, and we link
#    pcl_* targets by name (never ${PCL_LIBRARIES}, which lists VTK too).

set(QT_NO_CREATE_VERSIONLESS_TARGETS ON)
find_package(MPI COMPONENTS C)

if(S4D_BUILD_GUI)
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonColor CommonTransforms FiltersSources FiltersCore
    FiltersGeneral RenderingCore RenderingOpenGL2 RenderingAnnotation RenderingFreeType
    InteractionStyle)
endif()

find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search filters sample_consensus
             segmentation registration surface io)

foreach(_pcl_target IN ITEMS pcl_common pcl_kdtree pcl_search pcl_filters pcl_sample_consensus
                             pcl_segmentation pcl_registration pcl_surface pcl_io pcl_io_ply
                             pcl_features pcl_octree pcl_ml pcl_2d)
  if(TARGET ${_pcl_target})
    get_target_property(_libs ${_pcl_target} INTERFACE_LINK_LIBRARIES)
    if(_libs)
      list(FILTER _libs EXCLUDE REGEX "^VTK::|vtk")
      set_target_properties(${_pcl_target} PROPERTIES INTERFACE_LINK_LIBRARIES "${_libs}")
    endif()
  endif()
endforeach()
