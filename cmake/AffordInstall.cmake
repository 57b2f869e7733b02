# Installation, the CMake package (find_package(afford) -> afford::core, afford::robot, ...) and the
# Debian packages (CPack): `afford` (executables and the shipped data) and `afford-dev` (headers,
# static libraries, CMake files). docs/install.md tells how to use them.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The libraries a consumer may link, as afford::<name without afford_>.
set(AFFORD_EXPORTED_LIBRARIES
    afford_util afford_type_support afford_msgs afford_msgs_eigen afford_core afford_robot afford_robot_msg
    afford_reachability afford_perception afford_perception_msg afford_sim afford_affordances
    afford_affordances_msg afford_ik afford_ik_msg afford_can afford_ft afford_statechart
    afford_verification afford_planner afford_scenario)

# The shipped data, laid out as in the source tree below share/afford (afford::data_dir()).
set(AFFORD_DATA_FOLDERS components/robot/models components/affordances/rules components/sim/scenes
                        scenarios statecharts/verification)

# Every executable named afford* of the build: the components, the simulators and the CLI.
function(afford_collect_executables dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  set(found)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE" AND t MATCHES "^afford")
      list(APPEND found ${t})
    endif()
  endforeach()
  foreach(d IN LISTS subdirs)
    if(NOT d MATCHES "/(tests|bench)$")
      afford_collect_executables(${d} sub)
      list(APPEND found ${sub})
    endif()
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()

# A library's public include folders: build paths in the build tree, include/ once installed, and
# their headers installed there.
function(afford_install_library target)
  get_target_property(dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
  set(wrapped)
  if(dirs)
    foreach(d IN LISTS dirs)
      list(APPEND wrapped "$<BUILD_INTERFACE:${d}>")
      install(DIRECTORY ${d}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev
              FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
    endforeach()
  endif()
  list(APPEND wrapped "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  string(REGEX REPLACE "^afford_" "" name ${target})
  set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${wrapped}"
                                             EXPORT_NAME ${name})
  install(TARGETS ${target} EXPORT afford-targets COMPONENT dev
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

foreach(lib IN LISTS AFFORD_EXPORTED_LIBRARIES)
  afford_install_library(${lib})
endforeach()
# `cmake --install --strip` (and CPack) strips executables only; the static libraries' debug info
# is 95 % of their 440 MB, so it goes too.
install(CODE [[
  if(CMAKE_INSTALL_DO_STRIP)
    file(GLOB libs "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/lib*/libafford_*.a" "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/lib/*/libafford_*.a")
    foreach(lib IN LISTS libs)
      execute_process(COMMAND strip --strip-debug ${lib} COMMAND_ERROR_IS_FATAL ANY)
    endforeach()
  endif()
]] COMPONENT dev)

afford_collect_executables(${PROJECT_SOURCE_DIR} AFFORD_EXECUTABLES)
install(TARGETS ${AFFORD_EXECUTABLES} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
foreach(folder IN LISTS AFFORD_DATA_FOLDERS)
  get_filename_component(parent ${folder} DIRECTORY)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder} COMPONENT runtime
          DESTINATION ${CMAKE_INSTALL_DATADIR}/afford/${parent}
          FILES_MATCHING PATTERN "*.yaml" PATTERN "*.urdf" PATTERN "*.scxml")
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/afford)
install(EXPORT afford-targets NAMESPACE afford:: DESTINATION ${config_dir} COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/afford-config.cmake.in
                              ${PROJECT_BINARY_DIR}/afford-config.cmake INSTALL_DESTINATION ${config_dir}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/afford-config-version.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/afford-config.cmake ${PROJECT_BINARY_DIR}/afford-config-version.cmake
        DESTINATION ${config_dir} COMPONENT dev)

# Debian packages: `cpack -G DEB` in the build folder (scripts/package.sh).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME afford)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "whole-body affordances for humanoid robots: components over Fast DDS")
set(CPACK_PACKAGE_CONTACT "afford developers <afford-dev@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME afford)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION "afford: perception, affordances, reachability, whole-body IK, \
verification by touch\n The component processes, simulators, the afford CLI, the bundled humanoid, \
rules, scenes,\n scenarios and statecharts of afford (Kaiser et al., IJHR 2015).")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME afford-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
# What a consumer's find_package(afford) finds through afford-config.cmake.
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "afford (= ${PROJECT_VERSION}), libfastrtps-dev, libfastcdr-dev, libyaml-cpp-dev, libcli11-dev, \
nlohmann-json3-dev, libfmt-dev, libeigen3-dev, libzstd-dev, libstb-dev, libpcl-dev, libboost-dev, \
coinor-libipopt-dev, liburdfdom-dev, libconsole-bridge-dev, libtinyxml2-dev, pkg-config")
set(CPACK_DEBIAN_DEV_DESCRIPTION "afford: headers, static libraries and CMake package\n \
find_package(afford) gives afford::core, afford::robot, afford::perception and the other\n \
libraries of afford's components.")
include(CPack)
