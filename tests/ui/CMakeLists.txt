# SPDX-License-Identifier: MIT
# Headless panel tests (label unit) and the Xvfb workbench test (label gui).
add_executable(ui_tests ui_panels_test.cpp ui_item_check_test.cpp window_level_panel_test.cpp file_browser_test.cpp
               recent_files_test.cpp dock_layout_test.cpp dock_view_test.cpp)
target_link_libraries(ui_tests PRIVATE seedlings_ui GTest::gtest_main)
gtest_discover_tests(ui_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The shell Xvfb tests (scripts/*.sh, scripts/gui_xvfb.sh): each gets the two binaries, label
# gui, skipped (77) when a tool is missing.
function(seedlings_shell_gui_test name script timeout)
  if(TARGET seedlings)
    add_test(NAME ${name}
             COMMAND ${CMAKE_COMMAND} -E env SEEDLINGS=$<TARGET_FILE:seedlings>
                     SEEDLINGS_CLI=$<TARGET_FILE:seedlings-cli> bash ${PROJECT_SOURCE_DIR}/scripts/${script})
    set_tests_properties(${name} PROPERTIES LABELS gui TIMEOUT ${timeout} SKIP_RETURN_CODE 77)
  endif()
endfunction()

seedlings_shell_gui_test(gui_workbench gui_test.sh 300)
# Undo and redo with real Ctrl+Z / Ctrl+Shift+Z (xdotool).
seedlings_shell_gui_test(gui_undo gui_undo_test.sh 300)
# The slice views: right-drag window/level, click to place the seed, wheel, zoom, pan.
seedlings_shell_gui_test(gui_slices gui_slices_test.sh 120)
# A cut plane of any orientation: the Matte panel's plane controls and the picker's handle.
seedlings_shell_gui_test(gui_cut_plane gui_cut_plane_test.sh 300)
# The live image's hover readout with the real mouse over the analytic sphere.
seedlings_shell_gui_test(gui_hover gui_hover_test.sh 150)
# The frame slider of a 4-D dataset, pressed with xdotool.
seedlings_shell_gui_test(gui_frames gui_frame_test.sh 240)
# ParaView presets in the workbench: --tf, the TF panel's import and export.
seedlings_shell_gui_test(gui_tf_presets gui_tf_test.sh 90)

# The File menu with real X input: the open dialog, mask export (read back by nibabel), the
# screenshot against seedlings-cli render, Save as onto a read-only folder, drops (a script hook).
if(TARGET seedlings)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    # Real drops through the XDND protocol (xdotool sends none): a small Xlib drag source.
    find_package(X11)
    set(seedlings_xdnd)
    if(X11_FOUND)
      add_executable(xdnd_drop ${PROJECT_SOURCE_DIR}/tests/tools/xdnd_drop.cpp)
      target_link_libraries(xdnd_drop PRIVATE X11::X11)
      set(seedlings_xdnd --xdnd $<TARGET_FILE:xdnd_drop>)
    endif()
    add_test(NAME gui_files
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/gui_files_test.py
                     --seedlings $<TARGET_FILE:seedlings> --cli $<TARGET_FILE:seedlings-cli> ${seedlings_xdnd})
    set_tests_properties(gui_files PROPERTIES LABELS gui TIMEOUT 240 SKIP_RETURN_CODE 77)
  endif()
endif()

# The live image while the cache builds (scripts/gui_preview_test.py): a slowed build's
# progressive image against seedlings-cli render, the final image, and cancel with the real mouse.
if(TARGET seedlings AND Python3_EXECUTABLE)
  add_test(NAME gui_preview
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/gui_preview_test.py
                   --seedlings $<TARGET_FILE:seedlings> --cli $<TARGET_FILE:seedlings-cli>)
  set_tests_properties(gui_preview PROPERTIES LABELS gui TIMEOUT 180 SKIP_RETURN_CODE 77)
endif()

# A new user's first session on ch2 with real input: open by the dialog, window/level, plant in
# white matter, material from the seed, grow, side by side, export the mask, undo a TF switch
# (scripts/gui_first_session_test.py; skipped without mricron-data or nibabel).
if(TARGET seedlings AND Python3_EXECUTABLE)
  add_test(NAME gui_first_session
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/gui_first_session_test.py
                   --seedlings $<TARGET_FILE:seedlings> --cli $<TARGET_FILE:seedlings-cli>)
  set_tests_properties(gui_first_session PROPERTIES LABELS gui TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()

# Without a display the workbench says so in one sentence (not a raw "glfw error 65544").
if(TARGET seedlings)
  add_test(NAME gui_without_display
           COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY $<TARGET_FILE:seedlings> slab)
  set_tests_properties(gui_without_display PROPERTIES LABELS unit
                       PASS_REGULAR_EXPRESSION "seedlings: no display \\(DISPLAY is not set\\)"
                       FAIL_REGULAR_EXPRESSION "glfw error")
endif()

# The monkey (scripts/gui_monkey.py): every widget it sees clicked (at least 85% of them, popups
# reopened for their other items), the wide ones dragged, ctrl+clicked and typed into
# with real X input; the slow one has a longer every-widget pass and three minutes of random input (fixed seed).
if(TARGET seedlings)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME gui_monkey
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/gui_monkey.py
                     --seedlings $<TARGET_FILE:seedlings> --cli $<TARGET_FILE:seedlings-cli> --budget 120
                     --min-coverage 0.85)
    # Both assert frame times (no frame over 1 s), so they run alone: beside another test on
    # 2 cores, llvmpipe and the worker starve (a 1.4 s frame after a distance-range drag, with
    # a fuzz run and a ctest job beside it).
    set_tests_properties(gui_monkey PROPERTIES LABELS gui TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
    add_test(NAME gui_monkey_random
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/gui_monkey.py
                     --seedlings $<TARGET_FILE:seedlings> --cli $<TARGET_FILE:seedlings-cli> --budget 170
                     --random 180 --seed 1 --min-coverage 0.85)
    set_tests_properties(gui_monkey_random PROPERTIES LABELS "gui;slow" TIMEOUT 540 SKIP_RETURN_CODE 77
                         RUN_SERIAL TRUE)
  endif()
endif()

# Docking with real X input (scripts/gui_dock_test.py): panels dragged onto the other column,
# above a panel and onto one as a tab, hidden from the View menu, the layout kept over restarts,
# Reset layout; old and broken layout files.
if(TARGET seedlings)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME gui_dock COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/gui_dock_test.py --seedlings
                                   $<TARGET_FILE:seedlings>)
    set_tests_properties(gui_dock PROPERTIES LABELS gui TIMEOUT 240 SKIP_RETURN_CODE 77)
  endif()
endif()
