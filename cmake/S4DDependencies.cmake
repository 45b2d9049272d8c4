# Third-party dependencies, all from Debian 12 packages (scripts/setup.sh installs them).
# The GUI-only ones (Qt6, VTK) are found only when S4D_BUILD_GUI is on, so the core and
# its tests build on a machine without them.

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d objdetect videoio)
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)  # YAML fit presets (core/fit/fit_preset_yaml.cpp only)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)

if(S4D_BUILD_GUI)
  # Qt6 before PCL: PCL's config pulls in Qt5 (see S4DPclVtkTraps); neither may create the
  # versionless Qt:: targets, or the second one to load stops with "already defined".
  set(QT_NO_CREATE_VERSIONLESS_TARGETS ON)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Test)
endif()

include(S4DPclVtkTraps)
