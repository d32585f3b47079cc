// seepsph: command-line front end. Exit codes: 0 ok, 1 internal or I/O error, 2 bad input,
// 3 diverged.
#include "seep/scene.hpp"
#include "seep/scene_schema.hpp"
#include "seep/simulation.hpp"
#include "seep/version.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

namespace {

constexpr int exit_ok = 0, exit_error = 1, exit_bad_input = 2, exit_diverged = 3;

int run_command(const std::string& scene_path, const std::string& out_dir,
                const std::vector<std::string>& overrides, bool quiet) {
  const seep::Scene scene = seep::load_scene(scene_path, overrides);
  const std::filesystem::path dir = out_dir.empty() ? std::filesystem::path("output") / scene.name
                                                    : std::filesystem::path(out_dir);
  seep::RunOptions options;
  options.run_file = dir / (scene.name + ".h5");
  options.progress = !quiet;
  const seep::RunSummary s = seep::run_scene(scene, options);
  std::printf("%s: %s after %ld steps, t = %.6g s, %zu particles (%zu fluid), %.2f s wall, "
              "%.3g particle-steps/s\n",
              scene.name.c_str(), seep::to_string(s.status), s.steps, s.time, s.particles,
              s.fluid_particles, s.wall_seconds,
              s.wall_seconds > 0 ? s.steps * static_cast<double>(s.particles) / s.wall_seconds
                                 : 0.0);
  std::printf("time: neighbors %.2f s, kernel pairs %.2f s, PPE assembly %.2f s, PPE solve %.2f "
              "s (%.1f iterations per solve, worst residual %.2g), update %.2f s\n",
              s.timings.neighbors, s.timings.kernel_pairs, s.timings.ppe_assembly,
              s.timings.ppe_solve, s.steps ? static_cast<double>(s.ppe_iterations) / s.steps : 0.0,
              s.ppe_residual_max, s.timings.update);
  std::printf("run file: %s\n", options.run_file->c_str());
  if (s.status == seep::RunStatus::diverged) {
    std::fprintf(stderr, "seepsph: diverged: %s\n", s.message.c_str());
    return exit_diverged;
  }
  if (s.status != seep::RunStatus::ok) {
    std::fprintf(stderr, "seepsph: failed: %s\n", s.message.c_str());
    return exit_error;
  }
  return exit_ok;
}

int check_command(const std::string& scene_path, const std::vector<std::string>& overrides) {
  const seep::Scene scene = seep::load_scene(scene_path, overrides);
  std::printf("%s: valid %dD scene '%s'\n", scene_path.c_str(), scene.dim, scene.name.c_str());
  return exit_ok;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"seepsph: stabilized ISPH for free-surface and seepage flow"};
  app.footer("Exit status: 0 ok, 1 internal or I/O error, 2 bad input (scene or arguments),\n"
             "3 run diverged (the run file records status 'diverged' and why).");
  app.set_version_flag("--version",
                       std::string("seepsph ") + seep::version + " (" + seep::git_commit + ")");
  app.require_subcommand(1);

  std::string scene_path, out_dir;
  std::vector<std::string> overrides;
  bool quiet = false;
  auto* run = app.add_subcommand("run", "Run a scene and write its HDF5 run file (+ XDMF)");
  run->add_option("scene", scene_path, "Scene file (TOML)")->required();
  run->add_option("-o,--output", out_dir, "Output folder (default: output/<scene name>)");
  run->add_option("--set", overrides, "Override a scene value: key.path=value (repeatable)");
  run->add_flag("-q,--quiet", quiet, "No progress output");

  auto* check = app.add_subcommand("check", "Validate a scene file and exit");
  check->add_option("scene", scene_path, "Scene file (TOML)")->required();
  check->add_option("--set", overrides, "Override a scene value: key.path=value (repeatable)");

  app.add_subcommand("schema", "Print the scene-file reference (docs/scenes.md) as Markdown");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? exit_ok : exit_bad_input;
  }

  try {
    if (app.got_subcommand(run)) return run_command(scene_path, out_dir, overrides, quiet);
    if (app.got_subcommand(check)) return check_command(scene_path, overrides);
    std::cout << seep::scene_schema_markdown();
    return exit_ok;
  } catch (const seep::SceneError& e) {
    std::fprintf(stderr, "seepsph: %s\n", e.what());
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seepsph: error: %s\n", e.what());
    return exit_error;
  }
}
