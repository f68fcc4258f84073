// 3D cylinder r < R, |z| < b/2 between the plates of the 3D static bridge
// scene (prm/verification/bridge_3d.prm: b = 140 µm, Domain radius
// R = 160 µm), all hexahedra: an unstructured quad disk (Mesh.Algorithm 6 +
// Recombine; algorithm 8 segfaults in Debian's gmsh 4.8.4) extruded in
// nz layers. LiveBridge puts a cylindrical manifold on the outer wall.
// Physical tags (boundary ids in LiveBridge): 1 bottom plate, 2 top plate,
// 3 outer wall; volume 1 (material id).
SetFactory("OpenCASCADE");
b  = 140;
R  = 160;
nz = 2;
h  = 80; // target edge length of the disk mesh [µm]
Mesh.Algorithm = 6;
Mesh.CharacteristicLengthMin = h;
Mesh.CharacteristicLengthMax = h;
Disk(1) = {0, 0, -b/2, R};
Recombine Surface{1};
out[] = Extrude{0, 0, b}{ Surface{1}; Layers{nz}; Recombine; };
Physical Surface(1) = {1};      // bottom plate z = -b/2
Physical Surface(2) = {out[0]}; // top plate z = +b/2
Physical Surface(3) = {out[2]}; // outer wall
Physical Volume(1) = {out[1]};
