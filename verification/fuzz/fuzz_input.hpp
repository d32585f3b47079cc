// One fuzz input: leading lines "--set key=value" are command-line overrides, the rest is the
// scene text. Shared by the fuzzer and the regression test that replays the inputs it found.
#pragma once

#include "seep/scene.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace seep::fuzz {

/// Parses and validates the input; bad input is a SceneError, caught here. Anything else that
/// escapes is a bug.
inline void parse_scene_input(std::string_view input) {
  std::vector<std::string> overrides;
  constexpr std::string_view prefix = "--set ";
  while (input.starts_with(prefix)) {
    const std::size_t end = input.find('\n');
    overrides.emplace_back(input.substr(prefix.size(), end - prefix.size()));
    input = end == std::string_view::npos ? std::string_view{} : input.substr(end + 1);
  }
  try {
    parse_scene(std::string(input), "fuzz.toml", overrides);
  } catch (const SceneError&) {
    // Refused with a message: what bad input should get.
  }
}

} // namespace seep::fuzz
