file(GLOB lyapkit_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
# `lyapkit serve` (apps/explorer): the HTTP server on Debian's cpp-httplib, confined to that
# folder; the page it serves is apps/explorer/static and vendor (installed to share/lyapkit).
file(GLOB lyapkit_explorer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/explorer/*.cpp)
add_executable(lyapkit ${lyapkit_cli_sources} ${lyapkit_explorer_sources})
target_link_libraries(lyapkit PRIVATE lyapkit::solvers CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
                      PkgConfig::HTTPLIB Threads::Threads)
target_compile_definitions(lyapkit PRIVATE LYAPKIT_EXPLORER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/explorer")

# The Python module (LYAPKIT_BUILD_PYTHON; top-level CMakeLists.txt finds Python and pybind11).
if(LYAPKIT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(LYAPKIT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cpp)
  foreach(src ${bench_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE lyapkit::solvers benchmark::benchmark_main)
    # networks/ and models/ (apps/bench/fixtures.h)
    target_compile_definitions(${name} PRIVATE LYAPKIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endforeach()
  # /api/zubov of a `lyapkit serve` child process.
  target_link_libraries(explorer_bench PRIVATE PkgConfig::HTTPLIB Threads::Threads)
  target_compile_definitions(explorer_bench PRIVATE LYAPKIT_BIN="$<TARGET_FILE:lyapkit>")
  add_dependencies(explorer_bench lyapkit)
endif()

# Evaluator headers written at build time by `lyapkit codegen` (SPEC §7), for the example
# controller and the codegen benchmark:
# lyapkit_generate_evaluator(OUTVAR NAME LANG PRECISION SCHEME [EXTRA CODEGEN OPTIONS...]).
set(lyapkit_generated_evaluators ${CMAKE_BINARY_DIR}/generated/evaluators)
function(lyapkit_generate_evaluator outvar name lang precision scheme)
  set(header ${lyapkit_generated_evaluators}/${name}.h)
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${lyapkit_generated_evaluators}
    COMMAND $<TARGET_FILE:lyapkit> codegen --method zubov --degree 16 --phi 1,0,0.05
            --lang ${lang} --precision ${precision} --scheme ${scheme} --name ${name}
            --out ${header} ${ARGN}
    DEPENDS lyapkit
    COMMENT "lyapkit codegen: ${name}.h (Zubov M = 16, ${lang}, ${precision}, ${scheme} ${ARGN})"
    VERBATIM)
  set(${outvar} ${header} PARENT_SCOPE)
endfunction()

lyapkit_generate_evaluator(example_header lyapkit_v cpp double horner2)
add_executable(lyapkit_example_controller example_controller/main.cpp ${example_header})
target_include_directories(lyapkit_example_controller PRIVATE ${lyapkit_generated_evaluators})

if(TARGET codegen_bench)
  lyapkit_generate_evaluator(bench_double_header lkbench_d cpp double horner2)
  lyapkit_generate_evaluator(bench_float_header lkbench_f cpp float horner2)
  lyapkit_generate_evaluator(bench_horner_header lkbench_h cpp double horner)
  lyapkit_generate_evaluator(bench_sampled_header lkbench_s cpp double horner2 --uncertified)
  target_sources(codegen_bench PRIVATE ${bench_double_header} ${bench_float_header}
                 ${bench_horner_header} ${bench_sampled_header})
  target_include_directories(codegen_bench PRIVATE ${lyapkit_generated_evaluators})
  target_compile_options(codegen_bench PRIVATE -march=native)  # the header as built for this CPU
endif()
