// SPDX-License-Identifier: MIT
// seedlings: the GLFW + OpenGL 3.3 core + Dear ImGui workbench. Loop as in Dear ImGui's
// example_glfw_opengl3: poll, skip when iconified, NewFrame x3, panels, Render, draw, swap.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <CLI/CLI.hpp>

#include "app/gui_app.h"
#include "ui/item_record.h"

namespace {

// Undo and redo shortcuts, caught in GLFW's key callback (chained after ImGui's): ImGui 1.86
// reads key state once a frame, so a tap shorter than a frame (llvmpipe frames take 40-80 ms)
// would be lost. Main thread only.
GLFWkeyfun imguiKeyCallback = nullptr;
std::vector<bool> pendingUndo;      // true: redo
std::vector<char> pendingFileKeys;  // Ctrl+O 'o', Ctrl+S 's', Ctrl+Shift+S 'S'

void keyCallback(GLFWwindow* window, int key, int scancode, int action, int mods) {
  if (imguiKeyCallback) imguiKeyCallback(window, key, scancode, action, mods);
  if (action != GLFW_PRESS || !(mods & GLFW_MOD_CONTROL)) return;
  if (key == GLFW_KEY_Z) pendingUndo.push_back((mods & GLFW_MOD_SHIFT) != 0);
  if (key == GLFW_KEY_Y) pendingUndo.push_back(true);
  if (key == GLFW_KEY_O) pendingFileKeys.push_back('o');
  if (key == GLFW_KEY_S) pendingFileKeys.push_back((mods & GLFW_MOD_SHIFT) ? 'S' : 's');
}

// Paths dropped on the window, handed to the app after the poll (GLFW copies them only for the
// callback's duration). Main thread only.
std::vector<std::string> droppedPaths;

void dropCallback(GLFWwindow*, int count, const char** paths) {
  for (int i = 0; i < count; ++i) droppedPaths.emplace_back(paths[i]);
}

std::string& lastGlfwError() {
  static std::string text;
  return text;
}
bool glfwReady = false;  // set once glfwInit succeeded

// GLFW's messages are kept for the one clear sentence main prints; printed raw only after init.
void reportGlfwError(int code, const char* text) {
  lastGlfwError() = text ? text : "";
  if (glfwReady) std::fprintf(stderr, "seedlings: glfw error %d: %s\n", code, text);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"seedlings: volume seedlings workbench"};
  std::string input = "phantom", script, bench, dumpWidgets, frameLog, tf;
  std::vector<std::string> sets;
  int width = 1600, height = 1000;
  cli.add_option("input", input, "SESSION.json, a volume file, an alias or \"phantom\" (default)");
  cli.add_option("--script", script, "run scripted actions from FILE (tests)");
  cli.add_option("--bench-ui", bench,
                 "run a fixed TF drag, cache rebuild, grow, scrub (jumps over the timeline) and scrub_sweep (a slider "
                 "drag end -> 0 "
                 "-> end) on SESSION, print frame and image-update times as JSON, exit");
  cli.add_option("--set", sets, "session override /json/pointer=VALUE");
  std::string series;
  cli.add_option("--series", series, "a DICOM folder's series by UID (seedlings-cli info DIR lists them)");
  std::string frame;
  cli.add_option("--frame", frame, "a 4-D file's frame, 0-based, or mip (the maximum over frames)");
  cli.add_option("--tf", tf, "ParaView preset .json: its first preset becomes the active transfer function");
  cli.add_option("--window-width", width, "window width in pixels");
  cli.add_option("--window-height", height, "window height in pixels");
  cli.add_option("--dump-widgets", dumpWidgets,
                 "every third frame, write every visible ImGui item's ID, label and rectangle to FILE (JSON; GUI "
                 "tests); also turns on the duplicate-ID check");
  cli.add_option("--frame-log", frameLog, "append each frame's time in ms to FILE (GUI tests)");
  CLI11_PARSE(cli, argc, argv);
  if (!bench.empty()) input = bench;

  if (!series.empty()) sets.push_back("/dataset/series=\"" + series + "\"");
  if (!frame.empty()) sets.push_back("/dataset/frame=" + (frame == "mip" ? std::string("\"mip\"") : frame));
  std::vector<seed::NamedTransferFunction> presets;
  if (!tf.empty()) {
    auto read = seed::readParaViewPresets(tf);
    if (!read) {
      std::fprintf(stderr, "%s\n", read.error().message().c_str());
      return 2;
    }
    presets = std::move(*read);
  }
  auto wb = seed::gui::Workbench::open(input, sets, presets);
  if (!wb) {
    std::fprintf(stderr, "%s\n", wb.error().message().c_str());
    return 2;
  }
  std::vector<seed::gui::ScriptLine> lines;
  if (!script.empty()) {
    auto parsed = seed::gui::readScript(script);
    if (!parsed) {
      std::fprintf(stderr, "%s\n", parsed.error().message().c_str());
      return 2;
    }
    lines = std::move(*parsed);
  } else if (!bench.empty()) {
    lines = seed::gui::benchScript();
  }
  const bool scripted = !lines.empty();

  glfwSetErrorCallback(reportGlfwError);
  if (!glfwInit()) {
    // GLFW_PLATFORM_ERROR (65544) at init is, in practice, "no X display" (DISPLAY unset or unreachable).
    if (std::getenv("DISPLAY") == nullptr || *std::getenv("DISPLAY") == '\0')
      std::fprintf(stderr,
                   "seedlings: no display (DISPLAY is not set): the workbench needs a window. Run it on a "
                   "desktop, under xvfb-run, or use seedlings-cli for headless work.\n");
    else
      std::fprintf(stderr, "seedlings: cannot open the display %s (%s). Use seedlings-cli for headless work.\n",
                   std::getenv("DISPLAY"), lastGlfwError().c_str());
    return 1;
  }
  glfwReady = true;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  GLFWwindow* window = glfwCreateWindow(width, height, "Seedlings", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "seedlings: cannot create an OpenGL 3.3 core window: %s\n", lastGlfwError().c_str());
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(scripted ? 0 : 1);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the tiled layout is ours (layout.json)
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  imguiKeyCallback = glfwSetKeyCallback(window, keyCallback);
  glfwSetDropCallback(window, dropCallback);
  ImGui_ImplOpenGL3_Init("#version 330 core");
#ifdef NDEBUG
  const bool checkIds = !dumpWidgets.empty() || std::getenv("SEEDLINGS_CHECK_IDS") != nullptr;
#else
  const bool checkIds = true;  // debug builds: a duplicate ImGui ID aborts (ui/item_record.h)
#endif
  if (checkIds) seed::ui::startItemRecord(seed::ui::OnDuplicate::Abort);

  const std::filesystem::path layoutFile = seed::gui::configDir() / "layout.json";
  int exitCode = 0;
  {
    seed::gui::GuiApp app(std::move(*wb), seed::gui::loadLayout(layoutFile));
    if (scripted) app.setScript(std::move(lines), !bench.empty());
    if (!scripted) app.setLayoutFile(layoutFile);  // a test's or benchmark's moves are not kept
    app.setDumpFiles(dumpWidgets, frameLog);
    auto frameStart = std::chrono::steady_clock::now();
    std::string title = "Seedlings";
    while (!app.quit()) {
      glfwPollEvents();
      for (bool redo : pendingUndo) app.shortcutUndo(redo);
      pendingUndo.clear();
      for (char k : pendingFileKeys) app.shortcutFile(k);
      pendingFileKeys.clear();
      if (!droppedPaths.empty()) app.dropFiles(droppedPaths);
      droppedPaths.clear();
      if (glfwWindowShouldClose(window)) {  // the window's close button: asks about unsaved changes
        glfwSetWindowShouldClose(window, GLFW_FALSE);
        app.requestQuit();
      }
      if (!scripted && glfwGetWindowAttrib(window, GLFW_ICONIFIED)) {
        glfwWaitEventsTimeout(0.05);
        continue;
      }
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      app.injectInput();
      ImGui::NewFrame();
      app.draw();
      ImGui::Render();
      int w = 0, h = 0;
      glfwGetFramebufferSize(window, &w, &h);
      glViewport(0, 0, w, h);
      glClearColor(0.1f, 0.1f, 0.12f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      app.afterRender(w, h);
      if (app.windowTitle() != title) glfwSetWindowTitle(window, (title = app.windowTitle()).c_str());
      glfwSwapBuffers(window);
      // At most ~60 frames/s (Xvfb has no vsync), so a test's GUI does not starve the worker.
      if (bench.empty()) std::this_thread::sleep_until(frameStart + std::chrono::milliseconds(16));
      frameStart = std::chrono::steady_clock::now();
    }
    if (!scripted) seed::gui::saveLayout(app.layout(), layoutFile);
    exitCode = app.exitCode();
  }
  seed::ui::stopItemRecord();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return exitCode;
}
