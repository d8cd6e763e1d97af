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

# The Python Xvfb tests (scripts/*_test.py, scripts/gui_monkey.py): the workbench binary and
# any further arguments, label gui, skipped (77) when a tool or a module is missing.
find_package(Python3 COMPONENTS Interpreter)
function(seedlings_python_gui_test name script timeout)
  if(TARGET seedlings AND Python3_Interpreter_FOUND)
    add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/${script}
                                  --seedlings $<TARGET_FILE:seedlings> ${ARGN})
    set_tests_properties(${name} PROPERTIES LABELS gui TIMEOUT ${timeout} SKIP_RETURN_CODE 77)
  endif()
endfunction()
set(seedlings_cli --cli $<TARGET_FILE:seedlings-cli>)

# The File menu with real X input: the open dialog, mask export (read back by nibabel), the
# screenshot against seedlings-cli render, Save as onto a read-only folder, drops (a script hook).
# Real drops go through the XDND protocol (xdotool sends none): a small Xlib drag source.
set(seedlings_xdnd)
if(TARGET seedlings)
  find_package(X11)
  if(X11_FOUND)
    add_executable(xdnd_drop ${PROJECT_SOURCE_DIR}/tests/tools/xdnd_drop.cpp)
    target_link_libraries(xdnd_drop PRIVATE X11::X11)
    set(seedlings_xdnd --xdnd $<TARGET_FILE:xdnd_drop>)
  endif()
endif()
seedlings_python_gui_test(gui_files gui_files_test.py 240 ${seedlings_cli} ${seedlings_xdnd})

# The live image while the cache builds (scripts/gui_preview_test.py): a slowed build's
# progressive image against seedlings-cli render, the final image, and cancel with the real mouse.
seedlings_python_gui_test(gui_preview gui_preview_test.py 180 ${seedlings_cli})

# A new user's first session on ch2 with real input: open by the dialog, window/level, plant in
# white matter, material from the seed, grow, side by side, export the mask, undo a TF switch
# (scripts/gui_first_session_test.py; skipped without mricron-data or nibabel).
seedlings_python_gui_test(gui_first_session gui_first_session_test.py 900 ${seedlings_cli})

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
seedlings_python_gui_test(gui_monkey gui_monkey.py 300 ${seedlings_cli} --budget 120 --min-coverage 0.85)
seedlings_python_gui_test(gui_monkey_random gui_monkey.py 540 ${seedlings_cli} --budget 170 --random 180 --seed 1
                          --min-coverage 0.85)
if(TEST gui_monkey)
  # Both assert frame times (no frame over 1 s), so they run alone: beside another test on
  # 2 cores, llvmpipe and the worker starve (a 1.4 s frame after a distance-range drag, with
  # a fuzz run and a ctest job beside it).
  set_tests_properties(gui_monkey gui_monkey_random PROPERTIES RUN_SERIAL TRUE)
  set_tests_properties(gui_monkey_random PROPERTIES LABELS "gui;slow")
endif()

# Docking with real X input (scripts/gui_dock_test.py): panels dragged onto the other column,
# above a panel and onto one as a tab, hidden from the View menu, the layout kept over restarts,
# Reset layout; old and broken layout files.
seedlings_python_gui_test(gui_dock gui_dock_test.py 240)
