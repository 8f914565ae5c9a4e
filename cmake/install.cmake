# Install layout and the Debian package (CPack DEB generator).
#
#   /usr/bin/cfeard, /usr/bin/cfear              the daemon and the command-line tool
#   /etc/cfeard/cfeard.toml                      the configuration (a dpkg conffile)
#   /lib/systemd/system/cfeard.service           the hardened unit
#   /usr/share/cfeard/cfear.dbc                  the CAN contract
#   /usr/share/doc/cfeard/…                      operator guide, CAN bring-up, examples
#
# Everything is installed as component `cfeard`; the package contains that component only, so a
# stray install() rule elsewhere cannot leak files into it. Each piece is guarded so the tree
# configures while the daemon, the tool, the DBC or the config are still being written.
#
# /etc/cfeard and /lib/systemd/system are absolute destinations (outside the /usr prefix): stage
# an installation with `DESTDIR=/tmp/stage cmake --install <build>`, not with `--prefix`, which
# does not move them.

# A package for Debian installs under /usr (the unit file and /etc sit outside the prefix).
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX "/usr" CACHE PATH "Install prefix" FORCE)
endif()
include(GNUInstallDirs)  # again: the *_FULL_* paths follow the prefix set above

if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_cfeard_unitdir_default "/lib/systemd/system")  # Debian 12 (no merged-/usr unit dir yet)
else()
  set(_cfeard_unitdir_default "${CMAKE_INSTALL_PREFIX}/lib/systemd/system")
endif()
set(CFEARD_SYSTEMD_UNITDIR "${_cfeard_unitdir_default}" CACHE PATH "Where cfeard.service goes")
set(CFEARD_SYSCONFDIR "${CMAKE_INSTALL_FULL_SYSCONFDIR}/cfeard")
set(CFEARD_DATADIR "${CMAKE_INSTALL_DATADIR}/cfeard")
set(CFEARD_DOCDIR "${CMAKE_INSTALL_DATADIR}/doc/cfeard")

set(_c COMPONENT cfeard)

foreach(tool cfeard cfear)
  if(TARGET ${tool})
    install(TARGETS ${tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} ${_c})
  else()
    message(STATUS "cfear install: target ${tool} not defined yet, not installed")
  endif()
endforeach()

if(EXISTS ${PROJECT_SOURCE_DIR}/config/cfeard.toml)
  install(FILES config/cfeard.toml DESTINATION ${CFEARD_SYSCONFDIR} ${_c})
endif()

# The unit names /usr/bin/cfeard and /etc/cfeard/cfeard.toml; for another prefix the installed
# copy names the real paths (for the default /usr prefix it is byte-for-byte the tested file).
if(EXISTS ${PROJECT_SOURCE_DIR}/systemd/cfeard.service)
  file(READ ${PROJECT_SOURCE_DIR}/systemd/cfeard.service _cfeard_unit)
  string(REPLACE "/usr/bin/cfeard" "${CMAKE_INSTALL_FULL_BINDIR}/cfeard" _cfeard_unit "${_cfeard_unit}")
  string(REPLACE "/etc/cfeard/" "${CFEARD_SYSCONFDIR}/" _cfeard_unit "${_cfeard_unit}")
  file(WRITE ${PROJECT_BINARY_DIR}/packaging/cfeard.service "${_cfeard_unit}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/systemd/cfeard.service)
  install(FILES ${PROJECT_BINARY_DIR}/packaging/cfeard.service DESTINATION ${CFEARD_SYSTEMD_UNITDIR} ${_c})
endif()

if(EXISTS ${PROJECT_SOURCE_DIR}/firmware_if/can/cfear.dbc)
  install(FILES firmware_if/can/cfear.dbc DESTINATION ${CFEARD_DATADIR} ${_c})
endif()

# Documentation: the README, every page in docs/ (operating.md first among them) and the
# copyright file. CONFIGURE_DEPENDS: a page added later is picked up without a manual re-run.
file(GLOB _cfeard_docs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
foreach(doc ${PROJECT_SOURCE_DIR}/README.md ${_cfeard_docs} ${PROJECT_SOURCE_DIR}/packaging/copyright)
  if(EXISTS ${doc})
    install(FILES ${doc} DESTINATION ${CFEARD_DOCDIR} ${_c})
  endif()
endforeach()
if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/docs/examples)
  install(DIRECTORY docs/examples/ DESTINATION ${CFEARD_DOCDIR}/examples ${_c})
endif()

# --- Debian package ----------------------------------------------------------------------
# Debian architecture name for the target (a cross build packages for the target, not the host).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(_cfeard_deb_arch arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(_cfeard_deb_arch amd64)
else()
  set(_cfeard_deb_arch ${CMAKE_SYSTEM_PROCESSOR})
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME cfeard)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "cfeard maintainers <cfeard@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "real-time CFEAR radar odometry daemon (Navtech radar to CAN)")
set(CPACK_PACKAGE_DESCRIPTION
  "cfeard reads the TCP stream of a Navtech FMCW scanning radar, estimates the vehicle's motion\n"
  "with CFEAR radar odometry and publishes pose, velocity, quality and status on CAN every\n"
  "rotation. Includes the cfear command-line tool (record, replay, eval) and a hardened\n"
  "systemd unit.")
string(REPLACE ";" "" CPACK_PACKAGE_DESCRIPTION "${CPACK_PACKAGE_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_INSTALL_CMAKE_PROJECTS "${PROJECT_BINARY_DIR};${PROJECT_NAME};cfeard;/")
set(CPACK_STRIP_FILES TRUE)
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/packages)

set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # cfeard_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${_cfeard_deb_arch})
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Library dependencies come from the binaries themselves (dpkg-shlibdeps reads their NEEDED
# entries and the shlibs of the installed -dev packages' runtime libraries). passwd provides
# useradd for postinst. In a sanitizer build the list also names libasan/libubsan: such a
# package is for tests only.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "passwd")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "can-utils, tcpdump")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)

# conffiles lists what dpkg must not overwrite when the operator has changed it.
set(_cfeard_control ${PROJECT_BINARY_DIR}/packaging/control)
file(MAKE_DIRECTORY ${_cfeard_control})
if(EXISTS ${PROJECT_SOURCE_DIR}/config/cfeard.toml)
  file(WRITE ${_cfeard_control}/conffiles "${CFEARD_SYSCONFDIR}/cfeard.toml\n")
else()
  file(REMOVE ${_cfeard_control}/conffiles)
endif()
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "")
foreach(script postinst prerm postrm)
  file(COPY ${PROJECT_SOURCE_DIR}/packaging/${script} DESTINATION ${_cfeard_control}
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                        WORLD_READ WORLD_EXECUTE)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/packaging/${script})
  list(APPEND CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${_cfeard_control}/${script})
endforeach()
if(EXISTS ${_cfeard_control}/conffiles)
  list(APPEND CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${_cfeard_control}/conffiles)
endif()

include(CPack)
