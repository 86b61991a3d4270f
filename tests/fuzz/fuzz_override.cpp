// libFuzzer: arbitrary bytes as a --set KEY=VALUE argument. A refusal must be a ScenarioError
// that leaves the scenario untouched; an accepted value must leave a scenario that validates or
// is refused by validate(), never anything else.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "implab/scenario_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  implab::Scenario sc;
  const std::string before = implab::scenarioToText(sc);
  try {
    implab::applyOverride(sc, text);
  } catch (const implab::ScenarioError&) {
    if (implab::scenarioToText(sc) != before) std::abort();  // a refusal changed something
    return 0;
  }
  try {
    implab::validate(sc);
    implab::scenarioFromJson(implab::scenarioToJson(sc));  // what it writes reads back
  } catch (const implab::ScenarioError&) {
  }
  return 0;
}
