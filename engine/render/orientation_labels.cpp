// SPDX-License-Identifier: MIT
#include "engine/render/orientation_labels.h"

#include <algorithm>
#include <string>

#include <opencv2/imgproc.hpp>

#include "engine/io/world_frame.h"

namespace seed {

EdgeLabels orientationLabels(const ViewGeometry& view) {
  const glm::dvec3 right(view.rightRas()), up(view.upRas());
  return {directionLetter(-right), directionLetter(right), directionLetter(up), directionLetter(-up)};
}

void drawOrientationLabels(Image& image, const EdgeLabels& labels, int panels) {
  const int w = image.width / std::max(1, panels), h = image.height;
  if (w < 8 || h < 8) return;
  const int side = std::min(w, h);
  const double scale = std::max(0.3, side / 24.0 / 22.0);  // Hershey simplex caps are ~22 px at scale 1
  const int thick = std::max(1, int(scale * 1.5 + 0.5));
  cv::Mat ink(image.height, image.width, CV_8UC1, cv::Scalar(0)), halo = ink.clone();
  const int margin = std::max(2, side / 64);
  auto put = [&](char letter, int cx, int cy, int ax, int ay) {
    const std::string text(1, letter);
    int base = 0;
    const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thick, &base);
    // (ax, ay) in {-1, 0, 1}: which side of (cx, cy) the letter sits on.
    const int x = ax < 0 ? cx : ax > 0 ? cx - size.width : cx - size.width / 2;
    const int y = ay < 0 ? cy + size.height : ay > 0 ? cy : cy + size.height / 2;
    cv::putText(halo, text, {x, y}, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255), thick + 2, cv::LINE_AA);
    cv::putText(ink, text, {x, y}, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255), thick, cv::LINE_AA);
  };
  for (int x0 = 0; x0 + w <= image.width; x0 += w) {
    put(labels.left, x0 + margin, h / 2, -1, 0);
    put(labels.right, x0 + w - margin, h / 2, 1, 0);
    put(labels.top, x0 + w / 2, margin, 0, -1);
    put(labels.bottom, x0 + w / 2, h - margin, 0, 1);
  }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < image.width; ++x) {
      const float a = ink.at<uint8_t>(y, x) / 255.0f, o = halo.at<uint8_t>(y, x) / 255.0f;
      if (o == 0.0f) continue;
      glm::vec4& p = image.at(x, y);
      p = glm::vec4(glm::vec3(p) * (1.0f - o), std::max(p.a, o));  // dark outline
      p = glm::vec4(glm::vec3(p) + a * glm::vec3(1.0f, 1.0f, 0.85f), p.a);
    }
}

}  // namespace seed
