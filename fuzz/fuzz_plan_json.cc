// libFuzzer target: the trajectory-log JSON plan parser (app::ParsePlanText, JSON format:
// nlohmann parse, twin::LogFromJson, the structural plan checks). Any input must either parse
// or throw twin::InputError (the CLI's exit 2); any other exception, crash or hang is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/plan_input.h"
#include "twin/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    twinpick::app::ParsePlanText(text, twinpick::app::PlanFormat::kLogJson, "fuzz.json");
  } catch (const twinpick::twin::InputError&) {
    // Bad input, reported as such: fine.
  }
  return 0;
}
