// Heat-conduction strip 0 <= x <= L, 0 <= y <= w (m): heated at x = 0, insulated elsewhere.
// Structured (transfinite) so the profile along x is sampled evenly: nx cells along, ny across,
// the diagonals alternating (with them all one way, the rows along y = 0 and y = w see a lopsided
// stencil and the error falls more slowly than h^2).
DefineConstant[ L = 0.5 ];
DefineConstant[ w = 0.05 ];
DefineConstant[ nx = 50 ];
DefineConstant[ ny = 2 ];
Point(1) = {0, 0, 0};
Point(2) = {L, 0, 0};
Point(3) = {L, w, 0};
Point(4) = {0, w, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Curve{1, 3} = nx + 1;
Transfinite Curve{2, 4} = ny + 1;
Transfinite Surface{1} Alternate;
Physical Curve("bottom") = {1};
Physical Curve("right") = {2};
Physical Curve("top") = {3};
Physical Curve("heated") = {4};
Physical Surface("rock") = {1};
