// Quarter of a thick-walled cylinder in plane strain: the annulus a <= r <= b, x >= 0, y >= 0,
// centred on the origin. Lengths in m; h is the target element size (scaled by [mesh] size_factor).
DefineConstant[ a = 1.0 ];
DefineConstant[ b = 2.0 ];
DefineConstant[ h = 0.1 ];
Point(1) = {0, 0, 0, h};
Point(2) = {a, 0, 0, h};
Point(3) = {b, 0, 0, h};
Point(4) = {0, b, 0, h};
Point(5) = {0, a, 0, h};
Line(1) = {2, 3};       // on y = 0
Circle(2) = {3, 1, 4};  // outer surface r = b
Line(3) = {4, 5};       // on x = 0
Circle(4) = {5, 1, 2};  // inner surface r = a
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Curve("y0") = {1};
Physical Curve("outer") = {2};
Physical Curve("x0") = {3};
Physical Curve("inner") = {4};
Physical Surface("solid") = {1};
