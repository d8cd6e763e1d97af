// SPDX-License-Identifier: MIT
// seedlings-cli: parse flags, hand them to a subcommand, map failures to exit codes.
#include <cstdio>
#include <exception>
#include <new>

#include <CLI/CLI.hpp>

#include "app/cli_commands.h"

namespace {

constexpr const char* kFooter =
    "SESSION is a session .json, a volume file (.nii, .nii.gz, .nrrd, .mha, .mhd, .den), an alias\n"
    "(ch2, brainsmall) or a built-in scene (phantom, slab, sphere); volumes get a default session.\n"
    "--set /json/pointer=VALUE edits the session before use (VALUE is JSON, else a string), e.g.\n"
    "  seedlings-cli render phantom -o out.png --set /camera/width=256 --set /camera/azimuthDeg=30\n"
    "\n"
    "Exit codes: 0 success; 2 bad input (unreadable file, bad session field or --set value, bad\n"
    "flag; the reason is printed to stderr as 'file: field: reason'); 1 internal error.";

void addCommon(CLI::App* cmd, seed::cli::CommonOptions& o, const char* inputName, bool json) {
  cmd->add_option(inputName, o.input, "session .json, volume path, alias or phantom")->required();
  cmd->add_option("--set", o.sets, "override a session field: /json/pointer=VALUE (repeatable)")
      ->type_name("/PTR=VALUE")
      ->allow_extra_args(false);
  if (json) cmd->add_flag("--json", o.json, "print a JSON object instead of text");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace seed::cli;
  CLI::App app{"Seedlings: ray-cast volume rendering with a run-length encoded sample cache.",
               "seedlings-cli"};
  app.footer(kFooter);
  app.require_subcommand(1);

  CommonOptions infoOpts, renderOpts, statsOpts, benchOpts;
  CLI::App* info = app.add_subcommand("info", "volume dims, spacing, type, value range, percentiles");
  addCommon(info, infoOpts, "VOLUME", true);

  RenderOptions render;
  CLI::App* renderCmd = app.add_subcommand("render", "render a session to a PNG");
  addCommon(renderCmd, renderOpts, "SESSION", false);
  renderCmd->add_option("-o,--output", render.output, "output PNG")->required();
  renderCmd->add_flag("--mip", render.mip, "maximum intensity projection");
  renderCmd->add_flag("--reference", render.reference, "use the reference renderer (no cache)");

  CLI::App* stats = app.add_subcommand("cache-stats", "build the sample cache and report its size");
  addCommon(stats, statsOpts, "SESSION", true);

  CommonOptions sessionOpts;
  std::string sessionOut;
  CLI::App* sessionCmd = app.add_subcommand(
      "session", "print the resolved session JSON (defaults filled in, --set applied)");
  addCommon(sessionCmd, sessionOpts, "SESSION", false);
  sessionCmd->add_option("-o,--output", sessionOut, "save to this .json instead of printing");

  int repeats = 5;
  CLI::App* bench = app.add_subcommand(
      "bench", "median times: cache build, re-composite after a TF change, reference render");
  addCommon(bench, benchOpts, "SESSION", true);
  bench->add_option("--repeats", repeats, "timed re-composites per transfer function")
      ->check(CLI::Range(1, 1000));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }

  try {
    if (info->parsed()) return runInfo(infoOpts);
    if (renderCmd->parsed()) return runRender(renderOpts, render);
    if (stats->parsed()) return runCacheStats(statsOpts);
    if (bench->parsed()) return runBench(benchOpts, repeats);
    if (sessionCmd->parsed()) return runSession(sessionOpts, sessionOut);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "seedlings-cli: internal error: out of memory\n");
    return kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seedlings-cli: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return kExitInternal;
}
