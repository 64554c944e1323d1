# An outside project using the installed lyapkit through find_package (run by check.sh).
cmake_minimum_required(VERSION 3.20)
project(outside CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(lyapkit REQUIRED)
add_executable(outside main.cpp)
target_link_libraries(outside PRIVATE lyapkit::solvers)
