// One small mesh written by hand from the Gmsh and VTK format descriptions, in every encoding the readers
// take: nodes 10 (0,0), 20 (2,0), 30 (1,0), 40 (2,1), 50 (1,1), 60 (0,1); a quad 10-30-50-60 in physical
// surface 3, triangles 30-20-40 and 30-40-50 in physical surface 4, lines 10-30 and 30-20 in physical line 7,
// and a point element that the reader skips.
// In VTK the same points and faces come with a line cell 0-2 and a vertex cell 3 (cell data region 3 4 4 7 0).
#pragma once

#include <string>

namespace quadify::io::testing {

extern const double kX[6];  // the sample's node coordinates, in file order
extern const double kY[6];

std::string msh41_ascii_sample();
std::string msh41_binary_sample();
std::string msh22_ascii_sample();
std::string msh22_binary_sample();
std::string vtk_binary_sample(bool version5);  // classic or version-5 cell layout

}  // namespace quadify::io::testing
