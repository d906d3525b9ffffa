"""Reads an exported folder with OpenSim's own readers and prints what OpenSim computes, as
JSON. Run as a separate process: the opensim 4.6 wheel bundles its own CasADi 3.7, whose
symbols clash with the CasADi that optigait loads, so the two cannot share one process.
This file must therefore import neither optigait nor casadi.

    python opensim_probe.py DIR OUT.json  ->  {"mass", "labels", "in_degrees", "rows": [...], ...}

(a file, not standard output: OpenSim logs to standard output)
"""

import json
import sys
from pathlib import Path

import opensim as osim

POINTS = {  # name -> (body, station in the body frame or None for the body origin)
    "hip": ("thigh_r", None),
    "knee_r": ("shank_r", None),
    "ankle_r": ("foot_r", None),
    "knee_l": ("shank_l", None),
    "ankle_l": ("foot_l", None),
}
MARKERS = ("heel_r", "toe_r", "heel_l", "toe_l")
JOINT_COORDINATES = ("hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l")


def xy(v) -> list[float]:
    return [v.get(0), v.get(1)]


def main(folder: Path) -> dict:
    model = osim.Model(str(folder / "gait2d.osim"))
    state = model.initSystem()
    out = {"mass": model.getTotalMass(state), "bodies": {}, "moment_arms": {}}
    table = osim.TimeSeriesTable(str(folder / "kinematics.mot"))
    out["labels"] = list(table.getColumnLabels())
    out["in_degrees"] = table.getTableMetaDataAsString("inDegrees")
    coords = model.getCoordinateSet()
    names = [coords.get(i).getName() for i in range(coords.getSize())]
    out["coordinates"] = {n: {"range": [coords.get(n).getRangeMin(), coords.get(n).getRangeMax()]} for n in names}
    rows = _rows(model, state, folder / "kinematics.mot", names)
    out["coordinate_names"] = names
    out["rows"] = rows
    out["moment_arms"] = _moment_arms(model, state, names)
    bodies = model.getBodySet()
    out["bodies"] = {bodies.get(i).getName(): bodies.get(i).getMass() for i in range(bodies.getSize())}
    out["external_forces"] = _external_forces(folder, rows)
    return out


def _rows(model, state, mot: Path, names: list[str]) -> list[dict]:
    """Each row of the motion, as OpenSim's tools read it (IK/ID/analyses and Moco's table
    processors convert degrees so), posed: coordinates, joint and marker positions, centres of mass."""
    motion = osim.Storage(str(mot))
    model.getSimbodyEngine().convertDegreesToRadians(motion)
    coords, bodies = model.getCoordinateSet(), model.getBodySet()
    arr = motion.getColumnLabels()
    labels = [arr.get(i) for i in range(arr.getSize())]
    rows = []
    for r in range(motion.getSize()):
        vec = motion.getStateVector(r)
        data = vec.getData()
        for n in names:
            coords.get(n).setValue(state, data.get(labels.index(n) - 1), False)
        model.assemble(state)
        model.realizePosition(state)
        row = {"time": vec.getTime(), "q": [coords.get(n).getValue(state) for n in names]}
        for key, (body, _) in POINTS.items():
            row[key] = xy(bodies.get(body).getPositionInGround(state))
        for name in MARKERS:
            row[name] = xy(model.getMarkerSet().get(name).getLocationInGround(state))
        row["com"] = xy(model.calcMassCenterPosition(state))
        row["body_com"] = {
            bodies.get(i).getName(): xy(bodies.get(i).findStationLocationInGround(state, bodies.get(i).getMassCenter()))
            for i in range(bodies.getSize())
        }
        rows.append(row)
    return rows


def _moment_arms(model, state, names: list[str]) -> dict:
    """Every muscle's moment arms at the neutral pose (all coordinates zero but the hip height)."""
    coords = model.getCoordinateSet()
    for n in names:
        coords.get(n).setValue(state, 0.0 if n != "trunk_y" else 1.0, False)
    model.realizePosition(state)
    forces = model.getForceSet()
    arms = {}
    for i in range(forces.getSize()):
        act = osim.PathActuator.safeDownCast(forces.get(i))
        path = act.getPath()
        arms[act.getName()] = {c: path.computeMomentArm(state, coords.get(c)) for c in JOINT_COORDINATES}
    return arms


def _external_forces(folder: Path, rows: list[dict]) -> dict:
    """The ground reactions through OpenSim's ExternalLoads reader, as forces of a model (an
    ExternalForce builds its force and point functions from the data when connected)."""
    loads = osim.ExternalLoads(str(folder / "gait2d_external_loads.xml"), True)
    grf = osim.Storage(str(folder / loads.getDataFileName()))
    loaded = osim.Model(str(folder / "gait2d.osim"))
    applied = []
    for i in range(loads.getSize()):
        ef = loads.get(i).clone()
        ef.setDataSource(grf)
        loaded.addForce(ef)
        applied.append(ef)
    loaded.initSystem()
    return {
        ef.getName(): {
            "body": ef.getAppliedToBodyName(),
            "force": [xy(ef.getForceAtTime(row["time"])) for row in rows],
            "point": [xy(ef.getPointAtTime(row["time"])) for row in rows],
        }
        for ef in applied
    }


if __name__ == "__main__":
    Path(sys.argv[2]).write_text(json.dumps(main(Path(sys.argv[1]))))
