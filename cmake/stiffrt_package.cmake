# The Debian package of stiffrt, made by CPack from the install rules
# (cmake/stiffrt_install.cmake):
#   cmake --build build/release && (cd build/release && cpack -G DEB)
#   → build/release/stiffrt_<version>-<revision>_amd64.deb (version from project())
# One binary package for the robot PC: the programs, their man pages, the
# configs and robot models, the systemd/networkd files (not enabled), the
# site config /etc/stiffrt/robot.yaml (a conffile), and what a program
# needs to build against stiffrt (headers, libraries, CMake and pkg-config
# files). Depends come from dpkg-shlibdeps on the installed binaries, plus
# what the launcher and the development files need.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME stiffrt)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "stiffrt developers")
# The address is a placeholder (.invalid, RFC 2606) until the project has a
# list; set STIFFRT_DEB_MAINTAINER to publish packages.
set(STIFFRT_DEB_MAINTAINER "stiffrt maintainers <maintainers@stiffrt.invalid>" CACHE STRING
    "Maintainer field of the Debian package")
set(CPACK_PACKAGE_CONTACT "${STIFFRT_DEB_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "real-time Cartesian stiffness control runtime for torque-controlled arms")
set(CPACK_PACKAGE_DESCRIPTION "stiffrt runs a Cartesian stiffness controller at 1 kHz on CAN drives
(MIT motor mode, CANopen CiA 402) and computes at every tick how far the
tool can be pushed before a joint saturates (stiffness feasibility); a
redundant arm turns its nullspace to push that limit out. The package
holds the runtime (stiffrt), a simulated robot on the bus (stiffrt-sim),
CAN log and bus budget tools (stiffrt-can), the feasibility analysis CLI
(stiffrt-analyze), an lcm-spy launcher for its telemetry, configs and
robot models, a systemd unit, and the headers, libraries, CMake and
pkg-config files to build against it.")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)

# Version <project version>-<Debian revision>: the package is a packaging of
# the upstream tree, not a native Debian package, so its changelog is
# changelog.Debian.gz (as lintian wants for such a package).
set(STIFFRT_DEB_REVISION 1 CACHE STRING "Debian revision of the package version")
set(CPACK_DEBIAN_PACKAGE_RELEASE ${STIFFRT_DEB_REVISION})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)            # stiffrt_<version>-<revision>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# DEBIAN/shlibs lists the public shared libraries, only built with
# BUILD_SHARED_LIBS. It is written here from the library targets, as Debian's
# dh_makeshlibs writes it: CPack's own list (GENERATE_SHLIBS) scans every
# shared object in the package and warns that the Python extension module has
# no soname, which no CPython extension has (dh_makeshlibs leaves
# dist-packages out).
if(BUILD_SHARED_LIBS)
  set(_shlibs "")
  foreach(target IN LISTS STIFFRT_INSTALLED_LIBRARY_TARGETS)
    get_target_property(type ${target} TYPE)
    get_target_property(soversion ${target} SOVERSION)
    if(type STREQUAL "SHARED_LIBRARY" AND soversion)
      string(APPEND _shlibs "lib${target} ${soversion} stiffrt (= ${PROJECT_VERSION}-${STIFFRT_DEB_REVISION})\n")
    endif()
  endforeach()
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/debian)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/debian/shlibs "${_shlibs}")
  # The libraries in /usr/lib/<multiarch>: dpkg runs ldconfig once after the
  # transaction (lintian's lacks-ldconfig-trigger).
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/debian/triggers "activate-noawait ldconfig\n")
endif()
# Beyond the shared libraries: adduser for the postinst, Python for the module. Recommended: the
# Java side of stiffrt-lcm-spy (with jchart2d for its plots), and the -dev
# packages that find_package(stiffrt) and the pkg-config files name. They
# are not Depends because a robot PC that only runs stiffrt needs none of
# them; find_package says which one is missing.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
# The Python module (python/, when built) is an extension for one CPython
# version and imports numpy.
if(TARGET stiffrt_python)
  if(PYTHON_VERSION_MAJOR AND PYTHON_VERSION_MINOR)
    math(EXPR _stiffrt_py_next "${PYTHON_VERSION_MINOR} + 1")
    string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS
      ", python3 (>= ${PYTHON_VERSION_MAJOR}.${PYTHON_VERSION_MINOR}~), python3 (<< ${PYTHON_VERSION_MAJOR}.${_stiffrt_py_next})")
  else()
    string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", python3")
  endif()
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", python3-numpy")
endif()
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
  "liblcm-java, default-jre | java-runtime, libjchart2d-java, libeigen3-dev (>= 3.4), libyaml-cpp-dev, liburdfdom-dev, liblcm-dev, nlohmann-json3-dev")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "can-utils, liblcm-bin, linux-image-rt-amd64")
# stiffrt.capability_map returns a pandas DataFrame (imported when called,
# so `import stiffrt` needs only numpy) and runs on a Dask cluster when given
# a dask.distributed Client.
if(TARGET stiffrt_python)
  string(APPEND CPACK_DEBIAN_PACKAGE_RECOMMENDS ", python3-pandas")
  string(APPEND CPACK_DEBIAN_PACKAGE_SUGGESTS ", python3-distributed")
endif()
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${CMAKE_CURRENT_BINARY_DIR}/debian/conffiles
  ${CMAKE_CURRENT_BINARY_DIR}/debian/postinst)
if(BUILD_SHARED_LIBS)
  list(APPEND CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_CURRENT_BINARY_DIR}/debian/shlibs
       ${CMAKE_CURRENT_BINARY_DIR}/debian/triggers)
endif()
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

# Control files: the conffile list and the postinst (creates the system user
# the unit runs as; enables nothing).
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/debian)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/debian/conffiles "/etc/stiffrt/robot.yaml\n")
file(COPY ${CMAKE_CURRENT_LIST_DIR}/packaging/debian/postinst DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/debian
     FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

# /usr/share/doc/stiffrt: the copyright file in Debian's machine-readable
# format and the changelog compressed as Debian policy wants.
set(_stiffrt_deb_doc ${CMAKE_CURRENT_BINARY_DIR}/debian/doc)
file(MAKE_DIRECTORY ${_stiffrt_deb_doc})
configure_file(${CMAKE_CURRENT_LIST_DIR}/packaging/debian/changelog.in ${_stiffrt_deb_doc}/changelog.Debian @ONLY)
add_custom_command(OUTPUT ${_stiffrt_deb_doc}/changelog.Debian.gz
  COMMAND gzip -n -9 -f -k ${_stiffrt_deb_doc}/changelog.Debian
  DEPENDS ${_stiffrt_deb_doc}/changelog.Debian
  COMMENT "changelog.Debian.gz" VERBATIM)
add_custom_target(stiffrt_deb_changelog ALL DEPENDS ${_stiffrt_deb_doc}/changelog.Debian.gz)
install(FILES ${CMAKE_CURRENT_LIST_DIR}/packaging/debian/copyright ${_stiffrt_deb_doc}/changelog.Debian.gz
        DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT stiffrt)

include(CPack)
