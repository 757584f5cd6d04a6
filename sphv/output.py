"""Run output: particle frames ParaView opens (VTU, one per frame, indexed by a PVD collection) and
checkpoints (NumPy .npz with the solver state and the run's metadata as JSON).

Frame fields (point data, SI): temperature (K), phase (0 solid, 1 mushy, 2 liquid), liquid_fraction,
velocity (m/s, 3-vector), pressure (Pa), von_mises (Pa, sqrt(3 J2) of the deviatoric stress),
plastic_strain, density (kg/m^3), material (0 drop, 1 substrate), attached (1: connected to the
substrate), pair_dissipation_heat and plastic_work (J/kg since the start: where the budget's pair
dissipation and plastic work went; sum m q is the budget's entry).  Checkpoints are written to a
temporary file and renamed, so the last good one survives a crash or Ctrl-C while writing.
"""
from __future__ import annotations

import json
import os
from pathlib import Path
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np


#: Every point-data field of a frame: name -> (SI unit, meaning); the docs' outputs page is generated from it
#: and ``tests/test_run.py`` checks that a frame holds no field it does not name.
FRAME_FIELDS = {
    "temperature": ("K", "temperature T"),
    "velocity": ("m/s", "velocity, a 3-vector (2D and (r, z): its third component 0)"),
    "density": ("kg/m^3", "density rho"),
    "material": ("1", "0 drop, 1 substrate"),
    "liquid_fraction": ("1", "liquid fraction f (phase-change scenes)"),
    "phase": ("1", "0 solid, 1 mushy, 2 liquid"),
    "pressure": ("Pa", "pressure P from the EOS"),
    "plastic_strain": ("1", "accumulated equivalent plastic strain"),
    "pair_dissipation_heat": ("J/kg", "heat from the pair dissipation since the start (sum m q: the budget's entry)"),
    "plastic_work": ("J/kg", "plastic work since the start"),
    "von_mises": ("Pa", "von Mises stress sqrt(3 J2) of the deviatoric stress"),
    "attached": ("1", "1: connected to the substrate (sphv.splat), 0: detached"),
}


def von_mises(S):
    S = np.asarray(S)
    J2 = 0.5 * np.sum(S[:, :3] ** 2, axis=1) + np.sum(S[:, 3:] ** 2, axis=1)
    return np.sqrt(3.0 * J2)


def frame_data(p, attached=None) -> dict:
    nr = p.n_real
    r = lambda k: p.fields[k][:nr]       # noqa: E731
    out = {"temperature": r("T"), "velocity": r("v"), "density": r("rho"), "material": r("mat").astype(np.int32)}
    if "f" in p:
        out["liquid_fraction"] = r("f")
    if "phase" in p:
        out["phase"] = r("phase").astype(np.int32)
    for key, name in (("P", "pressure"), ("eps_p", "plastic_strain"), ("q_diss", "pair_dissipation_heat"),
                      ("w_plastic", "plastic_work")):
        if key in p:
            out[name] = r(key)
    if "S" in p:
        out["von_mises"] = von_mises(r("S"))
    if attached is not None:
        out["attached"] = attached.astype(np.int32)
    return {k: np.ascontiguousarray(v, dtype=np.float64 if v.dtype.kind == "f" else np.int32) for k, v in out.items()}


def revolve(pts, data, copies: int):
    """An axisymmetric (r, z) frame revolved into a 3D point cloud: each ring at ``copies`` azimuths
    theta_k = 2 pi k / copies, (x, y, z) = (r cos theta, r sin theta, z), its velocity
    (v_r cos theta, v_r sin theta, v_z); scalars repeated."""
    th = 2.0 * np.pi * np.arange(copies) / copies
    c, s = np.repeat(np.cos(th), len(pts)), np.repeat(np.sin(th), len(pts))
    r, z = np.tile(pts[:, 0], copies), np.tile(pts[:, 1], copies)
    out = {}
    for k, v in data.items():
        if k == "velocity":
            vr, vz = np.tile(v[:, 0], copies), np.tile(v[:, 1], copies)
            out[k] = np.ascontiguousarray(np.c_[vr * c, vr * s, vz])
        else:
            out[k] = np.ascontiguousarray(np.tile(v, copies))
    return np.ascontiguousarray(np.c_[r * c, r * s, z]), out


class FrameWriter:
    """Writes ``DIR/frames/frame_NNNNN.vtu`` and keeps ``DIR/particles.pvd`` up to date; with
    ``revolve`` > 0 (an axisymmetric run) also the frames revolved into 3D point clouds of that many
    azimuthal copies, ``DIR/frames3d/`` and ``DIR/particles3d.pvd``."""

    def __init__(self, out: Path, frames=None, revolve: int = 0):
        self.out = Path(out)
        (self.out / "frames").mkdir(parents=True, exist_ok=True)
        self.frames = list(frames or [])       # (time, relative file name)
        self.revolve = int(revolve)
        if self.revolve:
            (self.out / "frames3d").mkdir(parents=True, exist_ok=True)

    def write(self, p, t: float, attached=None) -> Path:
        i = len(self.frames)
        name = f"frames/frame_{i:05d}.vtu"
        pts = np.ascontiguousarray(p.fields["x"][:p.n_real], dtype=np.float64)
        cells = [("vertex", np.arange(len(pts), dtype=np.int64)[:, None])]
        data = frame_data(p, attached)
        meshio.write(self.out / name, meshio.Mesh(pts, cells, point_data=data), binary=True)
        self.frames.append((float(t), name))
        self._pvd()
        if self.revolve:
            p3, d3 = revolve(pts, data, self.revolve)
            c3 = [("vertex", np.arange(len(p3), dtype=np.int64)[:, None])]
            meshio.write(self.out / name.replace("frames/", "frames3d/"), meshio.Mesh(p3, c3, point_data=d3),
                         binary=True)
            self._pvd(revolved=True)
        return self.out / name

    def _pvd(self, revolved=False):
        files = [(t, f.replace("frames/", "frames3d/") if revolved else f) for t, f in self.frames]
        rows = "\n".join(f'    <DataSet timestep="{t:.9e}" group="" part="0" file={quoteattr(f)}/>'
                         for t, f in files)
        text = ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
                f"  <Collection>\n{rows}\n  </Collection>\n</VTKFile>\n")
        name = "particles3d.pvd" if revolved else "particles.pvd"
        tmp = self.out / f"{name}.tmp"
        tmp.write_text(text)
        os.replace(tmp, self.out / name)


def save_checkpoint(path: Path, state: dict, meta: dict) -> Path:
    """Solver ``state`` (see :meth:`sphv.solver.Solver.state`) and JSON-able ``meta``, atomically."""
    path = Path(path)
    arrays = {f"field:{k}": v for k, v in state["fields"].items()}
    if state["x_built"] is not None:
        arrays["x_built"] = state["x_built"]
    rest = {k: v for k, v in state.items() if k not in ("fields", "x_built")}
    arrays["meta"] = np.frombuffer(json.dumps({"solver": rest, "run": meta}).encode(), dtype=np.uint8)
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez(tmp, **arrays)
    os.replace(tmp, path)
    return path


def load_checkpoint(path) -> tuple[dict, dict]:
    from .errors import InputError
    path = Path(path)
    if not path.is_file():
        raise InputError("checkpoint not found", file=str(path))
    try:
        with np.load(path) as z:
            meta = json.loads(bytes(z["meta"]).decode())
            fields = {k[6:]: z[k].copy() for k in z.files if k.startswith("field:")}
            x_built = z["x_built"].copy() if "x_built" in z.files else None
    except (ValueError, KeyError, OSError) as exc:
        raise InputError(f"not an sphv checkpoint ({exc.__class__.__name__})", file=str(path)) from None
    state = {"fields": fields, "x_built": x_built, **meta["solver"]}
    return state, meta["run"]
