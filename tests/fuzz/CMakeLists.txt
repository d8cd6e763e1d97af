# SPDX-License-Identifier: MIT
# libFuzzer targets. Configure a separate tree with clang:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DSEEDLINGS_FUZZ=ON
# and build only the fuzz_* targets (scripts/fuzz.sh does both).
# Debian's ITK 5.2 headers refuse clang ("Unsupported compiler" in itk_compiler_detection.h), so
# volume_io_itk.cpp is compiled here by g++ with ASan+UBSan but without coverage: the fuzzer
# gets no feedback from inside the ITK boundary, only from our .den/raw/session code and the
# rest of the engine. ITK's own libraries are Debian's, uninstrumented.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SEEDLINGS_FUZZ needs clang: CC=clang CXX=clang++ cmake -DSEEDLINGS_FUZZ=ON")
endif()
find_package(ITK 5.2 REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIONIFTI ITKIONRRD ITKIOMeta
             ITKIOGDCM)
find_program(SEEDLINGS_GXX NAMES g++-12 g++ REQUIRED)

set(seed_san -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
set(itk_obj ${CMAKE_CURRENT_BINARY_DIR}/volume_io_itk_gxx.o)
set(itk_includes)
foreach(dir ${ITK_INCLUDE_DIRS})
  list(APPEND itk_includes -I${dir})
endforeach()
add_custom_command(
  OUTPUT ${itk_obj}
  COMMAND ${SEEDLINGS_GXX} -std=c++20 -O1 -g -fPIC ${seed_san} ${itk_includes}
          -I${PROJECT_SOURCE_DIR} -MD -MF ${itk_obj}.d
          -c ${PROJECT_SOURCE_DIR}/engine/volume_io_itk.cpp -o ${itk_obj}
  DEPENDS ${PROJECT_SOURCE_DIR}/engine/volume_io_itk.cpp
  DEPFILE ${itk_obj}.d
  COMMENT "g++ (ASan+UBSan, no coverage): engine/volume_io_itk.cpp"
  VERBATIM)

# The engine again, with coverage for libFuzzer and ASan+UBSan.
file(GLOB fuzz_engine_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/*.cpp)
list(REMOVE_ITEM fuzz_engine_sources ${PROJECT_SOURCE_DIR}/engine/volume_io_itk.cpp)
add_library(seedlings_fuzz_engine STATIC ${fuzz_engine_sources} ${itk_obj})
target_include_directories(seedlings_fuzz_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(seedlings_fuzz_engine PRIVATE -fsanitize=fuzzer-no-link ${seed_san} -g -O1)
target_link_options(seedlings_fuzz_engine INTERFACE ${seed_san})
target_link_libraries(seedlings_fuzz_engine
  PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads ${OpenCV_LIBS} ${ITK_LIBRARIES})

foreach(name volume raw session)
  add_executable(fuzz_${name} ${name}_fuzz.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${seed_san} -g -O1)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE seedlings_fuzz_engine)
endforeach()

# Writes the seed corpora with the engine's own writers (scripts/fuzz.sh --seeds).
add_executable(fuzz_make_seeds make_seeds.cpp)
target_compile_options(fuzz_make_seeds PRIVATE ${seed_san} -g -O1)
target_link_libraries(fuzz_make_seeds PRIVATE seedlings_fuzz_engine)
