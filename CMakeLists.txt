cmake_minimum_required(VERSION 3.20)
project(lyapkit VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(LYAPKIT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LYAPKIT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

# Dependencies (Debian packages; scripts/setup.sh installs them).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac cln)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
# Arb (outward-rounded ball arithmetic) for solvers/certify*: no pkg-config file on Debian.
find_path(ARB_INCLUDE_DIR arb.h REQUIRED)
find_library(ARB_LIBRARY NAMES flint-arb arb REQUIRED)
find_library(FLINT_LIBRARY flint REQUIRED)
find_library(MPFR_LIBRARY mpfr REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
set(ARB_LIBRARIES ${ARB_LIBRARY} ${FLINT_LIBRARY} ${MPFR_LIBRARY} ${GMP_LIBRARY})

add_compile_options(-Wall -Wextra -Wpedantic)

# One library target per layer; sources are the layer's *.cpp files, subfolders included
# (solvers/network/).
function(lyapkit_layer name folder)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${folder}/*.cpp)
  add_library(lyapkit_${name} ${sources})
  add_library(lyapkit::${name} ALIAS lyapkit_${name})
  set_target_properties(lyapkit_${name} PROPERTIES EXPORT_NAME ${name})  # lyapkit::${name} installed too
  target_include_directories(lyapkit_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}> $<INSTALL_INTERFACE:include/lyapkit>)
endfunction()

configure_file(lib/version.h.in ${CMAKE_BINARY_DIR}/generated/lib/version.h @ONLY)

lyapkit_layer(core lib)
target_include_directories(lyapkit_core PUBLIC $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
target_link_libraries(lyapkit_core PUBLIC Eigen3::Eigen PRIVATE tomlplusplus::tomlplusplus fmt::fmt)

lyapkit_layer(symbolic symbolic)
target_link_libraries(lyapkit_symbolic PUBLIC lyapkit::core PRIVATE PkgConfig::GINAC fmt::fmt)

lyapkit_layer(solvers solvers)
target_link_libraries(lyapkit_solvers PUBLIC lyapkit::symbolic Boost::boost
                      PRIVATE PkgConfig::NLOPT fmt::fmt ${ARB_LIBRARIES})
target_include_directories(lyapkit_solvers PRIVATE ${ARB_INCLUDE_DIR})

add_subdirectory(apps)
# `lyapkit network` finds the shipped networks/wscc9.m, and `--model NAME` the files of models/:
# installed in BIN/../share/lyapkit, else in the source tree.
target_compile_definitions(lyapkit PRIVATE LYAPKIT_NETWORKS_DIR="${CMAKE_SOURCE_DIR}/networks"
                                           LYAPKIT_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")
foreach(bench network_bench model_bench)  # read the files of networks/ and models/
  if(TARGET ${bench})
    target_compile_definitions(${bench} PRIVATE LYAPKIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endif()
endforeach()

if(LYAPKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(GNUInstallDirs)
install(TARGETS lyapkit_core lyapkit_symbolic lyapkit_solvers lyapkit
        EXPORT lyapkitTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY lib symbolic solvers DESTINATION include/lyapkit FILES_MATCHING PATTERN "*.h" PATTERN "*_internal.h" EXCLUDE)
install(FILES ${CMAKE_BINARY_DIR}/generated/lib/version.h DESTINATION include/lyapkit/lib)
install(EXPORT lyapkitTargets NAMESPACE lyapkit:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lyapkit)
install(FILES cmake/lyapkitConfig.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lyapkit)
# Data the commands read (networks/wscc9.m is `network`'s default case); BIN/../share/lyapkit.
install(DIRECTORY networks DESTINATION share/lyapkit)
if(EXISTS ${CMAKE_SOURCE_DIR}/models)
  install(DIRECTORY models DESTINATION share/lyapkit)
endif()
