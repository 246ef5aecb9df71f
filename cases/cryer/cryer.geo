// Octant x, y, z >= 0 of a sphere of radius R centred on the origin (DESIGN.md s.7): three
// symmetry planes x0, y0, z0 and the spherical surface "surface". Lengths in m; h is the target
// element size at the surface and hc at the centre (both scaled by [mesh] size_factor).
DefineConstant[ R = 1.0 ];
DefineConstant[ h = 0.15 ];
DefineConstant[ hc = 0.25 ];
Point(1) = {0, 0, 0, hc};
Point(2) = {R, 0, 0, h};
Point(3) = {0, R, 0, h};
Point(4) = {0, 0, R, h};
Line(1) = {1, 2};
Line(2) = {1, 3};
Line(3) = {1, 4};
Circle(4) = {2, 1, 3};
Circle(5) = {3, 1, 4};
Circle(6) = {4, 1, 2};
Curve Loop(1) = {1, 4, -2};
Plane Surface(1) = {1};   // z = 0
Curve Loop(2) = {2, 5, -3};
Plane Surface(2) = {2};   // x = 0
Curve Loop(3) = {3, 6, -1};
Plane Surface(3) = {3};   // y = 0
Curve Loop(4) = {4, 5, 6};
Surface(4) = {4};         // the spherical surface r = R
Surface Loop(1) = {1, 2, 3, 4};
Volume(1) = {1};
Physical Surface("z0") = {1};
Physical Surface("x0") = {2};
Physical Surface("y0") = {3};
Physical Surface("surface") = {4};
Physical Volume("sphere") = {1};
