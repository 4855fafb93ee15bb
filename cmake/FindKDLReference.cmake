# orocos-KDL and kdl_parser as an independent reference for tests and
# benchmarks only. Debian's kdl_parserConfig.cmake drags in ament/pluginlib
# (and a Python module Debian does not ship), so the libraries are found
# directly and wrapped in one imported target: stiffrt::kdl_reference.
find_path(KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
find_path(OROCOS_KDL_INCLUDE_DIR kdl/chain.hpp)
find_library(KDL_PARSER_LIBRARY kdl_parser)
find_library(OROCOS_KDL_LIBRARY orocos-kdl)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(KDLReference DEFAULT_MSG KDL_PARSER_INCLUDE_DIR OROCOS_KDL_INCLUDE_DIR
                                  KDL_PARSER_LIBRARY OROCOS_KDL_LIBRARY)
if(KDLReference_FOUND AND NOT TARGET stiffrt::kdl_reference)
  add_library(stiffrt::kdl_reference INTERFACE IMPORTED)
  set_target_properties(stiffrt::kdl_reference PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${KDL_PARSER_INCLUDE_DIR};${OROCOS_KDL_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${KDL_PARSER_LIBRARY};${OROCOS_KDL_LIBRARY};Eigen3::Eigen")
endif()
