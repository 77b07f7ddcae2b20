#pragma once
// H.264 MP4 through libavcodec / libavformat directly (inside the media module only): libx264 with
// the "veryfast" preset at crf 23, yuv420p, the MP4 index at the front (plays while it loads).
// OpenCV's FFmpeg backend leaves libx264 at its "medium" preset and has no way to pass another;
// on the 2-core machine that encoder thread took ~19 % of a replay's CPU (docs/benchmarks.md).
#include <memory>
#include <string>

#include "twin/render/media_module.h"

namespace twinpick::render {

// The encoder for path, or nullptr when it cannot open (no libx264, odd frame sizes, an
// unwritable path): the caller then falls back to OpenCV's writer. Write throws
// std::runtime_error naming the file when libavcodec refuses a frame.
std::unique_ptr<VideoEncoder> OpenH264Encoder(const std::string& path, double fps, int width_px, int height_px);

}  // namespace twinpick::render
