// SPDX-License-Identifier: MIT
// The only file that sees ITK headers (filled in by the IO work).
#include "engine/volume_io.h"
