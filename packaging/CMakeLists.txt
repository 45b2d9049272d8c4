# Install layout and the Debian package (cmake --install / cpack -G DEB):
#   bin/sloper4d-studio
#   lib/sloper4d-studio/plugins/*.so                (plugins/CMakeLists.txt)
#   include/sloper4d-studio/sloper4d/studio_plugin.h (for plugins built out of tree)
#   share/applications/org.sloper4d.Studio.desktop, share/metainfo/org.sloper4d.Studio.metainfo.xml
#   share/mime/packages/sloper4d-studio.xml         (*.s4dproj opens in the studio)
#   share/icons/hicolor/{16..256}/apps/sloper4d-studio.png, scalable/apps/sloper4d-studio.svg
#   share/doc/sloper4d-studio/                      (README, docs/*.md)
# Package dependencies are computed by dpkg-shlibdeps from the installed binaries.

set(S4D_ICON_SIZES 16 22 24 32 48 64 128 256)
set(_icons_dir ${CMAKE_BINARY_DIR}/packaging/icons)
find_program(S4D_CONVERT convert)
set(_icon_pngs)
if(S4D_CONVERT)
  foreach(_size IN LISTS S4D_ICON_SIZES)
    set(_png ${_icons_dir}/${_size}/sloper4d-studio.png)
    # Drawn at 256 px from the MVG twin of the SVG (this ImageMagick has no SVG reader),
    # then reduced, so small sizes stay smooth.
    add_custom_command(OUTPUT ${_png}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${_icons_dir}/${_size}
      COMMAND ${S4D_CONVERT} -background none mvg:${CMAKE_CURRENT_SOURCE_DIR}/icons/sloper4d-studio.mvg
              -resize ${_size}x${_size} PNG32:${_png}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/icons/sloper4d-studio.mvg
      COMMENT "Icon ${_size}x${_size}" VERBATIM)
    list(APPEND _icon_pngs ${_png})
    install(FILES ${_png} DESTINATION share/icons/hicolor/${_size}x${_size}/apps)
  endforeach()
  add_custom_target(s4d_icons ALL DEPENDS ${_icon_pngs})
else()
  message(WARNING "ImageMagick convert not found: the package will have only the SVG icon")
endif()

configure_file(org.sloper4d.Studio.metainfo.xml ${CMAKE_BINARY_DIR}/packaging/org.sloper4d.Studio.metainfo.xml @ONLY)
install(FILES org.sloper4d.Studio.desktop DESTINATION share/applications)
install(FILES ${CMAKE_BINARY_DIR}/packaging/org.sloper4d.Studio.metainfo.xml DESTINATION share/metainfo)
install(FILES sloper4d-studio-mime.xml DESTINATION share/mime/packages RENAME sloper4d-studio.xml)
install(FILES icons/sloper4d-studio.svg DESTINATION share/icons/hicolor/scalable/apps)
install(FILES ${CMAKE_SOURCE_DIR}/README.md DESTINATION share/doc/sloper4d-studio)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs/ DESTINATION share/doc/sloper4d-studio FILES_MATCHING PATTERN "*.md")

# --- CPack: one .deb -------------------------------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME sloper4d-studio)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "SLOPER4D Studio developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_DESCRIPTION
    "SLOPER4D Studio turns raw SLOPER4D captures (LiDAR, video and IMU motion capture of a\n"
    "performer) into dataset-grade ground truth. Every step also runs headless\n"
    "(sloper4d-studio --headless help); plugins add importers, exporters and actions.")
set(CPACK_PACKAGE_CONTACT "SLOPER4D Studio developers <sloper4d-studio@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # Depends: computed by dpkg-shlibdeps
# Loaded by Qt at run time, so no linker dependency shows them: the xcb platform plugin
# for the window, and the mime/icon caches the triggers refresh.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "shared-mime-info, desktop-file-utils")
# The static core makes a large binary: zstd packs it fast (the package test builds it).
set(CPACK_DEBIAN_COMPRESSION_TYPE zstd)
set(CPACK_STRIP_FILES ON)
set(CPACK_SOURCE_GENERATOR "")
include(CPack)
