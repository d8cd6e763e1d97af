# SPDX-License-Identifier: MIT
file(GLOB seedlings_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.cpp)
add_executable(seedlings-cli ${seedlings_cli_sources})
target_link_libraries(seedlings-cli PRIVATE seedlings_engine CLI11::CLI11)
# --version: the project version, and `git describe` of the tree at configure time when it is a
# git checkout (a tarball build says only the version).
set(seedlings_version ${PROJECT_VERSION})
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --tags --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE seedlings_git
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE seedlings_git_rc)
  if(seedlings_git_rc EQUAL 0 AND seedlings_git)
    set(seedlings_version "${PROJECT_VERSION} (git ${seedlings_git})")
  endif()
endif()
set_source_files_properties(cli_main.cpp PROPERTIES COMPILE_DEFINITIONS "SEEDLINGS_VERSION=\"${seedlings_version}\"")

# The seedlings workbench (GLFW + OpenGL 3.3 core + Dear ImGui).
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED)
file(GLOB seedlings_gui_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/workbench*.cpp)
add_executable(seedlings ${seedlings_gui_sources})
target_link_libraries(seedlings PRIVATE seedlings_ui glfw OpenGL::GL CLI11::CLI11 ${CMAKE_DL_LIBS} Threads::Threads)
