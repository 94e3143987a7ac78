# A consumer of the installed package (fmt's find-package test): find_package(wip) and link.
cmake_minimum_required(VERSION 3.18)
project(wip_consumer CXX)
find_package(wip REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE wip::wip)
