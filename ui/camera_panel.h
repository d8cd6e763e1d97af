// SPDX-License-Identifier: MIT
#pragma once
// Camera pose editor: azimuth, elevation, zoom, image size, projection. Any change needs a cache
// rebuild (the rays move); the caller decides when to rebuild.
#include "engine/render/camera.h"

namespace seed::ui {

bool editCamera(const char* id, CameraPose& pose);

}  // namespace seed::ui
