"""The files a visual run is seen through: ParaView's .vtp/.pvd (publish/paraview_files.py),
decoded back here and opened by OVITO, and the movie (publish/movie.py), counted frame by frame."""
import base64
import shutil
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from PIL import Image

from penetration.analysis import force_network as fn
from penetration.publish import movie, ovito_render, paraview_files
from test_force_network import CONTACT_COLUMNS, GRAIN_COLUMNS, GRAINS, IMPACT, REST, contacts, dump_text

pytestmark = pytest.mark.unit


@pytest.fixture
def frames(tmp_path):
    moved = [row[:3] + [row[3] - 0.002 * (row[0] == 5)] + row[4:] for row in GRAINS]
    (tmp_path / "grains.dump").write_text("".join(dump_text("atoms", step, GRAIN_COLUMNS, rows) for step, rows in
                                                  ((0, GRAINS), (1000, GRAINS), (2000, moved))))
    (tmp_path / "contacts.dump").write_text("".join(dump_text("local", step, CONTACT_COLUMNS, contacts(forces))
                                                    for step, forces in ((0, REST), (1000, IMPACT), (2000, IMPACT))))
    return fn.read_visual(tmp_path, timestep_s=1e-6)


def decoded(array: ET.Element) -> np.ndarray:
    dtype = {"Float64": "<f8", "Int64": "<i8", "Int32": "<i4"}[array.get("type")]
    raw = base64.b64decode(array.text)
    size = np.frombuffer(raw[:4], "<u4")[0]
    assert size == len(raw) - 4
    return np.frombuffer(raw[4:], dtype).reshape(-1, int(array.get("NumberOfComponents")))


def test_the_vtp_files_decode_to_the_frame(frames, tmp_path):
    out = tmp_path / "paraview"
    paths = paraview_files.write(frames, out, excess_factor=1.0)
    collection = ET.parse(paths["grains"]).getroot()
    entries = collection.find("Collection").findall("DataSet")
    assert [float(e.get("timestep")) for e in entries] == pytest.approx([0.0, 0.001, 0.002])
    grains = ET.parse(out / entries[1].get("file")).getroot()
    arrays = {a.get("Name"): decoded(a) for a in grains.iter("DataArray")}
    frame = frames[1]
    assert arrays["Points"][:, :2] == pytest.approx(frame.grains[["x", "y"]].to_numpy())
    assert (arrays["Points"][:, 2] == 0).all()
    assert arrays["Radius"].ravel() == pytest.approx(frame.grains["radius"].to_numpy())
    assert arrays["Speed"].ravel() == pytest.approx(np.hypot(frame.grains["vx"], frame.grains["vy"]))
    assert arrays["ContactForce"].ravel() == pytest.approx(fn.grain_force_N(frame))
    assert arrays["Intruder"].ravel().tolist() == [0, 0, 0, 0, 1]
    contacts_entry = ET.parse(paths["contacts"]).getroot().find("Collection").findall("DataSet")[1]
    lines = ET.parse(out / contacts_entry.get("file")).getroot()
    arrays = {a.get("Name"): decoded(a) for a in lines.iter("DataArray")}
    ids = frame.grains["id"].to_numpy()
    pairs = ids[arrays["connectivity"].ravel()].reshape(-1, 2)
    assert [tuple(p) for p in pairs] == list(IMPACT)
    assert arrays["offsets"].ravel().tolist() == [2, 4, 6, 8]
    assert arrays["ForceMagnitude"].ravel() == pytest.approx(list(IMPACT.values()))
    assert arrays["InChain"].ravel().tolist() == [1, 1, 1, 0]


def test_a_span_after_the_release_measures_loaded_contacts_from_the_bed_at_rest(frames, tmp_path):
    rest = fn.RestState.of(frames[0])
    paraview_files.write(frames[1:], tmp_path / "span", excess_factor=1.0, rest=rest)
    entry = ET.parse(tmp_path / "span" / "contacts.pvd").getroot().find("Collection").findall("DataSet")[0]
    arrays = {a.get("Name"): decoded(a) for a in ET.parse(tmp_path / "span" / entry.get("file")).getroot().iter("DataArray")}
    assert arrays["Loaded"].ravel().tolist() == [1, 1, 1, 0]   # as measured from the release's frame
    paraview_files.write(frames[1:], tmp_path / "own", excess_factor=1.0)
    entry = ET.parse(tmp_path / "own" / "contacts.pvd").getroot().find("Collection").findall("DataSet")[0]
    arrays = {a.get("Name"): decoded(a) for a in ET.parse(tmp_path / "own" / entry.get("file")).getroot().iter("DataArray")}
    assert arrays["Loaded"].ravel().tolist() == [0, 0, 0, 0]   # the impact's frame taken for rest: nothing added


def test_ovito_opens_the_grains_and_renders_a_picture(frames, tmp_path):
    paraview_files.write(frames, tmp_path / "paraview", excess_factor=1.0)
    seen = ovito_render.screenshot(tmp_path / "paraview", tmp_path / "ovito.png", frame=2, size=(160, 160))
    assert seen["frames"] == 3 and seen["particles"] == 5
    assert seen["time_s"] == pytest.approx(0.002)
    assert {"Radius", "Speed", "ContactForce", "Intruder"} <= set(seen["properties"])
    picture = np.asarray(Image.open(tmp_path / "ovito.png").convert("L"))
    assert picture.shape == (160, 160) and picture.std() > 5        # not a blank picture


def test_a_gif_movie_has_one_frame_per_dump_frame(frames, tmp_path):
    path = movie.render(frames, y_sup_m=0.006, box_x_m=0.1, out=tmp_path / "drop.gif", colour_by="force")
    assert Image.open(path).n_frames == len(frames)
    assert not list(tmp_path.glob(".*tmp*"))


def test_an_mp4_movie_has_one_frame_per_dump_frame(frames, tmp_path):
    # ffmpeg (and ffprobe) come with make setup (Makefile APT_PACKAGES).
    path = movie.render(frames, y_sup_m=0.006, box_x_m=0.1, out=tmp_path / "drop.mp4", frame_rate_hz=10)
    probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                            "stream=nb_read_frames,width,height", "-of", "csv=p=0", str(path)],
                           capture_output=True, text=True, check=True).stdout.strip()
    width, height, count = map(int, probe.split(","))
    assert count == len(frames) and width % 2 == 0 and height % 2 == 0


def test_without_ffmpeg_the_movie_is_a_gif(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    assert movie.movie_format() == "gif"
    monkeypatch.setattr(shutil, "which", lambda name: "/usr/bin/ffmpeg")
    assert movie.movie_format() == "mp4"


def test_an_unknown_colouring_is_refused(frames, tmp_path):
    with pytest.raises(ValueError, match="colour_by"):
        movie.render(frames, 0.006, 0.1, tmp_path / "drop.gif", colour_by="temperature")
