# find_package(lyapkit) support: re-finds the public dependencies, then loads the targets
# lyapkit::core, lyapkit::symbolic, lyapkit::solvers (the same names as in the build tree).
include(CMakeFindDependencyMacro)
find_dependency(PkgConfig)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac cln)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
find_dependency(Eigen3 3.4 NO_MODULE)
find_dependency(Boost 1.74)
find_dependency(tomlplusplus)
find_dependency(fmt)
find_dependency(nlohmann_json 3.10)
include(${CMAKE_CURRENT_LIST_DIR}/lyapkitTargets.cmake)
