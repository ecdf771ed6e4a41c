# quadify_core: the paper's method as a pure library (no gRPC, protobuf, logging or files).
add_library(quadify_core
  src/status.cpp
  src/mesh.cpp
  src/validation.cpp
  src/planar_overlap.cpp
  src/field/direction_field.cpp
  src/field/triangle_locator.cpp
  src/field/grid.cpp
  src/field/samples.cpp
  src/field/boundary.cpp
  src/field/harmonic.cpp
  src/field/surface_harmonic.cpp
  src/field/attached.cpp
  src/field/field_options.cpp
  src/numerical/sparse_matrix.cpp
  src/numerical/multigrid.cpp
  src/numerical/linear_solve.cpp
  src/field/surface_field.cpp
  src/geometry.cpp
  src/surface.cpp
  src/quality.cpp
  src/pairing.cpp
  src/planar_scoring.cpp
  src/surface_scoring.cpp
  src/pairing_strategy.cpp
  src/retriangulate/flip.cpp
  src/repair.cpp
  src/repair/candidate_graph.cpp
  src/retriangulate/point_placement.cpp
  src/retriangulate/remesh.cpp
  src/spatial_order.cpp
  src/matching.cpp
  src/split.cpp
  src/smoothing.cpp
  src/quad_descent.cpp
  src/surface_projection.cpp
  src/metrics.cpp
  src/pipeline.cpp
  src/option_names.cpp
  src/retriangulate/predicates.cpp
  src/retriangulate/cdt.cpp
)
target_include_directories(quadify_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(quadify_core PUBLIC Eigen3::Eigen)
quadify_precompile_core_headers(quadify_core)
# LEMON (Debian liblemon-dev, header-only for what we use) for the weighted blossom of --pairing optimal.
# LEMON 1.3.1 uses std::allocator members that C++20 removed, so its one translation unit is C++17.
find_package(LEMON REQUIRED CONFIG NAMES lemon LEMON)
add_library(quadify_lemon_matching OBJECT src/lemon_matching.cpp)
target_include_directories(quadify_lemon_matching SYSTEM PRIVATE ${LEMON_INCLUDE_DIRS})
set_target_properties(quadify_lemon_matching PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON)
target_sources(quadify_core PRIVATE $<TARGET_OBJECTS:quadify_lemon_matching>)
set_target_properties(quadify_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The exact predicates' expansion arithmetic needs every product and sum rounded on its own (no fused multiply-add).
set_source_files_properties(src/retriangulate/predicates.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# So do the loops on vector lanes (src/field/lanes.hpp: eq. 9 on a surface, the cube blend, a field per triangle, and
# the planar and surface scoring, src/quad_lanes.hpp), compiled for AVX-512 (whose instructions include fused multiply-adds) or AVX2 beside the
# baseline: the same bits on each. Without errno (which nothing reads), a square root on vector lanes is one instruction.
set_source_files_properties(src/field/samples.cpp src/field/surface_field.cpp src/planar_scoring.cpp src/surface_scoring.cpp
                            PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno")
# Their own flags, so the precompiled headers (built with the target's) are left out of them.
set_source_files_properties(src/retriangulate/predicates.cpp src/field/samples.cpp src/field/surface_field.cpp
                            src/planar_scoring.cpp src/surface_scoring.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
