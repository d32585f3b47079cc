// libFuzzer target over the scene parser and validator (fuzz_input.hpp says what an input is).
// A sanitizer report, an exception other than SceneError or a hang is a bug; ci/fuzz runs it,
// and the inputs of crashes found are kept in verification/fuzz/regressions/.
#include "fuzz_input.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  seep::fuzz::parse_scene_input(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
