// Sneddon's pressurized crack: a straight crack -a <= x <= a on y = 0 (the group "crack", split
// into interface elements at the start) in a square -L <= x, y <= L that stands for the infinite
// plane. The mesh is graded from h_crack along the crack to h_far at the outer boundary.
DefineConstant[ a = 1.0 ];
DefineConstant[ L = 20.0 ];
DefineConstant[ h_crack = 0.025 ];
DefineConstant[ h_far = 2.0 ];
Point(1) = {-L, -L, 0, h_far};
Point(2) = {L, -L, 0, h_far};
Point(3) = {L, L, 0, h_far};
Point(4) = {-L, L, 0, h_far};
Point(5) = {-a, 0, 0, h_crack};
Point(6) = {a, 0, 0, h_crack};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Line(5) = {5, 6};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Curve{5} In Surface{1};
Field[1] = Distance;
Field[1].EdgesList = {5};
Field[1].NumPointsPerCurve = 400;
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = h_crack;
Field[2].SizeMax = h_far;
Field[2].DistMin = 0.1 * a;
Field[2].DistMax = 6 * a;
Background Field = 2;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Physical Curve("outer") = {1, 2, 3, 4};
Physical Curve("crack") = {5};
Physical Surface("plane") = {1};
