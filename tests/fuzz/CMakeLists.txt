# SPDX-License-Identifier: MIT
# libFuzzer targets. Configure a separate tree with clang:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DSEEDLINGS_FUZZ=ON
# and build only the fuzz_* targets (scripts/fuzz.sh does both).
# Debian's ITK 5.2 headers refuse clang: itk_compiler_detection.h knows only GNU ("Unsupported
# compiler"). Clang is GNU-compatible, so engine/io/volume_io_itk.cpp is compiled here with
# __clang__ undefined and a GNU version that ITK accepts (10.2: glibc 2.36 uses GCC 11's
# malloc(deallocator) attribute, which clang lacks, from 11 on); so is volume_io_itk_write.cpp. That file then gets coverage
# like the rest: the fuzzer sees which branches of our ITK glue an input reaches. ITK's own
# libraries are Debian's, uninstrumented.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SEEDLINGS_FUZZ needs clang: CC=clang CXX=clang++ cmake -DSEEDLINGS_FUZZ=ON")
endif()
find_package(ITK 5.2 REQUIRED COMPONENTS ${SEEDLINGS_ITK_COMPONENTS})
find_package(hwy REQUIRED)

set(seed_san -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
# The engine again, with coverage for libFuzzer and ASan+UBSan.
file(GLOB_RECURSE fuzz_engine_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/*.cpp)
# ITK_INCLUDE_DIRS holds /usr/include too; as an -I it would break libstdc++'s #include_next.
set(itk_includes ${ITK_INCLUDE_DIRS})
list(REMOVE_ITEM itk_includes /usr/include)
# Every file of the ITK glue (engine/io/volume_io_itk*.cpp: reader, NIfTI header, writer, DICOM).
file(GLOB itk_glue CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/io/volume_io_itk*.cpp)
set_source_files_properties(${itk_glue} PROPERTIES
  COMPILE_OPTIONS "-U__clang__;-fgnuc-version=10.2.0;-Wno-unknown-warning-option;-Wno-builtin-macro-redefined"
  INCLUDE_DIRECTORIES "${itk_includes}")
add_library(seedlings_fuzz_engine STATIC ${fuzz_engine_sources})
target_include_directories(seedlings_fuzz_engine PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/engine/generated)
target_compile_options(seedlings_fuzz_engine PRIVATE -fsanitize=fuzzer-no-link ${seed_san} -g -O1)
target_link_options(seedlings_fuzz_engine INTERFACE ${seed_san})
target_link_libraries(seedlings_fuzz_engine
  PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads hwy::hwy ${OpenCV_LIBS} ${ITK_LIBRARIES})
set_source_files_properties(${PROJECT_SOURCE_DIR}/engine/render/compositor_simd.cpp
                            ${PROJECT_SOURCE_DIR}/engine/render/ray_values_simd.cpp PROPERTIES COMPILE_OPTIONS
                            -ffp-contract=off)

foreach(name volume raw session tf_preset nifti_family)
  add_executable(fuzz_${name} ${name}_fuzz.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${seed_san} -g -O1)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE seedlings_fuzz_engine)
endforeach()
# The workbench's script parser: pure and header-only below it, so it needs only its own file
# from app/ (not the engine).
add_executable(fuzz_gui_script gui_script_fuzz.cpp ${PROJECT_SOURCE_DIR}/app/gui_script_parse.cpp)
target_include_directories(fuzz_gui_script PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(fuzz_gui_script PRIVATE -fsanitize=fuzzer ${seed_san} -g -O1)
target_link_options(fuzz_gui_script PRIVATE -fsanitize=fuzzer ${seed_san})

# Writes the seed corpora with the engine's own writers (scripts/fuzz.sh --seeds).
add_executable(fuzz_make_seeds make_seeds.cpp)
target_compile_options(fuzz_make_seeds PRIVATE ${seed_san} -g -O1)
target_link_libraries(fuzz_make_seeds PRIVATE seedlings_fuzz_engine)
