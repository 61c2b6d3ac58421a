"""A trajectory as an MDAnalysis Universe, for its analyses.

MDAnalysis has no centimetres or seconds: numbers are handed over as they
are, so its Angstrom read as cm and its ps as s, and its results come back
in the stream's units (an MSD in cm^2 against lags in s).  Positions are
kept unwrapped, as stored, unless wrap is asked for; the box is the
scene's L (x and y, periodic) by its gap (z, between the plates, which
MDAnalysis treats as periodic too: only x and y are ever wrapped here).
MDAnalysis holds coordinates in float32, whatever the stream's encoding.
"""
import numpy as np

from .frames import check_values


def to_mdanalysis(trajectory, wrap=False, t_from=None, t_to=None, every=1, velocities=True):
    """An MDAnalysis Universe holding the frames of a window of trajectory
    (a granular.Trajectory) in memory: one atom per grain (name and type
    'G', radius sigma/2), positions unwrapped or, with wrap, x and y
    wrapped into [0, L) as gframe xyz does, velocities when the stream has
    them and velocities is true, box dimensions (L, L, gap, 90, 90, 90)
    from the scene (gap 1 when the scene has none, as gframe xyz; no box
    when it has no L).  Every frame must hold finite positions within
    +-1e7 cm, and finite velocities when it has them (ValueError naming the
    frame and grain otherwise).  MDAnalysis keeps one frame interval: ts.time is
    the first frame's time plus the mean interval times the frame number
    (gransim's frames are evenly spaced to within one integration step).
    ImportError when MDAnalysis is not installed."""
    try:
        import MDAnalysis
        from MDAnalysis.coordinates.memory import MemoryReader
    except ImportError as e:
        raise ImportError("granular.to_mdanalysis needs MDAnalysis "
                          "(Debian: apt-get install python3-mdanalysis; or pip install MDAnalysis)") from e
    scene = trajectory.scene
    L = scene.float("L") if "L" in scene else None
    if wrap and not (L is not None and L > 0):
        raise ValueError("%s: the scene has no box side L to wrap into" % trajectory.paths[0])
    fields = ("pos", "vel") if velocities else ("pos",)
    times, pos, vel = [], [], []
    for frame in trajectory.window(t_from, t_to, every, fields=fields):
        check_values(frame, "pos")  # present, finite, within bounds: as the C tools
        if frame.vel is not None and velocities:
            check_values(frame, "vel")
        times.append(frame.time)
        pos.append(frame.pos)
        vel.append(frame.vel)
    if not pos:
        raise ValueError("%s: no frames in the window" % trajectory.paths[0])
    coords = np.stack(pos)
    if wrap:
        xy = coords[:, :, :2]
        xy -= L * np.floor(xy / L)
        xy[xy >= L] = 0.0  # -1e-17 wraps to L in rounding
    have_vel = velocities and all(v is not None for v in vel)
    dt = (times[-1] - times[0]) / (len(times) - 1) if len(times) > 1 else 1.0
    u = MDAnalysis.Universe.empty(coords.shape[1], trajectory=False, velocities=have_vel)
    u.load_new(coords.astype(np.float32), format=MemoryReader, order="fac", dt=dt, time_offset=times[0],
               dimensions=None if L is None else [L, L, scene.float("gap", 1.0), 90, 90, 90],
               velocities=np.stack(vel).astype(np.float32) if have_vel else None)
    u.add_TopologyAttr("names", ["G"] * u.atoms.n_atoms)
    u.add_TopologyAttr("types", ["G"] * u.atoms.n_atoms)
    u.add_TopologyAttr("radii", [scene.float("sigma", 0.44) / 2] * u.atoms.n_atoms)
    return u
