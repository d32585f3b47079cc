#include "hypre_system.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define SEEP_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SEEP_ADDRESS_SANITIZER 1
#endif
#endif
#ifdef SEEP_ADDRESS_SANITIZER
#include <sanitizer/lsan_interface.h>
#endif

#include <cstdlib>

namespace seep {

// hypre is built with MPI: one process, MPI_COMM_SELF. MPI and hypre start once, on the first
// AMG solver, and stop at exit.
void start_hypre() {
  static const bool started = [] {
#ifdef SEEP_ADDRESS_SANITIZER
    // What MPI and hypre allocate to start is theirs to keep (Open MPI frees little of it, and
    // in plugins it unloads, so no suppression could name it): not a leak of ours.
    __lsan_disable();
#endif
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      MPI_Init(nullptr, nullptr);
      std::atexit([] {
        int finalised = 0;
        MPI_Finalized(&finalised);
        if (!finalised) MPI_Finalize();
      });
#ifdef SEEP_ADDRESS_SANITIZER
      // The leak check runs before MPI_Finalize (atexit is last in, first out), for the same
      // reason: what it leaves behind is Open MPI's.
      std::atexit([] { __lsan_do_leak_check(); });
#endif
    }
    HYPRE_Init();
#ifdef SEEP_ADDRESS_SANITIZER
    __lsan_enable();
#endif
    return true;
  }();
  (void)started;
}

// BoomerAMG's settings for 2D/3D Poisson-like M-matrices: HMIS coarsening, extended+i
// interpolation (at most 4 entries per row), strong threshold 0.25 (the fastest of eight
// settings measured in 2D, docs/performance.md), after the scene's aggressive levels (HMIS
// twice, hypre's default multipass interpolation there); for hypre's own cycle (amg_cg_fresh),
// one hybrid symmetric Gauss-Seidel sweep (symmetric, as CG needs) and one V-cycle per
// application. amg_cg runs its own cycle on the hierarchy (amg_vcycle.cpp).
void configure_amg(HYPRE_Solver amg, const AmgSettings& settings) {
  HYPRE_BoomerAMGSetPrintLevel(amg, 0);
  HYPRE_BoomerAMGSetCoarsenType(amg, 10); // HMIS
  HYPRE_BoomerAMGSetInterpType(amg, 6);   // extended+i
  HYPRE_BoomerAMGSetPMaxElmts(amg, 4);
  HYPRE_BoomerAMGSetRelaxType(amg, 6); // hybrid symmetric Gauss-Seidel
  HYPRE_BoomerAMGSetNumSweeps(amg, 1);
  HYPRE_BoomerAMGSetStrongThreshold(amg, 0.25);
  HYPRE_BoomerAMGSetAggNumLevels(amg, settings.aggressive_levels);
  HYPRE_BoomerAMGSetTol(amg, 0.0);
  HYPRE_BoomerAMGSetMaxIter(amg, 1);
}

} // namespace seep
