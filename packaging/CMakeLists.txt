# Install layout and the Debian package (CPack DEB): `cmake --build build --target package`
# or `cd build && cpack` writes pare-workbench_<version>_<arch>.deb. packaging/test-deb.sh
# installs it with apt-get and runs both programs from the installed paths (a CI step).
include(GNUInstallDirs)

# The programs find their resources at <bin>/../share/pare-workbench/resources.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/pare-workbench/resources
        PATTERN ".gitkeep" EXCLUDE)
if(PARE_BUILD_GUI)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/io.github.pareworkbench.Workbench.desktop
          DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/io.github.pareworkbench.Workbench.metainfo.xml
          DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/io.github.pareworkbench.Workbench.svg
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
endif()
# The code's licence; resources/ keeps the licences of its data (resources/*/LICENSES).
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/pare-workbench)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/pare-workbench RENAME copyright)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME pare-workbench)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "PARE Workbench")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Align pairs of 3D scans: PARE-Net, FPFH + RANSAC and ICP, with a workbench to inspect them")
set(CPACK_PACKAGE_DESCRIPTION
    "PARE Workbench registers two 3D scans with a learned engine (a LibTorch port of PARE-Net) or classical ones (FPFH + RANSAC, ICP), shows superpoints, matches and hypotheses, and exports aligned PLYs and transforms. Includes the pare command-line tool for batch registration, evaluation, benchmarks and training.")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGE_CONTACT "PARE Workbench developers <pare-workbench@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Library dependencies come from the binaries (dpkg-shlibdeps); these are loaded at run time
# without being linked: Qt's platform plugins ship in libqt6gui6 (found), the threaded BLAS
# LibTorch should use, and Mesa's software OpenGL driver.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libopenblas0-pthread, libgl1-mesa-dri")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "xvfb, xauth")
include(CPack)
