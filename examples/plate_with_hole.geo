// A 4 × 2 plate with a hole of radius 0.5 centred at (1.4, 1): the demo's mesh (about 2000 triangles).
// Regenerate with: gmsh -2 -format msh41 -o plate_with_hole.msh plate_with_hole.geo
SetFactory("OpenCASCADE");
lc = 0.09;
Rectangle(1) = {0, 0, 0, 4, 2};
Disk(2) = {1.4, 1, 0, 0.5};
BooleanDifference(3) = {Surface{1}; Delete;}{Surface{2}; Delete;};
MeshSize{PointsOf{Surface{3};}} = lc;
Mesh.MeshSizeMin = lc;
Mesh.MeshSizeMax = lc;
Mesh.Algorithm = 6;  // Frontal-Delaunay
Physical Surface("plate") = {3};
