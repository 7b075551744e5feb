"""Writes tests/freecad/data/pocket_block.step, the part of the FreeCAD add-on's tests.

Run with FreeCAD's headless interpreter from the repository root:
    /usr/lib/freecad/bin/freecadcmd-python3 tests/freecad/make_test_part.py

A 60 x 40 x 25 mm block with a pocket opening to +Z, a through hole along X, a notch across the
bottom (opening to -Z and to both Y sides) and a blind 2 mm-radius hole from +Y that a 3 mm ball
cannot enter (its bottom, at y = 32, is unreachable at that tool radius).
"""

import os

import FreeCAD
import Part

V = FreeCAD.Vector
block = Part.makeBox(60, 40, 25)
pocket = Part.makeBox(30, 20, 10, V(8, 10, 15))
through = Part.makeCylinder(4, 60, V(0, 30, 7), V(1, 0, 0))
notch = Part.makeBox(10, 40, 6, V(44, 0, 0))
blind = Part.makeCylinder(2, 8, V(20, 40, 18), V(0, -1, 0))
part = block.cut(pocket).cut(through).cut(notch).cut(blind)
part = part.removeSplitter()
assert part.isValid() and len(part.Solids) == 1
out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "pocket_block.step")
part.exportStep(out)
print(f"wrote {out}: {len(part.Faces)} faces, volume {part.Volume:.3f} mm^3")
