# A separate project that uses an installed clutchopt through find_package.
cmake_minimum_required(VERSION 3.25)
project(clutchopt_package_consumer LANGUAGES CXX)
find_package(clutchopt REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE clutchopt::model)
