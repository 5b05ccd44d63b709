# Installation and packages (CPack): `cmake --install`, `cpack -G DEB` (maxq_<version>_amd64.deb)
# and `cpack -G TGZ` (the same install tree as .tar.gz). See packaging/README.md.
#
#   bin/maxq, bin/maxq-cli
#   share/maxq/examples/multi-engine-rlb/      the bundled example (input files and README only)
#   share/doc/maxq/                            README.md, docs/*.md, screenshots, copyright, changelog.gz
#   share/man/man1/maxq.1.gz, maxq-cli.1.gz    generated from the programs' --help at build time
#   share/bash-completion/completions/maxq-cli
#   share/applications/${MAXQ_APP_ID}.desktop, share/metainfo/${MAXQ_APP_ID}.metainfo.xml
#   share/icons/hicolor/scalable/apps/maxq.svg, share/mime/packages/maxq.xml
include(GNUInstallDirs)

# Release identity. MaxQ has no public home yet: the defaults are placeholders under example.org;
# set them for a real release (packaging/README.md).
set(MAXQ_APP_ID "org.example.maxq" CACHE STRING "AppStream component id and desktop file name")
set(MAXQ_HOMEPAGE "https://example.org/maxq" CACHE STRING "Project home page (AppStream, Debian Homepage)")
set(MAXQ_MAINTAINER "MaxQ maintainers <maxq@example.org>" CACHE STRING "Debian Maintainer field")
set(MAXQ_RELEASE_DATE "2026-12-18" CACHE STRING "Date of this version's release (AppStream, changelog, man pages)")

set(_doc ${CMAKE_INSTALL_DATADIR}/doc/maxq)
set(_examples ${CMAKE_INSTALL_DATADIR}/maxq/examples)
set(_gen ${CMAKE_CURRENT_BINARY_DIR})

# ---- programs ----
install(TARGETS maxq-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(MAXQ_BUILD_GUI)
  install(TARGETS maxq RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ---- the bundled example: the tracked files only (a run in the source tree leaves outputs) ----
file(GLOB _example_inputs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data/examples/multi-engine-rlb/*.Inp)
install(FILES ${_example_inputs} ${CMAKE_SOURCE_DIR}/data/examples/multi-engine-rlb/README.md
        DESTINATION ${_examples}/multi-engine-rlb)
# The flexible variant: input files, modal data and README (not the generator script).
file(GLOB _flex_inputs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/data/examples/multi-engine-rlb-flex/*.Inp
     ${CMAKE_SOURCE_DIR}/data/examples/multi-engine-rlb-flex/*.Mod)
install(FILES ${_flex_inputs} ${CMAKE_SOURCE_DIR}/data/examples/multi-engine-rlb-flex/README.md
        DESTINATION ${_examples}/multi-engine-rlb-flex)

# ---- documentation ----
install(FILES ${CMAKE_SOURCE_DIR}/README.md ${CMAKE_CURRENT_SOURCE_DIR}/copyright DESTINATION ${_doc})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs/ DESTINATION ${_doc})
# Debian changelog (native package: changelog.gz), compressed reproducibly.
execute_process(COMMAND date -u -d "${MAXQ_RELEASE_DATE} 00:00:00" "+%a, %d %b %Y %H:%M:%S +0000"
                OUTPUT_VARIABLE MAXQ_RELEASE_DATE_RFC2822 OUTPUT_STRIP_TRAILING_WHITESPACE)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/changelog.in ${_gen}/changelog @ONLY)
add_custom_command(OUTPUT ${_gen}/changelog.gz
  COMMAND gzip -9nfk ${_gen}/changelog
  DEPENDS ${_gen}/changelog
  COMMENT "changelog.gz")

# ---- man pages, from --help of the built programs (paths as the Debian package has them) ----
set(MAXQ_PACKAGE_PREFIX /usr)
set(_man_args -DVERSION=${PROJECT_VERSION} -DDATE=${MAXQ_RELEASE_DATE}
    -DEXAMPLES=${MAXQ_PACKAGE_PREFIX}/${_examples} -DDOCS=${MAXQ_PACKAGE_PREFIX}/${_doc})
add_custom_command(OUTPUT ${_gen}/maxq-cli.1 ${_gen}/maxq-cli.1.gz
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:maxq-cli> -DKIND=cli -DOUT=${_gen}/maxq-cli.1 ${_man_args}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/gen_man.cmake
  DEPENDS maxq-cli ${CMAKE_CURRENT_SOURCE_DIR}/gen_man.cmake
  COMMENT "maxq-cli.1 from maxq-cli --help")
set(_man_outputs ${_gen}/maxq-cli.1.gz)
if(MAXQ_BUILD_GUI)
  add_custom_command(OUTPUT ${_gen}/maxq.1 ${_gen}/maxq.1.gz
    COMMAND ${CMAKE_COMMAND} -E env QT_QPA_PLATFORM=offscreen
            ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:maxq> -DKIND=gui -DOUT=${_gen}/maxq.1 ${_man_args}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/gen_man.cmake
    DEPENDS maxq ${CMAKE_CURRENT_SOURCE_DIR}/gen_man.cmake
    COMMENT "maxq.1 from maxq --help")
  list(APPEND _man_outputs ${_gen}/maxq.1.gz)
endif()
add_custom_target(maxq_packaging_files ALL DEPENDS ${_man_outputs} ${_gen}/changelog.gz)
install(FILES ${_man_outputs} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${_gen}/changelog.gz DESTINATION ${_doc})

# ---- shell completion ----
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/maxq-cli.bash-completion
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME maxq-cli)

# ---- desktop integration ----
if(MAXQ_BUILD_GUI)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/maxq.desktop.in ${_gen}/${MAXQ_APP_ID}.desktop @ONLY)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/maxq.metainfo.xml.in ${_gen}/${MAXQ_APP_ID}.metainfo.xml @ONLY)
  install(FILES ${_gen}/${MAXQ_APP_ID}.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES ${_gen}/${MAXQ_APP_ID}.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
  install(FILES ${CMAKE_SOURCE_DIR}/resources/maxq.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/maxq-mime.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages
          RENAME maxq.xml)
endif()

# ---- CPack: Debian package and tarball ----
set(CPACK_PACKAGE_NAME maxq)
set(CPACK_PACKAGE_VENDOR "MaxQ")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "${MAXQ_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "launch-vehicle flight-control analysis workbench")
set(CPACK_PACKAGE_DESCRIPTION_FILE ${CMAKE_CURRENT_SOURCE_DIR}/description.txt)
set(CPACK_RESOURCE_FILE_LICENSE ${CMAKE_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGE_INSTALL_DIRECTORY maxq)
set(CPACK_PACKAGING_INSTALL_PREFIX ${MAXQ_PACKAGE_PREFIX})
set(CPACK_STRIP_FILES ON)
set(CPACK_GENERATOR "DEB;TGZ")
set(CPACK_SOURCE_GENERATOR "")
set(CPACK_PACKAGE_FILE_NAME maxq_${PROJECT_VERSION}_amd64)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "${MAXQ_HOMEPAGE}")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
# The Qt platform plugin of the desktop (xcb, wayland) is loaded at run time, so
# shlibdeps cannot see them.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins")
file(READ ${CPACK_PACKAGE_DESCRIPTION_FILE} _desc)
string(STRIP "${_desc}" _desc)
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "${_desc}")  # CPack puts the summary first
include(CPack)
