// SPDX-License-Identifier: MIT
// seedlings-cli: parse flags, hand them to a subcommand, map failures to exit codes.
#include <cstdio>
#include <exception>
#include <new>

#include <CLI/CLI.hpp>

#include "app/cli_commands.h"
#include "engine/base/memory_stage.h"

namespace seed::cli {
int failWith(const Error& error) {
  std::fprintf(stderr, "%s\n", error.message().c_str());
  return kExitBadInput;
}
}  // namespace seed::cli

namespace {

constexpr const char* kSessionFooter =
    "SESSION is a session .json, a volume (.nii, .nii.gz, .hdr/.img, .nrrd, .mha, .mhd, .mnc, .den,\n"
    ".dcm, DICOMDIR, a DICOM folder; 4-D: --frame N|mip), an alias\n"
    "(ch2, brainsmall) or a built-in scene (phantom, slab, sphere); volumes get a default session.\n"
    "--set /json/pointer=VALUE edits the session before use (VALUE is JSON, else a string), e.g.\n"
    "  seedlings-cli render phantom -o out.png --set /camera/width=256 --set /camera/azimuthDeg=30\n"
    "Voxel indices (I,J,K) are 0-based; positions in mm are RAS world coordinates.\n"
    "\n";
constexpr const char* kExitFooter =
    "Exit codes: 0 success; 2 bad input (unreadable file, bad session field or --set value, bad\n"
    "flag; the reason is printed to stderr as 'file: field: reason'); 1 internal error.";

// The subcommand's input (SESSION or VOLUME), --set, and --json when it has a JSON report; the
// footer that explains them. Subcommands without a session input get only the exit codes.
void addCommon(CLI::App* cmd, seed::cli::CommonOptions& o, const char* inputName, bool json) {
  cmd->add_option(inputName, o.input, "session .json, volume path, alias or phantom")->required();
  cmd->add_option("--set", o.sets, "override a session field: /json/pointer=VALUE (repeatable)")
      ->type_name("/PTR=VALUE")
      ->default_str("")  // an empty list is no default worth showing
      ->allow_extra_args(false);
  if (json) cmd->add_flag("--json", o.json, "print a JSON object instead of text");
  cmd->add_option("--series", o.series,
                  "a DICOM folder's series to read, by UID as `info DIR` lists them (default: the largest)")
      ->type_name("UID");
  cmd->add_option("--frame", o.frame,
                  "a 4-D file's frame, 0-based, or mip: the maximum over all frames (= --set /dataset/frame=N)")
      ->type_name("N|mip");
  std::string footer = kSessionFooter;
  if (std::string(inputName) != "SESSION") footer.replace(0, 7, std::string(inputName));
  cmd->footer(footer + kExitFooter);
}

std::string subcommandList(const CLI::App& app) {
  std::string names;
  for (const CLI::App* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
  return names;
}

// CLI11 reads an unknown word as a stray positional and says "A subcommand is required"; say
// what happened instead. Returns false (after printing) when argv's first word is no subcommand.
bool knownSubcommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "seedlings-cli: a subcommand is required: %s (seedlings-cli --help)\n",
                 subcommandList(app).c_str());
    return false;
  }
  const std::string word = argv[1];
  if (word.empty() || word[0] == '-') return true;  // --help, --version, or a flag error CLI11 reports
  for (const CLI::App* sub : app.get_subcommands({}))
    if (sub->get_name() == word) return true;
  std::fprintf(stderr, "seedlings-cli: unknown subcommand '%s'; valid subcommands: %s (seedlings-cli --help)\n",
               word.c_str(), subcommandList(app).c_str());
  return false;
}

}  // namespace

namespace seed::cli {
int runCli(int argc, char** argv) {
  CLI::App app{"Seedlings: ray-cast volume rendering with a run-length encoded sample cache.", "seedlings-cli"};
  app.footer(std::string(kSessionFooter) + kExitFooter);
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("seedlings-cli ") + SEEDLINGS_VERSION);
  app.option_defaults()->always_capture_default();  // --help shows each option's default

  CommonOptions infoOpts, renderOpts, statsOpts, benchOpts;
  CLI::App* info = app.add_subcommand("info", "volume dims, spacing, type, value range, percentiles");
  addCommon(info, infoOpts, "VOLUME", true);

  RenderOptions render;
  CLI::App* renderCmd = app.add_subcommand("render", "render a session to an image (PNG, JPEG, TIFF or BMP)");
  addCommon(renderCmd, renderOpts, "SESSION", true);
  renderCmd
      ->add_option("-o,--output", render.output,
                   "output image; the extension picks the format: .png, .jpg/.jpeg, .tif/.tiff, .bmp")
      ->required();
  renderCmd->add_flag("--mip", render.mip, "maximum intensity projection");
  renderCmd->add_flag("--reference", render.reference, "use the reference renderer (no cache)");
  renderCmd->add_option("--view", render.view, "named view: anterior, posterior, left, right, superior, inferior")
      ->type_name("NAME");
  renderCmd->add_flag("--labels", render.labels, "orientation letters (R/L/A/P/S/I) at the image edges");
  renderCmd->add_option("--cut-mask", render.cutMask,
                        "cut away what a mask or label map (NIfTI, NRRD; matched in world space) covers");
  renderCmd->add_option("--label", render.label, "the label of a multi-label --cut-mask map (default: any > 0)")
      ->type_name("N")
      ->check(CLI::Range(0, 1 << 30));
  renderCmd->add_option("--tf", render.tf,
                        "ParaView preset .json: its first preset becomes the active transfer function");

  CLI::App* stats = app.add_subcommand("cache-stats", "build the sample cache and report its size");
  addCommon(stats, statsOpts, "SESSION", true);

  CommonOptions sessionOpts;
  std::string sessionOut;
  CLI::App* sessionCmd =
      app.add_subcommand("session", "print the resolved session JSON (defaults filled in, --set applied)");
  addCommon(sessionCmd, sessionOpts, "SESSION", false);
  sessionCmd->add_option("-o,--output", sessionOut, "save to this .json instead of printing");

  CommonOptions tfOpts;
  std::string tfName, tfOut;
  CLI::App* tfCmd = app.add_subcommand("tf", "transfer functions as ParaView presets (JSON)");
  tfCmd->require_subcommand(1);
  tfCmd->footer(kExitFooter);
  CLI::App* tfExport =
      tfCmd->add_subcommand("export", "write the session's transfer function NAME as a ParaView preset");
  addCommon(tfExport, tfOpts, "SESSION", true);
  tfExport->add_option("NAME", tfName, "a key of the session's transferFunctions (opaque, translucent, ...)")
      ->required();
  tfExport->add_option("-o,--output", tfOut, "the preset file (.json)")->required();

  int repeats = 5;
  CLI::App* bench =
      app.add_subcommand("bench", "median times: cache build, re-composite after a TF change, reference render");
  addCommon(bench, benchOpts, "SESSION", true);
  bench->add_option("--repeats", repeats, "timed re-composites per transfer function")->check(CLI::Range(1, 1000));

  CommonOptions growOpts, benchGrowOpts;
  GrowOptions grow;
  CLI::App* growCmd = app.add_subcommand(
      "grow", "grow the session's seedlings with live incremental rendering; mask, video, frames, CSV");
  addCommon(growCmd, growOpts, "SESSION", true);
  growCmd->add_option("--seed", grow.seed, "first seedling's seed, 0-based voxel indices (default: the session's)")
      ->type_name("I,J,K");
  growCmd
      ->add_option("--seed-ras", grow.seedRas,
                   "first seedling's seed in RAS millimetres, rounded to the nearest voxel (not with --seed)")
      ->type_name("R,A,S");
  growCmd->add_option("--view", grow.view, "named view: anterior, posterior, left, right, superior, inferior")
      ->type_name("NAME");
  growCmd->add_flag("--labels", grow.labels, "orientation letters (R/L/A/P/S/I) on every frame");
  growCmd
      ->add_option("--weights", grow.weights,
                   "priority weights: classification, gradient, position[, vesselness] (default: the session's)")
      ->type_name("C,G,P[,V]");
  growCmd->add_option("--material", grow.material, "material value range, classification term (default: the session's)")
      ->type_name("LO,HI");
  growCmd
      ->add_option("--eligibility", grow.eligibility,
                   "priority threshold for queueing, [0, 1] (default: the session's)")
      ->type_name("T");
  growCmd->add_option("--range", grow.range, "hard value range a voxel must lie in (default: the session's)")
      ->type_name("LO,HI");
  growCmd->add_option("--max-voxels", grow.maxVoxels, "voxel budget, 0 = none (default: the session's)")
      ->type_name("N");
  growCmd
      ->add_option("--preset", grow.preset,
                   "growth preset: vessel (weights, eligibility, leak control; the other flags override it)")
      ->type_name("NAME");
  growCmd->add_option("--steps", grow.steps, "voxels to grow per seedling (0 = until it stops)")->type_name("N");
  growCmd->add_option("--every", grow.every, "voxels between recorded steps; 0 = follow the growth: max(50, grown/40)")
      ->type_name("K");
  growCmd->add_option("--mask", grow.mask, "write the grown set as a uint8 volume (.nii.gz, ...)");
  growCmd->add_option("--video", grow.video,
                      "write a video of the recorded steps: .mp4 (H.264), .mkv (H.264) or .avi (Motion JPEG)");
  growCmd->add_option("--frames", grow.frames, "write each recorded step as DIR/frame_NNNNNN.png");
  growCmd->add_option("--csv", grow.csv, "a row per recorded step: timings, rays touched, Dice/precision/recall");
  growCmd->add_option("--truth", grow.truth,
                      "ground-truth mask or label map, matched in world space: another grid is resampled "
                      "nearest-neighbour (default: the phantom's own mask)");
  growCmd->add_option("--from-mask", grow.fromMask,
                      "the first seedling starts as this mask or label map's voxels (matched in world space)");
  growCmd->add_option("--label", grow.label, "the label of multi-label --truth and --from-mask maps (default: any > 0)")
      ->type_name("N")
      ->check(CLI::Range(0, 1 << 30));
  growCmd->add_flag("--mip", grow.mip, "frames side by side with a MIP of the same view");
  growCmd->add_option("--tf", grow.tf, "ParaView preset .json: its first preset becomes the active transfer function");
  growCmd->add_option("--save", grow.save,
                      "write the session as it stands after growing (timelines included): render of it equals the "
                      "last frame");

  int benchFrames = 90, benchJumps = 50;
  CLI::App* benchGrow = app.add_subcommand(
      "bench-grow", "voxels/s with the image current at 30 frames/s, dirty vs full re-composite, jump times");
  addCommon(benchGrow, benchGrowOpts, "SESSION", true);
  benchGrow->add_option("--frames", benchFrames, "timed frames")->check(CLI::Range(1, 100000));
  benchGrow->add_option("--jumps", benchJumps, "timed random jumps")->check(CLI::Range(1, 100000));

  TuneOptions tune;
  CLI::App* tuneCmd = app.add_subcommand(
      "tune", "sweep seedling settings over datasets with ground truth; results.csv, best_session.json, plot");
  tuneCmd->add_option("SPEC", tune.spec, "sweep specification .json")->required();
  tuneCmd
      ->add_option("--shard", tune.shard,
                   "run every N-th configuration from i into DIR/shard-III-of-NNN (default: the Slurm array task's)")
      ->type_name("i/N");
  tuneCmd->add_option("--jobs", tune.jobs, "parallel configurations (0 = all cores)")->check(CLI::Range(0, 4096));
  tuneCmd->add_option("-o,--output", tune.output, "output folder")->required();
  tuneCmd
      ->add_option("--merge", tune.merge, "merge result folders (or a folder of all shard folders) instead of running")
      ->expected(1, -1)
      ->default_str("");
  tuneCmd->add_flag("--json", tune.json, "stdout is the summary JSON only (the text line goes to stderr)");
  tuneCmd->footer(kExitFooter);

  CommonOptions accuracyOpts;
  AccuracyCliOptions accuracy;
  CLI::App* accuracyCmd =
      app.add_subcommand("accuracy", "error against run time of every shortcut: table (md, csv) and plots into DIR");
  addCommon(accuracyCmd, accuracyOpts, "SESSION", false);
  accuracyCmd->add_option("-o,--output", accuracy.output, "output folder")->required();
  accuracyCmd->add_option("--size", accuracy.size, "image width and height for the study")->check(CLI::Range(8, 2048));
  accuracyCmd->add_option("--repeats", accuracy.repeats, "timed runs per setting (medians)")->check(CLI::Range(1, 100));
  accuracyCmd->add_option("--name", accuracy.name,
                          "scene name in the report and plots (default: SESSION's file name without extension)");
  accuracyCmd->add_flag("--apply", accuracy.apply,
                        "write the Pareto choices of step and early termination into SESSION (a .json; "
                        "nothing else in it changes)");

  BatchOptions batch;
  CLI::App* batchCmd =
      app.add_subcommand("batch", "run the render/grow lines of LIST; summary.csv of Dice, voxels, times");
  batchCmd->add_option("LIST", batch.list, "a text file: one render or grow command line per line")->required();
  batchCmd->add_option("-o,--output", batch.output, "output folder")->required();
  batchCmd->add_option("--shard", batch.shard, "run every N-th item from i (default: the Slurm array task's)")
      ->type_name("i/N");
  batchCmd->add_flag("--merge", batch.merge, "join DIR's shard folders into DIR/summary.csv");
  batchCmd->footer(kExitFooter);

  std::string scalingOut;
  bool scalingQuick = false, scalingLarge = false;
  int scalingThreads = 0;
  CLI::App* scalingCmd = app.add_subcommand(
      "scaling", "cost against image, volume and seedling size on the phantom: table, fits, plots into DIR");
  scalingCmd->add_option("-o,--output", scalingOut, "output folder")->required();
  scalingCmd->add_flag("--quick", scalingQuick, "tiny sizes: a smoke run in seconds");
  scalingCmd->add_flag(
      "--large", scalingLarge,
      "also a 1024^3 phantom in the volume sweep (2 GiB uint16; minutes, about 7 GiB while it is made)");
  scalingCmd->add_option("--threads", scalingThreads, "threads (0 = all cores)")->check(CLI::Range(0, 4096));
  scalingCmd->footer(kExitFooter);

  if (!knownSubcommand(app, argc, argv)) return kExitBadInput;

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
    if (tfExport->parsed()) return runTfExport(tfOpts, tfName, tfOut);
    if (bench->parsed()) return runBench(benchOpts, repeats);
    if (sessionCmd->parsed()) return runSession(sessionOpts, sessionOut);
    if (growCmd->parsed()) return runGrow(growOpts, grow);
    if (benchGrow->parsed()) return runBenchGrow(benchGrowOpts, benchFrames, benchJumps);
    if (tuneCmd->parsed()) return runTune(tune);
    if (accuracyCmd->parsed()) return runAccuracy(accuracyOpts, accuracy);
    if (scalingCmd->parsed()) return runScaling(scalingOut, scalingQuick, scalingLarge, scalingThreads);
    if (batchCmd->parsed()) return runBatch(batch);
  } catch (const std::bad_alloc&) {
    // The machine or ulimit -v gave less than a stage needed: an Error naming the stage and the
    // budget (engine/base/memory_stage.h), exit 2, not an internal error.
    std::string input = "seedlings-cli";
    for (const CommonOptions* c : {&infoOpts, &renderOpts, &statsOpts, &benchOpts, &sessionOpts, &growOpts,
                                   &benchGrowOpts, &accuracyOpts, &tfOpts})
      if (!c->input.empty()) input = c->input;
    return failWith(seed::outOfMemoryError(input));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seedlings-cli: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return kExitInternal;
}
}  // namespace seed::cli

int main(int argc, char** argv) { return seed::cli::runCli(argc, argv); }
