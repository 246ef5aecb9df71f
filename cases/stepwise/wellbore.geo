// A hydraulic fracture from a wellbore, full plane-strain model: a square -L <= x, y <= L; the crack path
// -L_path <= x <= L_path on y = 0 (group "path": the only facets a crack may grow along), a
// pre-existing notch -l0 <= x <= l0 around the wellbore (group "notch") and the wellbore vertex
// at the origin (group "wellbore"). The element size along the path grows with the distance r
// from the wellbore, h = max(h0, r/q): a growing crack is resolved by about the same number of
// elements at every time (KGD-type solutions are self-similar). Away from the path the size
// grows with the distance d to it, up to h_far.
DefineConstant[ L = 60.0 ];
DefineConstant[ L_path = 12.0 ];
DefineConstant[ l0 = 0.1 ];
DefineConstant[ h0 = 0.02 ];
DefineConstant[ q = 25.0 ];
DefineConstant[ h_far = 8.0 ];
Point(1) = {-L, -L, 0};
Point(2) = {L, -L, 0};
Point(3) = {L, L, 0};
Point(4) = {-L, L, 0};
Point(5) = {-L_path, 0, 0};
Point(6) = {-l0, 0, 0};
Point(7) = {0, 0, 0};
Point(8) = {l0, 0, 0};
Point(9) = {L_path, 0, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Line(5) = {5, 6};
Line(6) = {6, 7};
Line(7) = {7, 8};
Line(8) = {8, 9};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Curve{5, 6, 7, 8} In Surface{1};
Field[1] = Distance;
Field[1].PointsList = {7};
Field[2] = Distance;
Field[2].EdgesList = {5, 6, 7, 8};
Field[2].NumPointsPerCurve = 4000;
Field[3] = MathEval;
Field[3].F = Sprintf("Min(%g, Max(%g, F1/%g) + 0.4*F2)", h_far, h0, q);
Background Field = 3;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;
Physical Curve("outer") = {1, 2, 3, 4};
Physical Curve("notch") = {6, 7};
Physical Curve("path") = {5, 8};
Physical Point("wellbore") = {7};
Physical Surface("rock") = {1};
