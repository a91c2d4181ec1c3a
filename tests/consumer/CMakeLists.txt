# tests/consumer — a project outside vcm's tree that uses an installed vcm the documented way
# (scripts/check_install.sh builds and runs it against a temporary install prefix):
#   cmake -S tests/consumer -B build-consumer -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-consumer
cmake_minimum_required(VERSION 3.22)
project(vcm_consumer LANGUAGES CXX)

find_package(vcm 0.1 REQUIRED)

add_executable(app main.cpp)
target_link_libraries(app PRIVATE vcm::vcm)  # C++20, the include directory and Eigen come with it
