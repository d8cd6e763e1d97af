// SPDX-License-Identifier: MIT
#pragma once
// Runs a volume reader in a child process, so that a library that aborts on bad input (Debian's
// GDCM is built with assert on) or allocates what a file claims cannot take the caller down.
// The child sends the Error or the Volume's header back through a pipe; its voxels are in shared
// memory (a memfd the parent maps, and the returned Volume reads the mapping). A reader that
// takes its buffer from the VoxelAllocator it is given writes them there in place, so they are
// never copied; a Volume built elsewhere is copied into the memfd once. A child that dies gives
// an Error naming the signal. Every ITK read (engine/io/volume_io_itk.cpp) and DICOM write use it.
#include <cstdint>
#include <functional>
#include <string>

#include "engine/base/result.h"
#include "engine/io/volume.h"
#include "engine/io/voxel_buffer.h"

namespace seed {

// What the reader child used, as it measured itself (for tests and benchmarks).
struct ReaderMemory {
  uint64_t startRssBytes = 0;  // resident when the read began (the child's share of the parent)
  uint64_t peakRssBytes = 0;   // VmHWM when it ended, reset to startRssBytes at the start
  uint64_t copiedBytes = 0;    // voxel bytes copied into the shared memory (0: read in place)
};

// `read` runs in the child; the first buffer it allocates is the shared memory (later ones are
// heap). `name` labels errors. `addressSpaceBytes` caps the child's extra address space
// (RLIMIT_AS on top of what the process maps already), so an absurd allocation fails in the
// child; it is not applied under AddressSanitizer, which maps terabytes of shadow memory.
// `timeoutSeconds` > 0 kills a child that takes longer (SIGALRM), for fuzzing; 0 waits as long
// as the read takes. `memory`, when given, receives the child's figures on success.
Result<Volume> readInChildProcess(const std::string& name, const std::function<Result<Volume>(VoxelAllocator&)>& read,
                                  uint64_t addressSpaceBytes, unsigned timeoutSeconds = 0,
                                  ReaderMemory* memory = nullptr);
// The same for a reader whose answer is text (a DICOM folder's series list): `work` runs in the
// child and its string or Error comes back.
Result<std::string> textInChildProcess(const std::string& name, const std::function<Result<std::string>()>& work,
                                       uint64_t addressSpaceBytes, unsigned timeoutSeconds = 0);

}  // namespace seed
