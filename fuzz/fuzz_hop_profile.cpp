// The hop profile loader (control/hopping/hop_profile.hpp, the YAML of configs/profiles and
// of a job's profile_yaml) on any text: it returns a profile that passes its own check, or
// throws plant::ConfigError, and nothing else.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "control/hopping/hop_profile.hpp"
#include "plant/plant_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kurmet;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const control::ProfileRange range;
  try {
    const control::HopProfile profile = control::ParseHopProfile(text, "fuzz", range);
    if (!control::CheckHopProfile(profile, range).empty()) std::abort();
    (void)profile.total_hops();
  } catch (const plant::ConfigError&) {
  }
  return 0;
}
