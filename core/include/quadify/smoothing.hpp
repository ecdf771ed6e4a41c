// Moving interior nodes toward the centre of their neighbours; boundary nodes never move.
#pragma once

#include "quadify/control.hpp"
#include "quadify/mesh.hpp"

namespace quadify {

// kLaplacian: the paper's plain smoothing (each node to the mean of the nodes it shares an edge with).
// kGuarded: a move is kept only where no incident element inverts and the worst quality of the
// star does not drop; otherwise it is halved, then dropped.
enum class SmoothingMethod { kLaplacian, kGuarded };

// Returns false if cancelled (the mesh then holds the last finished iteration).
// Nodes on tagged edges and region borders stay fixed too.
bool smooth(QuadMesh& mesh, int iterations, SmoothingMethod method, const RunControl& control = {});

}  // namespace quadify
