# `cpack -G DEB` in a release build directory makes motion-graph-studio_<version>_amd64.deb.
set(CPACK_PACKAGE_NAME "motion-graph-studio")
set(CPACK_PACKAGE_VENDOR "Motion Graph Studio")
set(CPACK_PACKAGE_CONTACT "Motion Graph Studio developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_DEBIAN_PACKAGE_SECTION "graphics")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # runtime dependencies from the linked libraries
set(CPACK_GENERATOR "DEB")
include(CPack)
