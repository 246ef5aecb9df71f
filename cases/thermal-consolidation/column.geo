// Column 0 <= x <= w, 0 <= y <= H (m) standing along y, heated and drained on top (DESIGN.md s.7).
// Structured (transfinite): nx cells across, ny along the height, graded towards the top (each
// cell `ratio` times the one above it), where the thermal and pressure boundary layers are;
// diagonals alternating.
DefineConstant[ w = 0.02 ];
DefineConstant[ H = 1.0 ];
DefineConstant[ nx = 1 ];
DefineConstant[ ny = 80 ];
DefineConstant[ ratio = 1.05 ];
Point(1) = {0, 0, 0};
Point(2) = {w, 0, 0};
Point(3) = {w, H, 0};
Point(4) = {0, H, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Curve{1, 3} = nx + 1;
// gmsh progression r: each cell r times the previous along the curve (2: bottom to top; 4: top
// to bottom), so both sides shrink towards the top.
Transfinite Curve{2} = ny + 1 Using Progression 1 / ratio;
Transfinite Curve{4} = ny + 1 Using Progression ratio;
Transfinite Surface{1} Alternate;
Physical Curve("bottom") = {1};
Physical Curve("right") = {2};
Physical Curve("top") = {3};
Physical Curve("left") = {4};
Physical Surface("rock") = {1};
