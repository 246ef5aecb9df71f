// Quarter of a slice of a thick-walled cylinder: a <= r <= b, x >= 0, y >= 0, 0 <= z <= t,
// axis along z through the origin. Lengths in m; h is the target element size (scaled by
// [mesh] size_factor).
DefineConstant[ a = 1.0 ];
DefineConstant[ b = 2.0 ];
DefineConstant[ t = 0.25 ];
DefineConstant[ h = 0.2 ];
Point(1) = {0, 0, 0, h};
Point(2) = {a, 0, 0, h};
Point(3) = {b, 0, 0, h};
Point(4) = {0, b, 0, h};
Point(5) = {0, a, 0, h};
Line(1) = {2, 3};
Circle(2) = {3, 1, 4};
Line(3) = {4, 5};
Circle(4) = {5, 1, 2};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
out[] = Extrude {0, 0, t} { Surface{1}; };
// out[0]: the top face z = t, out[1]: the volume, out[2..5]: faces swept from curves 1..4.
Physical Surface("z0") = {1};
Physical Surface("z1") = {out[0]};
Physical Surface("y0") = {out[2]};
Physical Surface("outer") = {out[3]};
Physical Surface("x0") = {out[4]};
Physical Surface("inner") = {out[5]};
Physical Volume("solid") = {out[1]};
