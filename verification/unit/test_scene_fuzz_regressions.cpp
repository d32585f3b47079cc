// Replays the kept scene inputs (verification/fuzz/regressions/, see its README): each must be
// parsed or refused with a SceneError, nothing else, and promptly.
#include "../fuzz/fuzz_input.hpp"

#include <gtest/gtest.h>

#include <chrono>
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
    const auto start = std::chrono::steady_clock::now();
    EXPECT_NO_THROW(seep::fuzz::parse_scene_input(text.str()));
    // A hang is a bug too: the slowest input took 44 s before its fix, 2 ms after.
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
    ++inputs;
  }
  EXPECT_GT(inputs, 0) << "no inputs in " << dir;
}

} // namespace
