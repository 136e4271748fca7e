add_subdirectory(allocation)

# Prompt templates are embedded at build time; editing a template re-runs the configuration.
# lipbench_read_prompt(<file> <variable>): the template without its file's final newline (which
# editors add), so a template ends where its text ends; one that must end with a newline ends its
# file with an empty line (docs/planners.md, "Prompt endings").
function(lipbench_read_prompt file variable)
  file(READ ${file} text)
  string(REGEX REPLACE "\r?\n$" "" text "${text}")
  set(${variable} "${text}" PARENT_SCOPE)
endfunction()
lipbench_read_prompt(lip_llm/prompts/skill_list.txt LIP_LLM_SKILL_LIST_PROMPT)
lipbench_read_prompt(lip_llm/prompts/dependencies.txt LIP_LLM_DEPENDENCY_PROMPT)
configure_file(lip_llm/prompts/prompts.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/lip_llm_prompts.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  lip_llm/prompts/skill_list.txt lip_llm/prompts/dependencies.txt lip_llm/prompts/prompts.cpp.in)
lipbench_read_prompt(smart_llm/prompts/decomposition.txt SMART_LLM_DECOMPOSITION_PROMPT)
lipbench_read_prompt(smart_llm/prompts/coalition.txt SMART_LLM_COALITION_PROMPT)
lipbench_read_prompt(smart_llm/prompts/allocation.txt SMART_LLM_ALLOCATION_PROMPT)
configure_file(smart_llm/prompts/prompts.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/smart_llm_prompts.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  smart_llm/prompts/decomposition.txt smart_llm/prompts/coalition.txt
  smart_llm/prompts/allocation.txt smart_llm/prompts/prompts.cpp.in)
file(READ roco/prompts/system.txt ROCO_SYSTEM_PROMPT)
file(READ roco/prompts/turn.txt ROCO_TURN_PROMPT)
file(READ roco/prompts/last_turn.txt ROCO_LAST_TURN_PROMPT)
configure_file(roco/prompts/prompts.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/roco_prompts.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  roco/prompts/system.txt roco/prompts/turn.txt roco/prompts/last_turn.txt
  roco/prompts/prompts.cpp.in)

add_library(lipbench_planners
  planners.cpp
  lip_llm/dependency_graph.cpp
  lip_llm/skill_list.cpp
  lip_llm/weights.cpp
  lip_llm/lip_llm_planner.cpp
  roco/roco_parser.cpp
  roco/roco_planner.cpp
  smart_llm/plan_language.cpp
  smart_llm/smart_llm_planner.cpp
  baselines/oracle.cpp
  baselines/sequential.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/smart_llm_prompts.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/lip_llm_prompts.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/roco_prompts.cpp
)
add_library(lipbench::planners ALIAS lipbench_planners)
target_include_directories(lipbench_planners PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/lipbench>)
target_link_libraries(lipbench_planners
  PUBLIC lipbench::harness lipbench::allocation
  PRIVATE fmt::fmt)
