// SPDX-License-Identifier: MIT
#pragma once
// Runs a volume reader in a child process, so that a library that aborts on bad input (Debian's
// GDCM is built with assert on) or allocates what a file claims cannot take the caller down.
// The child sends the Error or the Volume's header back through a pipe and its voxels through
// shared memory (a memfd the parent maps: the voxels are copied once, by the child, and the
// returned Volume reads the mapping); a child that dies gives an Error naming the signal. Used for DICOM folders
// (engine/io/volume_io_itk.cpp).
#include <cstdint>
#include <functional>
#include <string>

#include "engine/base/result.h"
#include "engine/io/volume.h"

namespace seed {

// `name` labels errors. `addressSpaceBytes` caps the child's extra address space (RLIMIT_AS on
// top of what the process maps already), so an absurd allocation fails in the child; it is not
// applied under AddressSanitizer, which maps terabytes of shadow memory. `timeoutSeconds` > 0
// kills a child that takes longer (SIGALRM), for fuzzing; 0 waits as long as the read takes.
Result<Volume> readInChildProcess(const std::string& name, const std::function<Result<Volume>()>& read,
                                  uint64_t addressSpaceBytes, unsigned timeoutSeconds = 0);
// The same for a reader whose answer is text (a DICOM folder's series list): `work` runs in the
// child and its string or Error comes back.
Result<std::string> textInChildProcess(const std::string& name, const std::function<Result<std::string>()>& work,
                                       uint64_t addressSpaceBytes, unsigned timeoutSeconds = 0);

}  // namespace seed
