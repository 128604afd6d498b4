// corner.geo: unstructured (Frontal-Delaunay) triangulation of the rectangle [0,W] x [0,H] refined at
// chosen corners: cell size h in the bulk, h/f at the corners, growing linearly with the distance to
// the nearest of them up to h at distance R (a gmsh Distance + Threshold size field).
//
// Parameters (override with gmsh -setnumber NAME VALUE):
//   W, H      rectangle size (default 1 x 1)
//   h         bulk cell size (default 0.1)
//   f         refinement at the corners, h / (size at a corner) (default 1 = uniform)
//   R         distance from the corners over which the size grows to h (default 0.25)
//   corners   bit mask as in rect.geo: 1 = (0,0), 2 = (W,0), 4 = (W,H), 8 = (0,H) (default 3)
//
// Physical groups as rect.geo: bottom = 1, right = 2, top = 3, left = 4 (curves), surface = 1.
// Write as MSH 2.2:  gmsh -2 -format msh2 -setnumber h 0.05 -setnumber f 4 corner.geo -o mesh.msh

If (!Exists(W))
  W = 1;
EndIf
If (!Exists(H))
  H = 1;
EndIf
If (!Exists(h))
  h = 0.1;
EndIf
If (!Exists(f))
  f = 1;
EndIf
If (!Exists(R))
  R = 0.25;
EndIf
If (!Exists(corners))
  corners = 3;
EndIf

Point(1) = {0, 0, 0};
Point(2) = {W, 0, 0};
Point(3) = {W, H, 0};
Point(4) = {0, H, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};

Physical Curve("bottom", 1) = {1};
Physical Curve("right", 2) = {2};
Physical Curve("top", 3) = {3};
Physical Curve("left", 4) = {4};
Physical Surface("body", 1) = {1};

refined[] = {};
If (corners & 1)
  refined[] += {1};
EndIf
If (corners & 2)
  refined[] += {2};
EndIf
If (corners & 4)
  refined[] += {3};
EndIf
If (corners & 8)
  refined[] += {4};
EndIf
If (#refined[] == 0 || f == 1)
  // no corner refined: a uniform size h
  refined[] = {1};
  f = 1;
EndIf

Field[1] = Distance;
Field[1].PointsList = {refined[]};
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = h / f;
Field[2].SizeMax = h;
Field[2].DistMin = 0;
Field[2].DistMax = R;
Background Field = 2;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;
Mesh.Algorithm = 6;
