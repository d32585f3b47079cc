// Replays every input the scene fuzzer found a bug with (verification/fuzz/regressions/): each
// must now be parsed or refused with a SceneError, nothing else.
#include "../fuzz/fuzz_input.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

TEST(SceneFuzzRegressions, EveryKeptInputIsParsedOrRefused) {
  const std::filesystem::path dir = SEEP_SOURCE_DIR "/verification/fuzz/regressions";
  int inputs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().filename() == "README.md") continue;
    std::ifstream file(entry.path(), std::ios::binary);
    std::ostringstream text;
    text << file.rdbuf();
    SCOPED_TRACE(entry.path().filename().string());
    EXPECT_NO_THROW(seep::fuzz::parse_scene_input(text.str()));
    ++inputs;
  }
  EXPECT_GT(inputs, 0) << "no inputs in " << dir;
}

} // namespace
