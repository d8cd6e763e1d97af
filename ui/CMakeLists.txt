# SPDX-License-Identifier: MIT
# seedlings_ui: ImGui panels that edit engine value types (no GL here; views live in app/).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
file(GLOB ui_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(seedlings_ui STATIC ${ui_sources})
target_include_directories(seedlings_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(seedlings_ui PUBLIC seedlings_engine PkgConfig::IMGUI ${CMAKE_DL_LIBS})
# ui/item_record.cpp hooks ImGui::ItemAdd and ImGuiWindow::GetID (duplicate-ID check, widget dump).
target_link_options(seedlings_ui PUBLIC "LINKER:--wrap=_ZN5ImGui7ItemAddERK6ImRectjPS1_i"
                    "LINKER:--wrap=_ZN11ImGuiWindow5GetIDEPKcS1_" "LINKER:--wrap=_ZN5ImGui6PushIDEPKc")
