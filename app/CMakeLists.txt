# SPDX-License-Identifier: MIT
add_executable(seedlings-cli cli_main.cpp cli_commands.cpp)
target_link_libraries(seedlings-cli PRIVATE seedlings_engine CLI11::CLI11)
