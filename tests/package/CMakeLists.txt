# Packaging tests (label `package`): the install tree, the CMake and pkg-config
# packages, the Debian package. They reuse this build tree (cpack, cmake
# --install) and write only under tests/package/ of the build directory.
# Order by fixtures: install tree → consumer + pkg-config; deb → unpack + lintian.
set(_pkg_dir ${CMAKE_CURRENT_BINARY_DIR})
set(_prefix ${_pkg_dir}/prefix)
set(_deb_dir ${_pkg_dir}/deb)
set(_deb ${_deb_dir}/stiffrt_${PROJECT_VERSION}-${STIFFRT_DEB_REVISION}_amd64.deb)

add_test(NAME package_install_tree
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_tree.sh ${CMAKE_BINARY_DIR} ${_prefix})
set_tests_properties(package_install_tree PROPERTIES FIXTURES_SETUP stiffrt_install_tree)

add_test(NAME package_install_tree_site_config_runs
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_site_config_runs.sh ${_prefix} ${PROJECT_SOURCE_DIR} ${_pkg_dir}/site-run)
set_tests_properties(package_install_tree_site_config_runs PROPERTIES FIXTURES_REQUIRED stiffrt_install_tree
  SKIP_RETURN_CODE 77 TIMEOUT 60)

add_test(NAME package_consumer_find_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer.sh ${PROJECT_SOURCE_DIR}/examples/consumer ${_prefix}
          ${_pkg_dir}/consumer-build ${CMAKE_CXX_COMPILER})
set_tests_properties(package_consumer_find_package PROPERTIES FIXTURES_REQUIRED stiffrt_install_tree)

add_test(NAME package_pkg_config
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pkg_config.sh ${_prefix} ${_pkg_dir}/pkg-config ${CMAKE_CXX_COMPILER}
          ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(package_pkg_config PROPERTIES FIXTURES_REQUIRED stiffrt_install_tree)

add_test(NAME package_deb_build
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build_deb.sh ${CMAKE_BINARY_DIR} ${_deb_dir} ${_deb})
set_tests_properties(package_deb_build PROPERTIES FIXTURES_SETUP stiffrt_deb)

add_test(NAME package_deb_unpacked_runs
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deb_unpacked_runs.sh ${_deb} ${_pkg_dir}/root)
set_tests_properties(package_deb_unpacked_runs PROPERTIES FIXTURES_REQUIRED stiffrt_deb)

add_test(NAME package_deb_lintian
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lintian.sh ${_deb})
set_tests_properties(package_deb_lintian PROPERTIES FIXTURES_REQUIRED stiffrt_deb SKIP_RETURN_CODE 77)

set_tests_properties(package_install_tree package_install_tree_site_config_runs package_consumer_find_package package_pkg_config
  package_deb_build package_deb_unpacked_runs package_deb_lintian PROPERTIES LABELS package)
# Two cpack/cmake --install runs over one build tree at once would race.
set_tests_properties(package_install_tree package_deb_build PROPERTIES RESOURCE_LOCK stiffrt_build_tree_install)
