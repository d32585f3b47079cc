// seepsph: command-line front end. Exit codes: 0 ok, 1 internal or I/O error, 2 bad input,
// 3 diverged, 130 interrupted (SIGINT; a final checkpoint is written).
#include "seep/checkpoint.hpp"
#include "seep/scene.hpp"
#include "seep/scene_schema.hpp"
#include "seep/simulation.hpp"
#include "seep/version.hpp"

#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

namespace {

constexpr int exit_ok = 0, exit_error = 1, exit_bad_input = 2, exit_diverged = 3,
              exit_interrupted = 130; // 128 + SIGINT, as a shell reports a signalled program

volatile std::sig_atomic_t stop_requested = 0;

// The first SIGINT asks the run to stop after its step; SA_RESETHAND makes a second one kill.
void install_stop_handler() {
  struct sigaction action {};
  action.sa_handler = [](int) { stop_requested = 1; };
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
}

struct RunArguments {
  std::string scene_path, out_dir, restart_path;
  std::vector<std::string> overrides;
  std::optional<long> max_particles;
  long checkpoint_every = 0;
  bool quiet = false;
};

// The CLI's own particle limit, beside the scene's output.max_particles.
void check_limit(const seep::Scene& scene, std::optional<long> max_particles) {
  if (max_particles) seep::check_particle_limit(scene, *max_particles, "--max-particles");
}

int run_command(const RunArguments& a) {
  if (a.scene_path.empty() == a.restart_path.empty())
    throw seep::SceneError("run: give a scene file or --restart CHECKPOINT, not both or neither");
  std::optional<seep::Checkpoint> restart;
  if (!a.restart_path.empty()) restart = seep::read_checkpoint(a.restart_path);
  const seep::Scene scene =
      restart ? seep::parse_scene(restart->scene_text, restart->scene_path, a.overrides)
              : seep::load_scene(a.scene_path, a.overrides);
  check_limit(scene, a.max_particles);
  const std::filesystem::path dir = a.out_dir.empty() ? std::filesystem::path("output") / scene.name
                                                      : std::filesystem::path(a.out_dir);
  seep::RunOptions options;
  options.run_file = dir / (scene.name + ".h5");
  options.progress = !a.quiet;
  options.checkpoint_file = dir / (scene.name + ".checkpoint.h5");
  options.checkpoint_every = a.checkpoint_every;
  options.restart = restart ? &*restart : nullptr;
  options.stop = &stop_requested;
  install_stop_handler();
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
  if (s.status == seep::RunStatus::interrupted) {
    std::fprintf(stderr, "seepsph: %s; checkpoint %s (continue with: seepsph run --restart %s)\n",
                 s.message.c_str(), options.checkpoint_file->c_str(),
                 options.checkpoint_file->c_str());
    return exit_interrupted;
  }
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

int check_command(const std::string& scene_path, const std::vector<std::string>& overrides,
                  std::optional<long> max_particles) {
  const seep::Scene scene = seep::load_scene(scene_path, overrides);
  check_limit(scene, max_particles);
  std::printf("%s: valid %dD scene '%s'\n", scene_path.c_str(), scene.dim, scene.name.c_str());
  return exit_ok;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"seepsph: stabilized ISPH for free-surface and seepage flow"};
  app.footer("Exit status: 0 ok, 1 internal or I/O error, 2 bad input (scene or arguments),\n"
             "3 run diverged (the run file records status 'diverged' and why),\n"
             "130 interrupted by SIGINT (after writing a final checkpoint).");
  app.set_version_flag("--version",
                       std::string("seepsph ") + seep::version + " (" + seep::git_commit + ")");
  app.require_subcommand(1);

  RunArguments a;
  auto* run = app.add_subcommand("run", "Run a scene and write its HDF5 run file (+ XDMF)");
  run->add_option("scene", a.scene_path, "Scene file (TOML); not with --restart");
  run->add_option("-o,--output", a.out_dir, "Output folder (default: output/<scene name>)");
  run->add_option("--set", a.overrides, "Override a scene value: key.path=value (repeatable)");
  run->add_flag("-q,--quiet", a.quiet, "No progress output");
  run->add_option("--restart", a.restart_path,
                  "Continue from a checkpoint (<output>/<name>.checkpoint.h5); its scene is used");
  run->add_option("--checkpoint-every", a.checkpoint_every,
                  "Write <output>/<name>.checkpoint.h5 every N steps (also on SIGINT)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--max-particles", a.max_particles,
                  "Refuse a scene needing more particles than N")
      ->check(CLI::PositiveNumber);

  auto* check = app.add_subcommand("check", "Validate a scene file and exit");
  check->add_option("scene", a.scene_path, "Scene file (TOML)")->required();
  check->add_option("--set", a.overrides, "Override a scene value: key.path=value (repeatable)");
  check
      ->add_option("--max-particles", a.max_particles,
                   "Refuse a scene needing more particles than N")
      ->check(CLI::PositiveNumber);

  app.add_subcommand("schema", "Print the scene-file reference (docs/scenes.md) as Markdown");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? exit_ok : exit_bad_input;
  }

  try {
    if (app.got_subcommand(run)) return run_command(a);
    if (app.got_subcommand(check)) return check_command(a.scene_path, a.overrides, a.max_particles);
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
