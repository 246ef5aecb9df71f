// Consolidation column 0 <= x <= w, 0 <= y <= H (m), standing along y with the drained, loaded
// face on top (DESIGN.md s.7). Structured (transfinite) so the profile along y is sampled evenly:
// ny cells over the height, nx across.
DefineConstant[ w = 1.0 ];
DefineConstant[ H = 10.0 ];
DefineConstant[ nx = 2 ];
DefineConstant[ ny = 50 ];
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
Transfinite Curve{2, 4} = ny + 1;
Transfinite Surface{1};
Physical Curve("bottom") = {1};
Physical Curve("right") = {2};
Physical Curve("top") = {3};
Physical Curve("left") = {4};
Physical Surface("soil") = {1};
