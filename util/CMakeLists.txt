# Header-only vocabulary shared by every layer (the Result type).
add_library(lipbench_util INTERFACE)
add_library(lipbench::util ALIAS lipbench_util)
target_include_directories(lipbench_util INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/lipbench>)
