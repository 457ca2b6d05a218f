# pullbounds::core — configs, geometry, mechanics, solvers, sweep, fit and
# table writers. CGAL is confined to geometry/polygon_validity.cpp and
# solve/reference_solver.cpp (which also holds solve_exact_lp, lp/exact_lp.h).
add_library(pullbounds_core STATIC
  # The slowest translation units first (CGAL's exact LP ~30 s, then Eigen's
  # dense solvers): with make -j2 they overlap the many small ones instead of
  # finishing last while the other core idles.
  solve/reference_solver.cpp
  fit/fourier_fit.cpp
  fit/dual_qp.cpp
  geometry/polygon_validity.cpp
  simulate/pressure_distribution.cpp
  config/config.cpp
  config/yaml_reader.cpp
  config/scene_yaml.cpp
  experiments/convergence_distance.cpp
  experiments/pulling_experiment.cpp
  experiments/table1.cpp
  experiments/discretization_error.cpp
  fit/fit_options.cpp
  cells/cell_union.cpp
  cells/certify_grid.cpp
  cells/float_certificates.cpp
  fit/sweep_fits.cpp
  sweep/sweep_summary.cpp
  sweep/half_turn.cpp
  geometry/discretize.cpp
  geometry/npod.cpp
  geometry/polygon.cpp
  geometry/cop_rules.cpp
  geometry/shapes.cpp
  io/atomic_output.cpp
  io/json_text.cpp
  mechanics/bound_class.cpp
  mechanics/support_set.cpp
  outer/outer_cells.cpp
  mechanics/near_contact.cpp
  model/object_model.cpp
  online/online_object.cpp
  online/save_table.cpp
  simulate/table_contact.cpp
  simulate/true_motion.cpp
  solve/bound_result.cpp
  cells/cell_solver.cpp
  cells/cor_arc.cpp
  cells/cor_interpolation.cpp
  cells/node_problem.cpp
  cells/node_root.cpp
  outer/outer_solver.cpp
  outer/outer_relaxation.cpp
  outer/knapsack_pricer.cpp
  outer/fill_pool.cpp
  outer/outer_master.cpp
  outer/outer_reference.cpp
  outer/outer_envelope.cpp
  solve/cor_breakpoints.cpp
  solve/fast_solver.cpp
  solve/omega_cover.cpp
  solve/frame_problem.cpp
  solve/solve_bound.cpp
  lp/three_row_simplex.cpp
  lp/three_row_kernels.cpp
  lp/three_row_ratio_test.cpp
  lp/weak_dual_bound.cpp
  sweep/sweep.cpp
  table/sweep_file.cpp
  table/discretization_file.cpp
  table/geometry_writer.cpp
  table/table_writer.cpp
  table/table_recompute.cpp
)
# The moment loops of the two solvers vectorise only without errno from sqrt
# and without trapping on the lanes they discard; neither changes a result
# (no code reads errno or FP exception flags).
# The hot loops (the moment passes of fast_solver.cpp and cell_solver.cpp, the
# simplex pricing and dual ratio test of three_row_simplex.cpp) have one clone
# per vector width (AVX-512, AVX2, baseline); -ffp-contract=off
# keeps every clone's results bit-identical (no FMA). -fno-rounding-math undoes
# CGAL's -frounding-math (it reaches every core file through the link
# interface) for these files, which never change the rounding mode: with it
# GCC keeps the loops scalar; the results are the same (round to nearest).
# -fno-semantic-interposition: the library is position-independent (the
# Python module links it), and without it GCC may not inline or call
# directly a function of the same file that another library could
# interpose; nothing interposes ours (measured: a cold fraction pair on
# make bench's ~600 points 5% faster).
set_source_files_properties(solve/fast_solver.cpp cells/cell_solver.cpp cells/cor_arc.cpp cells/node_problem.cpp
  cells/node_root.cpp outer/outer_solver.cpp outer/outer_relaxation.cpp outer/knapsack_pricer.cpp outer/fill_pool.cpp outer/outer_master.cpp
  lp/three_row_simplex.cpp
  lp/three_row_kernels.cpp lp/three_row_ratio_test.cpp lp/weak_dual_bound.cpp solve/omega_cover.cpp solve/frame_problem.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off;-fno-rounding-math;-fno-semantic-interposition")
add_library(pullbounds::core ALIAS pullbounds_core)
target_include_directories(pullbounds_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pullbounds_core
  PUBLIC pullbounds::runtime Eigen3::Eigen OpenMP::OpenMP_CXX
  # No core header includes yaml-cpp, CGAL or the runtime's internal headers
  # except the table writers' (geometry_writer.h, sweep_file.h): the stages
  # and tests that include those link pullbounds_runtime_internal themselves.
  PRIVATE yaml-cpp CGAL::CGAL pullbounds_runtime_internal)
