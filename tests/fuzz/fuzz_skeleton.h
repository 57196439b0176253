#pragma once
// The fixed Acclaim skeleton fuzz_amc reads every input against (a root and a chain with one,
// two and three rotation dofs and a translation and length dof, so that mutations reach every
// dof path), and a few frames of motion for it: the seed make_seeds writes.
namespace mg::fuzz {

inline const char* kAsf =
    ":version 1.10\n:name fuzz\n:units\n  mass 1.0\n  length 0.45\n  angle deg\n:root\n   order TX TY TZ RX RY RZ\n"
    "   axis XYZ\n   position 0 0 0\n   orientation 0 0 0\n:bonedata\n"
    "  begin\n     id 1\n     name lowerback\n     direction 0 1 0\n     length 2\n     axis 0 0 0 XYZ\n    dof rx ry "
    "rz\n  end\n"
    "  begin\n     id 2\n     name lhumerus\n     direction 1 0 0\n     length 5\n     axis 180 -30 -90 XYZ\n    dof "
    "rx rz\n  end\n"
    "  begin\n     id 3\n     name lradius\n     direction 1 0 0\n     length 4\n     axis 0 0 90 XYZ\n    dof rx tx "
    "l\n  end\n"
    ":hierarchy\n  begin\n    root lowerback\n    lowerback lhumerus\n    lhumerus lradius\n  end\n";

inline const char* kAmc =
    "#!OML:ASF fuzz.asf\n:FULLY-SPECIFIED\n:DEGREES\n"
    "1\nroot 0 1.5 0 0 0 0\nlowerback 1 2 3\nlhumerus 10 -20\nlradius 30 0.1 0.2\n"
    "2\nroot 0.1 1.5 0 5 0 0\nlowerback 2 3 4\nlhumerus 12 -18\nlradius 35 0.1 0.2\n"
    "3\nroot 0.2 1.5 0.1 10 2 0\nlowerback 3 4 5\nlhumerus 14 -16\nlradius 40 0.2 0.1\n";

}  // namespace mg::fuzz
