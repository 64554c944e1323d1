find_package(GTest REQUIRED)
include(GoogleTest)

# Sanitizer builds (scripts/sanitize.sh): LeakSanitizer reports CLN's one leak (global tables
# allocated at start-up, never freed) at every exit, so `--gtest_list_tests` fails and test
# discovery breaks the build. Every test process, discovery included, and the programs it
# starts run with the suppressions of scripts/lsan.supp.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set(lyapkit_lsan_options "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/scripts/lsan.supp:print_suppressions=0")
  set(lyapkit_test_launcher ${CMAKE_COMMAND} -E env ${lyapkit_lsan_options})
endif()

# The layers whose tests are built (tests/<layer>/, also their ctest label); empty means all.
# scripts/sanitize.sh builds only lib and apps (and of apps the untrusted-input units, below): the
# numeric pins of symbolic and solvers run in the normal build.
set(LYAPKIT_TEST_LAYERS "" CACHE STRING "Test layers to build (lib;symbolic;solvers;network;apps;slurm;browser), empty for all")
# Within those layers, the units (target names <layer>_<unit>) built: a regular expression,
# empty for all. scripts/sanitize.sh builds the units that feed the program untrusted input.
set(LYAPKIT_TEST_UNITS "" CACHE STRING "Regular expression of the test targets to build, empty for all")

# One GoogleTest executable per unit: tests/<layer>/<unit>_test.cpp.
file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${test_sources})
  get_filename_component(name ${src} NAME_WE)
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(layer ${dir} NAME)
  if(LYAPKIT_TEST_LAYERS AND NOT layer IN_LIST LYAPKIT_TEST_LAYERS)
    continue()
  endif()
  set(target ${layer}_${name})
  if(LYAPKIT_TEST_UNITS AND NOT target MATCHES "${LYAPKIT_TEST_UNITS}")
    continue()
  endif()
  add_executable(${target} ${src})
  # The test code's own compile time (GoogleTest's and nlohmann-json's templates) dominates the
  # build, not its speed: -O1 in optimised builds; the code under test keeps its -O3.
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>)
  target_link_libraries(${target} PRIVATE lyapkit::solvers PkgConfig::GINAC GTest::gtest_main fmt::fmt
    nlohmann_json::nlohmann_json)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_compile_definitions(${target} PRIVATE
    LYAPKIT_BIN="$<TARGET_FILE:lyapkit>" LYAPKIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests
    CROSSCOMPILING_EMULATOR "${lyapkit_test_launcher}")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${layer})
endforeach()

# The explorer's server tests talk HTTP to `lyapkit serve` (cpp-httplib's client).
foreach(target apps_cli_serve_test apps_serve_load_test apps_serve_security_test)
  if(TARGET ${target})
    target_link_libraries(${target} PRIVATE PkgConfig::HTTPLIB Threads::Threads)
  endif()
endforeach()

# The explorer page end to end in Debian's chromium (tests/browser: playwright-core, installed by
# scripts/setup.sh with `npm ci`); the screenshot is build/explorer_screenshot.png.
# A layer of its own for LYAPKIT_TEST_LAYERS (the sanitizer build leaves it out).
if(NOT LYAPKIT_TEST_LAYERS OR "browser" IN_LIST LYAPKIT_TEST_LAYERS)
  find_program(NODE_EXECUTABLE node REQUIRED)
  add_test(NAME Browser.ExplorerPageAgreesWithTheCli
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/explorer_test.mjs
                   $<TARGET_FILE:lyapkit> ${CMAKE_BINARY_DIR})
  set_tests_properties(Browser.ExplorerPageAgreesWithTheCli PROPERTIES LABELS browser TIMEOUT 120
    ENVIRONMENT "${lyapkit_lsan_options}")
endif()

# find_package(lyapkit) from an outside project, after installing this build.
add_test(NAME Install.FindPackageFromAnOutsideProject
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/check.sh ${CMAKE_BINARY_DIR})
set_tests_properties(Install.FindPackageFromAnOutsideProject PROPERTIES LABELS install
  ENVIRONMENT "${lyapkit_lsan_options}")

# The certificate's independent replay evaluates every leaf with MPFI (not Arb).
if(TARGET solvers_certify_replay_test)
  find_library(MPFI_LIBRARY mpfi REQUIRED)
  target_link_libraries(solvers_certify_replay_test PRIVATE ${MPFI_LIBRARY} ${MPFR_LIBRARY} ${GMP_LIBRARY})
endif()
# The Python module against the CLI (tests/python, pytest), when the module is built.
if(TARGET lyapkit_python)
  add_test(NAME Python.BindingsEqualTheCli
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.BindingsEqualTheCli PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;LYAPKIT_BIN=$<TARGET_FILE:lyapkit>;${lyapkit_lsan_options}")
endif()

# The notebooks (notebooks/*.ipynb) execute and export with their figures (Debian's nbconvert,
# nbclient, ipykernel and matplotlib, installed by scripts/setup.sh). CI runs it with the suite;
# the timeout is issue 12's budget for the export: under 3 minutes on 2 cores.
if(TARGET lyapkit_python)
  add_test(NAME Notebooks.ExportRunsAndHoldsFigures
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/notebooks/check_export.py
                   ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/notebooks_export)
  set_tests_properties(Notebooks.ExportRunsAndHoldsFigures PROPERTIES LABELS python
    TIMEOUT 180 ENVIRONMENT "${lyapkit_lsan_options}")
endif()
