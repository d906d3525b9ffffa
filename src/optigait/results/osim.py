"""An OpenSim model (.osim, OpenSim 4 XML) of this gait2d: the same bodies, joints, coordinate
names and signs, so ``kinematics.mot`` applies to it as it is and OpenSim's forward kinematics
can be compared with ours.

Body frames are ours (origin at the proximal joint, X anterior, Y up in neutral standing); the
trunk hangs on a planar joint whose coordinates are the hip position and the trunk angle, the
legs on pin joints about Z. Written with the standard library only: OpenSim is needed to open
the file, not to write it.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from ..atomic import atomic_file
from ..model import Model
from ..problem import bounds

# legs drawn this far either side of the sagittal plane; rotations are about Z, so the
# offset changes no X-Y position
HIP_Z = {"r": 0.09, "l": -0.09}
# muscle path points sit this far above and below the joint they cross
PATH_HALF_SPAN = 0.05  # m
CONTACT_SPHERE_RADIUS = 0.008  # m, display only
LIMB_RADIUS = 0.04  # m, display only
# the leg's joints from proximal to distal; joint i joins body i to body i + 1 of the chain
LEG_CHAIN = ("hip", "knee", "ankle")

NOTES = """gait2d (Ackermann & van den Bogert 2010) exported by optigait {version}, parameters {digest}.
Simplifications against the optigait model itself:
- planar: all joints rotate about Z; the legs are drawn 9 cm either side of the plane, which
  changes no X-Y position. Out-of-plane inertias equal the in-plane one (only Izz is ours).
- muscles are PathActuators (optimal_force = our Fmax) with straight paths placed so that each
  moment arm at the neutral pose (all angles zero) equals our constant moment arm; our model
  keeps the moment arms constant at every pose, these paths do not, and their lengths are not
  our muscle-tendon lengths. No Hill dynamics, no activation dynamics.
- contact: the 10 spheres per foot only show where our contact elements are; they carry no
  force law. Ground reactions come from grf.mot through gait2d_external_loads.xml.
- passive joint moments (range-of-motion springs) are not included.
"""


def _vec(*values: float) -> str:
    return " ".join(repr(float(v)) for v in values)


def _sub(parent: ET.Element, tag: str, text: str | None = None, **attrib: str) -> ET.Element:
    el = ET.SubElement(parent, tag, attrib)
    if text is not None:
        el.text = text
    return el


def _offset_frame(parent: ET.Element, name: str, socket_parent: str, translation=(0.0, 0.0, 0.0)) -> ET.Element:
    frame = _sub(parent, "PhysicalOffsetFrame", name=name)
    _sub(frame, "socket_parent", socket_parent)
    _sub(frame, "translation", _vec(*translation))
    _sub(frame, "orientation", _vec(0, 0, 0))
    return frame


class _Writer:
    def __init__(self, model: Model, speed: float, cycle_duration: float):
        self.model = model
        self.p = model.params
        lo, hi = bounds.state_bounds(model, speed, cycle_duration)
        self.ranges = {name: (lo[i], hi[i]) for i, name in enumerate(model.coordinate_names)}

    def joint_centre(self, joint: str, side: str) -> tuple[float, float, float]:
        """The joint's position in its parent body's frame."""
        if joint == "hip":
            return (0.0, 0.0, HIP_Z[side])
        return (0.0, -self.p.segment("thigh" if joint == "knee" else "shank", side).length, 0.0)

    @staticmethod
    def segment_of(joint: str, side: str, child: bool) -> str:
        chain = ["trunk", f"thigh_{side}", f"shank_{side}", f"foot_{side}"]
        i = LEG_CHAIN.index(joint)
        return chain[i + 1] if child else chain[i]

    # ------------------------------------------------------------------ bodies
    def body(self, parent: ET.Element, name: str) -> None:
        seg = self.p.segment(*name.split("_"))
        body = _sub(parent, "Body", name=name)
        # a limb drawn as an ellipsoid between the segment's joints; the foot along the sole
        if name == "trunk":
            centre, radii = (0.0, seg.length / 2, 0.0), (0.12, seg.length / 2, 0.1)
        elif name.startswith("foot"):
            c = self.p.contact
            centre = ((c.heel_x + c.toe_x) / 2, c.sole_y / 2, 0.0)
            radii = ((c.toe_x - c.heel_x) / 2, -c.sole_y / 2, 0.04)
        else:
            centre, radii = (0.0, -seg.length / 2, 0.0), (LIMB_RADIUS, seg.length / 2, LIMB_RADIUS)
        comps = _sub(body, "components")
        frame = _offset_frame(comps, f"{name}_shape_frame", "..", centre)
        geom = _sub(_sub(frame, "attached_geometry"), "Ellipsoid", name=f"{name}_shape")
        _sub(geom, "radii", _vec(*radii))
        _sub(body, "mass", repr(seg.mass))
        _sub(body, "mass_center", _vec(seg.com_x, seg.com_y, 0.0))
        # [Ixx Iyy Izz Ixy Ixz Iyz] about the CoM: only Izz is ours; equal diagonal entries
        # keep the tensor physical (triangle inequality) without inventing 3-D data
        _sub(body, "inertia", _vec(seg.inertia, seg.inertia, seg.inertia, 0, 0, 0))

    # ------------------------------------------------------------------ joints
    def coordinate(self, parent: ET.Element, name: str, default: float = 0.0) -> None:
        c = _sub(parent, "Coordinate", name=name)
        _sub(c, "default_value", repr(float(default)))
        _sub(c, "range", _vec(*self.ranges[name]))
        _sub(c, "clamped", "false")

    def trunk_joint(self, parent: ET.Element) -> None:
        j = _sub(parent, "PlanarJoint", name="trunk")
        _sub(j, "socket_parent_frame", "ground_offset")
        _sub(j, "socket_child_frame", "trunk_offset")
        coords = _sub(j, "coordinates")
        seg = self.p.segments
        standing_hip = seg["thigh"].length + seg["shank"].length - self.p.contact.sole_y
        # Simbody's planar mobiliser: rotation about Z, then X and Y translation in the parent
        for name, default in (("trunk_angle", 0.0), ("trunk_x", 0.0), ("trunk_y", standing_hip)):
            self.coordinate(coords, name, default)
        frames = _sub(j, "frames")
        _offset_frame(frames, "ground_offset", "/ground")
        _offset_frame(frames, "trunk_offset", "/bodyset/trunk")

    def pin_joint(self, parent: ET.Element, joint: str, side: str) -> None:
        name = f"{joint}_{side}"
        j = _sub(parent, "PinJoint", name=name)
        _sub(j, "socket_parent_frame", f"{name}_parent")
        _sub(j, "socket_child_frame", f"{name}_child")
        self.coordinate(_sub(j, "coordinates"), name)
        frames = _sub(j, "frames")
        _offset_frame(frames, f"{name}_parent", f"/bodyset/{self.segment_of(joint, side, False)}", self.joint_centre(joint, side))
        _offset_frame(frames, f"{name}_child", f"/bodyset/{self.segment_of(joint, side, True)}")

    # ------------------------------------------------------------------ muscles
    def muscle(self, parent: ET.Element, index: int) -> None:
        """Straight segments crossing each spanned joint on a line parallel to the segments at
        the signed moment-arm distance d in front of the joint centre: at the neutral pose that
        gives -dL/dphi = d, our convention (lmt = l0 - d phi)."""
        mus = self.p.muscles[index]
        arms = {"hip": mus.d_hip, "knee": mus.d_knee, "ankle": mus.d_ankle}
        act = _sub(parent, "PathActuator", name=mus.name)
        path = _sub(act, "GeometryPath", name="path")
        points = _sub(_sub(path, "PathPointSet"), "objects")
        k = 0
        for joint in LEG_CHAIN:
            d = arms[joint]
            if d == 0.0:
                continue
            cx, cy, cz = self.joint_centre(joint, mus.side)
            above = (self.segment_of(joint, mus.side, False), (d, cy + PATH_HALF_SPAN, cz))
            below = (self.segment_of(joint, mus.side, True), (d, -PATH_HALF_SPAN, 0.0))
            for body, loc in (above, below):
                k += 1
                pt = _sub(points, "PathPoint", name=f"{mus.name}-P{k}")
                _sub(pt, "socket_parent_frame", f"/bodyset/{body}")
                _sub(pt, "location", _vec(*loc))
        _sub(act, "optimal_force", repr(mus.f_max))

    # ------------------------------------------------------------------ feet
    def foot_points(self, markers: ET.Element, contacts: ET.Element, side: str) -> None:
        c = self.p.contact
        for name, x in (("heel", c.heel_x), ("toe", c.toe_x)):
            m = _sub(markers, "Marker", name=f"{name}_{side}")
            _sub(m, "socket_parent_frame", f"/bodyset/foot_{side}")
            _sub(m, "location", _vec(x, c.sole_y, 0.0))
        for i, (x, y) in enumerate(c.points):
            s = _sub(contacts, "ContactSphere", name=f"contact_{side}_{i + 1}")
            _sub(s, "socket_frame", f"/bodyset/foot_{side}")
            _sub(s, "location", _vec(x, y, 0.0))
            _sub(s, "orientation", _vec(0, 0, 0))
            _sub(s, "radius", repr(CONTACT_SPHERE_RADIUS))

    def document(self) -> ET.ElementTree:
        from .. import __version__

        doc = ET.Element("OpenSimDocument", Version="40600")
        model = _sub(doc, "Model", name="gait2d")
        model.append(ET.Comment("\n" + NOTES.format(version=__version__, digest=self.p.digest())))
        _sub(model, "credits", "gait2d: A.J. van den Bogert; exported by optigait (see the notes in this file)")
        _sub(model, "publications", "Ackermann M, van den Bogert AJ (2010) J Biomech 43:1055-1060")
        _sub(model, "length_units", "meters")
        _sub(model, "force_units", "N")
        _sub(model, "gravity", _vec(0.0, -self.p.gravity, 0.0))
        legs = [f"{s}_{side}" for side in ("r", "l") for s in ("thigh", "shank", "foot")]
        bodies = _sub(_sub(model, "BodySet", name="bodyset"), "objects")
        for name in ["trunk"] + legs:
            self.body(bodies, name)
        joints = _sub(_sub(model, "JointSet", name="jointset"), "objects")
        self.trunk_joint(joints)
        for side in ("r", "l"):
            for joint in LEG_CHAIN:
                self.pin_joint(joints, joint, side)
        forces = _sub(_sub(model, "ForceSet", name="forceset"), "objects")
        for i in range(len(self.p.muscles)):
            self.muscle(forces, i)
        markers = _sub(_sub(model, "MarkerSet", name="markerset"), "objects")
        contacts = _sub(_sub(model, "ContactGeometrySet", name="contactgeometryset"), "objects")
        for side in ("r", "l"):
            self.foot_points(markers, contacts, side)
        ET.indent(doc, space="\t")
        return ET.ElementTree(doc)


def write_osim(model: Model, path: str | Path, speed: float, cycle_duration: float) -> Path:
    """``speed`` and ``cycle_duration`` [s] set the range of trunk_x (our bound over that time)."""
    tree = _Writer(model, speed, cycle_duration).document()
    with atomic_file(path) as tmp:
        tree.write(tmp, encoding="UTF-8", xml_declaration=True)
    return Path(path)
