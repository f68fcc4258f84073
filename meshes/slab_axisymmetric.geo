// Axisymmetric (r, z) half-plane [0, R] x [-b/2, b/2] of the static bridge
// scene (prm/verification/static_bridge.prm: R0 = 100 µm, C = 0.3, so
// b = 140 µm; Domain radius R = 250 µm), as a structured quad mesh of
// nr x nz cells: the same coarse mesh that GridGenerator builds for
// "Coarse cells across gap = 2" (nr = round(R / (b / nz)) = 4).
// Physical tags (boundary ids in LiveBridge): 1 bottom plate, 2 top plate,
// 3 outer wall, 4 axis; surface 1 (material id).
b  = 140;
R  = 250;
nz = 2;
nr = 4;
Point(1) = {0, -b/2, 0};
Point(2) = {R, -b/2, 0};
Point(3) = {R,  b/2, 0};
Point(4) = {0,  b/2, 0};
Line(1) = {1, 2}; // bottom plate
Line(2) = {2, 3}; // outer wall
Line(3) = {3, 4}; // top plate
Line(4) = {4, 1}; // axis
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Curve{1, 3} = nr + 1;
Transfinite Curve{2, 4} = nz + 1;
Transfinite Surface{1};
Recombine Surface{1};
Physical Curve(1) = {1};
Physical Curve(2) = {3};
Physical Curve(3) = {2};
Physical Curve(4) = {4};
Physical Surface(1) = {1};
