# SPDX-License-Identifier: MIT
file(GLOB seedlings_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.cpp)
add_executable(seedlings-cli ${seedlings_cli_sources})
target_link_libraries(seedlings-cli PRIVATE seedlings_engine CLI11::CLI11)

# The seedlings workbench (GLFW + OpenGL 3.3 core + Dear ImGui).
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED)
file(GLOB seedlings_gui_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/workbench*.cpp)
add_executable(seedlings ${seedlings_gui_sources})
target_link_libraries(seedlings PRIVATE seedlings_ui glfw OpenGL::GL CLI11::CLI11 ${CMAKE_DL_LIBS} Threads::Threads)
