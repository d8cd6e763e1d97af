# SPDX-License-Identifier: MIT
# Benchmarks against other libraries, kept out of engine/: grow_vs_itk times plain growth
# (Growth::advance) beside ITK's ConnectedThresholdImageFilter on the same region.
find_package(ITK 5.2 REQUIRED COMPONENTS ITKCommon ITKRegionGrowing)
add_executable(grow_vs_itk grow_vs_itk.cpp)
target_include_directories(grow_vs_itk PRIVATE ${ITK_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR})
target_link_libraries(grow_vs_itk PRIVATE seedlings_engine ${ITK_LIBRARIES})

# The compositor's whole-image loop alone (tuning; see the file's head).
add_executable(compositor_loop compositor_loop.cpp)
target_include_directories(compositor_loop PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(compositor_loop PRIVATE seedlings_engine)
add_test(NAME compositor_loop_runs COMMAND compositor_loop ${PROJECT_SOURCE_DIR}/assets/sessions/phantom.json --repeats 3)
set_tests_properties(compositor_loop_runs PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "opaque +median [0-9.]+ ms.*visited [1-9]")
