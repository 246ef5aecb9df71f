// A hydraulic fracture from a wellbore, full plane-strain model on a mesh that is mirror-symmetric
// about x = 0: a square -L <= x, y <= L; the crack path -L_path <= x <= L_path on y = 0 (group
// "path": the only facets a crack may grow along), a pre-existing notch -l0 <= x <= l0 around the
// wellbore (group "notch") and the wellbore vertex at the origin (group "wellbore").
//
// The right half x >= 0 is meshed and the left half is its mirror image (gmsh's periodic
// constraints with the reflection x -> -x), so that both tips of a symmetric crack see the same
// stress and split in the same re-solve: on an unstructured mesh without this, the Rankine
// criterion reaches one tip a re-solve before the other and the wings differ by up to two
// elements. Along the path the elements are h0 (a cohesive process zone has a fixed size, so the
// path is uniformly fine); away from it they grow with the distance d, h = min(h_far, h0 + 0.4 d).
DefineConstant[ L = 50.0 ];
DefineConstant[ L_path = 6.0 ];
DefineConstant[ l0 = 0.2 ];
DefineConstant[ h0 = 0.05 ];
DefineConstant[ h_far = 8.0 ];
// right half
Point(1) = {0, -L, 0};
Point(2) = {L, -L, 0};
Point(3) = {L, L, 0};
Point(4) = {0, L, 0};
Point(5) = {0, 0, 0};
Point(6) = {l0, 0, 0};
Point(7) = {L_path, 0, 0};
// left half (its mirror image)
Point(12) = {-L, -L, 0};
Point(13) = {-L, L, 0};
Point(16) = {-l0, 0, 0};
Point(17) = {-L_path, 0, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 1};
Line(6) = {5, 6};
Line(7) = {6, 7};
Line(11) = {12, 1};
Line(12) = {13, 12};
Line(13) = {4, 13};
Line(16) = {5, 16};
Line(17) = {16, 17};
Curve Loop(1) = {1, 2, 3, 4, 5};
Plane Surface(1) = {1};
Curve Loop(2) = {-11, -12, -13, 4, 5};
Plane Surface(2) = {2};
Curve{6, 7} In Surface{1};
Curve{16, 17} In Surface{2};
Field[1] = Distance;
Field[1].CurvesList = {6, 7, 16, 17};
Field[1].NumPointsPerCurve = 4000;
Field[2] = MathEval;
Field[2].F = Sprintf("Min(%g, %g + 0.4*F1)", h_far, h0);
Background Field = 2;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;
// the reflection x -> -x, as a 4x4 affine matrix (row-major)
mirror[] = {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
Periodic Curve{11} = {1} Affine{mirror[]};
Periodic Curve{12} = {2} Affine{mirror[]};
Periodic Curve{13} = {3} Affine{mirror[]};
Periodic Curve{16} = {6} Affine{mirror[]};
Periodic Curve{17} = {7} Affine{mirror[]};
Periodic Surface{2} = {1} Affine{mirror[]};
Physical Curve("outer") = {1, 2, 3, 11, 12, 13};
Physical Curve("notch") = {6, 16};
Physical Curve("path") = {7, 17};
Physical Point("wellbore") = {5};
Physical Surface("rock") = {1, 2};
