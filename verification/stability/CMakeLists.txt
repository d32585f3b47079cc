add_executable(stability_case stability_case.cpp)
target_link_libraries(stability_case PRIVATE seep seep_warnings CLI11::CLI11)

# Stability sweeps (docs/method.md, section 14). Each test runs one study over
# its swept settings and passes when its --expect lines hold: the paper's settings come out as
# measured, known-bad settings unstable. Small runs: one OpenMP thread each, two at a time.
# The paper's settings: alpha = 0.01, cfl = 0.2, implicit drag, no shifting, no remeshing (the
# project's default porosity profile smoothed_resistance, docs/method.md section 10).
# These sweeps were measured under the former defaults, which they name (solver.scheme =
# "steady"; docs/method.md, section 4), and the dam break to T = 4 (the front at the right
# wall), as they were measured.
function(seep_stability_sweep name tier timeout)
  add_test(NAME verification.${name} COMMAND stability_case ${ARGN} --set solver.scheme=steady
           --case ${name} --results ${SEEP_RESULTS_DIR})
  set_tests_properties(verification.${name} PROPERTIES LABELS "verification;${tier}"
                       TIMEOUT ${timeout} ENVIRONMENT OMP_NUM_THREADS=1)
endfunction()

set(tank ${PROJECT_SOURCE_DIR}/scenes/hydrostatic_2d.toml)
set(dam_break ${PROJECT_SOURCE_DIR}/scenes/dam_break_2d.toml --set time.t_end=0.34488
    --set solver.scheme=steady)

# 1. The relaxation coefficient alpha: still tank (quick H/20 for 5 s, nightly H/25 for 20 s)
# and dam break (quick L/20, nightly L/25). The dam break at the paper's settings diverges at
# these dx (known, docs/surface-stability.md; at L/16 it reaches t_end, degraded): expected
# unstable until that is fixed. With the surface-band Fickian shifting it runs, and its wall
# pressure is noisier than the free-surface condition's known error (degraded).
set(alpha_tank ${tank} --study still_tank --sweep solver.alpha=0,0.001,0.01,0.1,1
    --expect alpha=0.01:stable)
seep_stability_sweep(stability_alpha_tank quick 600 ${alpha_tank}
                     --set discretisation.dx=0.025 --set time.t_end=5)
seep_stability_sweep(stability_alpha_tank.full nightly 1800 ${alpha_tank}
                     --set discretisation.dx=0.02 --set time.t_end=20)
set(alpha_dam_break ${dam_break} --study dam_break
    --expect shifting=none,alpha=0.01:unstable --expect shifting=fickian,alpha=0.01:degraded)
seep_stability_sweep(stability_alpha_dam_break quick 600 ${alpha_dam_break}
                     --sweep solver.alpha=0,0.01,1 --sweep solver.shifting=none,fickian)
seep_stability_sweep(stability_alpha_dam_break.full nightly 1800 ${alpha_dam_break}
                     --sweep solver.alpha=0,0.001,0.01,0.1,1 --sweep solver.shifting=none,fickian
                     --set discretisation.dx=0.00584)
# The density term where a free-surface particle is in the support: masked (the default) or
# only where the water is denser than its target ("compression"; docs/method.md, section 3).
# Without it the front along the floor compresses (n/n_0 1.2-1.25 by t = 0.08 s at L/20) and
# passes into the floor. At alpha = 0.1 "compression" runs to t_end at L/20 and L/25
# (degraded by the wall pressure's noise); the paper's alpha = 0.01 diverges either way.
set(surface_density_dam_break ${dam_break} --study dam_break --sweep solver.alpha=0.01,0.1,1
    --sweep solver.alpha_near_surface=off,compression
    --expect alpha=0.01,alpha_near_surface=off:unstable
    --expect alpha=0.1,alpha_near_surface=compression:degraded)
seep_stability_sweep(stability_surface_density_dam_break quick 600 ${surface_density_dam_break})
seep_stability_sweep(stability_surface_density_dam_break.full nightly 1800
                     ${surface_density_dam_break} --set discretisation.dx=0.00584)

# The neighbor-count surface test (docs/method.md, section 3): clumps of a few particles are
# surface particles whatever their n_i. At alpha = 0.01 with the density term at compressed
# surface water it carries the dam break to t_end at L/16, L/20, L/25 with either wall flux
# (degraded: drift 4-6%), where without it four of those six runs diverge; with the term masked
# (the paper's) it only moves the divergence later.
set(neighbor_count_dam_break ${dam_break} --study dam_break --sweep solver.alpha=0.01
    --sweep solver.surface_neighbor_fraction=0,0.5 --sweep solver.alpha_near_surface=off,compression
    --expect surface_neighbor_fraction=0,alpha_near_surface=off:unstable
    --expect surface_neighbor_fraction=0.5,alpha_near_surface=compression:degraded)
seep_stability_sweep(stability_neighbor_count_dam_break quick 600 ${neighbor_count_dam_break})
seep_stability_sweep(stability_neighbor_count_dam_break.full nightly 1800
                     ${neighbor_count_dam_break} --set discretisation.dx=0.00584)

# The paper's own pressure gradient (eq. 12, symmetric) with the three surface and wall measures
# above (the density term at compressed surface water, the neighbor count, the normal wall flux):
# the first set without shifting that reaches t_end at L/16, L/20 and L/25 with the density
# drift within its 1% (0.28, 0.19, 0.05%); the corrected gradient with the same measures drifts
# 4-6%. Both are degraded: the wall-foot pressure's noise stays 55-62 times its tolerance
# (docs/surface-stability.md).
set(surface_and_wall_measures --set solver.alpha_near_surface=compression
    --set solver.surface_neighbor_fraction=0.5 --set solver.wall_flux=normal)
set(gradient_dam_break ${dam_break} --study dam_break --set solver.alpha=0.01
    --sweep solver.pressure_gradient=symmetric,corrected ${surface_and_wall_measures}
    --expect pressure_gradient=symmetric:degraded
    --expect pressure_gradient=symmetric:within=density_drift_rel
    --expect pressure_gradient=corrected:degraded)
seep_stability_sweep(stability_gradient_dam_break quick 600 ${gradient_dam_break})
seep_stability_sweep(stability_gradient_dam_break.full nightly 1800 ${gradient_dam_break}
                     --sweep discretisation.dx=0.009125,0.0073,0.00584)
# The within form can fail: the corrected gradient's drift (4.6% at L/20) is beyond its 1%.
add_test(NAME verification.stability_expect_within_fails
         COMMAND stability_case ${dam_break} --study dam_break --case stability_expect_within
                 --sweep solver.pressure_gradient=corrected ${surface_and_wall_measures}
                 --expect pressure_gradient=corrected:within=density_drift_rel
                 --results ${CMAKE_CURRENT_BINARY_DIR}/expect_within)
set_tests_properties(verification.stability_expect_within_fails PROPERTIES
  LABELS "verification;quick" TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1
  PASS_REGULAR_EXPRESSION "FAIL: expected density_drift_rel within tolerance: so in 0 of 1")
add_test(NAME verification.stability_expect_rejects_bad_form
         COMMAND stability_case ${dam_break} --study dam_break --case stability_expect_form
                 --sweep solver.alpha=0.01 --expect alpha=0.01:within=
                 --results ${CMAKE_CURRENT_BINARY_DIR}/expect_form)
set_tests_properties(verification.stability_expect_rejects_bad_form PROPERTIES
  LABELS "verification;quick" TIMEOUT 60
  PASS_REGULAR_EXPRESSION "expected VARIANT:stable\\|degraded\\|unstable or VARIANT:within=METRIC")

# The wall rows' flux along the face normal (docs/method.md, section 4): at the paper's settings
# the dam break then runs to t_end at L/20 (degraded: drift 9.8%) where the full r_ij diverges,
# and still diverges at L/25 (t = 0.32 s). Under amg_cg instead of the scene's cholmod it
# diverges at L/20 too (t = 0.33 s, at the impact on the right wall): its survival turns on the
# solvers' 1e-8 differences.
set(wall_flux_dam_break ${dam_break} --study dam_break --sweep solver.alpha=0.01
    --sweep solver.wall_flux=radial,normal --expect wall_flux=radial:unstable)
seep_stability_sweep(stability_wall_flux_dam_break quick 600 ${wall_flux_dam_break}
                     --expect wall_flux=normal:degraded)
seep_stability_sweep(stability_wall_flux_dam_break.full nightly 1800 ${wall_flux_dam_break}
                     --expect wall_flux=normal:unstable --set discretisation.dx=0.00584)
# 2. The time step: cfl for each PPE form (alpha = 0 divergence-free, 0.01 the paper's, 1 the
# density-invariant form; docs/method.md section 14), over the range the scene validator allows,
# cfl in (0, 1]; the force limit (0.25 sqrt(h/g)) does not bind there in either scene.
set(cfl_tank ${tank} --study still_tank --set discretisation.dx=0.025
    --expect alpha=0.01,cfl=0.2:stable)
seep_stability_sweep(stability_cfl_tank quick 600 ${cfl_tank} --sweep time.cfl=0.05,0.2,1
                     --sweep solver.alpha=0,0.01,1 --set time.t_end=1)
seep_stability_sweep(stability_cfl_tank.full nightly 1800 ${cfl_tank}
                     --sweep time.cfl=0.05,0.1,0.2,0.4,0.7,1
                     --sweep solver.alpha=0,0.01,1 --set time.t_end=5)
set(cfl_dam_break ${dam_break} --study dam_break --set solver.shifting=fickian
    --expect alpha=0.01,cfl=0.2:degraded)
seep_stability_sweep(stability_cfl_dam_break quick 600 ${cfl_dam_break}
                     --sweep time.cfl=0.05,0.2,1 --sweep solver.alpha=0,0.01,1
                     --set discretisation.dx=0.009125)
seep_stability_sweep(stability_cfl_dam_break.full nightly 1800 ${cfl_dam_break}
                     --sweep time.cfl=0.05,0.1,0.2,0.4,0.7,1 --sweep solver.alpha=0,0.01,1
                     --set discretisation.dx=0.00584)

# 3. Drag stiffness, a dt = 0.01 .. 100 (the whole sweep is small: quick only). Explicit drag
# must fail beyond a dt = 2 Cr/eps = 6.3; implicit (the paper's) must hold everywhere.
seep_stability_sweep(stability_drag quick 600 ${PROJECT_SOURCE_DIR}/scenes/riccati_box_2d.toml
                     --study drag_stiffness --sweep solver.drag_treatment=explicit,implicit
                     --sweep a_dt=0.01,0.1,1,10,100 --expect drag_treatment=implicit:stable
                     --expect drag_treatment=explicit,a_dt=100:unstable)

# 4. Porosity jump at the block's top face, sharp against kernel-smoothed eps, with and without
# the paper's literal alpha term at the jump, for pore-velocity advection (two particle
# lattices meet at the face; with Darcy-velocity advection there is one lattice and the block is
# exact). Quick H/25 to 2 s; nightly H/50, and both advections.
set(porosity ${PROJECT_SOURCE_DIR}/scenes/porous_hydrostatic_2d.toml --study porosity_jump
    --sweep solver.porosity_profile=sharp,smoothed,smoothed_resistance
    --sweep solver.alpha_at_porosity_jumps=off,on
    --expect porosity_profile=smoothed_resistance,alpha_at_porosity_jumps=off:stable)
seep_stability_sweep(stability_porosity_jump quick 600 ${porosity}
                     --set solver.mound_advection=pore --set discretisation.dx=0.02)
seep_stability_sweep(stability_porosity_jump.full nightly 1800 ${porosity}
                     --sweep solver.mound_advection=pore,darcy --set discretisation.dx=0.01)

# 5. Particle disorder: the Taylor-Green vortex to t = 5 with and without shifting, with and
# without remeshing (quick nx = 25, nightly nx = 50). The paper's (no shifting, no remeshing)
# loses the vortex to the strained lattice without blowing up (degraded); remeshing holds it.
set(disorder ${PROJECT_SOURCE_DIR}/scenes/taylor_green_2d.toml --study taylor_green_disorder
    --sweep solver.shifting=none,fickian --sweep solver.remeshing=none,lattice
    --set time.t_end=5 --expect shifting=none,remeshing=none:degraded
    --expect remeshing=lattice:stable)
seep_stability_sweep(stability_taylor_green quick 600 ${disorder} --set discretisation.dx=0.04)
seep_stability_sweep(stability_taylor_green.full nightly 1800 ${disorder}
                     --set discretisation.dx=0.02)

# 6. Linear stability of still water: the one-step map's spectrum about a settled still strip
# (periodic, dx = 2 cm; spectrum_study.hpp). With water's viscosity the paper's step amplifies a
# particle-pairing mode (growth per step, the same at dx = 2 and 1 cm) and a short surface wave
# from round-off: the still tank's long-run blow-up (docs/method.md, section 14). An artificial
# viscosity C h U with C = 0.01 holds every mode at dx = 2 cm, C = 0.005 does not.
set(spectrum ${PROJECT_SOURCE_DIR}/scenes/still_strip_2d.toml --study surface_spectrum
    --expect artificial_viscosity=0,alpha=0.01:degraded --expect artificial_viscosity=0.02:stable)
seep_stability_sweep(stability_surface_spectrum quick 600 ${spectrum}
                     --sweep solver.artificial_viscosity=0,0.005,0.02 --sweep solver.alpha=0,0.01)
seep_stability_sweep(stability_surface_spectrum.full nightly 1800 ${spectrum}
                     --sweep solver.artificial_viscosity=0,0.005,0.01,0.02
                     --sweep solver.alpha=0,0.01,1 --sweep time.dt=0.0006,0.0015,0.003)
# dx = 1 cm (3 min a run, the eigenvalues of a 3200 x 3200 matrix): the same modes, the same C.
seep_stability_sweep(stability_surface_spectrum.fine nightly 1800 ${spectrum}
                     --sweep solver.artificial_viscosity=0,0.02 --sweep solver.alpha=0.01
                     --set discretisation.dx=0.01 --set time.dt=0.00075)
# The same viscosity in the dam break (L/20, alpha 0.01): it no longer diverges without
# shifting, but its density drifts (6.1%) and its wall pressure stays noisy (0.42 rho g H; 0.16
# with shifting): degraded at every C tried (0.01 .. 0.05), the linear modes are not all of it.
seep_stability_sweep(stability_viscosity_dam_break quick 600 ${dam_break} --study dam_break
                     --sweep solver.artificial_viscosity=0,0.02 --sweep solver.shifting=none,fickian
                     --expect artificial_viscosity=0,shifting=none:unstable
                     --expect artificial_viscosity=0.02:degraded)
# The kernel width h / dx at the paper's settings (the method's range is 1.2-1.3): in the moving
# water of the Kasama flume (with shifting) the pressure's step-to-step oscillation is 6-16 times
# smaller at 1.3 than at 1.2 (docs/method.md section 13); the still strip's spectrum does not
# change with it. The dam break: 1.2 diverges at L/20 and L/25, 1.3 reaches t_end at L/20
# (degraded: density drift 9%) and diverges at L/25, 1.5 reaches it at both (degraded: drift 6-7%).
set(kernel_width_dam_break ${dam_break} --study dam_break --sweep solver.alpha=0.01
    --sweep discretisation.h_over_dx=1.2,1.3,1.5 --expect h_over_dx=1.2:unstable
    --expect h_over_dx=1.5:degraded)
seep_stability_sweep(stability_kernel_width_dam_break quick 600 ${kernel_width_dam_break}
                     --expect h_over_dx=1.3:degraded)
seep_stability_sweep(stability_kernel_width_dam_break.full nightly 1800 ${kernel_width_dam_break}
                     --expect h_over_dx=1.3:unstable --set discretisation.dx=0.00584)

# The schemes (solver.scheme) on the dry dam break to T = 8, past the impact on the right wall:
# the robust set (the default) runs within every tolerance at L/20 (noise 0.0032 against
# 0.0125) and at L/40 (0.0020 against 0.0063; nightly); the paper's literal settings and the
# former defaults (steady) diverge (docs/method.md, section 4).
set(scheme_dam_break ${PROJECT_SOURCE_DIR}/scenes/dam_break_2d.toml --study dam_break
    --sweep solver.scheme=robust,paper,steady
    --expect scheme=paper:unstable --expect scheme=steady:unstable)
add_test(NAME verification.stability_scheme_dam_break COMMAND stability_case ${scheme_dam_break}
         --expect scheme=robust:stable --case stability_scheme_dam_break
         --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.stability_scheme_dam_break PROPERTIES
                     LABELS "verification;quick" TIMEOUT 600 ENVIRONMENT OMP_NUM_THREADS=1)
add_test(NAME verification.stability_scheme_dam_break.full
         COMMAND stability_case ${scheme_dam_break} --set discretisation.dx=0.00365
                 --expect scheme=robust:stable --case stability_scheme_dam_break
                 --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.stability_scheme_dam_break.full PROPERTIES
                     LABELS "verification;nightly" TIMEOUT 1800 ENVIRONMENT OMP_NUM_THREADS=1)
# The same schemes on still water (the tank at H/20 for 5 s): robust and steady hold it to
# 5e-9 sqrt(gH); the paper's symmetric gradient throws water over the wall at 0.43 s.
add_test(NAME verification.stability_scheme_still_tank
         COMMAND stability_case ${tank} --study still_tank --set discretisation.dx=0.025
                 --set time.t_end=5 --sweep solver.scheme=robust,steady,paper
                 --expect scheme=robust:stable --expect scheme=steady:stable
                 --expect scheme=paper:unstable --case stability_scheme_still_tank
                 --results ${SEEP_RESULTS_DIR})
set_tests_properties(verification.stability_scheme_still_tank PROPERTIES
                     LABELS "verification;quick" TIMEOUT 600 ENVIRONMENT OMP_NUM_THREADS=1)
