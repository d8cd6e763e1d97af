# SPDX-License-Identifier: MIT
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB engine_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/engine/*_test.cpp)
add_executable(engine_tests ${engine_tests})
target_link_libraries(engine_tests PRIVATE seedlings_engine GTest::gtest_main)
target_compile_definitions(engine_tests PRIVATE SEEDLINGS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(engine_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The command line, run as a user runs it (the seedlings-cli binary in a folder per test).
file(GLOB app_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*_test.cpp)
add_executable(app_tests ${app_tests} ${PROJECT_SOURCE_DIR}/app/gui_script_parse.cpp)
target_link_libraries(app_tests PRIVATE seedlings_engine GTest::gtest_main)
target_compile_definitions(app_tests PRIVATE
  SEEDLINGS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SEEDLINGS_CLI="$<TARGET_FILE:seedlings-cli>")
add_dependencies(app_tests seedlings-cli)
gtest_discover_tests(app_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
add_subdirectory(ui)

# House style: every C++ file is as .clang-format writes it (scripts/format.sh applies it).
add_test(NAME format_check COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/format.sh --check)
set_tests_properties(format_check PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

# A real single-node Slurm on localhost running scripts/slurm-tune.sh (docs/cluster.md); skipped
# (exit 77, reason printed) only where Slurm cannot run. Serial: it wants both cores.
add_test(NAME slurm_tune COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cluster/slurm_tune_test.sh
         $<TARGET_FILE:seedlings-cli>)
set_tests_properties(slurm_tune PROPERTIES LABELS "cluster;slow" SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)

# The public corpus: python3-nibabel's test data, read by seedlings-cli and compared with nibabel
# (tests/nibabel_corpus.py). Debian's python3 first: a pyenv shim ahead on PATH lacks nibabel.
find_program(SEEDLINGS_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SEEDLINGS_DEBIAN_PYTHON3)
  find_program(SEEDLINGS_DEBIAN_PYTHON3 python3)
endif()
if(SEEDLINGS_DEBIAN_PYTHON3)
  add_test(NAME nibabel_corpus
           COMMAND ${SEEDLINGS_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/nibabel_corpus.py
                   $<TARGET_FILE:seedlings-cli> ${CMAKE_CURRENT_BINARY_DIR}/nibabel_corpus)
  set_tests_properties(nibabel_corpus PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
