// libFuzzer target: the trajectory-log JSON plan parser (workflows::ParsePlanText, JSON format:
// nlohmann parse, twin::LogFromJson, the structural plan checks). Any input must either parse
// or throw twinpick::InputError (the CLI's exit 2); any other exception, crash or hang is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "workflows/validation/plan_input.h"
#include "common/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    twinpick::workflows::ParsePlanText(text, twinpick::workflows::PlanFormat::kLogJson, "fuzz.json");
  } catch (const twinpick::InputError&) {
    // Bad input, reported as such: fine.
  }
  return 0;
}
