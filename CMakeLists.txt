cmake_minimum_required(VERSION 3.25)
project(lipbench VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LIPBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LIPBENCH_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(LIPBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra)
if(LIPBENCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)

# Layers, bottom to top; a folder may link only the ones before it.
add_subdirectory(util)
add_subdirectory(metrics)
add_subdirectory(llm_cache)
add_subdirectory(harness)
add_subdirectory(planners)
add_subdirectory(app)

if(LIPBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LIPBENCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
