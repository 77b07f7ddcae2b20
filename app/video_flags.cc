// The flags of a video's look (docs/rendering.md "Video looks").
#include "app/commands.h"

namespace twinpick::app {

void AddVideoLookFlags(CLI::App* cmd, VideoOptions* video) {
  cmd->add_option("--video-layout", video->layout,
                  "single (the --camera) or quad (2x2: overview, pick camera, rack camera, hand close-up)")
      ->capture_default_str();
  cmd->add_flag("!--no-captions", video->captions, "no time/phase caption and no closing verdict card");
  cmd->add_option("--msaa", video->msaa_samples, "anti-aliasing samples, [0, 16]")->capture_default_str();
  cmd->add_flag("--shadows", video->shadows, "shadow mapping (docs/rendering.md: cost per frame)");
  cmd->add_flag("!--collision-look", video->robot_meshes, "draw the robot's collision geoms instead of its visual meshes");
}

}  // namespace twinpick::app
