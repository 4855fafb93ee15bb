# Install rules and the CMake/pkg-config package of stiffrt.
#
# Kept in one file, included once from the top-level CMakeLists.txt after every
# area has been added, so that the areas' CMakeLists.txt stay about building.
# What it installs (paths under CMAKE_INSTALL_PREFIX, GNUInstallDirs):
#   bin/                         stiffrt, stiffrt-sim, stiffrt-can, stiffrt-analyze, stiffrt-lcm-spy
#   lib/<multiarch>/             the libraries; cmake/stiffrt/ (package config), pkgconfig/
#   include/stiffrt/<area>/      public headers; include/stiffrt_lcm/ generated LCM types
#   share/stiffrt/config/        demo, analysis and simulator configs, robot models
#   share/stiffrt/lcmtypes/      the .lcm message definitions
#   share/java/stiffrt-lcm.jar   the LCM types for Java (lcm-spy), a link to the versioned jar
#   share/doc/stiffrt/           README, LICENSE, docs/
# Debian's multiarch library directory under every prefix, not only /usr
# (GNUInstallDirs' default): the .deb is staged from a build configured for
# /usr/local, and /usr/local/lib/<multiarch> is on Debian's search paths too.
if(CMAKE_LIBRARY_ARCHITECTURE AND NOT DEFINED CACHE{CMAKE_INSTALL_LIBDIR} AND EXISTS /etc/debian_version)
  set(CMAKE_INSTALL_LIBDIR lib/${CMAKE_LIBRARY_ARCHITECTURE} CACHE PATH "Object code libraries (lib)")
endif()
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(STIFFRT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/stiffrt)
set(STIFFRT_PACKAGING_DIR ${CMAKE_CURRENT_LIST_DIR}/packaging)

# Shared libraries installed outside the system's library directories need a
# run path; system directories (the .deb's /usr/lib/<multiarch>) must not get one.
if(BUILD_SHARED_LIBS)
  list(FIND CMAKE_PLATFORM_IMPLICIT_LINK_DIRECTORIES ${CMAKE_INSTALL_FULL_LIBDIR} _stiffrt_libdir_is_system)
  if(_stiffrt_libdir_is_system EQUAL -1)
    set_property(GLOBAL PROPERTY _stiffrt_install_rpath "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  endif()
endif()
get_property(STIFFRT_INSTALL_RPATH GLOBAL PROPERTY _stiffrt_install_rpath)

# The areas give their libraries build-tree include paths (source and binary
# directories). An exported target must carry install-tree paths instead, so
# each path becomes $<BUILD_INTERFACE:path>, and the install tree's include/
# is added. Done here rather than in each area so those files stay unchanged.
function(stiffrt_make_exportable target export_name)
  foreach(prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
    get_target_property(dirs ${target} ${prop})
    if(NOT dirs)
      continue()
    endif()
    set(wrapped "")
    foreach(d IN LISTS dirs)
      if(d MATCHES "^\\$<")
        list(APPEND wrapped "${d}")          # already a generator expression
      else()
        list(APPEND wrapped "$<BUILD_INTERFACE:${d}>")
      endif()
    endforeach()
    set_target_properties(${target} PROPERTIES ${prop} "${wrapped}")
  endforeach()
  set_property(TARGET ${target} APPEND PROPERTY INTERFACE_INCLUDE_DIRECTORIES
               "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "SHARED_LIBRARY")
    set_target_properties(${target} PROPERTIES
      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
    # A run path applies to a binary's direct dependencies only: each library
    # finds the stiffrt libraries it needs next to itself.
    if(STIFFRT_INSTALL_RPATH)
      set_target_properties(${target} PROPERTIES INSTALL_RPATH "$ORIGIN")
    endif()
  endif()
endfunction()

# --- Libraries -----------------------------------------------------------------
# source folder : library target : exported name (stiffrt::<name>). The public
# headers of a folder F are F/include/stiffrt/<last part of F>/.
set(_stiffrt_export_libs
  "common/error:stiffrt_error:error"
  "common:stiffrt_common:common"
  "core:stiffrt_core:core"
  "drivers:stiffrt_drivers:drivers"
  "sim_bus:stiffrt_sim_bus:sim_bus"
  "-:stiffrt_lcm_types:lcm_types"
  "firmware_rt:stiffrt_firmware_rt_lib:firmware_rt"
  "firmware_rt/sim_link:stiffrt_sim_link:sim_link"
  "replay:stiffrt_replay:replay")
set(STIFFRT_EXPORTED_TARGETS "")
set(STIFFRT_INSTALLED_LIBRARY_TARGETS "")  # the package's shlibs file (cmake/stiffrt_package.cmake)
foreach(entry IN LISTS _stiffrt_export_libs)
  string(REPLACE ":" ";" parts "${entry}")
  list(GET parts 0 folder)
  list(GET parts 1 target)
  list(GET parts 2 name)
  if(NOT TARGET ${target})
    continue()
  endif()
  stiffrt_make_exportable(${target} ${name})
  list(APPEND STIFFRT_INSTALLED_LIBRARY_TARGETS ${target})
  install(TARGETS ${target} EXPORT stiffrtTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT stiffrt
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT stiffrt
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT stiffrt
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  get_filename_component(leaf ${folder} NAME)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${folder}/include/stiffrt/${leaf})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/include/stiffrt/${leaf}
            DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/stiffrt COMPONENT stiffrt
            FILES_MATCHING PATTERN "*.hpp")
  elseif(EXISTS ${PROJECT_SOURCE_DIR}/${folder}/include/stiffrt/${leaf}.hpp)
    # A header-only target of one file (common/error: stiffrt/error.hpp).
    install(FILES ${PROJECT_SOURCE_DIR}/${folder}/include/stiffrt/${leaf}.hpp
            DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/stiffrt COMPONENT stiffrt)
  endif()
  list(APPEND STIFFRT_EXPORTED_TARGETS ${name})
endforeach()

# Forwarding headers at the include paths of before the layout by concern
# (packaging/deprecated_headers.txt): generated into the build tree, installed
# beside the real ones, never on the build tree's own include path.
set(_stiffrt_compat_dir ${CMAKE_CURRENT_BINARY_DIR}/compat_include)
file(STRINGS ${STIFFRT_PACKAGING_DIR}/deprecated_headers.txt _stiffrt_moved REGEX "^stiffrt/")
foreach(pair IN LISTS _stiffrt_moved)
  string(REPLACE " " ";" pair "${pair}")
  list(GET pair 0 old_path)
  list(GET pair 1 new_path)
  file(CONFIGURE OUTPUT ${_stiffrt_compat_dir}/${old_path} CONTENT
"// Deprecated forwarding header: <${old_path}> moved to
// <${new_path}> when the areas were laid out by concern (stiffrt 0.2).
// It keeps old includes working for one release. Define
// STIFFRT_NO_DEPRECATED_HEADER_NOTES to silence the note.
#pragma once
#ifndef STIFFRT_NO_DEPRECATED_HEADER_NOTES
#pragma message(\"<${old_path}> is deprecated: include <${new_path}>\")
#endif
#include \"${new_path}\"
" @ONLY)
endforeach()
install(DIRECTORY ${_stiffrt_compat_dir}/stiffrt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT stiffrt)

# The LCM types: C++ headers generated into the build tree, the definitions,
# and the Java jar (when the build made one).
if(TARGET stiffrt_lcm_types)
  # The generated headers' directory is the library's build-tree include path.
  get_target_property(_lcm_dirs stiffrt_lcm_types INTERFACE_INCLUDE_DIRECTORIES)
  foreach(d IN LISTS _lcm_dirs)
    if(d MATCHES "^\\$<BUILD_INTERFACE:(.*)>$")
      install(DIRECTORY ${CMAKE_MATCH_1}/stiffrt_lcm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
              COMPONENT stiffrt FILES_MATCHING PATTERN "*.hpp")
    endif()
  endforeach()
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/firmware_rt/lcmtypes/
          DESTINATION ${CMAKE_INSTALL_DATADIR}/stiffrt/lcmtypes COMPONENT stiffrt
          FILES_MATCHING PATTERN "*.lcm")
endif()
if(TARGET stiffrt_lcm_jar)
  # Named as Debian's Java policy wants: stiffrt-lcm-<version>.jar, and the
  # unversioned stiffrt-lcm.jar as a symbolic link to it.
  install(FILES ${CMAKE_BINARY_DIR}/stiffrt_lcm.jar DESTINATION ${CMAKE_INSTALL_DATADIR}/java
          RENAME stiffrt-lcm-${PROJECT_VERSION}.jar COMPONENT stiffrt)
  file(CREATE_LINK stiffrt-lcm-${PROJECT_VERSION}.jar ${CMAKE_CURRENT_BINARY_DIR}/stiffrt-lcm.jar SYMBOLIC)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/stiffrt-lcm.jar DESTINATION ${CMAKE_INSTALL_DATADIR}/java
          COMPONENT stiffrt)
endif()

# --- Executables -------------------------------------------------------------------
foreach(exe stiffrt stiffrt-sim stiffrt-can stiffrt-analyze)
  if(TARGET ${exe})
    if(STIFFRT_INSTALL_RPATH)
      set_target_properties(${exe} PROPERTIES INSTALL_RPATH "${STIFFRT_INSTALL_RPATH}")
    endif()
    install(TARGETS ${exe} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT stiffrt)
  endif()
endforeach()
# lcm-spy with stiffrt's types; finds the jars relative to itself, so an
# install tree can be moved.
install(PROGRAMS ${STIFFRT_PACKAGING_DIR}/stiffrt-lcm-spy DESTINATION ${CMAKE_INSTALL_BINDIR}
        COMPONENT stiffrt)

# --- Data and documentation -------------------------------------------------------
# The config tree as it is: configs name their models relative to themselves.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/stiffrt/config
        COMPONENT stiffrt)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT stiffrt)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs COMPONENT stiffrt)

# System files: the systemd units (stiffrt, and stiffrt-openarm@BUS for each
# OpenArm arm), the networkd files for can0 and the site
# config. Their place is fixed by the system, not by the prefix: with the
# prefix /usr (the .deb, or `cmake --install --prefix /usr`) they go to
# /lib/systemd/system, /lib/systemd/network and /etc/stiffrt; under any other
# prefix P (a test's temporary tree, /opt/stiffrt) to P/lib/systemd/... and
# P/etc/stiffrt, so that an install never writes outside its prefix. Decided
# at install time, because cpack and `cmake --install --prefix` change the prefix then.
# What they name follows the prefix too: the unit runs <prefix>/bin/stiffrt on
# <root>/etc/stiffrt/robot.yaml, and the site config's model path is relative
# from <root>/etc/stiffrt to <prefix>/share/stiffrt (the sources hold the
# /usr values; tests/package/install_tree.sh starts the installed ones).
set(_stiffrt_systemd_src ${PROJECT_SOURCE_DIR}/scripts/systemd)
set(_stiffrt_generated ${CMAKE_CURRENT_BINARY_DIR}/install-generated)
install(CODE "
  if(CMAKE_INSTALL_PREFIX MATCHES \"/usr/?$\")
    get_filename_component(_stiffrt_root \"\${CMAKE_INSTALL_PREFIX}/..\" ABSOLUTE)
    string(REGEX REPLACE \"/$\" \"\" _stiffrt_root \"\${_stiffrt_root}\")
  else()
    set(_stiffrt_root \"\${CMAKE_INSTALL_PREFIX}\")
  endif()
  string(REGEX REPLACE \"/$\" \"\" _stiffrt_prefix \"\${CMAKE_INSTALL_PREFIX}\")
  file(RELATIVE_PATH _stiffrt_share \"\${_stiffrt_root}/etc/stiffrt\" \"\${_stiffrt_prefix}/${CMAKE_INSTALL_DATADIR}/stiffrt\")
  file(READ \"${STIFFRT_PACKAGING_DIR}/robot.yaml\" _stiffrt_text)
  string(REPLACE \"../../usr/share/stiffrt/\" \"\${_stiffrt_share}/\" _stiffrt_text \"\${_stiffrt_text}\")
  file(WRITE \"${_stiffrt_generated}/robot.yaml\" \"\${_stiffrt_text}\")
  file(READ \"${_stiffrt_systemd_src}/stiffrt.service\" _stiffrt_text)
  string(REPLACE \"ExecStart=/usr/bin/stiffrt --config /etc/stiffrt/robot.yaml\"
         \"ExecStart=\${_stiffrt_prefix}/${CMAKE_INSTALL_BINDIR}/stiffrt --config \${_stiffrt_root}/etc/stiffrt/robot.yaml\"
         _stiffrt_text \"\${_stiffrt_text}\")
  file(WRITE \"${_stiffrt_generated}/stiffrt.service\" \"\${_stiffrt_text}\")
  file(READ \"${_stiffrt_systemd_src}/stiffrt-openarm@.service\" _stiffrt_text)
  string(REPLACE \"ExecStart=/usr/bin/stiffrt \" \"ExecStart=\${_stiffrt_prefix}/${CMAKE_INSTALL_BINDIR}/stiffrt \" _stiffrt_text \"\${_stiffrt_text}\")
  string(REPLACE \"--config /usr/share/stiffrt/\" \"--config \${_stiffrt_prefix}/${CMAKE_INSTALL_DATADIR}/stiffrt/\" _stiffrt_text \"\${_stiffrt_text}\")
  file(WRITE \"${_stiffrt_generated}/stiffrt-openarm@.service\" \"\${_stiffrt_text}\")
  file(INSTALL DESTINATION \"\${_stiffrt_root}/lib/systemd/system\" TYPE FILE PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ
       FILES \"${_stiffrt_generated}/stiffrt.service\" \"${_stiffrt_generated}/stiffrt-openarm@.service\")
  file(INSTALL DESTINATION \"\${_stiffrt_root}/lib/systemd/network\" TYPE FILE PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ
       FILES \"${_stiffrt_systemd_src}/80-can0.network\" \"${_stiffrt_systemd_src}/80-can0.link\")
  file(INSTALL DESTINATION \"\${_stiffrt_root}/etc/stiffrt\" TYPE FILE PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ
       FILES \"${_stiffrt_generated}/robot.yaml\")
" COMPONENT stiffrt)

# Man pages, one per executable (section 1), compressed as Debian wants them.
file(GLOB _stiffrt_man_pages ${STIFFRT_PACKAGING_DIR}/man/*.1)
set(_stiffrt_man_gz "")
foreach(page IN LISTS _stiffrt_man_pages)
  get_filename_component(name ${page} NAME)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/man/${name}.gz)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/man
    COMMAND sh -c "gzip -n -9 -c '${page}' > '${out}'"
    DEPENDS ${page} COMMENT "man page ${name}.gz" VERBATIM)
  list(APPEND _stiffrt_man_gz ${out})
endforeach()
add_custom_target(stiffrt_man_pages ALL DEPENDS ${_stiffrt_man_gz})
install(FILES ${_stiffrt_man_gz} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT stiffrt)

# --- CMake package -------------------------------------------------------------------
install(EXPORT stiffrtTargets NAMESPACE stiffrt:: DESTINATION ${STIFFRT_INSTALL_CMAKEDIR}
        FILE stiffrtTargets.cmake COMPONENT stiffrt)
if(BUILD_SHARED_LIBS)
  set(BUILD_SHARED_LIBS_BOOL ON)
else()
  set(BUILD_SHARED_LIBS_BOOL OFF)
endif()
configure_package_config_file(${STIFFRT_PACKAGING_DIR}/stiffrtConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/stiffrtConfig.cmake
  INSTALL_DESTINATION ${STIFFRT_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/stiffrtConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/stiffrtConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/stiffrtConfigVersion.cmake
        DESTINATION ${STIFFRT_INSTALL_CMAKEDIR} COMPONENT stiffrt)

# --- pkg-config ------------------------------------------------------------------------
# One .pc per library. For a static build the private dependencies must be on
# the link line of every consumer, so they go into Libs/Requires; for a shared
# build into Libs.private/Requires.private.
function(stiffrt_pkg_config name description lib requires requires_private libs_private)
  if(BUILD_SHARED_LIBS)
    set(PC_REQUIRES "${requires}")
    set(PC_REQUIRES_PRIVATE "${requires_private}")
    set(PC_LIBS "-L\${libdir} ${lib}")
    set(PC_LIBS_PRIVATE "${libs_private}")
  else()
    set(PC_REQUIRES "${requires}")
    if(requires_private)
      string(APPEND PC_REQUIRES ", ${requires_private}")
    endif()
    set(PC_REQUIRES_PRIVATE "")
    set(PC_LIBS "-L\${libdir} ${lib} ${libs_private}")
    set(PC_LIBS_PRIVATE "")
  endif()
  set(STIFFRT_PC_PREFIX "@STIFFRT_PC_PREFIX@")  # kept for install time
  set(PC_NAME ${name})
  set(PC_DESCRIPTION "${description}")
  set(template ${CMAKE_CURRENT_BINARY_DIR}/pkgconfig/${name}.pc.in)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/pkgconfig/install/${name}.pc)
  configure_file(${STIFFRT_PACKAGING_DIR}/stiffrt.pc.in ${template} @ONLY)
  # The prefix is known only at install time (cpack, `cmake --install --prefix`).
  install(CODE "
    set(STIFFRT_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
    configure_file(\"${template}\" \"${out}\" @ONLY)
    file(INSTALL DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig\" TYPE FILE
         PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ FILES \"${out}\")
  " COMPONENT stiffrt)
endfunction()

# urdfdom: Debian's urdfdom.pc derives its prefix from ${pcfiledir}, so a
# Requires on it made every stiffrt .pc print -I and -L paths through
# .../pkgconfig/../../..; stiffrt's headers do not include urdfdom's, so its
# libraries are all a consumer needs: its --libs, normalised, system
# directories left out.
set(STIFFRT_PC_URDFDOM_LIBS "")
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  execute_process(COMMAND ${PKG_CONFIG_EXECUTABLE} --libs urdfdom OUTPUT_VARIABLE _urdfdom_libs
                  RESULT_VARIABLE _urdfdom_rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_urdfdom_rc EQUAL 0)
    separate_arguments(_urdfdom_libs UNIX_COMMAND "${_urdfdom_libs}")
    foreach(flag IN LISTS _urdfdom_libs)
      if(flag MATCHES "^-L(.*)")
        cmake_path(SET dir NORMALIZE "${CMAKE_MATCH_1}")
        string(REGEX REPLACE "/$" "" dir "${dir}")
        if(dir IN_LIST CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES)
          continue()
        endif()
        set(flag "-L${dir}")
      endif()
      string(APPEND STIFFRT_PC_URDFDOM_LIBS " ${flag}")
    endforeach()
  endif()
endif()
if(STIFFRT_PC_URDFDOM_LIBS)
  set(_core_requires_private "yaml-cpp, tinyxml2")
else()
  set(_core_requires_private "yaml-cpp, urdfdom, tinyxml2")  # no pkg-config here: as urdfdom.pc says
endif()

if(TARGET stiffrt_core)
  stiffrt_pkg_config(stiffrt-core "stiffrt core: robot model, dynamics, stiffness feasibility, controller"
    "-lstiffrt_core" "eigen3" "${_core_requires_private}" "-lstiffrt_common${STIFFRT_PC_URDFDOM_LIBS}")
endif()
if(TARGET stiffrt_drivers)
  stiffrt_pkg_config(stiffrt-drivers "stiffrt drivers: CAN buses, candump logs, MIT and CiA 402 codecs"
    "-lstiffrt_drivers" "" "yaml-cpp" "-lstiffrt_common")
endif()
if(TARGET stiffrt_sim_bus)
  stiffrt_pkg_config(stiffrt-sim-bus "stiffrt sim_bus: a simulated robot on the CAN bus"
    "-lstiffrt_sim_bus" "stiffrt-core, stiffrt-drivers, eigen3" "yaml-cpp" "")
endif()
if(TARGET stiffrt_firmware_rt_lib)
  stiffrt_pkg_config(stiffrt-firmware-rt "stiffrt firmware_rt: the 1 kHz runtime as a library"
    "-lstiffrt_firmware_rt_lib -pthread" "stiffrt-core, stiffrt-drivers, eigen3, lcm" "yaml-cpp, nlohmann_json" "")
endif()
if(TARGET stiffrt_sim_link)
  stiffrt_pkg_config(stiffrt-sim-link "stiffrt sim_link: the in-process simulated robot behind the runtime's RobotLink"
    "-lstiffrt_sim_link" "stiffrt-firmware-rt, stiffrt-sim-bus" "" "")
endif()
