// SPDX-License-Identifier: MIT
#pragma once
// Orientation letters at the image edges (R/L/A/P/S/I): the patient direction each edge faces,
// from the view frame in RAS. On by default in the GUI, `--labels` in the CLI.
#include "engine/io/image.h"
#include "engine/render/camera.h"

namespace seed {

struct EdgeLabels {
  char left = '?', right = '?', top = '?', bottom = '?';
  bool operator==(const EdgeLabels&) const = default;
};
// The letter of the RAS direction nearest each edge's outward direction in the image plane.
EdgeLabels orientationLabels(const ViewGeometry& view);

// Draws the four letters into `image` (white with a dark outline, about 1/24 of the shorter
// side high, centred on each edge). `panels` > 1 splits the width into that many views side by
// side (RenderMode::SideBySide) and labels each.
void drawOrientationLabels(Image& image, const EdgeLabels& labels, int panels = 1);

}  // namespace seed
