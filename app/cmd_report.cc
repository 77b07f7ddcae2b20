// `twinpick report PATH`: the pre-flight page of a recorded run, or an index of a folder of runs.
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "common/input_error.h"
#include "workflows/validation/run_report.h"

namespace twinpick::app {

void RegisterReportCommand(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write the pre-flight HTML (checks, plots, 3D replay, video) for a recorded run directory (replay, demo,\n"
      "eval --record), or, for a folder of runs, every run's report.html and an index.html (verdict, planner,\n"
      "scene, thumbnail, link). The static checks are run again on the run's plan; the physics is the run's own.\n"
      "Exit 0: written, 2: bad input (not a run directory / no runs; nothing written).");
  struct Flags {
    std::string path, out;
  };
  auto flags = std::make_shared<Flags>();
  cmd->add_option("path", flags->path, "a run directory (log.json + scene.json) or a folder of them")->required();
  cmd->add_option("-o,--out", flags->out, "the HTML to write for one run (default: RUN_DIR/report.html)");
  cmd->callback([flags, &exit_code]() {
    if (IsRunDir(flags->path)) {
      const std::string out = flags->out.empty() ? flags->path + "/report.html" : flags->out;
      const RunSummary r = WriteRunReport(flags->path, out, std::cerr);
      std::cout << (r.approved ? "APPROVED" : "REJECTED") << " (judge: " << (r.success ? "success" : "failed") << ", "
                << r.reason << ")\n  report: " << out << "\n";
    } else {
      if (!flags->out.empty())
        throw twinpick::InputError("--out", "out", "--out names one run's report; a folder gets index.html in it");
      const auto runs = WriteRunIndex(flags->path, std::cerr);
      int approved = 0;
      for (const auto& r : runs) approved += r.approved ? 1 : 0;
      std::cout << runs.size() << " run(s), " << approved << " approved\n  index: " << flags->path << "/index.html\n";
    }
    exit_code = kExitOk;
  });
}

}  // namespace twinpick::app
