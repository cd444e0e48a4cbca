# An outside program, built against an installed Vision Workbench.
cmake_minimum_required(VERSION 3.22)
project(vw_consumer LANGUAGES CXX)
find_package(VisionWorkbench 3 REQUIRED COMPONENTS Core Math Image)
add_executable(vw_consumer main.cc)
target_link_libraries(vw_consumer PRIVATE VisionWorkbench::vw)
