# `cmake --install`: the lipbench program and the CMake package `lipbench` for out-of-tree planner
# plugins (docs/adding-a-planner.md). find_package(lipbench) gives lipbench::harness (the planner
# API, the simulator, the trial runner), lipbench::llm (the language-model interface) and
# the lipbench::util and lipbench::metrics they use. The libraries are static and
# position-independent, so a plugin links them into its shared library; the headers keep their
# repository-rooted paths under include/lipbench (`#include "harness/planner.h"`).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(LIPBENCH_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/lipbench)

set_target_properties(lipbench_util PROPERTIES EXPORT_NAME util)
set_target_properties(lipbench_metrics PROPERTIES EXPORT_NAME metrics)
set_target_properties(lipbench_llm PROPERTIES EXPORT_NAME llm)
set_target_properties(lipbench_harness PROPERTIES EXPORT_NAME harness)
install(TARGETS lipbench_util lipbench_metrics lipbench_llm lipbench_harness
  EXPORT lipbenchTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION include/lipbench)
install(TARGETS lipbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The data the program reads at run time, found from PREFIX/bin/lipbench as ../share/lipbench
# (util/install_paths.h): the scenarios (documents, schemas, min_steps.json), the paper's
# values of Tables II-V and the model profiles.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/lipbench/scenarios
  FILES_MATCHING PATTERN "*.json")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/results/paper/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/lipbench/results/paper)
# The model profiles of the reference model (reference:profile=NAME).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/llm_backends/reference/profiles/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/lipbench/profiles
  FILES_MATCHING PATTERN "*.json")

foreach(folder util metrics llm harness)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/
    DESTINATION include/lipbench/${folder}
    FILES_MATCHING PATTERN "*.h")
endforeach()

install(EXPORT lipbenchTargets
  NAMESPACE lipbench::
  DESTINATION ${LIPBENCH_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/lipbenchConfig.cmake.in
  ${PROJECT_BINARY_DIR}/lipbenchConfig.cmake
  INSTALL_DESTINATION ${LIPBENCH_INSTALL_CMAKEDIR})
# A plugin must be built against the lipbench it is loaded into (harness/plugin_api.h checks the
# API version at load time); the package accepts requests for the same major.minor version.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lipbenchConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/lipbenchConfig.cmake
  ${PROJECT_BINARY_DIR}/lipbenchConfigVersion.cmake
  DESTINATION ${LIPBENCH_INSTALL_CMAKEDIR})
