# Every dependency is a Debian package installed by scripts/install-deps.sh; nothing is downloaded.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(SUNDIALS REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# `lipbench calibrate`: derivative-free optimisation of model profiles (BOBYQA, COBYLA, Nelder-Mead).
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)

find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
add_library(lipbench_glpk INTERFACE)
target_include_directories(lipbench_glpk INTERFACE ${GLPK_INCLUDE_DIR})
target_link_libraries(lipbench_glpk INTERFACE ${GLPK_LIBRARY})

# WordNet (wordnet-dev: the C library and wn.h; wordnet-base: the database the reference model's
# lexicon reads at run time).
find_path(WORDNET_INCLUDE_DIR wn.h REQUIRED)
find_library(WORDNET_LIBRARY wordnet REQUIRED)
add_library(lipbench_wordnet INTERFACE)
target_include_directories(lipbench_wordnet INTERFACE ${WORDNET_INCLUDE_DIR})
target_link_libraries(lipbench_wordnet INTERFACE ${WORDNET_LIBRARY})

if(LIPBENCH_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(LIPBENCH_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
