# SPDX-License-Identifier: MIT
# Benchmarks against other libraries, kept out of engine/: grow_vs_itk times plain growth
# (Growth::advance) beside ITK's ConnectedThresholdImageFilter on the same region.
find_package(ITK 5.2 REQUIRED COMPONENTS ITKCommon ITKRegionGrowing)
add_executable(grow_vs_itk grow_vs_itk.cpp)
target_include_directories(grow_vs_itk PRIVATE ${ITK_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR})
target_link_libraries(grow_vs_itk PRIVATE seedlings_engine ${ITK_LIBRARIES})
