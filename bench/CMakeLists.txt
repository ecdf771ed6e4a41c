# Benchmarks: Google Benchmark per stage, and a one-shot pipeline run that reports wall time and peak memory.
find_package(benchmark REQUIRED)
if(NOT TARGET quadify_test_fixtures)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/support ${CMAKE_CURRENT_BINARY_DIR}/support)
endif()

add_executable(core_bench core_bench.cpp)
target_include_directories(core_bench PRIVATE ${PROJECT_SOURCE_DIR}/core/src)  # planar_overlap.hpp
target_link_libraries(core_bench PRIVATE quadify_core quadify_test_fixtures benchmark::benchmark)

add_executable(pairing_bench pairing_bench.cpp)
target_link_libraries(pairing_bench PRIVATE quadify_core quadify_test_fixtures benchmark::benchmark)

add_executable(pipeline_peak pipeline_peak.cpp)
target_link_libraries(pipeline_peak PRIVATE quadify_core quadify_test_fixtures)

add_executable(field_compare field_compare.cpp)
target_link_libraries(field_compare PRIVATE quadify_core quadify_test_fixtures)

add_executable(make_mesh make_mesh.cpp)
target_link_libraries(make_mesh PRIVATE quadify_test_fixtures quadify_mesh_io)

add_executable(pairing_probe pairing_probe.cpp)
target_link_libraries(pairing_probe PRIVATE quadify_client_lib)

# The CPU time of the planar pipeline's first stages taken apart (docs/PERFORMANCE.md, issue 12's core figures).
add_executable(stage_cpu stage_cpu.cpp)
target_include_directories(stage_cpu PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(stage_cpu PRIVATE quadify_client_lib)

# A Lagrangian lower bound (LEMON's weighted blossom, reached through the core's internal wrapper) on what any
# pairing can reach: proves or fails to prove issue 4's e_g/e_d ceilings unreachable (bench/quality.py).
add_executable(target_bound target_bound.cpp)
target_include_directories(target_bound PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(target_bound PRIVATE quadify_client_lib)

# Reads and writes of one mesh file, timed (docs/PERFORMANCE.md, "Mesh files at disk speed").
add_executable(mesh_io_bench mesh_io_bench.cpp)
target_link_libraries(mesh_io_bench PRIVATE quadify_mesh_io)

# Issue 9's figures on curved surfaces (scripts/make-surface-meshes), measured apart from the core's metrics
# (docs/QUALITY.md, "Curved surfaces").
add_executable(surface_quality surface_quality.cpp)
target_link_libraries(surface_quality PRIVATE quadify_core quadify_mesh_io)

# A mesh converted flat and bent (cylinder, saddle) with the same numbering (docs/PERFORMANCE.md).
add_executable(curved_speed curved_speed.cpp)
target_link_libraries(curved_speed PRIVATE quadify_core quadify_test_fixtures)
target_include_directories(curved_speed PRIVATE ${PROJECT_SOURCE_DIR}/proto/include)  # process_memory.hpp alone

# The stages of that figure a surface changes (validation, metrics, repair), one at a time on one thread.
add_executable(surface_stages surface_stages.cpp)
target_link_libraries(surface_stages PRIVATE quadify_core quadify_test_fixtures benchmark::benchmark)
target_include_directories(surface_stages PRIVATE ${PROJECT_SOURCE_DIR}/proto/include)  # process_memory.hpp alone

# The burst of bench/admission_burst.py from C++ threads (--cpp-client): the client-side refusal latency without
# the Python client's own per-call cost.
add_executable(burst_client burst_client.cpp)
target_link_libraries(burst_client PRIVATE quadify_proto)

# The lean load generator of bench/small-requests: chains of callback calls, the request sent as bytes, each response's
# quad and triangle counts read from its wire bytes (issue 12 item 4).
add_executable(small_client small_client.cpp)
target_link_libraries(small_client PRIVATE quadify_client_lib)

add_executable(heap_by_stage heap_by_stage.cpp)
target_link_libraries(heap_by_stage PRIVATE quadify_client_lib)

# The core's CPU per conversion and per triangle over many conversions of one mesh in one process (issue 12 item 4).
add_executable(request_cost request_cost.cpp)
target_link_libraries(request_cost PRIVATE quadify_client_lib)

# The constrained Delaunay triangulation that remesh uses, on about 500k points (docs/PERFORMANCE.md).
add_executable(cdt_bench cdt_bench.cpp)
target_include_directories(cdt_bench PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_link_libraries(cdt_bench PRIVATE quadify_test_fixtures benchmark::benchmark)
# CGAL (GPL-3) for the side-by-side comparison only, when installed (scripts/debian-packages.txt, [compare]).
find_package(CGAL QUIET)
if(CGAL_FOUND)
  target_compile_definitions(cdt_bench PRIVATE QUADIFY_BENCH_CGAL)
  target_link_libraries(cdt_bench PRIVATE CGAL::CGAL)
endif()

# Repair before and after flip_toward_field on one mesh and field, side by side (docs/QUALITY.md, issue 13 item 2).
add_executable(flip_probe flip_probe.cpp)
target_link_libraries(flip_probe PRIVATE quadify_client_lib)

# The dominant mesh of remesh + repair, its all-quad split and the split smoothed by each method, side by side, the
# split's e_g grouped by the parents' (docs/QUALITY.md, issue 13's mesh 1B recipe).
add_executable(smooth_probe smooth_probe.cpp)
target_link_libraries(smooth_probe PRIVATE quadify_client_lib)

# What a converted mesh's e_g is made of: skew, aspect and taper per quad (docs/QUALITY.md, remesh on graded meshes).
add_executable(quad_shape quad_shape.cpp)
target_link_libraries(quad_shape PRIVATE quadify_core quadify_mesh_io)
