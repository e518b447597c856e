"""A LIGGGHTS restart with more atom types, so that a settled bed's grains can be retyped.

A restart fixes the number of atom types it was written with (the settle's `create_box 2`), and
LIGGGHTS has no command to raise it: `set ... type k` refuses k > ntypes. The table path of the
drops (contact_table.py) needs a type per grain size class, one for the intruder and one for
the walls. This module copies a restart with a larger count and changes nothing else: every
atom, its velocity, its contact history and every fix's stored state stay the same bytes.

The file layout is LIGGGHTS 3.8's read_restart.cpp (native byte order, int 4 and bigint 8
bytes, which its own header records): a header of (flag, value) pairs ending with -1, the group
names, the per-type arrays (none for atom_style granular, which stores per-atom masses), then
the force fields. Of those, two depend on the type count: the header's NTYPES, and the
granular pair style's `setflag` for each type pair i <= j. Both are rewritten here; anything
else unexpected (a hybrid atom style, per-type masses, a pair style other than `gran`) is
refused rather than guessed.
"""
from __future__ import annotations

import struct
from pathlib import Path

from penetration.runtime import atomic_path

# Header flags in read_restart.cpp's order, with how each value is stored: "s" a string (int
# length, then the bytes), otherwise a struct format.
_HEADER_KINDS = (["s", "i", "i", "i", "s", "q"] + ["i"] * 16
                 + ["s", "q", "i", "q", "i", "i", "q", "i", "i", "q", "i", "i", "q", "i", "i"] + ["d"] * 15)
_ATOM_STYLE_FLAG, _NTYPES_FLAG = 22, 24
_PAIR_FLAG = 0


class RestartFormatError(ValueError):
    """The restart is not laid out as this module expects; the message names the file."""


class _Reader:
    def __init__(self, data: bytes, path: Path):
        self.data, self.path, self.pos = data, path, 0

    def value(self, kind: str):
        try:
            if kind == "s":
                length = self.value("i")
                text = self.data[self.pos:self.pos + length]
                if len(text) != length:
                    raise struct.error("string runs past the end")
                self.pos += length
                return text.rstrip(b"\0").decode(errors="replace")
            (found,) = struct.unpack_from(kind, self.data, self.pos)
        except struct.error as error:
            raise RestartFormatError(f"{self.path}: truncated or not a LIGGGHTS restart ({error})") from None
        self.pos += struct.calcsize(kind)
        return found


def atom_types(path: Path) -> int:
    """The number of atom types a restart was written with."""
    return _layout(Path(path))["ntypes"]


def _layout(path: Path) -> dict:
    """Offsets of the two type-count-dependent parts of a restart."""
    reader = _Reader(path.read_bytes(), path)
    ntypes_at = ntypes = None
    while (flag := reader.value("i")) >= 0:
        if flag >= len(_HEADER_KINDS):
            raise RestartFormatError(f"{path}: unknown header flag {flag}; not a LIGGGHTS 3.8 restart")
        if flag == _NTYPES_FLAG:
            ntypes_at = reader.pos
        value = reader.value(_HEADER_KINDS[flag])
        if flag == _NTYPES_FLAG:
            ntypes = value
        if flag == _ATOM_STYLE_FLAG and value != "granular":
            raise RestartFormatError(f"{path}: atom style {value!r}, expected granular")
    if ntypes is None:
        raise RestartFormatError(f"{path}: the header gives no number of atom types")
    for _ in range(reader.value("i")):  # group names
        reader.value("s")
    if reader.value("i") >= 0:
        raise RestartFormatError(f"{path}: per-type arrays (masses) present; expected per-atom masses only")
    if reader.value("i") != _PAIR_FLAG or reader.value("s") != "gran":
        raise RestartFormatError(f"{path}: the first force field is not the granular pair style `gran`")
    reader.value("q")  # the contact model's hash code
    setflag_at = reader.pos
    for _ in range(ntypes * (ntypes + 1) // 2):
        reader.value("i")
    setflag_end = reader.pos
    if reader.value("i") != -1:
        raise RestartFormatError(f"{path}: force fields other than the pair style; not a bed of this workflow")
    return {"data": reader.data, "ntypes": ntypes, "ntypes_at": ntypes_at,
            "setflag_at": setflag_at, "setflag_end": setflag_end}


def with_atom_types(source: Path, target: Path, ntypes: int) -> None:
    """Write `source` to `target` with `ntypes` atom types (at least the restart's own).

    The new type pairs are marked as set, as `pair_coeff * *` marks them in the deck anyway.
    """
    layout = _layout(Path(source))
    if ntypes < layout["ntypes"]:
        raise RestartFormatError(f"{source}: has {layout['ntypes']} atom types; cannot reduce them to {ntypes}")
    data = layout["data"]
    pairs = ntypes * (ntypes + 1) // 2
    header = bytearray(data[:layout["setflag_at"]])
    struct.pack_into("i", header, layout["ntypes_at"], ntypes)
    with atomic_path(target) as out:
        Path(out).write_bytes(bytes(header) + struct.pack(f"{pairs}i", *[1] * pairs) + data[layout["setflag_end"]:])
