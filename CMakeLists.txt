cmake_minimum_required(VERSION 3.25)
project(propsense VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PROPSENSE_WERROR "Treat warnings as errors" OFF)
option(PROPSENSE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PROPSENSE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PROPSENSE_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(PROPSENSE_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# Portable by default: the SIMD kernels and OpenBLAS choose the instruction set at run time.
# PROPSENSE_NATIVE builds everything for this machine's CPU only (-march=native).
option(PROPSENSE_NATIVE "Build for this machine's CPU only (-march=native)" OFF)

find_program(PROPSENSE_CCACHE ccache)
if(PROPSENSE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PROPSENSE_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PropsenseWarnings)
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
include(PropsenseBlas)
if(PROPSENSE_NATIVE)
  add_compile_options(-march=native)
endif()

if(PROPSENSE_BUILD_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
endif()
if(PROPSENSE_SANITIZE)
  # -O1 -g1 (after the build type's flags, so they win): the sanitized suite needs line numbers in
  # its stack traces, not full debug info or -O2; this halves the ASan build's compile time.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

configure_file(cmake/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/propsense/version.h @ONLY)

add_subdirectory(libtrain)
propsense_use_blas(propsense_train)
if(TARGET propsense_train_nomalloc)
  propsense_use_blas(propsense_train_nomalloc)
endif()
add_subdirectory(libplant)
add_subdirectory(apps)

# `cmake --install`: the libraries, public headers, the propsense command, the ship and scenario
# files and the shipped models under share/propsense, and a relocatable package config
# (find_package(propsense) gives propsense::train and propsense::plant; see README).
include(CMakePackageConfigHelpers)
set(PROPSENSE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/propsense)
set(PROPSENSE_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/propsense)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/propsense/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/propsense)
install(EXPORT propsenseTargets NAMESPACE propsense:: DESTINATION ${PROPSENSE_CMAKE_DIR})
configure_package_config_file(cmake/propsenseConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/propsenseConfig.cmake
  INSTALL_DESTINATION ${PROPSENSE_CMAKE_DIR}
  PATH_VARS PROPSENSE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/propsenseConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/propsenseConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/propsenseConfigVersion.cmake
        DESTINATION ${PROPSENSE_CMAKE_DIR})
install(DIRECTORY datasets/ships datasets/scenarios DESTINATION ${PROPSENSE_INSTALL_DATADIR}/datasets
        PATTERN "README.md" EXCLUDE)
install(DIRECTORY models/ DESTINATION ${PROPSENSE_INSTALL_DATADIR}/models FILES_MATCHING PATTERN "*.json")

if(PROPSENSE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(PROPSENSE_BUILD_BENCH)
  find_package(benchmark QUIET)
  add_subdirectory(bench)
endif()
if(PROPSENSE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
