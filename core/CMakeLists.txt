# quadify_core: the paper's method as a pure library (no gRPC, protobuf, logging or files).
add_library(quadify_core
  src/status.cpp
  src/mesh.cpp
  src/validation.cpp
  src/field.cpp
  src/quality.cpp
  src/pairing.cpp
  src/split.cpp
  src/smoothing.cpp
  src/metrics.cpp
  src/pipeline.cpp
)
target_include_directories(quadify_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadify_core PUBLIC Eigen3::Eigen)
set_target_properties(quadify_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
