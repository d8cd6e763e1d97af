# SPDX-License-Identifier: MIT
add_executable(seedlings-cli cli_main.cpp cli_commands.cpp)
target_link_libraries(seedlings-cli PRIVATE seedlings_engine CLI11::CLI11)

# The seedlings workbench (GLFW + OpenGL 3.3 core + Dear ImGui).
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED)
file(GLOB seedlings_gui_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/workbench*.cpp)
add_executable(seedlings ${seedlings_gui_sources})
target_link_libraries(seedlings PRIVATE seedlings_ui glfw OpenGL::GL CLI11::CLI11 ${CMAKE_DL_LIBS} Threads::Threads)
