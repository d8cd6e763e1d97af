# SPDX-License-Identifier: MIT
# ITK stays behind the IO boundary: only io/volume_io_itk{,_nifti,_write,_dicom}.cpp see its headers.
# Folders are the stages of the data flow (docs/design.md): base -> io -> render -> grow -> scene
# -> studies; each uses only the folders before it.
find_package(ITK 5.2 REQUIRED COMPONENTS ${SEEDLINGS_ITK_COMPONENTS})
add_library(seedlings_itk_io OBJECT io/volume_io_itk.cpp io/volume_io_itk_nifti.cpp io/volume_io_itk_write.cpp
            io/volume_io_itk_dicom.cpp)
target_include_directories(seedlings_itk_io PRIVATE ${ITK_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR})
target_link_libraries(seedlings_itk_io PRIVATE glm::glm)
set_target_properties(seedlings_itk_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB_RECURSE engine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM engine_sources ${CMAKE_CURRENT_SOURCE_DIR}/io/volume_io_itk.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/io/volume_io_itk_nifti.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/volume_io_itk_write.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/io/volume_io_itk_dicom.cpp)
add_library(seedlings_engine STATIC ${engine_sources} $<TARGET_OBJECTS:seedlings_itk_io>)
target_include_directories(seedlings_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(seedlings_engine
  PUBLIC glm::glm nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE hwy::hwy ${OpenCV_LIBS} ${ITK_LIBRARIES} gdcmCommon gdcmMSFF)  # gdcm::Trace, Reader, IPPSorter (io/volume_io_itk_dicom.cpp)

# The alias "phantom" is the shipped phantom session, compiled in (engine/scene/dataset.cpp).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/assets/sessions/phantom.json)
file(READ ${PROJECT_SOURCE_DIR}/assets/sessions/phantom.json SEEDLINGS_PHANTOM_SESSION)
configure_file(scene/builtin_sessions.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/engine/scene/builtin_sessions.h @ONLY)
target_include_directories(seedlings_engine PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)

# The SIMD loops (and the compositor's F16C loop) are compiled once per target; none may fuse a multiply and an add that the
# scalar path keeps apart (the paths are bit-identical, tests/engine/compositor_simd_test.cpp).
set_source_files_properties(render/compositor.cpp render/compositor_f16c.cpp render/compositor_simd.cpp render/ray_values_simd.cpp PROPERTIES COMPILE_OPTIONS
                            -ffp-contract=off)
