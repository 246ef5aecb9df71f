// Mandel's slab, quarter model 0 <= x <= a, 0 <= y <= b (m) on the symmetry planes x = 0 and
// y = 0 (DESIGN.md s.7): the drained, traction-free lateral face at x = a, the rigid plate on
// top at y = b. Structured (transfinite) so the mid-line y = 0 and the face x = a are sampled
// evenly: nx cells across, ny up.
DefineConstant[ a = 1.0 ];
DefineConstant[ b = 1.0 ];
DefineConstant[ nx = 20 ];
DefineConstant[ ny = 10 ];
Point(1) = {0, 0, 0};
Point(2) = {a, 0, 0};
Point(3) = {a, b, 0};
Point(4) = {0, b, 0};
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
Physical Surface("slab") = {1};
