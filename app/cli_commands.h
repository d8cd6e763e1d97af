// SPDX-License-Identifier: MIT
#pragma once
// The seedlings-cli subcommands. Each opens its input with openSessionOrVolume, calls the
// engine and prints a report; each returns a process exit code (kExit*). Errors go to stderr as
// "file: field: reason".
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/base/result.h"
#include "engine/scene/scene.h"
#include "engine/scene/tf_preset.h"

namespace seed::cli {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;  // a bug or an exhausted machine (bad_alloc, ...)
constexpr int kExitBadInput = 2;  // bad file, session field, --set value or flag

// Prints "file: field: reason" to stderr; returns kExitBadInput.
int failWith(const Error& error);

struct CommonOptions {
  std::string input;              // SESSION.json, a volume path, an alias or "phantom"
  std::vector<std::string> sets;  // "--set /json/pointer=VALUE", applied in order
  bool json = false;              // machine-readable report on stdout
  std::string series;             // --series UID: a DICOM folder's series (= --set /dataset/series=UID)
  std::string frame;              // --frame N|mip: a 4-D file's frame (= --set /dataset/frame=N)
};

// openSessionOrVolume of the command's input with --set and --series applied; its notices (the
// DICOM series it chose, ...) are printed to stderr.
Result<LoadedSession> openInput(const CommonOptions& options);

// A scene brought up to date with a progress bar (cache build, seedling timelines replayed).
Result<std::unique_ptr<Scene>> openScene(LoadedSession loaded, const SceneOptions& options = {});

int runInfo(const CommonOptions& options);

// bench's loop figures for one TF: the scalar loop and each SIMD target this CPU runs, timed in
// the same run (medians of `repeats`), whether each image is bit-identical to the scalar one,
// and the bytes read per visited sample against the measured memory bandwidth.
nlohmann::json compositorLoops(const SampleCache& cache, const Shading& shading, const MapSettings& maps, int threads,
                               int repeats);

// Label maps from the command line become seedlings (Seedling::fromMask, paths made absolute):
// `fromMask` the first seedling's grown set (a default seedling when there is none), `cutMask` a
// new seedling that removes what it covers (matte mn 1, mx 0, coreMm half a voxel diagonal,
// radius one voxel, maxVoxels 1 so it never grows). `label` >= 0 selects one label of each. Empty paths: nothing
// changes.
void addMaskSeedlings(LoadedSession& loaded, const std::string& fromMask, const std::string& cutMask, int label);

// Sets the session camera to a named view (engine/render/camera.h namedView); `flag` names the
// option in the error. Empty `name`: nothing changes.
Status applyNamedView(Session& session, const std::string& name, const char* flag);

// With options.json, render prints {"output", "width", "height", "renderer", "ms", ...}.
struct RenderOptions {
  std::string output;  // image path; its extension picks the format (engine/io/image.h)
  bool mip = false;
  bool reference = false;  // the oracle (no cache) instead of cache + compositor
  std::string view;        // a named view (camera/namedView): anterior, ..., inferior; empty = the session's
  bool labels = false;     // orientation letters at the image edges
  std::string cutMask;     // a label map cut away (addMaskSeedlings)
  int label = -1;          // >= 0: the one label of cutMask that counts
  std::string tf;          // a ParaView preset .json: its first preset becomes the active TF
};
int runRender(const CommonOptions& options, const RenderOptions& render);

int runCacheStats(const CommonOptions& options);

// `tf export`: the session's transfer function `name` as a ParaView preset file (`output`, .json).
int runTfExport(const CommonOptions& options, const std::string& name, const std::string& output);
// `--tf FILE` of render and grow: reads the presets (empty `file`: nothing to do).
Result<std::vector<NamedTransferFunction>> readTfFlag(const std::string& file);

// The resolved session (defaults filled in, --set applied) as JSON: to stdout, or saved to
// `output` when it is not empty. The way to start a session file from a volume.
int runSession(const CommonOptions& options, const std::string& output);

// Median timings over `repeats` runs (>= 1) of each measured step.
int runBench(const CommonOptions& options, int repeats);

// `grow`: the flags override the session's first seedling (strings as typed; parsed and
// checked by runGrow, errors name the flag). Empty string = keep the session's value.
struct GrowOptions {
  std::string seed, seedRas, weights, material, eligibility, range, maxVoxels;
  std::string preset;  // "vessel": engine/grow/growth_presets.h, applied before the other flags
  int64_t steps = 0;   // voxels per seedling to grow; 0 = until every seedling stops
  int64_t every = 0;   // voxels between recorded steps; 0 = max(50, grown/40): follows the growth
  std::string mask, video, frames, csv, truth;
  std::string save;  // the session after growing (SESSION.json)
  std::string tf;    // a ParaView preset .json: its first preset becomes the active TF
  bool mip = false;
  std::string view;      // as RenderOptions::view
  bool labels = false;   // orientation letters on every frame
  int label = -1;        // >= 0: the label of every multi-label map given that counts (else any value > 0.5)
  std::string fromMask;  // a label map: the first seedling's grown set
};
int runGrow(const CommonOptions& options, const GrowOptions& grow);

// `bench-grow`: growth with the image kept current at 30 frames/s, dirty vs full re-composite,
// timeline jumps on a 20,000-voxel seedling. Medians over frames/jumps.
int runBenchGrow(const CommonOptions& options, int frames, int jumps);

// `tune`: a sweep of seedling settings over datasets with ground truth (engine/studies/tuning.h).
struct TuneOptions {
  std::string spec;                // SPEC.json
  std::string shard;               // "i/N"; empty = the Slurm array task's shard, else all
  int jobs = 0;                    // 0 = all cores
  std::string output;              // DIR (a shard writes DIR/shard-III-of-NNN only)
  std::vector<std::string> merge;  // result folders, or folders of complete shard folders
  bool json = false;               // stdout: the summary JSON only
};
int runTune(const TuneOptions& options);

// `batch`: the `render` and `grow` lines of `list` (one command each, as typed after
// seedlings-cli; # comments) run in this process, outputs in `output`/items/NNNN, a summary.csv
// of exit code, wall time, voxels, Dice and step times per item. `shard` ("i/N", else the Slurm
// array task's) runs items k % N == i into `output`/shard-III-of-NNN; `merge` joins the shards.
struct BatchOptions {
  std::string list, output, shard;
  bool merge = false;
};
int runBatch(const BatchOptions& options);

// A whole command line (argv[0] first) as main() runs it: parse, dispatch, map exceptions to
// exit codes. Not reentrant with itself on other threads (commands print to stdout).
int runCli(int argc, char** argv);

// `accuracy`: error against run time for step, quantization widths, cache vs direct, RLE,
// early termination and MIP (engine/studies/accuracy.h), written into `output`.
struct AccuracyCliOptions {
  std::string output;
  int size = 192;
  int repeats = 3;
  std::string name;
  bool apply = false;  // write the Pareto choices (step, early termination) into the session file
};
int runAccuracy(const CommonOptions& options, const AccuracyCliOptions& accuracy);

// `scaling`: cost against image, volume and seedling size (engine/studies/scaling.h) into `output`;
// `quick` uses tiny sizes (a smoke run).
// `large` adds a 1024^3 phantom to the volume sweep.
int runScaling(const std::string& output, bool quick, bool large, int threads);

}  // namespace seed::cli
