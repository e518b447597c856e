"""A picture of a visual run's ParaView files rendered by OVITO (its Python module, PyPI
`ovito`), headless with the Tachyon renderer, which needs no GPU: proof that the files open in
a real viewer, and a still for a talk. OVITO reads the grains' collection (grains.pvd) as
particles with their radius and arrays; it does not read lines, so the contacts' collection is
for ParaView.
"""
from __future__ import annotations

from pathlib import Path

from penetration.publish.paraview_files import COLLECTIONS
from penetration.runtime import atomic_path


def screenshot(folder: str | Path, out: str | Path, frame: int | None = None, size=(640, 720)) -> dict:
    """Render one frame (the middle one by default) of `folder`'s grains.pvd, coloured by Speed,
    seen along z, into the PNG `out`; return what OVITO read."""
    from ovito.io import import_file
    from ovito.modifiers import ColorCodingModifier
    from ovito.vis import TachyonRenderer, Viewport

    pipeline = import_file(str(Path(folder) / COLLECTIONS["grains"]))
    frames = pipeline.source.num_frames
    frame = frames // 2 if frame is None else frame
    pipeline.modifiers.append(ColorCodingModifier(property="Speed", gradient=ColorCodingModifier.Viridis()))
    data = pipeline.compute(frame)
    pipeline.add_to_scene()
    viewport = Viewport(type=Viewport.Type.Top)
    viewport.zoom_all(size)
    with atomic_path(out) as tmp:
        viewport.render_image(filename=str(tmp.with_suffix(".png")), size=size, frame=frame,
                              renderer=TachyonRenderer())
        tmp.with_suffix(".png").replace(tmp)
    pipeline.remove_from_scene()
    return {"frames": frames, "frame": frame, "particles": int(data.particles.count),
            "time_s": float(data.attributes.get("Time", float("nan"))),
            "properties": sorted(data.particles.keys())}
