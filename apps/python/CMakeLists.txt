# The Python module `lyapkit` (pybind11), written to BUILD/python so that
# PYTHONPATH=BUILD/python python3 -c "import lyapkit" finds it. One binding file per concept.
pybind11_add_module(lyapkit_python MODULE module.cpp types.cpp arguments.cpp interrupt.cpp
  model.cpp model_file.cpp cct.cpp sd.cpp zubov.cpp ablm.cpp codegen.cpp atrm.cpp certify.cpp
  simulate.cpp)
set_target_properties(lyapkit_python PROPERTIES OUTPUT_NAME lyapkit
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(lyapkit_python PRIVATE lyapkit::solvers fmt::fmt)
