# A project of a user of loopdyn: finds the installed package and links loopdyn::loopdyn
# (tests/consumer/run.sh installs loopdyn into a temporary prefix, configures, builds and runs it).
cmake_minimum_required(VERSION 3.20)
project(loopdyn_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(loopdyn 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE loopdyn::loopdyn)
