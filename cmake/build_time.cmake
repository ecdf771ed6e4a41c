# What shortens a clean build (CI's three builds from scratch, docs/PERFORMANCE.md "Build and CI time"); neither
# changes what is compiled or how it runs.
#
# QUADIFY_PCH: the core's standard and Eigen headers precompiled, once for the core and once for the mesh files'
# library: their sources spent most of their time parsing them. Only stable headers (one of ours would rebuild the
# set at every edit), and nothing relies on them: each source still includes what it uses. Not for the gRPC, gtest
# or JSON headers: a set that large (300 MB) costs each source more to load than it saves.
# QUADIFY_UNITY: the test programs and the client library compiled a batch of sources at a time (CMake's unity
# build), so that the headers and templates their sources share are compiled once per batch. Two sources of one such
# target must then not define the same name in an anonymous namespace (share the helper in a header instead).
#
# ccache cannot cache a compile that reads a precompiled header (unless told to be sloppy about it), so QUADIFY_PCH
# is off by default when ccache compiles (as the launcher, or first on PATH, and not CCACHE_DISABLE'd): its hits are
# worth more there.
if((CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache" OR CMAKE_CXX_COMPILER MATCHES "ccache") AND NOT "$ENV{CCACHE_DISABLE}")
  set(quadify_pch_default OFF)
else()
  set(quadify_pch_default ON)
endif()
option(QUADIFY_PCH "Precompile the core's standard and Eigen headers" ${quadify_pch_default})
option(QUADIFY_UNITY "Unity builds of the test programs and the client library" ON)

function(quadify_precompile_core_headers target)
  if(QUADIFY_PCH)
    target_precompile_headers(${target} PRIVATE
      <algorithm> <array> <atomic> <chrono> <cmath> <cstdint> <cstring> <functional> <limits> <map> <memory> <mutex>
      <optional> <set> <span> <string> <string_view> <thread> <utility> <vector> <Eigen/Core> <Eigen/Geometry>)
  endif()
endfunction()

function(quadify_unity_build target)
  set_target_properties(${target} PROPERTIES UNITY_BUILD ${QUADIFY_UNITY})
endfunction()
