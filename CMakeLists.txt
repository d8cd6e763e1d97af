# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(seedlings VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

option(SEEDLINGS_SANITIZE "Build with ASan + UBSan" OFF)
if(SEEDLINGS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

option(SEEDLINGS_TSAN "Build with ThreadSanitizer (scripts/tsan.sh)" OFF)
if(SEEDLINGS_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc videoio)
find_package(CLI11 REQUIRED)
find_package(hwy REQUIRED)  # Google Highway: the compositor's SIMD loop, dispatched at run time
# ITK's modules, one list for the engine and for the fuzz tree's copy of the engine (a module
# missing from one of them links in the other and fails only there).
set(SEEDLINGS_ITK_COMPONENTS ITKCommon ITKIOImageBase ITKIONIFTI ITKIONRRD ITKIOMeta ITKIOGDCM
    ITKGDCM ITKIOMINC)

enable_testing()
add_subdirectory(engine)
add_subdirectory(ui)
add_subdirectory(app)
add_subdirectory(tests)
add_subdirectory(bench)

# libFuzzer targets (clang only, a separate build tree): see tests/fuzz/CMakeLists.txt.
option(SEEDLINGS_FUZZ "Build the libFuzzer targets under tests/fuzz (needs clang)" OFF)
if(SEEDLINGS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
