# An out-of-tree lipbench planner plugin, built against an installed lipbench:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<lipbench install prefix>
#   cmake --build build
#   lipbench run --plugin build/libstepwise_planner.so --planners stepwise,lip-llm --out runs/x
cmake_minimum_required(VERSION 3.25)
project(stepwise_planner LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(lipbench 0.1 REQUIRED)

add_library(stepwise_planner MODULE stepwise_planner.cpp)
target_link_libraries(stepwise_planner PRIVATE lipbench::harness lipbench::llm)
