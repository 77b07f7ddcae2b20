// libFuzzer target: the CSV plan parser (workflows::ParsePlanText with format detection, then
// twin::PlannedFromCsv and the structural plan checks). Any input must either parse or throw
// twinpick::InputError (the CLI's exit 2); any other exception, crash or hang is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "workflows/validation/plan_input.h"
#include "common/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    twinpick::workflows::ParsePlanText(text, twinpick::workflows::PlanFormat::kCsv, "fuzz.csv");
  } catch (const twinpick::InputError&) {
    // Bad input, reported as such: fine.
  }
  try {
    twinpick::workflows::ParsePlanText(text, "fuzz.plan");  // the format detection in front
  } catch (const twinpick::InputError&) {
  }
  return 0;
}
