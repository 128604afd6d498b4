// rect.geo: structured (transfinite) triangulation of the rectangle [0,W] x [0,H].
//
// Parameters (override with gmsh -setnumber NAME VALUE):
//   W, H      rectangle size (default 1 x 1)
//   m         squares per side (default 10); mx, my override it per direction
//   diag      diagonal pattern: 0 = Left, 1 = Right, 2 = Alternate (default 0)
//   grade     h_max / h_min along a graded direction (default 1 = uniform)
//   corners   bit mask of the corners the cells shrink towards (default 3):
//             1 = (0,0), 2 = (W,0), 4 = (W,H), 8 = (0,H)
// Grading is a tensor product (transfinite): the x spacing is refined towards x = 0 if a
// chosen corner lies on the left edge, towards x = W if one lies on the right edge (both:
// geometric from both ends to the middle), and likewise in y. Grading a direction from both
// ends needs an even number of cells in that direction.
//
// Physical groups: bottom = 1, right = 2, top = 3, left = 4 (curves), surface = 1.
// Write as MSH 2.2:  gmsh -2 -format msh2 -setnumber m 20 rect.geo -o mesh.msh
// (Once a physical group exists gmsh writes only physical entities: keep the surface group.)

If (!Exists(W))
  W = 1;
EndIf
If (!Exists(H))
  H = 1;
EndIf
If (!Exists(m))
  m = 10;
EndIf
If (!Exists(mx))
  mx = m;
EndIf
If (!Exists(my))
  my = m;
EndIf
If (!Exists(diag))
  diag = 0;
EndIf
If (!Exists(grade))
  grade = 1;
EndIf
If (!Exists(corners))
  corners = 3;
EndIf

// which ends of each direction are refined
gl = 0; gr = 0; gb = 0; gt = 0;
If (grade != 1)
  If ((corners & 1) || (corners & 8))
    gl = 1;
  EndIf
  If ((corners & 2) || (corners & 4))
    gr = 1;
  EndIf
  If ((corners & 1) || (corners & 2))
    gb = 1;
  EndIf
  If ((corners & 4) || (corners & 8))
    gt = 1;
  EndIf
EndIf
splitx = gl && gr;
splity = gb && gt;
If (splitx && (mx % 2 != 0))
  Error("rect.geo: grading x from both ends needs an even mx (got %g)", mx);
  Abort;
EndIf
If (splity && (my % 2 != 0))
  Error("rect.geo: grading y from both ends needs an even my (got %g)", my);
  Abort;
EndIf

Point(1) = {0, 0, 0};
Point(2) = {W, 0, 0};
Point(3) = {W, H, 0};
Point(4) = {0, H, 0};
Point(5) = {W/2, 0, 0};
Point(6) = {W, H/2, 0};
Point(7) = {W/2, H, 0};
Point(8) = {0, H/2, 0};

// Progression ratio r of a run of n cells whose largest/smallest ratio is grade.
nhx = mx; nhy = my;
If (splitx)
  nhx = mx/2;
EndIf
If (splity)
  nhy = my/2;
EndIf
rx = 1; ry = 1;
If (nhx > 1)
  rx = grade^(1/(nhx - 1));
EndIf
If (nhy > 1)
  ry = grade^(1/(nhy - 1));
EndIf

// Curves are oriented in +x / +y so that one progression describes both opposite sides.
// A progression r > 1 makes cells grow along the curve: fine at its start point.
If (splitx)
  Line(1) = {1, 5}; Line(2) = {5, 2};    // bottom
  Line(5) = {4, 7}; Line(6) = {7, 3};    // top
  Transfinite Curve{1, 5} = nhx + 1 Using Progression rx;
  Transfinite Curve{2, 6} = nhx + 1 Using Progression 1/rx;
  bottom[] = {1, 2}; top[] = {5, 6};
Else
  Line(1) = {1, 2};
  Line(5) = {4, 3};
  px = 1;
  If (gl)
    px = rx;
  EndIf
  If (gr)
    px = 1/rx;
  EndIf
  Transfinite Curve{1, 5} = mx + 1 Using Progression px;
  bottom[] = {1}; top[] = {5};
EndIf
If (splity)
  Line(3) = {2, 6}; Line(4) = {6, 3};    // right
  Line(7) = {1, 8}; Line(8) = {8, 4};    // left
  Transfinite Curve{3, 7} = nhy + 1 Using Progression ry;
  Transfinite Curve{4, 8} = nhy + 1 Using Progression 1/ry;
  right[] = {3, 4}; left[] = {7, 8};
Else
  Line(3) = {2, 3};
  Line(7) = {1, 4};
  py = 1;
  If (gb)
    py = ry;
  EndIf
  If (gt)
    py = 1/ry;
  EndIf
  Transfinite Curve{3, 7} = my + 1 Using Progression py;
  right[] = {3}; left[] = {7};
EndIf

// counter-clockwise loop: bottom (+x), right (+y), top (-x), left (-y)
loop[] = {};
loop[] += bottom[];
loop[] += right[];
For i In {#top[]-1 : 0 : -1}
  loop[] += -top[i];
EndFor
For i In {#left[]-1 : 0 : -1}
  loop[] += -left[i];
EndFor
Curve Loop(1) = loop[];
Plane Surface(1) = {1};

If (diag == 0)
  Transfinite Surface{1} = {1, 2, 3, 4} Left;
ElseIf (diag == 1)
  Transfinite Surface{1} = {1, 2, 3, 4} Right;
Else
  Transfinite Surface{1} = {1, 2, 3, 4} Alternate;
EndIf

Physical Curve("bottom", 1) = bottom[];
Physical Curve("right", 2) = right[];
Physical Curve("top", 3) = top[];
Physical Curve("left", 4) = left[];
Physical Surface("body", 1) = {1};
