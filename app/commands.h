#pragma once
// Each subcommand registers itself on the CLI11 app; its callback stores the exit code
// (0 ok, 1 task failed / plan rejected, 2 bad input).
#include <CLI/CLI.hpp>

#include "workflows/validation/replay_pipeline.h"

namespace twinpick::workflows {}

namespace twinpick::app {

// The commands drive the workflow libraries (workflows/): their names are used unqualified.
using namespace twinpick::workflows;

inline constexpr int kExitOk = 0;
inline constexpr int kExitTaskFailed = 1;
inline constexpr int kExitBadInput = 2;

void RegisterSceneCommand(CLI::App& app, int& exit_code);
void RegisterReplayCommand(CLI::App& app, int& exit_code);
void RegisterDemoCommand(CLI::App& app, int& exit_code);
void RegisterObjectsCommand(CLI::App& app, int& exit_code);
void RegisterPlanCommand(CLI::App& app, int& exit_code);
void RegisterEvalCommand(CLI::App& app, int& exit_code);
void RegisterDatagenCommand(CLI::App& app, int& exit_code);
void RegisterTrainCommand(CLI::App& app, int& exit_code);
void RegisterGraspEvalCommand(CLI::App& app, int& exit_code);
void RegisterValidateCommand(CLI::App& app, int& exit_code);
void RegisterPreflightCommand(CLI::App& app, int& exit_code);
void RegisterSubmitCommand(CLI::App& app, int& exit_code);
void RegisterReportCommand(CLI::App& app, int& exit_code);

// The video's look, shared by replay, demo and preflight: --video-layout, --no-captions,
// --msaa, --shadows, --collision-look (app/video_flags.cc).
void AddVideoLookFlags(CLI::App* cmd, VideoOptions* video);

}  // namespace twinpick::app
